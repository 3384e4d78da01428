//! The task's `base` key: how the root link is held. `fixed` (the default: the root link
//! welded to the world, the paper's foot restraint), `free` (free-floating, momentum conserved,
//! [`crate::multibody::base`]), or `{attached: <link>}` (re-rooted at a hand on a handrail).

use crate::error::Result;
use crate::multibody::base::{self, Base};
use crate::multibody::model::Model;
use crate::util::suggest::{closest, did_you_mean};

use super::raw::TaskFile;
use super::reader::Reader;

/// The base the task asks for, read from `raw.base` (a robot file whose root joint to the world
/// is `floating` floats free unless the task says `base: fixed`).
pub(crate) fn read(raw: &TaskFile, model: &Model, r: &Reader) -> Result<Base> {
    let Some(value) = &raw.base else {
        return Ok(if model.floating_root { Base::Free } else { Base::Fixed });
    };
    match value {
        serde_yaml::Value::String(s) if s == "fixed" => Ok(Base::Fixed),
        serde_yaml::Value::String(s) if s == "free" => Ok(Base::Free),
        serde_yaml::Value::String(s) => {
            let hint = did_you_mean(closest(s, ["fixed", "free"].into_iter()));
            Err(r.bad(
                "base",
                format!("base '{s}' is not known: fixed, free or {{attached: <link>}}{hint}"),
            ))
        }
        serde_yaml::Value::Mapping(m) => attached(m, model, r),
        _ => Err(r.bad("base", "base is fixed, free or {attached: <link>}")),
    }
}

/// `{attached: <link>}`: the link must exist; re-rooting the tree is not built yet.
fn attached(m: &serde_yaml::Mapping, model: &Model, r: &Reader) -> Result<Base> {
    let mut link = None;
    for (k, v) in m {
        match (k.as_str(), v.as_str()) {
            (Some("attached"), Some(l)) => link = Some(l),
            (Some("attached"), None) => return Err(r.bad("attached", "attached is the name of a link")),
            (Some(other), _) => {
                return Err(r.bad(other, format!("'{other}' does not belong to base (attached: <link>)")))
            }
            _ => return Err(r.bad("base", "base is fixed, free or {attached: <link>}")),
        }
    }
    let Some(link) = link else {
        return Err(r.bad("base", "base as a mapping is {attached: <link>}"));
    };
    if model.frame(link).is_none() {
        let hint = did_you_mean(model.closest_frame(link));
        return Err(r.bad("attached", format!("robot '{}' has no link '{link}'{hint}", model.name)));
    }
    Err(r.bad(
        "attached",
        format!("base: {{attached: {link}}} (re-rooting the tree at a held link) is not supported yet; use base: fixed with the robot file rooted at '{link}', or base: free"),
    ))
}

/// The model for `base`: as given for a fixed base, with six virtual base coordinates for a
/// free one. Options that assume a root welded to the world are refused with a free base.
pub(crate) fn apply(base: &Base, raw: &TaskFile, model: Model, r: &Reader) -> Result<Model> {
    match base {
        Base::Fixed => Ok(model),
        Base::Free => {
            // Contacts hold the body: gravity and loads are theirs to carry.
            if raw.contacts.is_empty() {
                refuse_fixed_only(raw, r)?;
            }
            Ok(base::free_floating(&model))
        }
    }
}

/// The keys a free base cannot take yet: gravity (the body would fall, and its momentum is not
/// conserved), external loads, and a grasp (the held payload is outside the body's momentum).
fn refuse_fixed_only(raw: &TaskFile, r: &Reader) -> Result<()> {
    if let Some(g) = &raw.gravity {
        if g.iter().any(|x| x.0 != 0.0) {
            return Err(r.bad(
                "gravity",
                "base: free conserves momentum, which gravity does not: a free-floating task is posed in orbit, with gravity [0, 0, 0] (or leave gravity out)",
            ));
        }
    }
    if !raw.loads.is_empty() {
        return Err(r.bad(
            "loads",
            "base: free conserves momentum, which external loads do not; free-floating tasks with loads are not supported yet",
        ));
    }
    if raw.grasp.is_some() {
        return Err(r.bad(
            "grasp",
            "base: free with a grasp is not supported yet (the grasped payload is outside the body's momentum); fix the payload to one hand with payload: instead",
        ));
    }
    Ok(())
}
