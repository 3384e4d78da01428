//! Suit resistance: the torque a pressurised suit opposes a joint's motion with, which the
//! muscles must supply on top of the rigid-body torque: `effort = tau + suit`.
//!
//! Per joint, an elastic part as a table of torque against joint angle (interpolated linearly,
//! held beyond the ends) and a viscous part `damping * qd` (N m s/rad):
//!
//! ```yaml
//! elbow: { angle: [25 deg, 65 deg, 105 deg], torque: [1.0, 6.0, 15.0], damping: 0.2 }
//! knee: { damping: 0.5 }
//! ```
//!
//! The table's torque is the one the muscles must add to hold the joint at that angle against
//! the suit, in the joint's sign convention (positive drives the joint value up); the viscous
//! part always opposes the motion, so the muscles add `+damping * qd`. Measured EMU
//! torque-angle curves are not public as numbers: fill a table from joint-torque tests of the
//! suit at its operating pressure (torque needed to hold each angle), taking the mean of the
//! loading and unloading branches where the data show hysteresis.
//!
//! The URDF's `<dynamics damping friction>` of each joint add to the suit's part, whether or not
//! the suit names the joint: `damping * qd` and a Coulomb friction that opposes the motion.
//! `friction * sign(qd)` jumps at rest, which no smooth motion's effort can follow sample by
//! sample, so it is regularised as `friction * tanh(qd / v0)` with `v0 =`
//! [`FRICTION_SPEED`] (0.01 rad/s, or m/s for a prismatic joint): 76 % of the friction at
//! 0.01 rad/s, 99.9 % above 0.04 rad/s, and 0 at rest (a held joint is not charged its
//! friction).

use serde_yaml::Value;

use crate::error::{Error, Result};
use crate::human::capacity::Bound;
use crate::multibody::model::Model;

/// One joint's resistance.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSuit {
    /// Elastic torque against the joint value (N m, or N for prismatic joints).
    pub elastic: Bound,
    /// Viscous coefficient (N m s/rad, or N s/m).
    pub damping: f64,
}

/// The speed (rad/s for a rotational joint, m/s for a prismatic one) of the friction's
/// regularisation `friction * tanh(qd / FRICTION_SPEED)`.
pub const FRICTION_SPEED: f64 = 0.01;

/// The suit's resistance at every degree of freedom (`None`: none), and the URDF's joint
/// dynamics.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Suit {
    pub joints: Vec<Option<JointSuit>>,
    /// The URDF's `<dynamics>` per degree of freedom: `(damping, friction)`, zero without one.
    pub urdf: Vec<(f64, f64)>,
}

impl Suit {
    /// No suit: the URDF's joint dynamics alone.
    pub fn none(model: &Model) -> Suit {
        Suit {
            joints: vec![None; model.nv()],
            urdf: model.dofs.iter().map(|d| (d.damping, d.friction)).collect(),
        }
    }

    /// True when no joint resists at all (no suit entry, no URDF damping or friction).
    pub fn is_empty(&self) -> bool {
        self.joints.iter().all(Option::is_none) && self.urdf.iter().all(|&(c, f)| c == 0.0 && f == 0.0)
    }

    /// A suit mapping (a task's `suit:` value or a suit file's content); `file` and `text` name
    /// the place in messages.
    pub fn parse(model: &Model, value: &Value, file: &str, text: &str) -> Result<Suit> {
        let mut suit = Suit::none(model);
        let Value::Mapping(map) = value else {
            return Err(Error::input(
                file,
                "suit",
                "expected a mapping of joint names to { angle, torque, damping }",
            ));
        };
        for (key, entry) in map {
            let name = key.as_str().unwrap_or_default();
            let place = crate::human::capacity::place_of(text, name);
            let bad = |msg: String| Error::input(file, place.clone(), msg);
            let Some(d) = model.dof(name) else {
                let hint = crate::util::suggest::did_you_mean(model.closest_dof(name));
                return Err(bad(format!(
                    "suit resistance for '{name}', which is not a degree of freedom of '{}'{hint}",
                    model.name
                )));
            };
            suit.joints[d] = Some(parse_joint(entry).map_err(|m| bad(format!("joint '{name}': {m}")))?);
        }
        Ok(suit)
    }

    /// Reads a suit file (YAML) for `model`.
    pub fn load(model: &Model, path: &std::path::Path) -> Result<Suit> {
        let (file, text, value) = crate::human::capacity::read_yaml(path, "suit")?;
        Suit::parse(model, &value, &file, &text)
    }

