//! Numbers with units in task files: `30 deg`, `12 mm`, `20 s`, `1 kHz`, `6 kg`. Each key takes one kind
//! of unit (or a plain number in SI); a unit of another kind is refused with the units that key
//! takes.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;

/// A number that may carry a unit: `0.5`, `30 deg`, `0.5 rad`, `12 mm`, `20 s`, `1 kHz`, `6 kg`.
/// Angles are stored in radians, lengths in metres, times in seconds, rates in hertz, masses in
/// kilograms; the unit's kind is kept so that a length given in degrees (or a mass in degrees)
/// is refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity(pub f64, pub Dim);

impl Quantity {
    /// A plain number (SI).
    pub fn plain(v: f64) -> Quantity {
        Quantity(v, Dim::Plain)
    }
}

/// What kind of unit a quantity was written with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// A plain number.
    Plain,
    /// `deg` or `rad`.
    Angle,
    /// `m`, `cm` or `mm`.
    Length,
    /// `s`, `ms` or `min`.
    Time,
    /// `Hz` or `kHz`.
    Rate,
    /// `kg` or `g`.
    Mass,
}

impl Dim {
    /// The units of this kind, for hints.
    pub fn units(self) -> &'static str {
        match self {
            Dim::Plain => "no unit",
            Dim::Angle => "deg, rad",
            Dim::Length => "m, cm, mm",
            Dim::Time => "s, ms, min",
            Dim::Rate => "Hz, kHz",
            Dim::Mass => "kg, g",
        }
    }

    /// The SI unit values of this kind are kept in (`rad`, `m`, `s`, `Hz`, `kg`; empty for a
    /// plain number).
    pub fn si_unit(self) -> &'static str {
        match self {
            Dim::Angle => "rad",
            Dim::Length => "m",
            Dim::Time => "s",
            Dim::Rate => "Hz",
            Dim::Mass => "kg",
            Dim::Plain => "",
        }
    }

    /// The kind in words, with its article.
    pub fn noun(self) -> &'static str {
        match self {
            Dim::Plain => "a plain number",
            Dim::Angle => "an angle",
            Dim::Length => "a length",
            Dim::Time => "a time",
            Dim::Rate => "a rate",
            Dim::Mass => "a mass",
        }
    }

    /// What a plain number means for this kind.
    fn plain_meaning(self) -> &'static str {
        match self {
            Dim::Plain => "",
            Dim::Angle => " (radians)",
            Dim::Length => " (metres)",
            Dim::Time => " (seconds)",
            Dim::Rate => " (per second)",
            Dim::Mass => " (kilograms)",
        }
    }

    /// What a key of this kind takes, for messages: `a time (s, ms, min) or a plain number
    /// (seconds)`.
    pub fn takes(self) -> String {
        match self {
            Dim::Plain => "a plain number".into(),
            d => format!("{} ({}) or a plain number{}", d.noun(), d.units(), d.plain_meaning()),
        }
    }
}

/// Every unit evasolve reads, for the hint on an unknown one.
pub const ALL_UNITS: &str = "deg, rad, m, cm, mm, s, ms, min, Hz, kHz, kg, g";

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Quantity;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or a number with a unit such as `30 deg`")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Quantity, E> {
                if v.is_finite() {
                    Ok(Quantity(v, Dim::Plain))
                } else {
                    Err(E::custom(format!("{v} is not a finite number")))
                }
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Quantity, E> {
                Ok(Quantity(v as f64, Dim::Plain))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Quantity, E> {
                Ok(Quantity(v as f64, Dim::Plain))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> std::result::Result<Quantity, E> {
                parse_quantity(s).map(|(v, d)| Quantity(v, d)).map_err(E::custom)
            }
        }
        d.deserialize_any(V)
    }
}

