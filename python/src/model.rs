//! `evasolve.Model`: a robot read from URDF, and the engines on it (inverse dynamics, mass
//! matrix, forward dynamics, frame poses and Jacobians, centre of mass), one state or a batch.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use evasolve::algorithm::kane::Loads;
use evasolve::algorithm::kinematics;
use evasolve::sweep::portable::{Reader, Writer};
use evasolve::Data;
use evasolve::Model;
use nalgebra::Matrix6xX;
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::arrays::{batch_shape, output, same_count, states, vector3, States};
use crate::errors::{bad_argument, to_py, to_py_at, Stage};
use crate::restorer;
use crate::task::PyTask;

type Arg<'py> = Bound<'py, PyAny>;
type Vec3Arg<'a, 'py> = Option<&'a Bound<'py, PyAny>>;

/// A robot read from a URDF file: its degrees of freedom, frames and inertias.
///
/// Arrays are float64, SI units, radians. Every method takes one state as 1-D arrays of length
/// `dof`, or a batch as 2-D arrays with one state a row (looped over in Rust without the GIL),
/// and returns one result or a batch of them.
#[pyclass(name = "Model", module = "evasolve", frozen)]
pub struct PyModel {
    pub(crate) model: Arc<Model>,
    file: String,
    /// Scratch for single calls, so that they allocate nothing in the engines; a call that finds
    /// it in use (another thread) takes fresh scratch.
    data: Mutex<Data>,
    /// What pickling sends: the URDF text, or the task whose robot this is (with its payload).
    origin: Origin,
}

/// Where a model came from, as pickling sends it.
enum Origin {
    Urdf(Arc<String>),
    Task(PyTask),
}

impl PyModel {
    fn with_origin(model: Model, file: String, origin: Origin) -> PyModel {
        let data = Mutex::new(Data::new(&model));
        PyModel {
            model: Arc::new(model),
            file,
            data,
            origin,
        }
    }

    /// The robot of `task` (its payload on), named by its URDF `file`.
    pub(crate) fn of_task(task: PyTask, file: String) -> PyModel {
        PyModel::with_origin(task.task.model.clone(), file, Origin::Task(task))
    }

    /// The model as bytes: its file's name, and its URDF text or its task's bytes.
    fn state(&self) -> evasolve::Result<Vec<u8>> {
        let mut w = Writer::new("model");
        w.str(&self.file);
        match &self.origin {
            Origin::Urdf(text) => w.u64(0).str(text),
            Origin::Task(task) => w.u64(1).bytes(&task.state()?),
        };
        Ok(w.finish())
    }

    /// The model that [`PyModel::state`] wrote, built without reading a file.
    fn from_state(bytes: &[u8]) -> evasolve::Result<PyModel> {
        let mut r = Reader::new(bytes, "model")?;
        let file = r.str()?;
        let model = match r.u64()? {
            0 => {
                let text = r.str()?;
                let model = evasolve::parsers::urdf::parse(&text, &file)?;
                PyModel::with_origin(model, file, Origin::Urdf(Arc::new(text)))
            }
            1 => PyModel::of_task(PyTask::from_state(r.bytes()?)?, file),
            other => return Err(r.bad(&format!("origin {other} is unknown"))),
        };
        r.end()?;
        Ok(model)
    }

    fn frame_index(&self, frame: &str) -> PyResult<usize> {
        self.model.frame(frame).ok_or_else(|| {
            bad_argument(
                "frame",
                format!(
                    "no frame '{frame}' in robot '{}'{}",
                    self.model.name,
                    evasolve::multibody::model::did_you_mean(self.model.closest_frame(frame))
                ),
            )
        })
    }

