//! `evasolve.SweepPlan`: a task file and the grid of its variants, read once, that solves any
//! list of its variants (without the GIL) and pickles into bytes that carry the task's files,
//! so that a Dask or Ray worker solves its chunk without them; and the sweep's two files, the
//! same bytes `evasolve sweep` writes. `evasolve.sweep` (evasolve/_sweep.py) drives it.

use std::path::PathBuf;
use std::sync::Arc;

use evasolve::sweep::portable::{self, Reader, Writer};
use evasolve::sweep::table::{self, Meta};
use evasolve::sweep::{self, parse_range, Axis, Grid, Key, Shard, Study};
use evasolve::units::Dim;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyString};

use crate::errors::{bad_argument, to_py, Stage};
use crate::restorer;

/// One `vary` entry: a range as the command line writes it (`"15..25:11"`, `"40deg..50deg:3"`,
/// `"1..100:5:log"`, `"0.05,0.1"`) or a sequence of numbers (SI).
fn axis(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Axis> {
    if value.is_instance_of::<PyString>() {
        let text: String = value.extract()?;
        return parse_range(key, &text).map_err(|e| to_py(e, Stage::Read));
    }
    let values: Vec<f64> = value.extract().map_err(|_| not_numbers(key, value))?;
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

/// The error for a `vary` value that is neither a range nor numbers, naming the first item of a
/// sequence that is not a number.
fn not_numbers(key: &str, value: &Bound<'_, PyAny>) -> PyErr {
    let kind = |v: &Bound<'_, PyAny>| v.get_type().name().map(|n| n.to_string()).unwrap_or_default();
    let expected = "where a range such as '15..25:11' or a sequence of numbers is expected";
    if !value.is_instance_of::<PyString>() {
        if let Ok(items) = value.try_iter() {
            for (i, item) in items.enumerate() {
                match item {
                    Ok(item) if item.extract::<f64>().is_err() => {
                        let what = format!("a value of type {}, {expected}", kind(&item));
                        return bad_argument(&format!("vary['{key}'][{i}]"), what);
                    }
                    Err(e) => return e,
                    Ok(_) => {}
                }
            }
        }
    }
    bad_argument(
        &format!("vary['{key}']"),
        format!("a value of type {}, {expected}", kind(value)),
    )
}

/// The grid of `vary`, in its order (the last key varies fastest).
fn grid_of(vary: &Bound<'_, PyDict>) -> PyResult<Grid> {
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
    Grid::new(axes).map_err(|e| to_py(e, Stage::Read))
}

/// A sweep ready to run anywhere: the task file read once, the grid, its keys checked.
#[pyclass(name = "SweepPlan", module = "evasolve", frozen)]
pub struct PySweepPlan {
    study: Arc<Study>,
    grid: Grid,
    keys: Vec<Key>,
    meta: Meta,
}

impl PySweepPlan {
    fn build(study: Study, grid: Grid) -> evasolve::Result<PySweepPlan> {
        let keys = study.keys(&grid)?;
        let meta = portable::meta(&study, &grid, &keys)?;
        Ok(PySweepPlan {
            study: Arc::new(study),
            grid,
            keys,
            meta,
        })
    }

    fn state(&self) -> evasolve::Result<Vec<u8>> {
        let mut w = Writer::new("sweep plan");
        w.bytes(&self.study.to_bytes()?)
            .bytes(&portable::grid_to_bytes(&self.grid));
        Ok(w.finish())
    }

    fn from_state(bytes: &[u8]) -> evasolve::Result<PySweepPlan> {
        let mut r = Reader::new(bytes, "sweep plan")?;
        let study = Study::from_bytes(r.bytes()?)?;
        let grid = portable::grid_from_bytes(r.bytes()?)?;
        r.end()?;
        PySweepPlan::build(study, grid)
    }
}

#[pymethods]
impl PySweepPlan {
    /// Reads the task file `task` (and its robot, crew, suit and samples files) and checks the
    /// keys and ranges of `vary` against it; raises InputError naming what is wrong.
    #[new]
    fn new(py: Python<'_>, task: PathBuf, vary: &Bound<'_, PyDict>) -> PyResult<PySweepPlan> {
        let grid = grid_of(vary)?;
        py.detach(|| PySweepPlan::build(Study::load(&task)?, grid))
            .map_err(|e| to_py(e, Stage::Read))
    }

    /// Number of variants in the grid.
    #[getter]
    fn variants(&self) -> usize {
        self.grid.len()
    }

    /// The varied keys, in grid order.
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.meta.keys.clone()
    }

    /// The joints, in the order of the per-joint columns.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.meta.joints.clone()
    }

    /// The header line of `sweep.csv` (the columns, in order).
    #[getter]
    fn header(&self) -> String {
        table::header(&self.meta.keys, &self.meta.joints)
    }

    /// Solves the variants at `variants` (indices into the grid) one after the other, without
    /// the GIL, and returns their rows as bytes for [`PySweepPlan::files`].
    fn solve<'py>(&self, py: Python<'py>, variants: Vec<usize>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = py
            .detach(|| {
                let rows = portable::run_variants(&self.study, &self.grid, &self.keys, &variants)?;
                Ok::<_, evasolve::Error>(portable::rows_to_bytes(&rows, self.meta.joints.len()))
            })
            .map_err(|e| to_py(e, Stage::Read))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Solves every variant here on `jobs` threads (0: one per core), without the GIL, and
    /// returns the texts of `sweep.csv` and `sweep.json`.
    fn run(&self, py: Python<'_>, jobs: usize) -> PyResult<(String, String)> {
        py.detach(|| {
            let rows = sweep::run(&self.study, &self.grid, &self.keys, Shard::whole(), jobs, &|| {})?;
            portable::files(&self.meta, rows)
        })
        .map_err(|e| to_py(e, Stage::Read))
    }

    /// The texts of `sweep.csv` and `sweep.json` from the rows of `parts` (what
    /// [`PySweepPlan::solve`] returned, in any order); raises InputError when a variant is
    /// missing or given twice.
    fn files(&self, py: Python<'_>, parts: Vec<Vec<u8>>) -> PyResult<(String, String)> {
        py.detach(|| {
            let mut rows = Vec::with_capacity(self.grid.len());
            for p in &parts {
                rows.extend(portable::rows_from_bytes(p, &self.meta)?);
            }
            portable::files(&self.meta, rows)
        })
        .map_err(|e| to_py(e, Stage::Read))
    }

    /// Pickling: the task with every file it read, and the grid, as bytes.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let state = py.detach(|| self.state()).map_err(|e| to_py(e, Stage::Read))?;
        Ok((restorer(py, "sweep_plan")?, (PyBytes::new(py, &state),)))
    }

    /// The plan that pickling wrote (`pickle` calls this).
    #[staticmethod]
    fn _from_state(py: Python<'_>, state: &[u8]) -> PyResult<PySweepPlan> {
        py.detach(|| PySweepPlan::from_state(state))
            .map_err(|e| to_py(e, Stage::Read))
    }

    fn __repr__(&self) -> String {
        let sizes: Vec<String> = self.grid.axes.iter().map(|a| a.values.len().to_string()).collect();
        format!(
            "<evasolve.SweepPlan of {}: {} variants of {} ({})>",
            self.study.file,
            self.grid.len(),
            self.meta.keys.join(" x "),
            sizes.join(" x ")
        )
    }
}

