//! The Python package `evasolve`: robots read from URDF, their dynamics and kinematics, and
//! tasks solved over time, with numpy arrays of float64 in and out. The Python side
//! (`evasolve/__init__.py`) re-exports what this module defines.

mod arrays;
mod errors;
mod model;
mod solution;
mod sweep;
mod task;

use pyo3::prelude::*;

/// The function of `evasolve._pickle` that builds a `kind` of object again from its bytes: what
/// a `__reduce__` names, so that pickle finds it by its module.
pub(crate) fn restorer<'py>(py: Python<'py>, kind: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("evasolve._pickle")?.getattr(kind)
}

/// The compiled part of the `evasolve` package; import `evasolve` instead.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<model::PyModel>()?;
    m.add_class::<task::PyTask>()?;
    m.add_class::<solution::PySolution>()?;
    m.add_class::<sweep::PySweepPlan>()?;
    m.add_function(wrap_pyfunction!(sweep::write_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_merge, m)?)?;
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SolveError", py.get_type::<errors::SolveError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
