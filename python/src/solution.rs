//! `evasolve.Solution`: a solved task as arrays, with the columns of `trajectory.csv`, the
//! content of `summary.json`, and the verification.

use std::sync::{Arc, OnceLock};

use evasolve::solve::Solution;
use evasolve::task::Task;
use numpy::{PyArray1, PyArrayDyn};
use pyo3::exceptions::{PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::output;
use crate::errors::{to_py, Stage};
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
}

impl PySolution {
    pub(crate) fn new(owner: PyTask, sol: Solution) -> PySolution {
        PySolution {
            task: Arc::clone(&owner.task),
            owner,
            sol,
            table: OnceLock::new(),
            verdict: OnceLock::new(),
        }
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

    fn joints<'py>(&self, py: Python<'py>, flat: &[f64]) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, flat.to_vec(), &[self.sol.len(), self.sol.nv])
    }

    fn column_at<'py>(&self, py: Python<'py>, c: usize) -> Bound<'py, PyArray1<f64>> {
        let (names, values) = self.table();
        PyArray1::from_vec(py, values.iter().skip(c).step_by(names.len()).copied().collect())
    }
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
        let joints = evasolve::report::summarise(&self.task, &self.sol);
        to_python(py, &evasolve::report::summary_json(&self.task, &self.sol, &joints))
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
