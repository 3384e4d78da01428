//! The task's `contacts` and `contact_split` keys: links held in the world (a foot in a
//! restraint, a hand on a handrail) that take load.
//!
//! ```yaml
//! contacts:
//!   - {link: left_foot, kind: weld}    # holds the link's pose (6 rows)
//!   - {link: right_hand, kind: point}  # holds the link origin (3 rows)
//! contact_split: effort-shares         # or least-norm
//! ```
//!
//! Each contact is held where it is at t = 0, as an end-effector whose target never moves,
//! stacked with the task's end-effectors (first, so at top priority under `tasks: ordered`);
//! in the dynamics it is a loop whose wrench the split of
//! [`crate::algorithm::contact_split`] finds.

use nalgebra::Vector3;

use crate::algorithm::contact_split::{ContactKind, Criterion};
use crate::algorithm::kinematics::{self, Data};
use crate::error::Result;
use crate::ik::effector::Effector;
use crate::ik::path::Path;
use crate::multibody::model::Model;
use crate::util::suggest::{closest, did_you_mean};

use super::raw::ContactFile;
use super::reader::Reader;

/// One contact of a task.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// The link's name (and the output columns' `contact.<link>.*`).
    pub link: String,
    pub frame: usize,
    pub kind: ContactKind,
}

/// The contacts of `raw`, checked against the model.
pub(crate) fn read(list: &[ContactFile], model: &Model, r: &Reader) -> Result<Vec<Contact>> {
    let mut out: Vec<Contact> = Vec::with_capacity(list.len());
    for c in list {
        let Some(frame) = model.frame(&c.link) else {
            let hint = did_you_mean(model.closest_frame(&c.link));
            return Err(r.bad(
                "contacts",
                format!(
                    "contact on link '{}': robot '{}' has no such link{hint}",
                    c.link, model.name
                ),
            ));
        };
        let kind = match c.kind.as_str() {
            "weld" => ContactKind::Weld,
            "point" => ContactKind::Point,
            other => {
                let hint = did_you_mean(closest(other, ["weld", "point"].into_iter()));
                return Err(r.bad(
                    "kind",
                    format!("contact kind '{other}' is not known: weld or point{hint}"),
                ));
            }
        };
        if let Some(twin) = out
            .iter()
            .find(|o| model.frames[o.frame].body == model.frames[frame].body)
        {
            let why = if twin.link == c.link {
                format!("link '{}' is given twice", c.link)
            } else {
                format!("links '{}' and '{}' are one rigid body", twin.link, c.link)
            };
            return Err(r.bad(
                "contacts",
                format!("contradictory contacts: {why}; hold each rigid body by one contact"),
            ));
        }
        if model.frames[frame].body.is_none() {
            return Err(r.bad(
                "contacts",
                format!(
                    "contact on link '{}': no joint moves it, it is welded to the world with the root '{}' already",
                    c.link, model.root
                ),
            ));
        }
        out.push(Contact {
            link: c.link.clone(),
            frame,
            kind,
        });
    }
    Ok(out)
}

/// The criterion of `contact_split` (effort shares unless given).
pub(crate) fn criterion(value: Option<&str>, r: &Reader) -> Result<Criterion> {
    let Some(key) = value else {
        return Ok(Criterion::default());
    };
    Criterion::from_key(key).ok_or_else(|| {
        let hint = did_you_mean(closest(key, ["effort-shares", "least-norm"].into_iter()));
        r.bad(
            "contact_split",
            format!("contact_split '{key}' is not known: effort-shares or least-norm{hint}"),
        )
    })
}

/// The contacts as held end-effectors, put ahead of the task's: a contact's link may not be
/// one of them (its path would move what the contact holds), and all the rows together may not
/// outnumber the degrees of freedom that move them.
pub(crate) fn hold(
    contacts: &[Contact],
    model: &Model,
    q0: &[f64],
    duration: f64,
    effectors: &mut Vec<Effector>,
    r: &Reader,
) -> Result<()> {
    if contacts.is_empty() {
        return Ok(());
    }
    if let Some(e) = effectors.iter().find(|e| contacts.iter().any(|c| c.frame == e.frame)) {
        return Err(r.bad(
            "contacts",
            format!(
                "contradictory contacts: link '{}' is an end-effector (its path moves it) and a contact (held still)",
                e.link
            ),
        ));
    }
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let mut held: Vec<Effector> = contacts
        .iter()
        .map(|c| {
            let pose = kinematics::frame_pose(model, &data, c.frame);
            Effector {
                link: c.link.clone(),
                frame: c.frame,
                path: Path::Line {
                    start: pose.pos,
                    end: pose.pos,
                    duration,
                    turn: Vector3::zeros(),
                },
                rot0: pose.rot,
                rows: (0..c.kind.rows()).collect(),
                weight: 1.0,
            }
        })
        .collect();
    check_rows(model, contacts, effectors, r)?;
    held.append(effectors);
    *effectors = held;
    Ok(())
}

/// More constraint rows than the degrees of freedom that move them can never all be held.
fn check_rows(model: &Model, contacts: &[Contact], effectors: &[Effector], r: &Reader) -> Result<()> {
    let frames = contacts
        .iter()
        .map(|c| c.frame)
        .chain(effectors.iter().map(|e| e.frame));
    let mut dofs: Vec<usize> = frames.flat_map(|f| super::checks::chain_dofs(model, f)).collect();
    dofs.sort_unstable();
    dofs.dedup();
    let held: usize = contacts.iter().map(|c| c.kind.rows()).sum();
    let task: usize = effectors.iter().map(|e| e.rows.len()).sum();
    if held + task <= dofs.len() {
        return Ok(());
    }
    let links: Vec<&str> = contacts.iter().map(|c| c.link.as_str()).collect();
    Err(r.bad(
        "contacts",
        format!(
            "the contacts [{}] hold {held} rows and the end-effectors ask {task} more, but only {} degrees of freedom move them: \
             the chain cannot hold these contacts and still move; hold fewer rows (a point contact holds 3, a weld 6)",
            links.join(", "),
            dofs.len()
        ),
    ))
}
