//! `evasolve.Solution`: a solved task as arrays, with the columns of `trajectory.csv`, the
//! content of `summary.json`, and the verification.

use std::sync::{Arc, OnceLock};

use evasolve::solve::{Solution, Track};
use evasolve::sweep::portable::{Reader, Writer};
use evasolve::task::Task;
use numpy::{PyArray1, PyArrayDyn};
use pyo3::exceptions::{PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::arrays::output;
use crate::errors::{to_py, Stage};
use crate::restorer;
use crate::task::PyTask;

/// A solved task, sample by sample: `time` (k), `q`, `qd`, `qdd`, `tau` (k x dof), and every
/// column of the `trajectory.csv` that `evasolve solve` writes, by its name (`s["ee.x"]`).
#[pyclass(name = "Solution", module = "evasolve", frozen)]
pub struct PySolution {
    owner: PyTask,
    task: Arc<Task>,
    sol: Solution,
    /// The CSV's column names and its numbers, row-major (filled on first use).
    table: OnceLock<(Vec<String>, Vec<f64>)>,
    verdict: OnceLock<evasolve::feasibility::Verdict>,
    /// With `optimize:`, what the optimisation bought (summary.json's `optimize`).
    optimization: Option<serde_json::Value>,
}

impl PySolution {
    pub(crate) fn new(owner: PyTask, sol: Solution) -> PySolution {
        PySolution {
            task: Arc::clone(&owner.task),
            owner,
            sol,
            table: OnceLock::new(),
            verdict: OnceLock::new(),
            optimization: None,
        }
    }

    /// The solution of an optimised task, with the optimiser's report.
    pub(crate) fn with_optimization(mut self, json: serde_json::Value) -> PySolution {
        self.optimization = Some(json);
        self
    }

    fn table(&self) -> &(Vec<String>, Vec<f64>) {
        self.table.get_or_init(|| {
            let header = evasolve::report::csv_header(&self.task);
            let names = header.trim_end().split(',').map(str::to_string).collect();
            let mut rows = evasolve::report::RowMaker::new(&self.task);
            let mut values = Vec::with_capacity(self.sol.len() * rows.width());
            for k in 0..self.sol.len() {
                rows.push(&self.sol, k, &mut values);
            }
            (names, values)
        })
    }

    /// The feasibility verdict (computed on first use).
    fn assessment(&self) -> &evasolve::feasibility::Verdict {
        self.verdict
            .get_or_init(|| evasolve::feasibility::assess_task(&self.task, &self.sol, None).verdict)
    }

    /// A samples x joints array of a flat samples x nv series. A free base's six coordinates
    /// (ahead of the joints) are left out, as in trajectory.csv, whose `root.*` columns give
    /// the base's pose and twist (`solution["root.x"]`, ...).
    fn joints<'py>(&self, py: Python<'py>, flat: &[f64]) -> Bound<'py, PyArrayDyn<f64>> {
        let (nv, nb) = (self.sol.nv, self.task.model.base_dofs);
        let values: Vec<f64> = flat
            .chunks(nv.max(1))
            .flat_map(|row| row[nb.min(row.len())..].iter().copied())
            .collect();
        output(py, values, &[self.sol.len(), nv - nb.min(nv)])
    }

    fn column_at<'py>(&self, py: Python<'py>, c: usize) -> Bound<'py, PyArray1<f64>> {
        let (names, values) = self.table();
        PyArray1::from_vec(py, values.iter().skip(c).step_by(names.len()).copied().collect())
    }
}

/// Appends 3-vectors (or 6-vectors) to `w` as one list of numbers.
fn write_points<const N: usize>(w: &mut Writer, v: &[nalgebra::SVector<f64, N>]) {
    let flat: Vec<f64> = v.iter().flat_map(|p| p.iter().copied()).collect();
    w.f64s(&flat);
}

/// The vectors that [`write_points`] wrote.
fn read_points<const N: usize>(r: &mut Reader<'_>) -> evasolve::Result<Vec<nalgebra::SVector<f64, N>>> {
    let flat = r.f64s()?;
    if flat.len() % N != 0 {
        return Err(r.bad(&format!("{} numbers are not {N}-vectors", flat.len())));
    }
    Ok(flat.chunks_exact(N).map(nalgebra::SVector::from_column_slice).collect())
}

