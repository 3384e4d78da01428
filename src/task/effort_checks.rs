//! What `redundancy: {method: least-effort}` needs from a task, checked when it is read: one
//! end-effector, the consistent acceleration, and a capacity (or an explicit waiver) for every
//! degree of freedom, since the objective divides each joint's effort by its capacity
//! ([`crate::ik::least_effort`]).

use crate::error::Result;
use crate::human::capacity::Capacity;
use crate::ik::settings::{Acceleration, Method};
use crate::multibody::model::Model;
use crate::task::reader::Reader;

/// Refuses a least-effort task that the method cannot resolve, naming what is missing.
pub(crate) fn check(
    method: &Method,
    model: &Model,
    capacity: &Capacity,
    effectors: usize,
    acceleration: Acceleration,
    r: &Reader,
) -> Result<()> {
    if !matches!(method, Method::LeastEffort { .. }) {
        return Ok(());
    }
    if effectors > 1 {
        return Err(r.bad(
            "method",
            "least-effort resolves one end_effector (or end_effectors with one entry); this task has several",
        ));
    }
    if acceleration == Acceleration::Paper {
        return Err(r.bad(
            "acceleration",
            "least-effort chooses the consistent acceleration itself: use acceleration: consistent",
        ));
    }
    let missing = unjudged(model, capacity);
    if !missing.is_empty() {
        return Err(r.bad(
            "method",
            format!(
                "least-effort minimises the effort shares tau / capacity, but joint(s) {} have no capacity (no entry in the crew file or the task's capacity, and no URDF effort limit): give them one, or waive them with `joint: none`",
                missing.join(", ")
            ),
        ));
    }
    Ok(())
}

/// The degrees of freedom with neither a capacity nor a waiver, by name.
pub(crate) fn unjudged(model: &Model, capacity: &Capacity) -> Vec<String> {
    (0..model.nv())
        .filter(|&d| capacity.joints[d].is_none() && capacity.waived.get(d).is_none_or(|w| w.is_none()))
        .map(|d| format!("'{}'", model.dofs[d].name))
        .collect()
}