/// Writes `sweep.csv` and `sweep.json` into `dir` (made when missing), together: both or
/// neither.
#[pyfunction]
pub fn write_sweep(py: Python<'_>, dir: PathBuf, csv: &str, json: &str) -> PyResult<()> {
    py.detach(|| write_files(&dir, csv, json))
        .map_err(|e| to_py(e, Stage::Read))
}

fn write_files(dir: &std::path::Path, csv: &str, json: &str) -> evasolve::Result<()> {
    let mut files = evasolve::util::io::Batch::default();
    files.push(evasolve::util::io::prepare(&dir.join("sweep.csv"), csv.as_bytes())?);
    files.push(evasolve::util::io::prepare(&dir.join("sweep.json"), json.as_bytes())?);
    files.commit()
}

/// `evasolve sweep-merge`: joins the shards in `dirs` (each an `evasolve sweep --shard` or
/// `to_csv` folder) into `output`'s `sweep.csv` and `sweep.json`, and returns their texts.
#[pyfunction]
pub fn sweep_merge(py: Python<'_>, dirs: Vec<PathBuf>, output: PathBuf) -> PyResult<(String, String)> {
    py.detach(|| {
        let dirs: Vec<&std::path::Path> = dirs.iter().map(PathBuf::as_path).collect();
        let (meta, rows) = table::merge(&dirs)?;
        let texts = (
            table::csv(&meta.keys, &meta.joints, &rows),
            table::meta_json(&meta, &rows),
        );
        write_files(&output, &texts.0, &texts.1)?;
        Ok(texts)
    })
    .map_err(|e| to_py(e, Stage::Read))
}
