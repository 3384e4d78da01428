//! `evasolve pose`: where every frame is at a posture, the whole-body centre of mass and the
//! total mass. Joints not set are at 0.

use std::fmt::Write;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde_json::{json, Value};

use crate::algorithm::kinematics::{self, Data};
use crate::error::{Error, Result};
use crate::multibody::model::{JointKind, Model};
use crate::units::{parse_quantity, Dim};

/// The frames' poses at one posture.
#[derive(Debug, Clone)]
pub struct Posed {
    pub robot: String,
    /// Joint names and values (rad or m), in degree-of-freedom order.
    pub joints: Vec<(String, JointKind, f64)>,
    /// Frame name, world position (m), roll-pitch-yaw (rad, URDF convention).
    pub frames: Vec<(String, Vector3<f64>, Vector3<f64>)>,
    pub com: Vector3<f64>,
    pub total_mass: f64,
}

/// Parses `knee=47deg,hip=-52deg` into (degree of freedom, value) pairs for `model`; `file`
/// and `key` name the robot and the option in messages. Angles accept deg or rad (plain is
/// rad), prismatic joints m, cm or mm.
pub fn parse_joint_values(model: &Model, file: &str, key: &str, text: &str) -> Result<Vec<(usize, f64)>> {
    let mut out: Vec<(usize, f64)> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((name, value)) = item.split_once('=') else {
            return Err(Error::input(
                "",
                key,
                format!("'{item}' is not joint=value (e.g. knee=47deg)"),
            ));
        };
        let name = name.trim();
        let k = model.dof(name).ok_or_else(|| {
            let hint = crate::util::suggest::did_you_mean(model.closest_dof(name));
            Error::input(
                file,
                key,
                format!("no joint '{name}' (a degree of freedom) in the robot{hint}"),
            )
        })?;
        let (v, dim) = parse_quantity(value).map_err(|e| Error::input("", format!("{key} {name}"), e))?;
        let rotational = model.dofs[k].kind.is_rotational();
        let fits = match dim {
            Dim::Plain => true,
            Dim::Angle => rotational,
            Dim::Length => !rotational,
            _ => false,
        };
        if !fits {
            let want = if rotational {
                "an angle (deg or rad)"
            } else {
                "a length (m, cm or mm)"
            };
            return Err(Error::input(
                "",
                format!("{key} {name}"),
                format!("'{value}' should be {want}"),
            ));
        }
        if out.iter().any(|&(j, _)| j == k) {
            return Err(Error::input("", key, format!("joint '{name}' is given twice")));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// URDF roll-pitch-yaw of a rotation (`R = Rz(yaw) Ry(pitch) Rx(roll)`); at pitch = +-90 deg
/// the roll is taken as 0.
pub fn rpy_of(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = (-r[(2, 0)]).clamp(-1.0, 1.0);
    let pitch = s.asin();
    if s.abs() > 1.0 - 1e-12 {
        Vector3::new(0.0, pitch, (-r[(0, 1)]).atan2(r[(1, 1)]))
    } else {
        Vector3::new(r[(2, 1)].atan2(r[(2, 2)]), pitch, r[(1, 0)].atan2(r[(0, 0)]))
    }
}

/// The poses of every frame of `model` at `q`.
pub fn pose(model: &Model, q: &[f64]) -> Posed {
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q);
    let frames = (0..model.frames.len())
        .map(|f| {
            let p = kinematics::frame_pose(model, &data, f);
            (model.frames[f].name.clone(), p.pos, rpy_of(&p.rot))
        })
        .collect();
    Posed {
        robot: model.name.clone(),
        joints: model
            .dofs
            .iter()
            .zip(q)
            .map(|(d, &v)| (d.name.clone(), d.kind, v))
            .collect(),
        frames,
        com: kinematics::center_of_mass(model, &data),
        total_mass: model.total_mass(),
    }
}

/// `evasolve pose ROBOT --set ...`.
pub fn run(robot: &Path, set: &str) -> Result<Posed> {
    let model = crate::parsers::urdf::load(robot)?;
    let mut q = vec![0.0; model.nv()];
    for (k, v) in parse_joint_values(&model, &robot.display().to_string(), "--set", set)? {
        q[k] = v;
    }
    Ok(pose(&model, &q))
}

/// A joint value for people: degrees for angles, metres otherwise.
pub fn human(kind: JointKind, v: f64) -> String {
    if kind.is_rotational() {
        format!("{:.4} deg", v.to_degrees())
    } else {
        format!("{v:.6} m")
    }
}

impl Posed {
    /// The table `evasolve pose` prints.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "robot: {} ({} degrees of freedom)", self.robot, self.joints.len());
        let posture: Vec<String> = self
            .joints
            .iter()
            .map(|(n, k, v)| format!("{n} {}", human(*k, *v)))
            .collect();
        let _ = writeln!(
            s,
            "posture: {}",
            if posture.is_empty() {
                "-".into()
            } else {
                posture.join(", ")
            }
        );
        let w = self.frames.iter().map(|f| f.0.len()).max().unwrap_or(5).max(5);
        let _ = writeln!(
            s,
            "\n{:<w$}  {:>11} {:>11} {:>11}  {:>10} {:>10} {:>10}",
            "frame", "x (m)", "y (m)", "z (m)", "roll (deg)", "pitch", "yaw"
        );
        for (name, p, rpy) in &self.frames {
            let _ = writeln!(
                s,
                "{name:<w$}  {:>11.6} {:>11.6} {:>11.6}  {:>10.4} {:>10.4} {:>10.4}",
                p.x,
                p.y,
                p.z,
                rpy.x.to_degrees() + 0.0,
                rpy.y.to_degrees() + 0.0,
                rpy.z.to_degrees() + 0.0
            );
        }
        let c = self.com.map(|v| v + 0.0);
        let _ = writeln!(s, "\ncentre of mass: {:.6} {:.6} {:.6} m", c.x, c.y, c.z);
        let _ = writeln!(s, "total mass: {:.4} kg", self.total_mass);
        s
    }

    /// The same as JSON (radians and metres).
    pub fn json(&self) -> Value {
        let joints: serde_json::Map<String, Value> =
            self.joints.iter().map(|(n, _, v)| (n.clone(), json!(v))).collect();
        let frames: Vec<Value> = self
            .frames
            .iter()
            .map(|(n, p, r)| json!({"name": n, "position": [p.x, p.y, p.z], "rpy": [r.x, r.y, r.z]}))
            .collect();
        json!({
            "robot": self.robot,
            "joints": joints,
            "frames": frames,
            "com": [self.com.x, self.com.y, self.com.z],
            "total_mass": self.total_mass,
        })
    }
}
