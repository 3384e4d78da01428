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
    let suit = match &raw.suit {
        None => Suit::none(model),
        Some(Value::String(file)) => Suit::load(model, &r.dir.join(file))?,
        Some(v) => Suit::parse(model, v, r.file, &from_key(r.text, "suit"))?,
    };
    let interfaces = Interfaces::new(model, &raw.interface_loads).map_err(|m| r.bad("interface_loads", m))?;
    Ok((capacity, suit, interfaces))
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