    /// Runs `f` on every state `k` of `states`, each writing `item` numbers; a batch runs
    /// without the GIL on scratch of its own.
    fn each<F>(&self, py: Python<'_>, states: &States, item: usize, mut f: F) -> PyResult<Vec<f64>>
    where
        F: FnMut(&Model, &mut Data, usize, &mut [f64]) -> evasolve::Result<()> + Send,
    {
        let count = states.count();
        let model = &*self.model;
        let result = match (states.rows, self.data.try_lock()) {
            (None, Ok(mut data)) => run_all(model, &mut data, count, item, &mut f),
            (None, Err(_)) => run_all(model, &mut Data::new(model), count, item, &mut f),
            (Some(_), _) => py.detach(|| run_all(model, &mut Data::new(model), count, item, &mut f)),
        };
        result.map_err(|(k, e)| to_py_at(e, Stage::Compute, states.rows.map(|_| k)))
    }

    fn nv(&self) -> usize {
        self.model.nv()
    }
}

/// Calls `f` for states `0..count`, each writing its `item` numbers of the result; the first
/// failure stops the loop and says at which state.
fn run_all<F>(
    model: &Model,
    data: &mut Data,
    count: usize,
    item: usize,
    f: &mut F,
) -> Result<Vec<f64>, (usize, evasolve::Error)>
where
    F: FnMut(&Model, &mut Data, usize, &mut [f64]) -> evasolve::Result<()>,
{
    let mut out = vec![0.0; count * item];
    if item > 0 {
        for (k, chunk) in out.chunks_exact_mut(item).enumerate() {
            f(model, data, k, chunk).map_err(|e| (k, e))?;
        }
    }
    Ok(out)
}

/// Limits as an array, NaN where there is none.
fn limits<'py>(py: Python<'py>, values: impl Iterator<Item = Option<f64>>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(
        py,
        values
            .map(|v| v.filter(|x| x.is_finite()).unwrap_or(f64::NAN))
            .collect(),
    )
}

