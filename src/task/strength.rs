//! The task's feasibility keys: `capacity` (the astronaut's strength, [`Capacity`]), `suit`
//! (the suit's resistance, [`Suit`]) and `interface_loads` (the joints whose wrenches the
//! trajectory reports, [`Interfaces`]). `capacity` and `suit` take a mapping or the path of a
//! file (relative to the task), so that several tasks share one crew file.

use serde_yaml::Value;

use super::raw::TaskFile;
use super::reader::{line_of, Reader};
use crate::algorithm::interface_loads::Interfaces;
use crate::error::Result;
use crate::human::capacity::Capacity;
use crate::human::suit::Suit;
use crate::multibody::model::Model;

/// The three keys of `raw`, checked against `model`.
pub(crate) fn read(raw: &TaskFile, model: &Model, r: &Reader) -> Result<(Capacity, Suit, Interfaces)> {
    let capacity = match &raw.capacity {
        None => Capacity::from_efforts(model),
        Some(Value::String(file)) => Capacity::load(model, &r.dir.join(file))?,
        Some(v) => Capacity::parse(model, v, r.file, &from_key(r.text, "capacity"))?,
    };
    let mut capacity = capacity;
    if let Some(w) = &raw.waive {
        waive(&mut capacity, model, w, r.file, &from_key(r.text, "waive"))?;
    }
    let suit = match &raw.suit {
        None => Suit::none(model),
        Some(Value::String(file)) => Suit::load(model, &r.dir.join(file))?,
        Some(v) => Suit::parse(model, v, r.file, &from_key(r.text, "suit"))?,
    };
    let interfaces = Interfaces::new(model, &raw.interface_loads).map_err(|m| r.bad("interface_loads", m))?;
    Ok((capacity, suit, interfaces))
}

/// The task's `waive:` key: `{joint: reason}` or `[joint, ...]` (the reason then the line's
/// comment): each joint's strength, and its range when it has none, is not judged and the
/// verdict lists it as waived.
fn waive(capacity: &mut Capacity, model: &Model, value: &Value, file: &str, text: &str) -> Result<()> {
    let entries: Vec<(String, Option<String>)> = match value {
        Value::Mapping(m) => m
            .iter()
            .map(|(k, v)| {
                let reason = v
                    .as_str()
                    .filter(|s| !crate::human::capacity::is_none(v) && !s.is_empty());
                (k.as_str().unwrap_or_default().to_string(), reason.map(str::to_string))
            })
            .collect(),
        Value::Sequence(s) => s
            .iter()
            .map(|v| (v.as_str().unwrap_or_default().to_string(), None))
            .collect(),
        _ => {
            return Err(crate::error::Error::input(
                file,
                crate::human::capacity::place_of(text, "waive"),
                "expected {joint: reason} or a list of joints",
            ))
        }
    };
    for (name, reason) in entries {
        let Some(d) = model.dof(&name) else {
            let hint = crate::util::suggest::did_you_mean(model.closest_dof(&name));
            return Err(crate::error::Error::input(
                file,
                crate::human::capacity::place_of(text, &name),
                format!("waive: '{name}' is not a degree of freedom of '{}'{hint}", model.name),
            ));
        };
        let reason = reason
            .or_else(|| crate::human::capacity::comment_of(text, &name))
            .unwrap_or_else(|| format!("waived in {file}"));
        capacity.waive(d, reason);
    }
    Ok(())
}

/// `text` with the lines before `key:` blanked, so that a joint's key is looked up inside that
/// mapping and its line number stays the file's.
fn from_key(text: &str, key: &str) -> String {
    let from = line_of(text, key, 1).unwrap_or(1);
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 < from { "" } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}
