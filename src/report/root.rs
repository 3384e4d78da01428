//! The free base's columns of `trajectory.csv`: the root link's pose (position, unit quaternion
//! scalar last, as Pinocchio writes a free-flyer configuration), its twist (the root origin's
//! linear velocity and the angular velocity, world axes, unlike Pinocchio's local frame) and
//! its acceleration (the root origin's and the angular, world axes), from which the base rows of
//! the equations of motion can be recomputed without evasolve.

use crate::algorithm::kinematics;
use crate::multibody::base;
use crate::multibody::data::Data;
use crate::multibody::model::Model;

/// The column names, in order.
pub const COLUMNS: [&str; 19] = [
    "root.x", "root.y", "root.z", "root.qx", "root.qy", "root.qz", "root.qw", "root.vx", "root.vy", "root.vz",
    "root.wx", "root.wy", "root.wz", "root.ax", "root.ay", "root.az", "root.dwx", "root.dwy", "root.dwz",
];

/// Appends the root's columns at `(q, qd, qdd)` of a free model.
pub fn push(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut Vec<f64>) {
    kinematics::accelerations(model, data, q, qd, qdd);
    let root = model.base_dofs - 1;
    let p = data.pose[root].pos;
    let quat = base::root_quaternion(q);
    let (v, w) = (data.vel[root], data.omega[root]);
    let (a, dw) = (data.acc[root], data.alpha[root]);
    out.extend_from_slice(&[p.x, p.y, p.z]);
    out.extend_from_slice(&quat);
    for x in [v, w, a, dw] {
        out.extend_from_slice(&[x.x, x.y, x.z]);
    }
}
