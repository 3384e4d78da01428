//! The task values a sweep may vary: dotted paths to the numeric leaves of the task document
//! (`path.period`, `initial.knee`, `gravity.1`, `capacity.knee.1`), where a number in a list is
//! named by its index. A key is checked once against the document, with a "did you mean" among
//! its numeric leaves, and then set in each variant's copy by its resolved steps.

use serde_yaml::Value;

use crate::error::{Error, Result};
use crate::task::Task;
use crate::units::{parse_quantity, Dim};

/// What a sweep key can change, from the most to the least: a variant that differs from
/// another only in keys below [`Class::Motion`] has that variant's motion, and one that differs
/// only in [`Class::Judgement`] keys its torques too ([`Key::classify`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Class {
    /// Only the verdict (the capacity, the suit).
    Judgement,
    /// The torques and loads, not the motion (a payload's mass on a fixed base, gravity).
    Dynamics,
    /// The motion itself, or not known not to: each value is solved in full.
    Motion,
}

impl Class {
    /// `motion`, `dynamics` or `judgement`.
    pub fn name(self) -> &'static str {
        match self {
            Class::Motion => "motion",
            Class::Dynamics => "dynamics",
            Class::Judgement => "judgement",
        }
    }
}

/// Whether a payload's frame is one the motion controls or holds: an end-effector, a grasp hand
/// or a contact (then its offset moves the motion).
fn frame_is_kinematic(task: &Task) -> bool {
    let frames: Vec<usize> = task.model.payloads.iter().map(|p| p.frame).collect();
    let payload_names: Vec<&str> = task.model.payloads.iter().map(|p| p.link.as_str()).collect();
    // Only payload frames hang from a payload's frame (a payload attached to another), and the
    // offset of a payload moves nothing else: its body and the frames of the robot stay.
    let controlled = task
        .effectors
        .iter()
        .map(|e| e.frame)
        .chain(std::iter::once(task.frame))
        .chain(task.grasp.iter().flat_map(|g| g.hands.iter().map(|h| h.frame)))
        .chain(task.contacts.iter().map(|c| c.frame));
    let mut controlled = controlled;
    controlled.any(|f| frames.contains(&f) || payload_names.contains(&task.model.frames[f].name.as_str()))
}

/// One step into a YAML document.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
}

/// A checked key: where its value sits in the document, the value the task gives it and the
/// kind of unit the task wrote it with.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    pub name: String,
    steps: Vec<Step>,
    /// The task's own value (SI).
    pub base: f64,
    /// The unit kind the task's value was written with (`Plain` for a bare number).
    pub dim: Dim,
    /// The task wrote a whole number (so a whole varied value stays one: `substeps`).
    integer: bool,
}

/// Keys whose value the task may take from a file named in its place.
const FROM_FILES: [&str; 2] = ["capacity", "suit"];

/// The number a leaf holds, if it is one (a plain number or a quantity such as `30 deg`).
fn number(v: &Value) -> Option<(f64, Dim)> {
    match v {
        Value::Number(n) => n.as_f64().map(|x| (x, Dim::Plain)),
        Value::String(s) => parse_quantity(s).ok(),
        _ => None,
    }
}