/// A solution as bytes: every series and number, by their exact bits.
fn write_solution(w: &mut Writer, s: &Solution) {
    w.u64(s.nv as u64);
    for v in [
        &s.time,
        &s.q,
        &s.qd,
        &s.qdd,
        &s.tau,
        &s.position_error,
        &s.orientation_error,
    ] {
        w.f64s(v);
    }
    write_points(w, &s.ee);
    write_points(w, &s.target);
    w.f64(s.sigma_min).f64(s.sigma_min_time).f64(s.max_damping);
    w.count(s.effectors.len());
    for t in &s.effectors {
        w.str(&t.link);
        write_points(w, &t.ee);
        write_points(w, &t.target);
        w.f64s(&t.position_error).f64s(&t.orientation_error);
    }
    write_points(w, &s.grip);
    w.f64s(&s.contact);
    w.u64(s.steps as u64).u64(s.most_substeps as u64);
}

/// The solution that [`write_solution`] wrote.
fn read_solution(r: &mut Reader<'_>) -> evasolve::Result<Solution> {
    let nv = r.u64()? as usize;
    let mut series = Vec::with_capacity(7);
    for _ in 0..7 {
        series.push(r.f64s()?);
    }
    let [time, q, qd, qdd, tau, position_error, orientation_error]: [Vec<f64>; 7] =
        series.try_into().expect("seven series");
    let (ee, target) = (read_points(r)?, read_points(r)?);
    let (sigma_min, sigma_min_time, max_damping) = (r.f64()?, r.f64()?, r.f64()?);
    let mut effectors = Vec::new();
    for _ in 0..r.count()? {
        effectors.push(Track {
            link: r.str()?,
            ee: read_points(r)?,
            target: read_points(r)?,
            position_error: r.f64s()?,
            orientation_error: r.f64s()?,
        });
    }
    let grip = read_points(r)?;
    let contact = r.f64s()?;
    let (steps, most_substeps) = (r.u64()? as usize, r.u64()? as usize);
    if [&q, &qd, &qdd, &tau].iter().any(|v| v.len() != time.len() * nv) {
        return Err(r.bad("the joint series do not have samples x dof numbers"));
    }
    Ok(Solution {
        nv,
        time,
        q,
        qd,
        qdd,
        tau,
        ee,
        target,
        position_error,
        orientation_error,
        sigma_min,
        sigma_min_time,
        max_damping,
        effectors,
        grip,
        contact,
        steps,
        most_substeps,
    })
}

/// A JSON value as the Python object `json.loads` gives.
fn to_python<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).expect("JSON of plain values");
    py.import("json")?.call_method1("loads", (text,))
}

