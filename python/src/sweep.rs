//! `evasolve.sweep`: many variants of a task file at once, on every core, as `evasolve sweep`
//! solves them, with the rows as numpy arrays.

use std::path::PathBuf;

use evasolve::sweep::{parse_range, run, Axis, Grid, Metrics, Row, Shard, Study};
use evasolve::units::Dim;
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::arrays::output;
use crate::errors::{bad_argument, to_py, Stage};

/// One `vary` entry: a range as the command line writes it (`"15..25:11"`, `"40deg..50deg:3"`,
/// `"1..100:5:log"`, `"0.05,0.1"`) or a sequence of numbers (SI).
fn axis(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Axis> {
    if value.is_instance_of::<PyString>() {
        let text: String = value.extract()?;
        return parse_range(key, &text).map_err(|e| to_py(e, Stage::Read));
    }
    let values: Vec<f64> = value.extract().map_err(|_| {
        bad_argument(
            &format!("vary['{key}']"),
            "expected a range such as '15..25:11' or a sequence of numbers",
        )
    })?;
    if values.is_empty() {
        return Err(bad_argument(&format!("vary['{key}']"), "no values"));
    }
    if let Some(at) = values.iter().position(|v| !v.is_finite()) {
        return Err(bad_argument(
            &format!("vary['{key}'][{at}]"),
            format!("{}, where every value must be finite", values[at]),
        ));
    }
    Ok(Axis {
        key: key.to_string(),
        values,
        dim: Dim::Plain,
    })
}

/// A per-variant column, NaN where the variant failed or the value is missing.
fn column(rows: &[Row], f: impl Fn(&Metrics) -> Option<f64>) -> Vec<f64> {
    rows.iter()
        .map(|r| r.outcome.as_ref().ok().and_then(&f).unwrap_or(f64::NAN))
        .collect()
}

/// A per-variant, per-joint table (`variants x joints`), NaN where missing.
fn table<'py>(
    py: Python<'py>,
    rows: &[Row],
    nv: usize,
    f: impl Fn(&Metrics, usize) -> Option<f64>,
) -> Bound<'py, PyArrayDyn<f64>> {
    let mut v = Vec::with_capacity(rows.len() * nv);
    for r in rows {
        for d in 0..nv {
            v.push(r.outcome.as_ref().ok().and_then(|m| f(m, d)).unwrap_or(f64::NAN));
        }
    }
    output(py, v, &[rows.len(), nv])
}

/// Solves every variant of the task file `task` over the grid of `vary` (a dictionary of
/// dotted keys to ranges, in grid order: the last key varies fastest) on `jobs` threads (0: one
/// per core), without the GIL, each as `evasolve sweep` would, and returns the rows as a
/// dictionary of arrays (NaN where a variant failed).
#[pyfunction]
#[pyo3(signature = (task, vary, jobs = 0))]
pub fn sweep<'py>(
    py: Python<'py>,
    task: PathBuf,
    vary: &Bound<'py, PyDict>,
    jobs: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let study = py.detach(|| Study::load(&task)).map_err(|e| to_py(e, Stage::Read))?;
    let mut axes = Vec::with_capacity(vary.len());
    for (k, v) in vary.iter() {
        let key: String = k
            .extract()
            .map_err(|_| bad_argument("vary", "every key must be a string such as 'path.period'"))?;
        axes.push(axis(&key, &v)?);
    }
    if axes.is_empty() {
        return Err(bad_argument("vary", "nothing to vary: give at least one key"));
    }
    let grid = Grid::new(axes).map_err(|e| to_py(e, Stage::Read))?;
    let keys = study.keys(&grid).map_err(|e| to_py(e, Stage::Read))?;
    let rows = py
        .detach(|| run(&study, &grid, &keys, Shard::whole(), jobs, &|| {}))
        .map_err(|e| to_py(e, Stage::Read))?;
    let nv = study.model.nv();
    let out = PyDict::new(py);
    out.set_item("keys", grid.keys())?;
    out.set_item("joints", study.joints())?;
    out.set_item(
        "variant",
        PyArray1::from_vec(py, rows.iter().map(|r| r.variant as i64).collect()),
    )?;
    let values = PyDict::new(py);
    for (k, name) in grid.keys().iter().enumerate() {
        values.set_item(
            *name,
            PyArray1::from_vec(py, rows.iter().map(|r| r.values[k]).collect()),
        )?;
    }
    out.set_item("values", values)?;
    out.set_item(
        "ok",
        PyArray1::from_vec(py, rows.iter().map(|r| r.outcome.is_ok()).collect()),
    )?;
    let feasible: Vec<bool> = rows
        .iter()
        .map(|r| r.outcome.as_ref().is_ok_and(|m| m.feasible))
        .collect();
    out.set_item("feasible", PyArray1::from_vec(py, feasible))?;
    let verdict: Vec<Option<&str>> = rows
        .iter()
        .map(|r| r.outcome.as_ref().ok().map(|m| m.status.key()))
        .collect();
    out.set_item("verdict", PyList::new(py, verdict)?)?;
    let unjudged: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.outcome.as_ref().map(|m| m.unjudged.clone()).unwrap_or_default())
        .collect();
    out.set_item("unjudged", unjudged)?;
    let messages: Vec<Option<&str>> = rows
        .iter()
        .map(|r| r.outcome.as_ref().err().map(String::as_str))
        .collect();
    out.set_item("message", PyList::new(py, messages)?)?;
    let limiting: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.outcome.as_ref().map(|m| m.limiting.clone()).unwrap_or_default())
        .collect();
    out.set_item("limiting", limiting)?;
    out.set_item(
        "min_margin_pct",
        PyArray1::from_vec(py, column(&rows, |m| m.min_margin_pct)),
    )?;
    out.set_item(
        "max_path_error",
        PyArray1::from_vec(py, column(&rows, |m| Some(m.max_path_error))),
    )?;
    out.set_item("peak_tau", table(py, &rows, nv, |m, d| Some(m.peak_tau[d])))?;
    out.set_item("peak_effort", table(py, &rows, nv, |m, d| Some(m.peak_effort[d])))?;
    out.set_item("peak_capacity", table(py, &rows, nv, |m, d| m.peak_capacity[d]))?;
    out.set_item("effort_margin_pct", table(py, &rows, nv, |m, d| m.effort_margin_pct[d]))?;
    Ok(out)
}
