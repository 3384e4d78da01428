//! The task's `clearance:` key: `off` (not judged, and the verdict says so), or
//! `{exclude: [link, ...]}`: links the payload is not checked against, besides the ones holding
//! it ([`crate::assess::clearance`]).

use serde_yaml::Value;

use super::reader::Reader;
use crate::error::Result;
use crate::multibody::collision::ClearanceSettings;
use crate::multibody::model::Model;

/// The `clearance` value of a task, checked against `model`.
pub(crate) fn read(value: Option<&Value>, model: &Model, r: &Reader) -> Result<ClearanceSettings> {
    let Some(value) = value else {
        return Ok(ClearanceSettings::default());
    };
    let off = |v: &Value| matches!(v, Value::Bool(false)) || v.as_str().is_some_and(|s| s == "off" || s == "none");
    if off(value) {
        return Ok(ClearanceSettings {
            off: true,
            exclude: Vec::new(),
        });
    }
    let Value::Mapping(m) = value else {
        return Err(r.bad("clearance", "expected `off` or a mapping {exclude: [link, ...]}"));
    };
    let mut settings = ClearanceSettings::default();
    for (k, v) in m {
        match k.as_str() {
            Some("exclude") => {
                let names: Option<Vec<&str>> = match v {
                    Value::Sequence(s) => s.iter().map(Value::as_str).collect(),
                    Value::String(s) => Some(vec![s.as_str()]),
                    _ => None,
                };
                let Some(names) = names else {
                    return Err(r.bad("exclude", "clearance.exclude: expected a list of link names"));
                };
                for name in names {
                    if model.frame(name).is_none() {
                        let hint = crate::util::suggest::did_you_mean(model.closest_frame(name));
                        return Err(r.bad(
                            "exclude",
                            format!("clearance.exclude: '{name}' is not a link of '{}'{hint}", model.name),
                        ));
                    }
                    settings.exclude.push(name.to_string());
                }
            }
            Some("judge") if matches!(v, Value::Bool(_)) => settings.off = v == &Value::Bool(false),
            _ => {
                let key = k.as_str().unwrap_or("?");
                return Err(r.bad(key, format!("clearance: unknown key '{key}' (expected exclude, judge)")));
            }
        }
    }
    Ok(settings)
}