#[pymethods]
impl PySolution {
    /// Sample times (s), length k.
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.sol.time)
    }

    /// Joint values (rad or m), k x dof.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.joints(py, &self.sol.q)
    }

    /// Joint velocities (rad/s or m/s), k x dof.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.joints(py, &self.sol.qd)
    }

    /// Joint accelerations (rad/s^2 or m/s^2), k x dof.
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.joints(py, &self.sol.qdd)
    }

    /// Joint torques (N m, N for prismatic joints), k x dof.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.joints(py, &self.sol.tau)
    }

    /// The names of the trajectory.csv columns, in its order: `time`, `q.<joint>`, `qd.<joint>`,
    /// `qdd.<joint>`, `tau.<joint>`, `ee.x`, `ee.y`, `ee.z`, `path_error`, `orientation_error`.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.table().0.clone()
    }

    /// The column called `name`, length k.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let names = &self.table().0;
        match names.iter().position(|c| c == name) {
            Some(c) => Ok(self.column_at(py, c)),
            None => Err(PyKeyError::new_err(format!(
                "no column '{name}' in the solution of {}{}",
                self.task.name,
                evasolve::model::did_you_mean(evasolve::model::closest(name, names.iter().map(String::as_str)))
            ))),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        self.table().0.iter().any(|c| c == name)
    }

    /// Number of samples.
    fn __len__(&self) -> usize {
        self.sol.len()
    }

    /// The task that was solved.
    #[getter]
    fn task(&self) -> PyTask {
        self.owner.share()
    }

    /// The content of the summary.json that `evasolve solve` writes, as a dictionary: run
    /// facts, per-joint extremes with their times, limits, margins and violations.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = py.detach(|| {
            let joints = evasolve::report::summarise(&self.task, &self.sol);
            let mut json = evasolve::report::summary_json(&self.task, &self.sol, &joints);
            if let (Some(o), Some(map)) = (&self.optimization, json.as_object_mut()) {
                map.insert("optimize".into(), o.clone());
            }
            json
        });
        to_python(py, &json)
    }

    /// For a task with `optimize:`, what the optimisation bought, as summary.json's
    /// `optimize` gives it: the objective, the warm start's and the optimum's largest share
    /// (with the joint and time), iterations, solves, the KKT residual, whether it converged,
    /// and the time; `None` for a task without it.
    #[getter]
    fn optimization<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.optimization.as_ref().map(|o| to_python(py, o)).transpose()
    }

    /// The payload's clearance from the body, as summary.json's `clearance` gives it: the
    /// smallest distance (m, negative: a penetration), the segment, the payload and the time,
    /// the links left out and why, and whether it was judged; `None` for a task with no payload.
    #[getter]
    fn clearance<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let json = py.detach(|| {
            let joints = evasolve::report::summarise(&self.task, &self.sol);
            evasolve::report::summary_json(&self.task, &self.sol, &joints)
        });
        json.get("clearance").map(|c| to_python(py, c)).transpose()
    }

    /// The verdict: `feasible` (every joint judged or waived, nothing fails), `not_feasible`
    /// or `undetermined` (nothing judged fails, something was not judged); the reasons are in
    /// `summary["headline"]` and `summary["unjudged"]`.
    #[getter]
    fn verdict(&self) -> &'static str {
        self.assessment().status.key()
    }

    /// True only for the `feasible` verdict.
    #[getter]
    fn feasible(&self) -> bool {
        self.assessment().feasible
    }

    /// Runs the checks of `evasolve verify` (kinematic replay, dynamic replay by an adaptive
    /// integrator, Kane's torques against M qdd + h) without the GIL, and returns the content
    /// of verify.json: `passed`, and `checks`, each with `name`, `value`, `tolerance`, `unit`
    /// and `passed`. Raises SolveError when the replay itself cannot be carried out.
    fn verify<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let replay = py
            .detach(|| evasolve::verify::verify(&self.task, &self.sol))
            .map_err(|e| to_py(e, Stage::Compute))?;
        to_python(py, &evasolve::verify::json(&replay))
    }

    /// The columns as a pandas DataFrame with the CSV's column names. Raises ImportError when
    /// pandas is not installed.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            if e.is_instance_of::<PyImportError>(py) {
                PyImportError::new_err("Solution.to_pandas needs pandas, which is not installed (pip install pandas)")
            } else {
                e
            }
        })?;
        let columns = PyDict::new(py);
        for (c, name) in self.table().0.iter().enumerate() {
            columns.set_item(name, self.column_at(py, c))?;
        }
        pandas.call_method1("DataFrame", (columns,))
    }

    /// Pickling: the task's bytes (with its files) and every series by its exact bits, so that
    /// a solution solved on a worker comes back whole without being solved again.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let state = py
            .detach(|| {
                let mut w = Writer::new("solution");
                w.bytes(&self.owner.state()?);
                write_solution(&mut w, &self.sol);
                let optimization = self.optimization.as_ref().map(|o| o.to_string()).unwrap_or_default();
                w.str(&optimization);
                Ok::<_, evasolve::Error>(w.finish())
            })
            .map_err(|e| to_py(e, Stage::Read))?;
        Ok((restorer(py, "solution")?, (PyBytes::new(py, &state),)))
    }

    /// The solution that pickling wrote (`pickle` calls this).
    #[staticmethod]
    fn _from_state(py: Python<'_>, state: &[u8]) -> PyResult<PySolution> {
        py.detach(|| {
            let mut r = Reader::new(state, "solution")?;
            let task = PyTask::from_state(r.bytes()?)?;
            let sol = read_solution(&mut r)?;
            let optimization = r.str()?;
            r.end()?;
            let solution = PySolution::new(task, sol);
            Ok(match optimization.as_str() {
                "" => solution,
                text => solution.with_optimization(serde_json::from_str(text).map_err(|e| {
                    evasolve::Error::input(
                        "<pickle>",
                        "solution",
                        format!("the optimisation's report is not JSON ({e})"),
                    )
                })?),
            })
        })
        .map_err(|e| to_py(e, Stage::Read))
    }

    fn __repr__(&self) -> String {
        let (sol, model) = (&self.sol, &self.task.model);
        let n = sol.nv;
        let mut peak = (0.0f64, 0usize);
        for (i, t) in sol.tau.iter().enumerate() {
            if t.abs() > peak.0 {
                peak = (t.abs(), i % n.max(1));
            }
        }
        let worst = sol.position_error.iter().fold(0.0f64, |a, &b| a.max(b));
        let peak_text = match model.dofs.get(peak.1) {
            Some(d) => format!("peak |tau| {:.3} at {}", peak.0, d.name),
            None => "no joints".to_string(),
        };
        format!(
            "<evasolve.Solution of '{}': {} samples over {} s, {} dof, {}, path error up to {:.2e} m>",
            self.task.name,
            sol.len(),
            sol.time.last().copied().unwrap_or(0.0),
            n,
            peak_text,
            worst
        )
    }
}
