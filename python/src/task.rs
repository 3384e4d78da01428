//! `evasolve.Task`: a task read from a YAML file or built from a dictionary with the same keys,
//! and `solve`, which gives an [`crate::solution::PySolution`].

use std::path::PathBuf;
use std::sync::Arc;

use evasolve::sweep::portable::{self, Reader, Writer};
use evasolve::task::{SampleFiles, Task};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

use crate::errors::{bad_argument, to_py, Stage};
use crate::model::PyModel;
use crate::restorer;
use crate::solution::PySolution;

/// What `from_dict` calls the dictionary in messages, in place of a file name.
const DICT_FILE: &str = "<dict>";

/// A task ready to solve: robot, controlled frame, path over time, redundancy resolution and
/// loads, read and checked as `evasolve solve` reads a task file.
#[pyclass(name = "Task", module = "evasolve", frozen)]
pub struct PyTask {
    pub(crate) task: Arc<Task>,
    /// The task's keys as a YAML document, and the folder its relative paths start from: what
    /// `with_values` changes and builds again.
    doc: Arc<serde_yaml::Value>,
    dir: PathBuf,
}

impl PyTask {
    pub(crate) fn share(&self) -> PyTask {
        PyTask {
            task: Arc::clone(&self.task),
            doc: Arc::clone(&self.doc),
            dir: self.dir.clone(),
        }
    }
}

impl PyTask {
    /// The task as bytes that carry every file it reads (its robot, crew, suit and samples
    /// files), read here; the warnings as they are, so that the task built again from them
    /// gives the same summary.
    pub(crate) fn state(&self) -> evasolve::Result<Vec<u8>> {
        let doc = evasolve::sweep::study::inline_files(&self.doc, &self.dir)?;
        let samples = SampleFiles::of_document(&doc, &self.dir);
        let robot = &self.task.robot_file;
        let robot_text = std::fs::read_to_string(robot).map_err(|e| {
            evasolve::Error::input(
                robot.display().to_string(),
                "",
                format!("cannot be read to send the task to another process ({e})"),
            )
        })?;
        let mut w = Writer::new("task");
        w.str(&self.task.file).str(&self.dir.to_string_lossy());
        w.str(&serde_yaml::to_string(&doc).unwrap_or_default());
        w.str(&robot.to_string_lossy()).str(&robot_text);
        portable::write_samples(&mut w, &samples)?;
        w.strs(&self.task.warnings);
        Ok(w.finish())
    }

    /// The task that [`PyTask::state`] wrote, built without reading a file.
    pub(crate) fn from_state(bytes: &[u8]) -> evasolve::Result<PyTask> {
        let mut r = Reader::new(bytes, "task")?;
        let (file, dir, doc_text) = (r.str()?, PathBuf::from(r.str()?), r.str()?);
        let (robot_file, robot_text) = (r.str()?, r.str()?);
        let samples = portable::read_samples(&mut r)?;
        let warnings = r.strs()?;
        r.end()?;
        let doc: serde_yaml::Value = serde_yaml::from_str(&doc_text).map_err(|e| r.bad(&e.to_string()))?;
        let robot = evasolve::parsers::urdf::parse(&robot_text, &robot_file)?;
        let mut task = evasolve::task::from_value_with(&doc, &file, &dir, Some(&robot), &samples)?;
        task.warnings = warnings;
        Ok(PyTask {
            task: Arc::new(task),
            doc: Arc::new(doc),
            dir,
        })
    }
}

/// A dictionary as the YAML document of a task.
fn document(values: &Bound<'_, PyDict>) -> PyResult<serde_yaml::Value> {
    let json = to_json(values.as_any(), "")?;
    serde_yaml::to_value(&json).map_err(|e| bad_argument(DICT_FILE, format!("cannot be written as a task: {e}")))
}