    /// The torque the muscles must add at degree of freedom `d` for joint value `q` and rate
    /// `qd`: the suit's elastic and viscous parts and the URDF's damping and regularised
    /// friction.
    pub fn torque(&self, d: usize, q: f64, qd: f64) -> f64 {
        let suit = self.joints[d]
            .as_ref()
            .map_or(0.0, |j| j.elastic.at(q) + j.damping * qd);
        let (damping, friction) = self.urdf.get(d).copied().unwrap_or_default();
        let coulomb = if friction == 0.0 {
            0.0
        } else {
            friction * (qd / FRICTION_SPEED).tanh()
        };
        suit + damping * qd + coulomb
    }
}

fn parse_joint(entry: &Value) -> std::result::Result<JointSuit, String> {
    let Value::Mapping(m) = entry else {
        return Err("expected { angle: [...], torque: [...], damping: c }".into());
    };
    for k in m.keys() {
        let k = k.as_str().unwrap_or_default();
        if !["angle", "torque", "damping"].contains(&k) {
            return Err(format!(
                "unknown key '{k}'{} (use angle, torque, damping)",
                crate::util::suggest::suggest(k, &["angle", "torque", "damping"])
            ));
        }
    }
    let damping = match m.get("damping") {
        Some(v) => crate::human::capacity::number(v, "damping")?,
        None => 0.0,
    };
    if damping < 0.0 {
        return Err(format!("damping must not be negative, not {damping}"));
    }
    let elastic = match (m.get("angle"), m.get("torque")) {
        (None, None) => Bound::Constant(0.0),
        (Some(a), Some(t)) => {
            let angle = crate::human::capacity::numbers(a, "an angle")?;
            let torque = crate::human::capacity::numbers(t, "a torque")?;
            if angle.is_empty() || angle.len() != torque.len() {
                return Err(format!(
                    "the torque table has {} torques for {} angles; give one per angle",
                    torque.len(),
                    angle.len()
                ));
            }
            if let Some(k) = (1..angle.len()).find(|&k| angle[k] <= angle[k - 1]) {
                return Err(format!("angles must increase: entry {} is not above entry {k}", k + 1));
            }
            Bound::Table { angle, value: torque }
        }
        _ => return Err("give both 'angle' and 'torque' for the elastic table, or neither".into()),
    };
    Ok(JointSuit { elastic, damping })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Model {
        crate::parsers::urdf::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/robots/astronaut_emu.urdf"
        )))
        .unwrap()
    }

    fn parse(text: &str) -> Result<Suit> {
        let value: Value = serde_yaml::from_str(text).unwrap();
        Suit::parse(&model(), &value, "suit.yaml", text)
    }

    #[test]
    fn elastic_and_viscous_parts_add() {
        let s =
            parse("elbow: { angle: [0 deg, 90 deg], torque: [0, 9], damping: 0.5 }\nknee: { damping: 2 }\n").unwrap();
        let m = model();
        let (elbow, knee, hip) = (m.dof("elbow").unwrap(), m.dof("knee").unwrap(), m.dof("hip").unwrap());
        assert!((s.torque(elbow, 45f64.to_radians(), 0.2) - (4.5 + 0.1)).abs() < 1e-12);
        assert!((s.torque(elbow, 2.0, -1.0) - (9.0 - 0.5)).abs() < 1e-12);
        assert_eq!(s.torque(knee, 1.0, -0.25), -0.5);
        assert_eq!(s.torque(hip, 1.0, 3.0), 0.0);
    }

    #[test]
    fn the_example_suit_file_reads() {
        let m = model();
        let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/emu_suit.example.yaml"));
        let s = Suit::load(&m, path).unwrap();
        let elbow = m.dof("elbow").unwrap();
        assert!((s.torque(elbow, 65f64.to_radians(), 0.0) - 6.0).abs() < 1e-12);
        assert!(s.joints.iter().all(Option::is_some));
    }

    #[test]
    fn bad_tables_are_named() {
        for (text, want) in [
            (
                "elbw: { damping: 1 }\n",
                "line 1, key 'elbw': suit resistance for 'elbw'",
            ),
            (
                "elbow: { angle: [0, 1, 2], torque: [0, 1] }\n",
                "2 torques for 3 angles",
            ),
            ("elbow: { angle: [0, 0], torque: [0, 1] }\n", "angles must increase"),
            ("elbow: { damping: -1 }\n", "must not be negative"),
            ("elbow: { angle: [0, 1] }\n", "give both"),
            ("elbow: { torque: [0, .inf], angle: [0, 1] }\n", "not finite"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text}: {e}");
        }
    }
}