/// Splits `30 deg` into the number's text and the unit's (an exponent `e` followed by a digit
/// or sign belongs to the number).
fn split_unit(t: &str) -> (String, String) {
    let chars: Vec<char> = t.chars().collect();
    let mut split = chars.len();
    for (i, &c) in chars.iter().enumerate() {
        let exponent = (c == 'e' || c == 'E')
            && i > 0
            && chars
                .get(i + 1)
                .is_some_and(|n| n.is_ascii_digit() || *n == '-' || *n == '+');
        if !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+' || exponent) {
            split = i;
            break;
        }
    }
    (chars[..split].iter().collect(), chars[split..].iter().collect())
}

/// The SI factor and kind of a unit, `None` for a unit evasolve does not read.
fn unit(name: &str) -> Option<(f64, Dim)> {
    Some(match name {
        "" => (1.0, Dim::Plain),
        "rad" => (1.0, Dim::Angle),
        "deg" | "°" => (std::f64::consts::PI / 180.0, Dim::Angle),
        "m" => (1.0, Dim::Length),
        "mm" => (1e-3, Dim::Length),
        "cm" => (1e-2, Dim::Length),
        "s" => (1.0, Dim::Time),
        "ms" => (1e-3, Dim::Time),
        "min" => (60.0, Dim::Time),
        "Hz" => (1.0, Dim::Rate),
        "kHz" => (1e3, Dim::Rate),
        "kg" => (1.0, Dim::Mass),
        "g" => (1e-3, Dim::Mass),
        _ => return None,
    })
}

/// Parses `30 deg`, `30deg`, `30°`, `0.5 rad`, `0.5`, `12 mm`, `1.2 m`, `20 s`, `250 ms`,
/// `2 min`, `100 Hz`, `1 kHz`, `6 kg`, `500 g`: the value in SI units (radians, metres, seconds,
/// hertz, kilograms) and the kind of unit.
pub fn parse_quantity(s: &str) -> std::result::Result<(f64, Dim), String> {
    let (num, unit_name) = split_unit(s.trim());
    let value: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number (write e.g. 0.5, 30 deg or 0.5 rad)"))?;
    let (factor, dim) = unit(unit_name.trim())
        .ok_or_else(|| format!("unknown unit '{}' in '{s}' (use {ALL_UNITS})", unit_name.trim()))?;
    if !value.is_finite() || !(value * factor).is_finite() {
        return Err(format!("'{s}' is not a finite number"));
    }
    Ok((value * factor, dim))
}

/// The kind of unit a task key takes, by the key's last name (`duration`, `points[2].time`,
/// `radius`); `None` for a joint value (an angle or a length, by the joint) or a key not known.
pub fn dim_of_key(key: &str) -> Option<Dim> {
    Some(match key {
        "duration" | "period" | "time" | "replay_window" => Dim::Time,
        "rate" => Dim::Rate,
        "mass" => Dim::Mass,
        "radius" | "to" | "by" | "max_path_error" => Dim::Length,
        "orientation" | "rotate" => Dim::Angle,
        "gravity" | "feedback" | "damping" | "threshold" | "posture" | "joint_limits" | "force" | "moment"
        | "weights" => Dim::Plain,
        _ => return None,
    })
}

/// The parser's messages about a value end with a hint listing every unit; for a key known to
/// take one kind, the hint lists that kind only. `path` is serde's place of the value
/// (`path.points[1].time`).
pub fn hint_for_key(path: &str, msg: &str) -> String {
    let Some(open) = msg.rfind(" (") else {
        return msg.to_string();
    };
    let segments: Vec<&str> = path.split('.').map(|s| s.split('[').next().unwrap_or(s)).collect();
    let last = segments.last().copied().unwrap_or("");
    let parent = segments.len().checked_sub(2).map(|i| segments[i]);
    let takes = match (parent, dim_of_key(last)) {
        (Some("initial"), _) => {
            "an angle (deg, rad) for a rotational joint, a length (m, cm, mm) for a prismatic one".to_string()
        }
        (Some("weights"), _) | (_, Some(Dim::Plain)) => "a plain number, without a unit".to_string(),
        (_, Some(d)) => d.takes(),
        (_, None) => return msg.to_string(),
    };
    format!("{} ('{last}' takes {takes})", &msg[..open])
}
