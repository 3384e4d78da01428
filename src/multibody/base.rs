//! The base as part of the model: welded to the world (the paper's foot restraint, the default)
//! or free-floating.
//!
//! A free base is six unactuated virtual coordinates ahead of the joints: three translations
//! along the world axes (`root.x`, `root.y`, `root.z`), then a chain of three rotations
//! `R = Rz(root.rz) Ry(root.ry) Rx(root.rx)` carrying the root link. Why this and not a 6-DoF
//! free-flyer joint with a quaternion: every engine (kinematics, frame Jacobians and their
//! derivative, Kane's inverse dynamics, the composite-body mass matrix, forward dynamics and
//! the tree Cholesky) then works on the free model unchanged, because the virtual coordinates
//! are ordinary prismatic and continuous joints. The price is the chart's singularity at
//! `root.ry = ±90°` (gimbal lock), where the three rotation axes lose rank: the solve checks
//! the middle angle at every sample and refuses, with a clear message, before it comes within
//! [`GIMBAL_MARGIN`] of the singularity, rather than let it bite silently (see
//! [`gimbal_margin`]). The root pose written out is a unit quaternion, which has no such
//! singularity.
//!
//! The virtual coordinates are degrees of freedom `0..6` ([`Model::base_dofs`]): never judged
//! for strength, never written as joints.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::multibody::model::{Body, Dof, Inertia, JointKind, Model};
use crate::spatial::Pose;

/// How the root link is held.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Base {
    /// Welded to the world at its start pose (the paper's foot restraint).
    #[default]
    Fixed,
    /// Free-floating: six unactuated virtual coordinates ahead of the joints.
    Free,
    /// Held at one link (a hand on a handrail, no foot restraint): a free base with that link
    /// welded to the world where it is at t = 0. This is the tree re-rooted at the link, by
    /// another route: the held link cannot move, the rest moves about it, and the weld's six
    /// rows make the split of the six unactuated base equations unique (`task::base`).
    Attached(String),
}

/// Number of virtual base coordinates of a free base.
pub const FREE_DOFS: usize = 6;

/// The names of the virtual base coordinates, in order.
pub const NAMES: [&str; FREE_DOFS] = ["root.x", "root.y", "root.z", "root.rz", "root.ry", "root.rx"];

/// The closest the middle rotation angle `root.ry` may come to ±90° (rad, 10°).
pub const GIMBAL_MARGIN: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// `model` with its root link floating free: six virtual bodies ahead of its own, the root
/// link's mass and frames carried by the last. A model that is already free is returned as it is.
pub fn free_floating(model: &Model) -> Model {
    if model.is_free() {
        return model.clone();
    }
    let axes = [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::z(),
        Vector3::y(),
        Vector3::x(),
    ];
    let n = FREE_DOFS;
    let mut bodies: Vec<Body> = (0..n)
        .map(|i| Body {
            link: if i + 1 == n {
                model.root.clone()
            } else {
                format!("{}#{}", model.root, NAMES[i])
            },
            joint: NAMES[i].to_string(),
            parent: i.checked_sub(1),
            subtree_end: n + model.bodies.len(),
            origin: Pose::IDENTITY,
            origin_turns: false,
            axis: axes[i],
            kind: if i < 3 {
                JointKind::Prismatic
            } else {
                JointKind::Continuous
            },
            dof: i,
            scale: 1.0,
            offset: 0.0,
            inertia: if i + 1 == n { model.base_inertia } else { Inertia::ZERO },
        })
        .collect();
    for b in &model.bodies {
        let mut b = b.clone();
        b.parent = Some(b.parent.map_or(n - 1, |p| p + n));
        b.subtree_end += n;
        b.dof += n;
        bodies.push(b);
    }
    let mut dofs: Vec<Dof> = (0..n)
        .map(|i| Dof {
            name: NAMES[i].to_string(),
            kind: bodies[i].kind,
            body: i,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            effort: None,
            velocity: None,
            damping: 0.0,
            friction: 0.0,
        })
        .collect();
    for d in &model.dofs {
        let mut d = d.clone();
        d.body += n;
        dofs.push(d);
    }
    let mut frames = model.frames.clone();
    for f in &mut frames {
        f.body = Some(f.body.map_or(n - 1, |b| b + n));
    }
    let mut out = Model::new(
        model.name.clone(),
        model.root.clone(),
        bodies,
        dofs,
        frames,
        model.joints.clone(),
        Inertia::ZERO,
    );
    out.warnings = model.warnings.clone();
    out.payloads = model.payloads.clone();
    out.base_dofs = n;
    out.floating_root = model.floating_root;
    out.body = model.body;
    out.shapes = model.shapes.clone();
    out.up = model.up;
    out
}