/// A dictionary value as JSON, with `place` (the dotted key) named when it cannot be one.
fn to_json(value: &Bound<'_, PyAny>, place: &str) -> PyResult<Value> {
    if value.is_none() {
        return Ok(Value::Null);
    }
    if value.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(Value::String(value.extract()?));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in dict.iter() {
            let key: String = k.extract().map_err(|_| {
                bad_argument(
                    place_or_top(place),
                    format!(
                        "the key {}, not a string",
                        k.repr().map(|r| r.to_string()).unwrap_or_default()
                    ),
                )
            })?;
            let inner = if place.is_empty() {
                key.clone()
            } else {
                format!("{place}.{key}")
            };
            map.insert(key, to_json(&v, &inner)?);
        }
        return Ok(Value::Object(map));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() || is_ndarray(value) {
        let items: Vec<Bound<'_, PyAny>> = value.try_iter()?.collect::<PyResult<_>>()?;
        return items
            .iter()
            .enumerate()
            .map(|(i, v)| to_json(v, &format!("{}[{i}]", place_or_top(place))))
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array);
    }
    if value.is_instance_of::<PyInt>() {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(Value::from(i));
        }
    }
    if value.is_instance_of::<PyFloat>() || value.hasattr("__float__")? {
        let x: f64 = value
            .extract()
            .or_else(|_| value.call_method0("__float__")?.extract())?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| bad_argument(place_or_top(place), format!("{x}, where every number must be finite")));
    }
    Err(bad_argument(
        place_or_top(place),
        format!(
            "a value of type {}, which a task cannot hold (use numbers, strings, lists and dictionaries)",
            value.get_type().name()?
        ),
    ))
}

fn place_or_top(place: &str) -> &str {
    if place.is_empty() {
        DICT_FILE
    } else {
        place
    }
}

fn is_ndarray(value: &Bound<'_, PyAny>) -> bool {
    value.hasattr("ndim").unwrap_or(false)
        && value.hasattr("tolist").unwrap_or(false)
        && !value
            .getattr("ndim")
            .and_then(|n| n.extract::<usize>())
            .is_ok_and(|n| n == 0)
}

/// An error about the YAML text `from_dict` wrote, told of the dictionary: without the text's
/// line and column (the key names the place), paths relative to the working directory.
fn dict_error(err: evasolve::Error) -> evasolve::Error {
    let evasolve::Error::Input { file, place, msg } = err else {
        return err;
    };
    let mut rest = place.as_str();
    if let Some(after) = rest.strip_prefix("line ") {
        let digits = after.find(|c: char| !c.is_ascii_digit()).unwrap_or(after.len());
        rest = after[digits..].trim_start_matches(", ");
        if let Some(col) = rest.strip_prefix("column ") {
            let digits = col.find(|c: char| !c.is_ascii_digit()).unwrap_or(col.len());
            rest = col[digits..].trim_start_matches(", ");
        }
    }
    let msg = if file == DICT_FILE {
        msg.replace("relative to the task file", "relative to the working directory")
    } else {
        msg
    };
    evasolve::Error::input(file, rest, msg)
}

#[pymethods]
impl PyTask {
    /// Reads and checks the task file at `path` (YAML, as `evasolve solve` takes); the robot
    /// path in it is relative to the task file. Raises InputError naming the file, the line or
    /// key and what is wrong.
    #[new]
    fn new(py: Python<'_>, path: PathBuf) -> PyResult<PyTask> {
        let task = py
            .detach(|| evasolve::task::load(&path))
            .map_err(|e| to_py(e, Stage::Read))?;
        let file = path.display().to_string();
        let doc = std::fs::read_to_string(&path)
            .ok()
            .and_then(|text| serde_yaml::from_str(&text).ok())
            .ok_or_else(|| bad_argument(&file, "changed while it was read"))?;
        let dir = path.parent().map(PathBuf::from).unwrap_or_default();
        Ok(PyTask {
            task: Arc::new(task),
            doc: Arc::new(doc),
            dir,
        })
    }

    /// A task from a dictionary with the keys of a task file (nested dictionaries for nested
    /// keys, strings such as "30 deg" where the file takes them); the robot path is relative to
    /// the working directory. Messages name `<dict>` and the key.
    #[staticmethod]
    fn from_dict(py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<PyTask> {
        let mut doc = document(values)?;
        if doc.get("name").is_none() {
            evasolve::task::builder::set_key(&mut doc, "name", "task".into()).map_err(|e| to_py(e, Stage::Read))?;
        }
        // Relative paths joined to an empty folder stay relative: to the working directory.
        let dir = PathBuf::new();
        let task = py
            .detach(|| evasolve::task::from_value(&doc, DICT_FILE, &dir, None))
            .map_err(|e| to_py(dict_error(e), Stage::Read))?;
        Ok(PyTask {
            task: Arc::new(task),
            doc: Arc::new(doc),
            dir,
        })
    }

    /// A copy of the task with some keys set, dotted for nested ones:
    /// `t.with_values({"path.radius": 0.1, "initial.knee": "50 deg", "rate": 200})`. The copy
    /// is checked as a task file would be; the robot is read again only when `robot` is set.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<PyTask> {
        let mut doc = (*self.doc).clone();
        let mut robot = false;
        for (k, v) in values.iter() {
            let key: String = k
                .extract()
                .map_err(|_| bad_argument("with_values", "every key must be a string such as 'path.radius'"))?;
            let value = serde_yaml::to_value(to_json(&v, &key)?)
                .map_err(|e| bad_argument(&key, format!("cannot be written as a task value: {e}")))?;
            evasolve::task::builder::set_key(&mut doc, &key, value).map_err(|e| to_py(e, Stage::Read))?;
            robot |= key == "robot";
        }
        let (file, dir) = (self.task.file.clone(), self.dir.clone());
        let model = (!robot).then_some(&self.task.model);
        let task = py
            .detach(|| evasolve::task::from_value(&doc, &file, &dir, model))
            .map_err(|e| to_py(dict_error(e), Stage::Read))?;
        Ok(PyTask {
            task: Arc::new(task),
            doc: Arc::new(doc),
            dir: self.dir.clone(),
        })
    }