/// Every numeric leaf of `doc`, by dotted name, in document order.
pub fn numeric_leaves(doc: &Value) -> Vec<String> {
    fn walk(v: &Value, name: &str, out: &mut Vec<String>) {
        let join = |part: &str| {
            if name.is_empty() {
                part.to_string()
            } else {
                format!("{name}.{part}")
            }
        };
        match v {
            Value::Mapping(m) => {
                for (k, v) in m {
                    if let Some(k) = key_text(k) {
                        walk(v, &join(&k), out);
                    }
                }
            }
            Value::Sequence(s) => {
                for (i, v) in s.iter().enumerate() {
                    walk(v, &join(&i.to_string()), out);
                }
            }
            v if number(v).is_some() && !name.is_empty() => out.push(name.to_string()),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(doc, "", &mut out);
    out
}

/// A mapping key as text (YAML keys may be numbers or booleans too).
fn key_text(k: &Value) -> Option<String> {
    match k {
        Value::String(s) => Some(s.clone()),
        Value::Number(n) => Some(n.to_string()),
        Value::Bool(b) => Some(b.to_string()),
        _ => None,
    }
}

/// What a value is, in words, for messages.
fn kind_of(v: &Value) -> String {
    match v {
        Value::Mapping(_) => "a mapping".into(),
        Value::Sequence(s) => format!("a list of {}", s.len()),
        Value::String(s) => format!("the text '{s}'"),
        Value::Bool(b) => format!("{b}"),
        Value::Null => "empty".into(),
        _ => "not a number".into(),
    }
}

/// Resolves `name` in `doc` (the task file `file`) to a numeric leaf.
pub fn resolve(doc: &Value, name: &str, file: &str) -> Result<Key> {
    let bad = |msg: String| Error::input(file, format!("key '{name}'"), msg);
    let parts: Vec<&str> = name.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(bad("a dotted key needs a name between dots".into()));
    }
    let mut at = doc;
    let mut steps = Vec::with_capacity(parts.len());
    for (i, part) in parts.iter().enumerate() {
        let so_far = parts[..i].join(".");
        let next = match at {
            Value::Mapping(m) => m
                .iter()
                .find(|(k, _)| key_text(k).as_deref() == Some(part))
                .map(|(k, v)| (Step::Key(key_text(k).unwrap_or_default()), v)),
            Value::Sequence(s) => match part.parse::<usize>() {
                Ok(k) if k < s.len() => Some((Step::Index(k), &s[k])),
                Ok(k) => {
                    return Err(bad(format!(
                        "'{so_far}' is a list of {} (indices 0 to {}), which has no index {k}",
                        s.len(),
                        s.len() - 1
                    )))
                }
                Err(_) => {
                    return Err(bad(format!(
                        "'{so_far}' is a list: name its values by index ({so_far}.0, {so_far}.1, ...)"
                    )))
                }
            },
            Value::String(f) if i == 1 && FROM_FILES.contains(&parts[0]) => {
                return Err(bad(format!(
                "the task takes '{}' from the file '{f}': give it in the task itself (a mapping) to vary its values",
                parts[0]
            )))
            }
            other => {
                return Err(bad(format!(
                    "'{so_far}' is {}, which has no '{part}' inside",
                    kind_of(other)
                )))
            }
        };
        let Some((step, v)) = next else {
            return Err(not_in_task(doc, name, file));
        };
        steps.push(step);
        at = v;
    }
    let Some((base, dim)) = number(at) else {
        let hint = match at {
            Value::Mapping(_) | Value::Sequence(_) => {
                let inside: Vec<String> = numeric_leaves(at)
                    .into_iter()
                    .take(4)
                    .map(|l| format!("{name}.{l}"))
                    .collect();
                if inside.is_empty() {
                    String::new()
                } else {
                    format!(
                        ": name one of its numbers ({}{})",
                        inside.join(", "),
                        if inside.len() == 4 { ", ..." } else { "" }
                    )
                }
            }
            _ => String::new(),
        };
        return Err(bad(format!("is {}, not a number{hint}", kind_of(at))));
    };
    let integer = matches!(at, Value::Number(n) if n.is_i64() || n.is_u64());
    Ok(Key {
        name: name.into(),
        steps,
        base,
        dim,
        integer,
    })
}

/// The error for a key the document does not hold, with the closest numeric key.
fn not_in_task(doc: &Value, name: &str, file: &str) -> Error {
    let leaves = numeric_leaves(doc);
    let hint =
        crate::util::suggest::did_you_mean(crate::util::suggest::closest(name, leaves.iter().map(String::as_str)));
    let hint = if hint.is_empty() && !leaves.is_empty() {
        let some: Vec<&str> = leaves.iter().take(6).map(String::as_str).collect();
        format!(" (its numeric keys include {})", some.join(", "))
    } else {
        hint
    };
    Error::input(
        file,
        format!("key '{name}'"),
        format!("the task has no such value{hint}; a key the task leaves out takes its default: write it in the task to vary it"),
    )
}

impl Key {
    /// The key's names, list indices left out (`payload.1.mass` is `[payload, mass]`).
    fn names(&self) -> Vec<&str> {
        self.steps
            .iter()
            .filter_map(|s| match s {
                Step::Key(k) => Some(k.as_str()),
                Step::Index(_) => None,
            })
            .collect()
    }

    /// What this key can change in `task` (the task as written: what decides the class, its
    /// method, base, contacts and frames, is text no sweep varies), with the reason; see
    /// [`Class`] and the table in the book's sweep chapter. Whatever is not known to keep the
    /// motion is [`Class::Motion`]: its variants are solved in full.
    pub fn classify(&self, task: &Task) -> (Class, &'static str) {
        use Class::*;
        let names = self.names();
        let least_effort = matches!(task.method, crate::ik::settings::Method::LeastEffort { .. });
        if task.optimize.is_some() {
            return (
                Motion,
                "`optimize` chooses the motion by its efforts, which every key may change",
            );
        }
        let head = names.first().copied().unwrap_or("");
        match head {
            "capacity" | "suit" => {
                if least_effort {
                    (Motion, "`least-effort` picks the motion by the effort shares, which the capacity and the suit set")
                } else if !task.contacts.is_empty() {
                    (Dynamics, "with contacts, the split of the load between the joints and the contacts weighs the joints by their capacity and suit (effort shares): the torques change, not the motion")
                } else {
                    (Judgement, "the capacity and the suit judge the motion and its torques without changing either")
                }
            }
            "gravity" | "loads" => {
                if task.model.is_free() {
                    (Motion, "on a free base the loads change the momentum, hence the motion")
                } else if least_effort {
                    (Motion, "`least-effort` picks the motion by the torques, which the loads change")
                } else {
                    (Dynamics, "on a fixed base the loads enter Kane's torques only: the motion is kinematic")
                }
            }
            "payload" => {
                let field = names.get(1).copied().unwrap_or("");
                if task.model.is_free() {
                    (Motion, "on a free base a payload's mass properties change the momentum, hence the motion")
                } else if least_effort {
                    (Motion, "`least-effort` picks the motion by the torques, which the payload changes")
                } else {
                    match field {
                        "mass" | "inertia" | "box" | "com" | "axes" => (
                            Dynamics,
                            "a payload's mass properties on a fixed attachment change the torques (affinely: tau = tau_rest + Y pi) and, for `box`, the clearance's shape: its link's frame stays where it is",
                        ),
                        "offset" | "rpy" if !frame_is_kinematic(task) => (
                            Dynamics,
                            "an attached payload's frame that no end-effector, grasp hand or contact uses moves only its mass properties and its box",
                        ),
                        "offset" | "rpy" => (Motion, "the payload's frame is one the motion controls (an end-effector, grasp hand or contact)"),
                        _ => (Motion, "not known to keep the motion"),
                    }
                }
            }
            "grasp" => match names.get(1).copied() {
                Some("squeeze") | Some("weights") => (
                    Dynamics,
                    "the grip's squeeze and weights split the payload's wrench between the hands: the torques change, not the hands' paths",
                ),
                Some("payload") if matches!(names.get(2).copied(), Some("mass" | "inertia" | "box")) => (
                    Dynamics,
                    "the grasped payload's mass properties change the wrench the hands apply, not its path (the hands follow it kinematically)",
                ),
                _ => (Motion, "the grasped payload's path, offset and axes move the hands"),
            },
            "view" => (Judgement, "`view` sets only the animation's camera"),
            "replay_window" => (Judgement, "`replay_window` is `verify`'s, not the solve's"),
            "path" | "initial" | "duration" | "rate" | "redundancy" | "feedback" | "substeps" | "step_tolerance"
            | "max_path_error" | "effectors" | "end_effectors" => (
                Motion,
                "the path, timing, initial posture, resolution and its tolerances decide the motion",
            ),
            _ => (Motion, "not known to keep the motion"),
        }
    }

    /// Sets this key of `doc` (a copy of the document it was resolved in) to `value` (SI).
    pub fn set(&self, doc: &mut Value, value: f64) {
        let mut at = doc;
        for step in &self.steps {
            at = match (step, at) {
                (Step::Key(k), Value::Mapping(m)) => m.get_mut(k.as_str()).expect("a key resolved in this document"),
                (Step::Index(i), Value::Sequence(s)) => &mut s[*i],
                _ => unreachable!("a key resolved in this document"),
            };
        }
        *at = if self.integer && value.fract() == 0.0 && value.abs() < 9e15 {
            Value::from(value as i64)
        } else {
            Value::from(value)
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Value {
        serde_yaml::from_str(
            "duration: 20\ngravity: [0, -9.81, 0]\ninitial: { knee: 47 deg }\npath: { kind: circle, radius: 0.075, period: 20 }\ncapacity: crew.yaml\nsubsteps: 2\n",
        )
        .unwrap()
    }

    #[test]
    fn keys_resolve_and_set() {
        let mut d = doc();
        let k = resolve(&d, "initial.knee", "t.yaml").unwrap();
        assert!((k.base - 47f64.to_radians()).abs() < 1e-15);
        assert_eq!(k.dim, Dim::Angle);
        k.set(&mut d, 0.5);
        assert_eq!(d["initial"]["knee"].as_f64(), Some(0.5));
        let g = resolve(&d, "gravity.1", "t.yaml").unwrap();
        g.set(&mut d, -1.62);
        assert_eq!(d["gravity"][1].as_f64(), Some(-1.62));
        let s = resolve(&d, "substeps", "t.yaml").unwrap();
        s.set(&mut d, 3.0);
        assert_eq!(d["substeps"].as_i64(), Some(3));
        assert_eq!(
            numeric_leaves(&doc()),
            [
                "duration",
                "gravity.0",
                "gravity.1",
                "gravity.2",
                "initial.knee",
                "path.radius",
                "path.period",
                "substeps"
            ]
        );
    }

    #[test]
    fn bad_keys_say_why() {
        let d = doc();
        let msg = |k: &str| resolve(&d, k, "t.yaml").unwrap_err().to_string();
        assert!(
            msg("path.perod").contains("did you mean 'path.period'"),
            "{}",
            msg("path.perod")
        );
        assert!(msg("path.kind").contains("not a number"));
        assert!(msg("path").contains("path.radius"));
        assert!(msg("gravity.3").contains("no index 3"));
        assert!(msg("capacity.knee.1").contains("from the file 'crew.yaml'"));
        assert!(msg("duration.x").contains("has no 'x'"));
    }
}