/// The root link's world pose at the base coordinates `q[0..6]` of a free model.
pub fn root_pose(q: &[f64]) -> Pose {
    Pose {
        rot: attitude(q),
        pos: Vector3::new(q[0], q[1], q[2]),
    }
}

/// The root's rotation `Rz(q3) Ry(q4) Rx(q5)`.
fn attitude(q: &[f64]) -> Matrix3<f64> {
    let r = |axis: Vector3<f64>, a: f64| {
        *UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), a)
            .to_rotation_matrix()
            .matrix()
    };
    r(Vector3::z(), q[3]) * r(Vector3::y(), q[4]) * r(Vector3::x(), q[5])
}

/// The root's attitude as a unit quaternion `[qx, qy, qz, qw]` (scalar last, as Pinocchio),
/// with `qw >= 0`.
pub fn root_quaternion(q: &[f64]) -> [f64; 4] {
    let u = UnitQuaternion::from_matrix(&attitude(q));
    let c: Quaternion<f64> = *u.quaternion();
    let s = if c.w < 0.0 { -1.0 } else { 1.0 };
    [s * c.i, s * c.j, s * c.k, s * c.w]
}

/// The root origin's linear velocity and the root's angular velocity (world axes) from the
/// base coordinates and their rates.
pub fn root_twist(q: &[f64], qd: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let v = Vector3::new(qd[0], qd[1], qd[2]);
    let rz = *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[3])
        .to_rotation_matrix()
        .matrix();
    let ry = *UnitQuaternion::from_axis_angle(&Vector3::y_axis(), q[4])
        .to_rotation_matrix()
        .matrix();
    let w = Vector3::z() * qd[3] + rz * Vector3::y() * qd[4] + rz * ry * Vector3::x() * qd[5];
    (v, w)
}

/// The rotation angle (rad) between the root's attitude at `q` and at `q0`.
pub fn attitude_change(q0: &[f64], q: &[f64]) -> f64 {
    let rel = attitude(q) * attitude(q0).transpose();
    crate::spatial::rotation_log(&rel).norm()
}

/// How far (rad) the middle rotation angle `root.ry` is from the chart's singularity at ±90°.
pub fn gimbal_margin(q: &[f64]) -> f64 {
    (q[4].rem_euclid(std::f64::consts::PI) - std::f64::consts::FRAC_PI_2).abs()
}

/// Refuses a base attitude within [`GIMBAL_MARGIN`] of the rotation chart's singularity, with
/// what to do.
pub fn check_chart(q: &[f64]) -> Result<(), String> {
    let margin = gimbal_margin(q);
    if margin >= GIMBAL_MARGIN {
        return Ok(());
    }
    Err(format!(
        "the free base has turned to root.ry = {:.1} deg, within {:.0} deg of the base rotation chart's singularity at +-90 deg (gimbal lock of Rz Ry Rx), where evasolve stops rather than lose the base's attitude; start the robot turned so that its largest counter-rotation is about the world z axis, or shorten the motion",
        q[4].to_degrees(),
        GIMBAL_MARGIN.to_degrees()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_twist_is_the_derivative_of_the_attitude() {
        let q = [0.1, 0.2, 0.3, 0.4, -0.5, 0.6];
        let qd = [0.0, 0.0, 0.0, 0.7, 0.3, -0.2];
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let rd = (attitude(&qp) - attitude(&qm)) / (2.0 * h);
        let w = crate::spatial::skew(&root_twist(&q, &qd).1);
        assert!((rd - w * attitude(&q)).norm() < 1e-8);
        let [x, y, z, w0] = root_quaternion(&q);
        assert!(((x * x + y * y + z * z + w0 * w0) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn the_margin_is_the_distance_to_ninety_degrees() {
        let m = |a: f64| gimbal_margin(&[0.0, 0.0, 0.0, 0.0, a, 0.0]);
        assert!((m(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((m(1.5) - (std::f64::consts::FRAC_PI_2 - 1.5)).abs() < 1e-12);
        assert!((m(-1.5) - (std::f64::consts::FRAC_PI_2 - 1.5)).abs() < 1e-12);
        assert!(m(3.0) > 1.4);
    }
}
