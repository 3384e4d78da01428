//! The dynamic replay (paper Figs. 9-12): from the solved state, forward dynamics under the
//! solved torques (cubic Hermite between samples, [`super::interpolation`]) is integrated by the
//! adaptive Dormand-Prince method ([`super::dormand_prince`]); the replay restarts from the
//! solved state at the start of every window ([`super::growth`]). Joint angles, velocities,
//! accelerations and the end-effector trace are compared with the solution.

use nalgebra::Vector3;

use super::dormand_prince::DormandPrince;
use super::interpolation::TorqueSpline;
use crate::algorithm::forward_dynamics;
use crate::algorithm::kinematics::{self, Data};
use crate::error::{Error, Result};
use crate::solve::Solution;
use crate::task::Task;

/// The dynamic replay at the samples.
#[derive(Debug, Clone, Default)]
pub struct DynamicReplay {
    /// Joint states and accelerations (flat, samples x nv).
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// End-effector trace.
    pub ee: Vec<Vector3<f64>>,
    /// Integrator work: accepted and rejected steps.
    pub steps: usize,
    pub rejected: usize,
}

/// Why a dynamic replay stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// Forward dynamics is impossible (a singular mass matrix): the check cannot run.
    Impossible(String),
    /// The integration diverged or needed vanishing steps: the check ran and failed.
    Diverged(String),
}

/// Replays `sol` under its torques, restarting from the solved state every `window` samples.
pub fn replay(task: &Task, sol: &Solution, window: usize, data: &mut Data) -> std::result::Result<DynamicReplay, Stop> {
    let model = &task.model;
    let (n, len) = (model.nv(), sol.len());
    let dt = 1.0 / task.rate;
    let spline = TorqueSpline::new(&sol.tau, n, &sol.time, dt, &task.path.breaks());
    let mut out = DynamicReplay {
        q: Vec::with_capacity(len * n),
        qd: Vec::with_capacity(len * n),
        qdd: Vec::with_capacity(len * n),
        ee: Vec::with_capacity(len),
        ..DynamicReplay::default()
    };
    let mut state = vec![0.0; 2 * n];
    restart(sol, 0, &mut state);
    let mut tau = vec![0.0; n];
    let mut integrator = DormandPrince::new(2 * n);
    let mut rhs = |t: f64, x: &[f64], dx: &mut [f64], data: &mut Data| -> Result<()> {
        spline.at(&sol.tau, t, &mut tau);
        dx[..n].copy_from_slice(&x[n..]);
        forward_dynamics::forward_dynamics(model, data, &x[..n], &x[n..], &tau, &task.loads, &mut dx[n..])
            .map_err(|e| Error::input(&task.file, format!("replay at t = {t:.4} s"), e.to_string()))
    };
    let stop = |e: Error| match e {
        Error::Check(msg) => Stop::Diverged(msg),
        other => Stop::Impossible(other.to_string()),
    };
    let mut step = dt.min(1e-3);
    let mut dx = vec![0.0; 2 * n];
    for k in 0..len {
        let t = sol.time[k];
        if k > 0 {
            step = integrator
                .advance(&mut state, sol.time[k - 1], t, step, data, &mut rhs)
                .map_err(stop)?;
        }
        rhs(t, &state, &mut dx, data).map_err(stop)?;
        out.q.extend_from_slice(&state[..n]);
        out.qd.extend_from_slice(&state[n..]);
        out.qdd.extend_from_slice(&dx[n..]);
        kinematics::positions(model, data, &state[..n]);
        out.ee.push(kinematics::frame_pose(model, data, task.frame).pos);
        if k > 0 && k % window == 0 {
            restart(sol, k, &mut state);
        }
    }
    out.steps = integrator.accepted;
    out.rejected = integrator.rejected;
    Ok(out)
}

/// The solved state of sample `k` into `state` (q then qd): the next window starts from it.
fn restart(sol: &Solution, k: usize, state: &mut [f64]) {
    let n = sol.nv;
    state[..n].copy_from_slice(sol.q_at(k));
    state[n..].copy_from_slice(&sol.qd[k * n..(k + 1) * n]);
}

/// The largest end-effector distance between the replay and the solution (m).
pub fn end_effector_error(sol: &Solution, replay: &DynamicReplay) -> f64 {
    sol.ee
        .iter()
        .zip(&replay.ee)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).norm()))
}
