//! numpy arrays in and out: joint vectors one state or a batch of states a row, checked for
//! shape and for NaN before any of them reaches the library (whose engines assume both).

use numpy::{AllowTypeChange, PyArrayDyn, PyArrayLike1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::bad_argument;

/// An array argument as the engines take it: `rows x width` numbers, row-major; `rows` is
/// `None` for a single state given as a 1-D array.
pub struct States<'py> {
    array: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    /// A C-ordered copy when the array is not contiguous.
    copy: Option<Vec<f64>>,
    pub rows: Option<usize>,
    pub width: usize,
}

impl States<'_> {
    /// Number of states (1 for a 1-D argument).
    pub fn count(&self) -> usize {
        self.rows.unwrap_or(1)
    }

    /// Every number, row after row.
    pub fn values(&self) -> &[f64] {
        match &self.copy {
            Some(v) => v,
            None => self.array.as_slice().expect("checked contiguous"),
        }
    }

    /// The states as plain numbers, which the engines may read without the GIL (the array
    /// stays borrowed read-only, by numpy's borrow flags, while `self` lives).
    pub fn rows(&self) -> Rows<'_> {
        Rows {
            values: self.values(),
            width: self.width,
        }
    }
}

/// The numbers of [`States`], one state a row.
#[derive(Clone, Copy)]
pub struct Rows<'a> {
    values: &'a [f64],
    width: usize,
}

impl Rows<'_> {
    /// State `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        &self.values[k * self.width..(k + 1) * self.width]
    }
}

/// A shape as Python prints it: `(7,)`, `(3, 7)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Reads argument `name`: a 1-D array of `width` numbers (one state) or a 2-D array of rows of
/// `width` numbers (a batch), every number finite; anything numpy turns into such an array of
/// float64 is taken.
pub fn states<'py>(arg: &Bound<'py, PyAny>, name: &str, width: usize) -> PyResult<States<'py>> {
    let array: PyArrayLikeDyn<'py, f64, AllowTypeChange> = arg
        .extract()
        .map_err(|e: PyErr| bad_argument(name, format!("not an array of numbers ({})", one_line(&e.to_string()))))?;
    let shape = array.shape();
    let rows = match shape {
        [n] if *n == width => None,
        [k, n] if *n == width => Some(*k),
        _ => {
            return Err(bad_argument(
                name,
                format!(
                    "shape {} where this takes ({width},) for one state or (k, {width}) for k states",
                    shape_text(shape)
                ),
            ))
        }
    };
    let copy = match array.as_slice() {
        Ok(_) => None,
        Err(_) => Some(array.as_array().iter().copied().collect()),
    };
    let states = States {
        array,
        copy,
        rows,
        width,
    };
    if let Some(at) = states.values().iter().position(|v| !v.is_finite()) {
        let place = match rows {
            None => format!("{name}[{at}]"),
            Some(_) => format!("{name}[{}, {}]", at / width.max(1), at % width.max(1)),
        };
        return Err(bad_argument(
            &place,
            format!("{}, where every value must be finite", states.values()[at]),
        ));
    }
    Ok(states)
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Checks that `other` holds as many states as `first` and in the same form (both 1-D, or both
/// 2-D with the same number of rows).
pub fn same_count(first: &States, first_name: &str, other: &States, name: &str) -> PyResult<()> {
    if first.rows == other.rows {
        return Ok(());
    }
    let describe = |s: &States| match s.rows {
        None => format!("one state ({},)", s.width),
        Some(k) => format!("{k} states ({k}, {})", s.width),
    };
    Err(bad_argument(
        name,
        format!(
            "holds {} but {first_name} holds {}: give both as 1-D arrays or both with one row per state",
            describe(other),
            describe(first)
        ),
    ))
}

/// Reads a vector of three finite numbers (gravity); `None` is zero.
pub fn vector3(arg: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<nalgebra::Vector3<f64>> {
    let Some(arg) = arg.filter(|a| !a.is_none()) else {
        return Ok(nalgebra::Vector3::zeros());
    };
    // The common case, a tuple or list of three numbers, without building an array.
    if let Ok([x, y, z]) = arg.extract::<[f64; 3]>() {
        if let Some(at) = [x, y, z].iter().position(|v| !v.is_finite()) {
            return Err(bad_argument(
                &format!("{name}[{at}]"),
                format!("{}, where every value must be finite", [x, y, z][at]),
            ));
        }
        return Ok(nalgebra::Vector3::new(x, y, z));
    }
    let arr: PyArrayLike1<'_, f64, AllowTypeChange> = arg
        .extract()
        .map_err(|e: PyErr| bad_argument(name, format!("not three numbers ({})", one_line(&e.to_string()))))?;
    let v = arr.as_array();
    if v.len() != 3 {
        return Err(bad_argument(
            name,
            format!("{} values where this takes three (x, y, z)", v.len()),
        ));
    }
    if let Some(at) = v.iter().position(|x| !x.is_finite()) {
        return Err(bad_argument(
            &format!("{name}[{at}]"),
            format!("{}, where every value must be finite", v[at]),
        ));
    }
    Ok(nalgebra::Vector3::new(v[0], v[1], v[2]))
}

/// A float64 array of `shape` holding `values` (row-major), in memory numpy owns.
pub fn output<'py>(py: Python<'py>, values: Vec<f64>, shape: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    // SAFETY: the array is new, C-ordered and of `values.len()` elements, and every element is
    // written before Python can see it.
    unsafe {
        let array = PyArrayDyn::<f64>::new(py, shape, false);
        array
            .as_slice_mut()
            .expect("a new array is contiguous")
            .copy_from_slice(&values);
        array
    }
}

/// The output shape for per-state results of `item` shape: `item` alone for one state, with a
/// leading count for a batch.
pub fn batch_shape(states: &States, item: &[usize]) -> Vec<usize> {
    let mut shape = Vec::with_capacity(item.len() + 1);
    if let Some(k) = states.rows {
        shape.push(k);
    }
    shape.extend_from_slice(item);
    shape
}
