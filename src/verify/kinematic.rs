//! The kinematic replay (paper Fig. 8): the solved q(t) drives forward kinematics, and the
//! end-effector is compared with the commanded path over exactly the task's controlled rows,
//! at every sample and, through a cubic Hermite interpolation of (q, qd) that also checks that
//! q and qd agree, at the midpoints between samples.
//!
//! Position rows compare the selected components of `p_d - p` (world axes); rotational rows the
//! selected components of the rotation vector `e = log(R_d R^T)` (world axes), which is what a
//! subset of `rx`, `ry`, `rz` controls ([`crate::redundancy`]). The components of `e` that the
//! task does not select are reported as information only.

use nalgebra::{Matrix3, Vector3};

use super::interpolation::hermite;
use crate::kinematics::{self, Data};
use crate::solve::Solution;
use crate::spatial::rotation_log;
use crate::task::Task;

/// What the kinematic replay found.
#[derive(Debug, Clone, Default)]
pub struct KinematicReplay {
    /// Error over the selected position rows (m) and rotational rows (rad), per sample.
    pub position_error: Vec<f64>,
    pub orientation_error: Vec<f64>,
    /// Largest errors at the midpoints between samples (m, rad).
    pub midpoint_position_error: f64,
    pub midpoint_orientation_error: f64,
    /// Largest norm of the rotation-vector components the task does not control (rad), when it
    /// controls some but not all of them; information, not a check.
    pub uncontrolled_rotation: Option<f64>,
}

/// The controlled-row errors and the norm of the uncontrolled rotation components of a pose
/// against the target at `t`.
fn task_errors(task: &Task, pos: &Vector3<f64>, rot: &Matrix3<f64>, t: f64, rot0: &Matrix3<f64>) -> [f64; 3] {
    let target = task.path.at(t, rot0);
    let dp = target.pos - pos;
    let dr = rotation_log(&(target.rot * rot.transpose()));
    let (mut p, mut o) = (0.0, 0.0);
    let mut free = dr.norm_squared();
    for &r in &task.rows {
        if r < 3 {
            p += dp[r] * dp[r];
        } else {
            o += dr[r - 3] * dr[r - 3];
            free -= dr[r - 3] * dr[r - 3];
        }
    }
    [p.sqrt(), o.sqrt(), free.max(0.0).sqrt()]
}

/// Replays `sol` kinematically.
pub fn replay(task: &Task, sol: &Solution, data: &mut Data, rot0: &Matrix3<f64>) -> KinematicReplay {
    let model = &task.model;
    let (n, len) = (model.nv(), sol.len());
    let dt = 1.0 / task.rate;
    let mut out = KinematicReplay {
        position_error: Vec::with_capacity(len),
        orientation_error: Vec::with_capacity(len),
        ..KinematicReplay::default()
    };
    let mut free: f64 = 0.0;
    for k in 0..len {
        kinematics::positions(model, data, sol.q_at(k));
        let pose = kinematics::frame_pose(model, data, task.frame);
        let [p, o, f] = task_errors(task, &pose.pos, &pose.rot, sol.time[k], rot0);
        out.position_error.push(p);
        out.orientation_error.push(o);
        free = free.max(f);
    }
    let mut qm = vec![0.0; n];
    for k in 0..len.saturating_sub(1) {
        for (j, v) in qm.iter_mut().enumerate() {
            let (a, b) = (k * n + j, (k + 1) * n + j);
            *v = hermite(sol.q[a], sol.qd[a], sol.q[b], sol.qd[b], dt, 0.5);
        }
        kinematics::positions(model, data, &qm);
        let pose = kinematics::frame_pose(model, data, task.frame);
        let [p, o, f] = task_errors(task, &pose.pos, &pose.rot, sol.time[k] + 0.5 * dt, rot0);
        out.midpoint_position_error = out.midpoint_position_error.max(p);
        out.midpoint_orientation_error = out.midpoint_orientation_error.max(o);
        free = free.max(f);
    }
    let rotations = task.rows.iter().filter(|&&r| r >= 3).count();
    out.uncontrolled_rotation = (rotations > 0 && rotations < 3).then_some(free);
    out
}

/// The names of the rotational rows the task does not control, e.g. `rx, ry`.
pub fn uncontrolled_rows(task: &Task) -> String {
    let names = ["rx", "ry", "rz"];
    (3..6)
        .filter(|r| !task.rows.contains(r))
        .map(|r| names[r - 3])
        .collect::<Vec<_>>()
        .join(", ")
}
