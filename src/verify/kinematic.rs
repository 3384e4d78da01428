//! The kinematic replay (paper Fig. 8): the solved q(t) drives forward kinematics, and the
//! end-effector is compared with the commanded path over exactly the task's controlled rows,
//! at every sample and, through a cubic Hermite interpolation of (q, qd) that also checks that
//! q and qd agree, at the midpoints between samples.
//!
//! Position rows compare the selected components of `p_d - p` (world axes); rotational rows the
//! selected components of the rotation vector `e = log(R_d R^T)` (world axes), which is what a
//! subset of `rx`, `ry`, `rz` controls ([`crate::ik::redundancy`]). The components of `e` that the
//! task does not select are reported as information only.

use nalgebra::{Matrix3, Vector3};

use super::interpolation::hermite;
use crate::algorithm::kinematics::{self, Data};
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
    /// With several end-effectors, each one's replay (empty with one; the fields above are
    /// then the first one's).
    pub effectors: Vec<EffectorReplay>,
}

/// One end-effector's kinematic replay, when a task has several.
#[derive(Debug, Clone, Default)]
pub struct EffectorReplay {
    pub link: String,
    /// Errors over its controlled rows per sample (m, rad), and the largest at the midpoints.
    pub position_error: Vec<f64>,
    pub orientation_error: Vec<f64>,
    pub midpoint_position_error: f64,
    pub midpoint_orientation_error: f64,
}

/// The controlled-row errors and the norm of the uncontrolled rotation components of a pose
/// against the target at `t`.
fn task_errors(task: &Task, pos: &Vector3<f64>, rot: &Matrix3<f64>, t: f64, rot0: &Matrix3<f64>) -> [f64; 3] {
    errors_against(&task.path, &task.rows, pos, rot, t, rot0)
}

/// [`task_errors`] against any path and rows.
fn errors_against(
    path: &crate::ik::path::Path,
    rows: &[usize],
    pos: &Vector3<f64>,
    rot: &Matrix3<f64>,
    t: f64,
    rot0: &Matrix3<f64>,
) -> [f64; 3] {
    let target = path.at(t, rot0);
    let dp = target.pos - pos;
    let dr = rotation_log(&(target.rot * rot.transpose()));
    let (mut p, mut o) = (0.0, 0.0);
    let mut free = dr.norm_squared();
    for &r in rows {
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
    if task.effectors.len() > 1 {
        out.effectors = task
            .effectors
            .iter()
            .enumerate()
            // The task's frame is its own first end-effector's, which held contacts come ahead
            // of: each other one is judged from its own start attitude.
            .map(|(i, e)| {
                let own = if i == 0 && e.frame == task.frame { rot0 } else { &e.rot0 };
                replay_effector(task, e, sol, data, own)
            })
            .collect();
    }
    out
}

/// One end-effector's errors over its own rows, at the samples and the midpoints.
fn replay_effector(
    task: &Task,
    e: &crate::task::Effector,
    sol: &Solution,
    data: &mut Data,
    rot0: &Matrix3<f64>,
) -> EffectorReplay {
    let model = &task.model;
    let (n, len) = (model.nv(), sol.len());
    let dt = 1.0 / task.rate;
    let mut out = EffectorReplay {
        link: e.link.clone(),
        ..EffectorReplay::default()
    };
    for k in 0..len {
        kinematics::positions(model, data, sol.q_at(k));
        let pose = kinematics::frame_pose(model, data, e.frame);
        let [p, o, _] = errors_against(&e.path, &e.rows, &pose.pos, &pose.rot, sol.time[k], rot0);
        out.position_error.push(p);
        out.orientation_error.push(o);
    }
    let mut qm = vec![0.0; n];
    for k in 0..len.saturating_sub(1) {
        for (j, v) in qm.iter_mut().enumerate() {
            let (a, b) = (k * n + j, (k + 1) * n + j);
            *v = hermite(sol.q[a], sol.qd[a], sol.q[b], sol.qd[b], dt, 0.5);
        }
        kinematics::positions(model, data, &qm);
        let pose = kinematics::frame_pose(model, data, e.frame);
        let t = sol.time[k] + 0.5 * dt;
        let [p, o, _] = errors_against(&e.path, &e.rows, &pose.pos, &pose.rot, t, rot0);
        out.midpoint_position_error = out.midpoint_position_error.max(p);
        out.midpoint_orientation_error = out.midpoint_orientation_error.max(o);
    }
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

/// With several end-effectors, one check per end-effector and kind of row: those the
/// `max_path_error` stop applies to (all under `stacked`, the first under `ordered`) against the
/// tolerance at samples and midpoints; a lower-priority one's replayed errors against those the
/// solve reported for it (its remaining error is not a failure, but it must be what it says).
pub(super) fn effector_checks(task: &Task, sol: &Solution, k: &KinematicReplay) -> Vec<super::Check> {
    use super::{tolerance, Check};
    let worst = |v: &[f64], mid: f64| v.iter().fold(mid, |a, &b| a.max(b));
    let apart = |a: &[f64], b: &[f64]| a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let ordered = task.tasks == crate::task::Tasks::Ordered;
    let mut checks = Vec::new();
    for (i, ((r, e), track)) in k.effectors.iter().zip(&task.effectors).zip(&sol.effectors).enumerate() {
        let kinds = [
            (
                e.rows.iter().any(|&r| r < 3),
                "position",
                "m",
                tolerance::KINEMATIC_POSITION,
            ),
            (
                e.rows.iter().any(|&r| r >= 3),
                "orientation",
                "rad",
                tolerance::KINEMATIC_ORIENTATION,
            ),
        ];
        for (present, what, unit, tol) in kinds {
            if !present {
                continue;
            }
            let (replayed, mid, solved) = if what == "position" {
                (&r.position_error, r.midpoint_position_error, &track.position_error)
            } else {
                (
                    &r.orientation_error,
                    r.midpoint_orientation_error,
                    &track.orientation_error,
                )
            };
            checks.push(if ordered && i > 0 {
                Check::measured(
                    format!(
                        "kinematic replay: '{}' (priority {}) {what} error as the solve reported it, at samples",
                        r.link,
                        i + 1
                    ),
                    apart(replayed, solved),
                    tol,
                    unit,
                )
            } else {
                Check::measured(
                    format!("kinematic replay: '{}' {what} at samples and midpoints", r.link),
                    worst(replayed, mid),
                    tol,
                    unit,
                )
            });
        }
    }
    checks
}