    /// Solves the task over its whole duration (without the GIL), with the task's `optimize:`
    /// when it has one (the solution's `optimization` then holds what it bought). Raises
    /// SolveError at a singular posture, a target out of reach or a path error beyond
    /// `max_path_error`.
    fn solve(&self, py: Python<'_>) -> PyResult<PySolution> {
        let task = Arc::clone(&self.task);
        if task.optimize.is_some() {
            // `optimize:` as `evasolve solve` runs it: the optimiser's solves, then the best
            // motion solved with the task's own settings; its diagnostics go with the solution.
            let (sol, json) = py
                .detach(|| {
                    evasolve::optimize::solve_optimized(&task, &mut |_, _| std::ops::ControlFlow::Continue(()))
                        .map(|(sol, outcome, best)| (sol, outcome.json(&task, &best)))
                })
                .map_err(|e| to_py(e, Stage::Compute))?;
            return Ok(PySolution::new(self.share(), sol).with_optimization(json));
        }
        let sol = py
            .detach(|| evasolve::solve::solve(&task))
            .map_err(|e| to_py(e, Stage::Compute))?;
        Ok(PySolution::new(self.share(), sol))
    }

    /// Pickling: the task as bytes that carry its robot, crew, suit and samples files, so that
    /// a process without them (a Dask or Ray worker) builds the same task.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let state = py.detach(|| self.state()).map_err(|e| to_py(e, Stage::Read))?;
        Ok((restorer(py, "task")?, (PyBytes::new(py, &state),)))
    }

    /// The task that pickling wrote (`pickle` calls this).
    #[staticmethod]
    fn _from_state(py: Python<'_>, state: &[u8]) -> PyResult<PyTask> {
        py.detach(|| PyTask::from_state(state))
            .map_err(|e| to_py(e, Stage::Read))
    }

    /// The task's name (the file stem unless the task gives `name`).
    #[getter]
    fn name(&self) -> &str {
        &self.task.name
    }

    /// The task file as given (`<dict>` for `from_dict`).
    #[getter]
    fn file(&self) -> &str {
        &self.task.file
    }

    /// The URDF file of the robot.
    #[getter]
    fn robot_file(&self) -> String {
        self.task.robot_file.display().to_string()
    }

    /// The robot, as `Model` reads it.
    #[getter]
    fn model(&self) -> PyModel {
        PyModel::of_task(self.share(), self.robot_file())
    }

    /// The controlled frame.
    #[getter]
    fn frame(&self) -> &str {
        &self.task.model.frames[self.task.frame].name
    }

    /// Duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.task.duration
    }

    /// Output samples per second.
    #[getter]
    fn rate(&self) -> f64 {
        self.task.rate
    }

    /// Number of output samples of a solve (one at t = 0 and one every 1/rate).
    #[getter]
    fn samples(&self) -> usize {
        evasolve::solve::sample_count(&self.task)
    }

    /// Gravity (m/s^2, world axes).
    #[getter]
    fn gravity(&self) -> [f64; 3] {
        let g = self.task.loads.gravity;
        [g.x, g.y, g.z]
    }

    /// Initial joint values (rad or m).
    #[getter]
    fn q0(&self) -> Vec<f64> {
        self.task.q0.clone()
    }

    fn __repr__(&self) -> String {
        let t = &self.task;
        format!(
            "<evasolve.Task '{}': robot '{}' ({} dof), frame '{}', {} s at {} Hz ({} samples)>",
            t.name,
            t.model.name,
            t.model.nv(),
            self.frame(),
            t.duration,
            t.rate,
            self.samples()
        )
    }
}
