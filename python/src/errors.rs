//! The Python exceptions, and the one place that decides which of them an evasolve error becomes.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::PyErr;

create_exception!(
    evasolve,
    Error,
    PyException,
    "Base of every error evasolve raises; the message is one line naming the file, the place and what is wrong."
);
create_exception!(
    evasolve,
    InputError,
    Error,
    "Bad input: a file that cannot be read or parsed, an unknown key or name, a value out of range, an array of the wrong shape or with NaN."
);
create_exception!(
    evasolve,
    SolveError,
    Error,
    "A computation that could not be carried out on valid input: a singular posture, a target out of reach, a mass matrix that is not positive definite, a diverging replay."
);

/// What the library was doing when the error arose. The library types its numerical failures
/// (singular posture, out of reach, departure from the path, divergence, a mass matrix that is
/// not positive definite); a few failures of a computation on accepted input still come as
/// [`evasolve::Error::Input`], and the stage tells those from bad input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Reading a URDF or task, checking arguments.
    Read,
    /// Solving, replaying, forward dynamics.
    Compute,
}

/// The Python exception for an evasolve error, with the command line's one-line message.
pub fn to_py(err: evasolve::Error, stage: Stage) -> PyErr {
    to_py_at(err, stage, None)
}

/// [`to_py`] for the state at `row` of a batch, which the message then names.
pub fn to_py_at(err: evasolve::Error, stage: Stage, row: Option<usize>) -> PyErr {
    let mut msg = err.to_string();
    if let Some(k) = row {
        msg.push_str(&format!(" (state {k} of the batch)"));
    }
    match (&err, stage) {
        _ if err.is_numerical() => SolveError::new_err(msg),
        (evasolve::Error::Input { .. }, Stage::Read) => InputError::new_err(msg),
        (evasolve::Error::Input { .. }, Stage::Compute) => SolveError::new_err(msg),
        // A check that ran and failed, and whatever kind the library adds next.
        _ => Error::new_err(msg),
    }
}

/// A bad argument: `place` (the argument, with an index where one applies) and what is wrong,
/// on one line as the library writes its messages.
pub fn bad_argument(place: &str, msg: impl Into<String>) -> PyErr {
    to_py(evasolve::Error::input("", place, msg), Stage::Read)
}