#[pymethods]
impl PyModel {
    /// Reads and checks the URDF file at `path`; raises InputError naming the file and the
    /// element when it is malformed.
    #[new]
    fn new(py: Python<'_>, path: PathBuf) -> PyResult<PyModel> {
        let file = path.display().to_string();
        let (model, text) = py
            .detach(|| {
                let model = evasolve::parsers::urdf::load(&path)?;
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| evasolve::Error::input(&file, "", format!("cannot read the file again ({e})")))?;
                Ok::<_, evasolve::Error>((model, text))
            })
            .map_err(|e| to_py(e, Stage::Read))?;
        Ok(PyModel::with_origin(model, file, Origin::Urdf(Arc::new(text))))
    }

    /// Pickling: the model as bytes (its URDF text, or the task it is the robot of), so that a
    /// process without the file (a Dask or Ray worker) builds the same model.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let state = py.detach(|| self.state()).map_err(|e| to_py(e, Stage::Read))?;
        Ok((restorer(py, "model")?, (PyBytes::new(py, &state),)))
    }

    /// The model that pickling wrote (`pickle` calls this).
    #[staticmethod]
    fn _from_state(py: Python<'_>, state: &[u8]) -> PyResult<PyModel> {
        py.detach(|| PyModel::from_state(state))
            .map_err(|e| to_py(e, Stage::Read))
    }

    /// The `<robot name>` of the URDF.
    #[getter]
    fn name(&self) -> &str {
        &self.model.name
    }

    /// The URDF file, as given.
    #[getter]
    fn file(&self) -> &str {
        &self.file
    }

    /// Number of degrees of freedom (joints that are neither fixed nor mimic).
    #[getter]
    fn dof(&self) -> usize {
        self.nv()
    }

    /// Names of the degree-of-freedom joints, in the order of q.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// Names of every frame (every URDF link), in URDF order.
    #[getter]
    fn frames(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }

    /// Total mass (kg), base included.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Lower position limits (rad or m), NaN where a joint has none.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        limits(py, self.model.dofs.iter().map(|d| Some(d.lower)))
    }

    /// Upper position limits (rad or m), NaN where a joint has none.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        limits(py, self.model.dofs.iter().map(|d| Some(d.upper)))
    }

    /// Effort limits (N m or N), NaN where the URDF gives none.
    #[getter]
    fn effort_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        limits(py, self.model.dofs.iter().map(|d| d.effort))
    }

    /// Velocity limits (rad/s or m/s), NaN where the URDF gives none.
    #[getter]
    fn velocity_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        limits(py, self.model.dofs.iter().map(|d| d.velocity))
    }

    /// Joint torques (N m, N for prismatic joints) that produce `qdd` at `(q, qd)` under
    /// `gravity` (m/s^2, world axes): Kane's method, O(n).
    #[pyo3(signature = (q, qd, qdd, gravity = None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Arg<'py>,
        qd: &Arg<'py>,
        qdd: &Arg<'py>,
        gravity: Vec3Arg<'_, 'py>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.nv();
        let (q, qd, qdd) = (states(q, "q", n)?, states(qd, "qd", n)?, states(qdd, "qdd", n)?);
        same_count(&q, "q", &qd, "qd")?;
        same_count(&q, "q", &qdd, "qdd")?;
        let (qr, qdr, qddr) = (q.rows(), qd.rows(), qdd.rows());
        let loads = Loads::gravity(vector3(gravity, "gravity")?);
        let out = self.each(py, &q, n, |model, data, k, tau| {
            evasolve::algorithm::kane::inverse_dynamics(model, data, qr.row(k), qdr.row(k), qddr.row(k), &loads, tau);
            Ok(())
        })?;
        Ok(output(py, out, &batch_shape(&q, &[n])))
    }

    /// The joint-space mass matrix M(q), dof x dof (composite rigid bodies).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Arg<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.nv();
        let q = states(q, "q", n)?;
        let qr = q.rows();
        let out = self.each(py, &q, n * n, |model, data, k, m| {
            evasolve::algorithm::mass_matrix::mass_matrix(model, data, qr.row(k));
            for r in 0..n {
                for c in 0..n {
                    m[r * n + c] = data.mass[(r, c)];
                }
            }
            Ok(())
        })?;
        Ok(output(py, out, &batch_shape(&q, &[n, n])))
    }

    /// Joint accelerations under torques `tau` at `(q, qd)` and `gravity`: solves
    /// M(q) qdd = tau - h(q, qd). Raises SolveError when M is not positive definite.
    #[pyo3(signature = (q, qd, tau, gravity = None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Arg<'py>,
        qd: &Arg<'py>,
        tau: &Arg<'py>,
        gravity: Vec3Arg<'_, 'py>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.nv();
        let (q, qd, tau) = (states(q, "q", n)?, states(qd, "qd", n)?, states(tau, "tau", n)?);
        same_count(&q, "q", &qd, "qd")?;
        same_count(&q, "q", &tau, "tau")?;
        let (qr, qdr, taur) = (q.rows(), qd.rows(), tau.rows());
        let loads = Loads::gravity(vector3(gravity, "gravity")?);
        let out = self.each(py, &q, n, |model, data, k, qdd| {
            evasolve::algorithm::forward_dynamics::forward_dynamics(
                model,
                data,
                qr.row(k),
                qdr.row(k),
                taur.row(k),
                &loads,
                qdd,
            )
        })?;
        Ok(output(py, out, &batch_shape(&q, &[n])))
    }

    /// World pose of `frame` as a 4 x 4 homogeneous matrix (rotation, then the origin in the
    /// last column; metres).
    fn frame_pose<'py>(&self, py: Python<'py>, q: &Arg<'py>, frame: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let f = self.frame_index(frame)?;
        let q = states(q, "q", self.nv())?;
        let qr = q.rows();
        let out = self.each(py, &q, 16, |model, data, k, t| {
            kinematics::positions(model, data, qr.row(k));
            let pose = kinematics::frame_pose(model, data, f);
            for r in 0..3 {
                for c in 0..3 {
                    t[r * 4 + c] = pose.rot[(r, c)];
                }
                t[r * 4 + 3] = pose.pos[r];
            }
            t[15] = 1.0;
            Ok(())
        })?;
        Ok(output(py, out, &batch_shape(&q, &[4, 4])))
    }

    /// The 6 x dof Jacobian of `frame`: rows 0-2 the velocity of the frame origin, rows 3-5 the
    /// angular velocity, both in world axes.
    fn frame_jacobian<'py>(&self, py: Python<'py>, q: &Arg<'py>, frame: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.nv();
        let f = self.frame_index(frame)?;
        let q = states(q, "q", n)?;
        let qr = q.rows();
        let mut jac = Matrix6xX::zeros(n);
        let out = self.each(py, &q, 6 * n, |model, data, k, out| {
            kinematics::positions(model, data, qr.row(k));
            kinematics::frame_jacobian(model, data, f, &mut jac);
            for r in 0..6 {
                for c in 0..n {
                    out[r * n + c] = jac[(r, c)];
                }
            }
            Ok(())
        })?;
        Ok(output(py, out, &batch_shape(&q, &[6, n])))
    }

    /// World position of the centre of mass of the whole robot, base included (m).
    fn center_of_mass<'py>(&self, py: Python<'py>, q: &Arg<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = states(q, "q", self.nv())?;
        let qr = q.rows();
        let out = self.each(py, &q, 3, |model, data, k, c| {
            kinematics::positions(model, data, qr.row(k));
            c.copy_from_slice(kinematics::center_of_mass(model, data).as_slice());
            Ok(())
        })?;
        Ok(output(py, out, &batch_shape(&q, &[3])))
    }

    fn __repr__(&self) -> String {
        format!(
            "<evasolve.Model '{}' from {}: {} dof, {} frames, {:.6} kg>",
            self.model.name,
            self.file,
            self.nv(),
            self.model.frames.len(),
            self.model.total_mass()
        )
    }
}
