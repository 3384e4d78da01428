//! The task's `base` key: how the root link is held. `fixed` (the default: the root link
//! welded to the world, the paper's foot restraint), `free` (free-floating, momentum conserved,
//! [`crate::multibody::base`]), or `{attached: <link>}` (a hand on a handrail, no foot
//! restraint: the body anchored at that link).
//!
//! `{attached: <link>}` is built as a free base plus a `weld` contact at the link, held where it
//! is at t = 0 ([`attach`]), rather than by re-rooting the tree. The two are the same mechanics:
//! re-rooting makes the held link the world-welded root and every joint's torque the one that
//! drives the bodies beyond it; here the same link is welded to the world by the six contact
//! rows, and with the six base coordinates unactuated, the six base equations of
//! `M qdd + h = Sᵀ τ + J_cᵀ λ` fix the weld's wrench λ uniquely (`J_c`'s base block is the
//! rigid-body transfer of the six base rates to the link, invertible away from the chart's
//! gimbal lock), so the joint torques are what the re-rooted tree's inverse dynamics gives
//! (up to each joint's sign, its parent and child swapped) and λ is the re-rooted root's
//! reaction (`tests/it/handrail.rs` checks both against a robot file written rooted at the held
//! link). The route reuses the contact solver, the free base's outputs (the URDF root's pose as
//! `root.*`, the held link's load as `contact.<link>.*`) and its checks, and needs no second
//! model with its joints' signs and frames turned round.

use crate::algorithm::contact_split::ContactKind;
use crate::error::Result;
use crate::multibody::base::{self, Base};
use crate::multibody::model::Model;
use crate::util::suggest::{closest, did_you_mean};

use super::contacts::Contact;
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

/// `{attached: <link>}`: the link must exist.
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
    Ok(Base::Attached(link.to_string()))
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
        // The held link's weld carries gravity and the loads, as a contact does.
        Base::Attached(_) => Ok(base::free_floating(&model)),
    }
}

/// For `{attached: <link>}`, the weld that holds the link where it is at t = 0, put first among
/// the `contacts` of the (free) `model`. The link may not also be an explicit contact (nor share
/// a rigid body with one) nor one of the `effectors`, and the task may not grasp a payload
/// (contacts with a grasp are not supported).
pub(crate) fn attach(
    base: &Base,
    raw: &TaskFile,
    model: &Model,
    effectors: &[crate::ik::effector::Effector],
    contacts: &mut Vec<Contact>,
    r: &Reader,
) -> Result<()> {
    let Base::Attached(link) = base else {
        return Ok(());
    };
    let frame = model.frame(link).expect("checked when read");
    let body = model.frames[frame].body;
    if let Some(c) = contacts.iter().find(|c| model.frames[c.frame].body == body) {
        let why = if c.link == *link {
            format!("link '{link}' is the attached link and a contact too")
        } else {
            format!(
                "the attached link '{link}' and the contact '{}' are one rigid body",
                c.link
            )
        };
        return Err(r.bad(
            "attached",
            format!("contradictory contacts: {why}; base: {{attached: {link}}} already welds it to the world, so leave it out of contacts"),
        ));
    }
    if let Some(e) = effectors.iter().find(|e| e.frame == frame) {
        return Err(r.bad(
            "attached",
            format!(
                "contradictory base: the attached link '{}' is an end-effector (its path moves it) and held still by base: {{attached: {link}}}",
                e.link
            ),
        ));
    }
    if raw.grasp.is_some() {
        return Err(r.bad(
            "attached",
            "base: {attached: <link>} with a grasp is not supported yet (contacts with a grasp are not); hold the payload with payload: instead",
        ));
    }
    contacts.insert(
        0,
        Contact {
            link: link.clone(),
            frame,
            kind: ContactKind::Weld,
        },
    );
    Ok(())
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
