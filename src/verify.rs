//! `evasolve verify`: the paper's ADAMS check (Section 4, Figs. 7-12) done with numbers.
//!
//! 1. Kinematic replay: the solved q(t) drives the model; the end-effector trace is compared with
//!    the commanded path at every sample, and between samples through a cubic Hermite
//!    interpolation of (q, qd), which also checks that q and qd agree.
//! 2. Dynamic replay: from the initial state, forward dynamics under the solved torques is
//!    integrated by an adaptive Dormand-Prince 5(4) method with error control (independent of the
//!    fixed-step Runge-Kutta the solver uses); the torques between samples are cubic Hermite
//!    interpolants with fourth-order difference slopes. Joint angles, velocities, accelerations
//!    and the end-effector trace are compared with the solution.
//! 3. Cross-algorithm torques: Kane's torques against M(q) qdd + h(q, qd) at every sample.

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::kinematics::{self, Data};
use crate::solve::Solution;
use crate::spatial::rotation_log;
use crate::task::Task;

/// One pass/fail line.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    pub name: String,
    pub value: f64,
    pub tolerance: f64,
    pub unit: &'static str,
}

impl Check {
    /// True when the value is within the tolerance.
    pub fn passed(&self) -> bool {
        self.value <= self.tolerance
    }
}

/// Tolerances of the checks (README: "Verification").
pub mod tolerance {
    /// Kinematic replay, end-effector position at samples and midpoints (m).
    pub const KINEMATIC_POSITION: f64 = 1e-6;
    /// Kinematic replay, orientation (rad).
    pub const KINEMATIC_ORIENTATION: f64 = 1e-6;
    /// Dynamic replay, end-effector position over the whole run (m).
    pub const DYNAMIC_POSITION: f64 = 1e-4;
    /// Kane against M qdd + h, relative to the largest torque.
    pub const TORQUE_RELATIVE: f64 = 1e-9;
}

/// Everything the replays found, sample by sample, for the report and the plots.
#[derive(Debug, Clone)]
pub struct Replay {
    /// End-effector trace of the kinematic replay and its error against the commanded path.
    pub kinematic_error: Vec<f64>,
    pub kinematic_orientation_error: Vec<f64>,
    /// Largest error at the midpoints between samples.
    pub midpoint_error: f64,
    /// Dynamic replay: joint states and accelerations at the samples (flat, samples x nv).
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// End-effector trace of the dynamic replay.
    pub ee: Vec<Vector3<f64>>,
    /// Torques by the mass-matrix route, M qdd + h (flat).
    pub tau_mass_matrix: Vec<f64>,
    /// Integrator work: accepted and rejected steps.
    pub steps: usize,
    pub rejected: usize,
    pub checks: Vec<Check>,
}

impl Replay {
    /// True when every check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(Check::passed)
    }
}

fn max(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, f64::max)
}

/// Selected-row position error and orientation error of frame pose against the target.
fn task_errors(
    task: &Task,
    pos: &Vector3<f64>,
    rot: &nalgebra::Matrix3<f64>,
    t: f64,
    rot0: &nalgebra::Matrix3<f64>,
) -> (f64, f64) {
    let target = task.path.at(t, rot0);
    let dp = target.pos - pos;
    let dr = rotation_log(&(target.rot * rot.transpose()));
    let (mut p, mut o) = (0.0, 0.0);
    for &r in &task.rows {
        if r < 3 {
            p += dp[r] * dp[r];
        } else {
            o += dr[r - 3] * dr[r - 3];
        }
    }
    (p.sqrt(), o.sqrt())
}

/// Weights of the derivative at 0 of the Lagrange interpolant through integer `nodes`.
fn derivative_weights(nodes: &[i64], w: &mut [f64]) {
    for (i, &xi) in nodes.iter().enumerate() {
        let mut sum = 0.0;
        for (m, &xm) in nodes.iter().enumerate() {
            if m == i {
                continue;
            }
            let mut prod = 1.0 / (xi - xm) as f64;
            for (l, &xl) in nodes.iter().enumerate() {
                if l != i && l != m {
                    prod *= (0 - xl) as f64 / (xi - xl) as f64;
                }
            }
            sum += prod;
        }
        w[i] = sum;
    }
}

/// Slopes of the samples `v` (flat, `len x n`, spacing `h`) at both ends of every interval, by
/// fourth-order differences on a five-point stencil that stays inside the interval's smooth
/// segment (`segment_of[k]` = the sample range `lo..=hi` of the segment holding interval k).
/// Returns (slope at the start, slope at the end) per interval, flat `(len-1) x n`.
fn interval_slopes(v: &[f64], n: usize, h: f64, segment_of: &[(usize, usize)]) -> (Vec<f64>, Vec<f64>) {
    let intervals = segment_of.len();
    let mut start = vec![0.0; intervals * n];
    let mut end = vec![0.0; intervals * n];
    let mut nodes = [0i64; 5];
    let mut w = [0.0; 5];
    let mut slope_at = |k: usize, (lo, hi): (usize, usize), out: &mut [f64]| {
        let count = (hi - lo + 1).min(5);
        let first = k.saturating_sub(count / 2).max(lo).min(hi + 1 - count);
        for (i, node) in nodes.iter_mut().enumerate().take(count) {
            *node = (first + i) as i64 - k as i64;
        }
        derivative_weights(&nodes[..count], &mut w[..count]);
        for (j, o) in out.iter_mut().enumerate() {
            *o = (0..count).map(|i| w[i] * v[(first + i) * n + j]).sum::<f64>() / h;
        }
    };
    for (k, &seg) in segment_of.iter().enumerate() {
        slope_at(k, seg, &mut start[k * n..(k + 1) * n]);
        slope_at(k + 1, seg, &mut end[k * n..(k + 1) * n]);
    }
    (start, end)
}

/// For every interval between samples, the range of samples `lo..=hi` of the smooth segment
/// (between two consecutive breaks) that holds it.
fn segments(time: &[f64], breaks: &[f64]) -> Vec<(usize, usize)> {
    let len = time.len();
    let eps = 1e-9 * time[len - 1].abs().max(1.0);
    let mut cuts: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|&b| b > time[0] + eps && b < time[len - 1] - eps)
        .collect();
    cuts.sort_by(f64::total_cmp);
    let mut out = Vec::with_capacity(len - 1);
    let mut c = 0;
    for k in 0..len - 1 {
        let mid = 0.5 * (time[k] + time[k + 1]);
        while c < cuts.len() && cuts[c] < mid {
            c += 1;
        }
        let left = if c > 0 { cuts[c - 1] } else { f64::NEG_INFINITY };
        let right = cuts.get(c).copied().unwrap_or(f64::INFINITY);
        let lo = (0..=k).rev().take_while(|&i| time[i] >= left - eps).last().unwrap_or(k);
        let hi = (k + 1..len)
            .take_while(|&i| time[i] <= right + eps)
            .last()
            .unwrap_or(k + 1);
        out.push((lo, hi));
    }
    out
}

/// Cubic Hermite interpolation on [0, h] at fraction `s`.
#[inline]
fn hermite(p0: f64, m0: f64, p1: f64, m1: f64, h: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * p0 + (s3 - 2.0 * s2 + s) * h * m0 + (-2.0 * s3 + 3.0 * s2) * p1 + (s3 - s2) * h * m1
}

/// Runs the three checks on a solved task.
pub fn verify(task: &Task, sol: &Solution) -> Result<Replay> {
    let model = &task.model;
    let n = model.nv();
    let len = sol.len();
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
    let dt = 1.0 / task.rate;

    // 1. Kinematic replay.
    let mut kinematic_error = Vec::with_capacity(len);
    let mut kinematic_orientation_error = Vec::with_capacity(len);
    for k in 0..len {
        kinematics::positions(model, &mut data, sol.q_at(k));
        let pose = kinematics::frame_pose(model, &data, task.frame);
        let (p, o) = task_errors(task, &pose.pos, &pose.rot, sol.time[k], &rot0);
        kinematic_error.push(p);
        kinematic_orientation_error.push(o);
    }
    let mut midpoint_error: f64 = 0.0;
    let mut qm = vec![0.0; n];
    for k in 0..len.saturating_sub(1) {
        for j in 0..n {
            let (a, b) = (k * n + j, (k + 1) * n + j);
            qm[j] = hermite(sol.q[a], sol.qd[a], sol.q[b], sol.qd[b], dt, 0.5);
        }
        kinematics::positions(model, &mut data, &qm);
        let pose = kinematics::frame_pose(model, &data, task.frame);
        let (p, o) = task_errors(task, &pose.pos, &pose.rot, sol.time[k] + 0.5 * dt, &rot0);
        midpoint_error = midpoint_error.max(p).max(o);
    }

    // 2. Dynamic replay.
    if len < 2 {
        return Err(Error::input(
            &task.file,
            "rate",
            "verification needs at least two samples",
        ));
    }
    let segment_of = segments(&sol.time, &task.path.breaks());
    let (slope0, slope1) = interval_slopes(&sol.tau, n, dt, &segment_of);
    let torque = |t: f64, out: &mut [f64]| {
        let k = ((t / dt).floor().max(0.0) as usize).min(len - 2);
        let s = ((t - k as f64 * dt) / dt).clamp(0.0, 1.0);
        for j in 0..n {
            let (a, b, i) = (k * n + j, (k + 1) * n + j, k * n + j);
            out[j] = hermite(sol.tau[a], slope0[i], sol.tau[b], slope1[i], dt, s);
        }
    };
    let mut replay_q = Vec::with_capacity(len * n);
    let mut replay_qd = Vec::with_capacity(len * n);
    let mut replay_qdd = Vec::with_capacity(len * n);
    let mut ee = Vec::with_capacity(len);
    let mut state = vec![0.0; 2 * n];
    state[..n].copy_from_slice(sol.q_at(0));
    state[n..].copy_from_slice(&sol.qd[..n]);
    let mut tau = vec![0.0; n];
    let mut acc = vec![0.0; n];
    let mut integrator = DormandPrince::new(2 * n);
    let mut rhs = |t: f64, x: &[f64], dx: &mut [f64], data: &mut Data| -> Result<()> {
        torque(t, &mut tau);
        dx[..n].copy_from_slice(&x[n..]);
        crate::forward_dynamics::forward_dynamics(model, data, &x[..n], &x[n..], &tau, &task.loads, &mut dx[n..])
            .map_err(|e| Error::input(&task.file, format!("replay at t = {t:.4} s"), e.to_string()))
    };
    let mut step = dt.min(1e-3);
    let mut dx = vec![0.0; 2 * n];
    let window = ((task.replay_window * task.rate).round() as usize).max(1);
    for k in 0..len {
        let t = sol.time[k];
        if k > 0 {
            step = integrator.advance(&mut state, sol.time[k - 1], t, step, &mut data, &mut rhs)?;
        }
        rhs(t, &state, &mut dx, &mut data)?;
        acc.copy_from_slice(&dx[n..]);
        replay_q.extend_from_slice(&state[..n]);
        replay_qd.extend_from_slice(&state[n..]);
        replay_qdd.extend_from_slice(&acc);
        kinematics::positions(model, &mut data, &state[..n]);
        ee.push(kinematics::frame_pose(model, &data, task.frame).pos);
        if k > 0 && k % window == 0 {
            // The next window restarts from the solved state.
            state[..n].copy_from_slice(sol.q_at(k));
            state[n..].copy_from_slice(&sol.qd[k * n..(k + 1) * n]);
        }
    }

    // 3. Torques by the mass-matrix route.
    let mut tau_mm = Vec::with_capacity(len * n);
    let mut h = vec![0.0; n];
    for k in 0..len {
        let q = sol.q_at(k);
        let qd = &sol.qd[k * n..(k + 1) * n];
        let qdd = &sol.qdd[k * n..(k + 1) * n];
        crate::mass_matrix::bias_forces(model, &mut data, q, qd, &task.loads, &mut h);
        crate::mass_matrix::mass_matrix(model, &mut data, q);
        for i in 0..n {
            let mut s = h[i];
            for j in 0..n {
                s += data.mass[(i, j)] * qdd[j];
            }
            tau_mm.push(s);
        }
    }
    let tau_scale = max(sol.tau.iter().map(|x| x.abs())).max(1e-12);
    let tau_diff = max(sol.tau.iter().zip(&tau_mm).map(|(a, b)| (a - b).abs())) / tau_scale;
    let dyn_ee = max(sol.ee.iter().zip(&ee).map(|(a, b)| (a - b).norm()));
    let mut checks = vec![
        Check {
            name: "kinematic replay: end-effector position at samples and midpoints".into(),
            value: max(kinematic_error.iter().copied()).max(midpoint_error.min(f64::MAX)),
            tolerance: tolerance::KINEMATIC_POSITION,
            unit: "m",
        },
        Check {
            name: if window + 1 >= len {
                "dynamic replay: end-effector position".into()
            } else {
                format!(
                    "dynamic replay: end-effector position (windows of {} s)",
                    task.replay_window
                )
            },
            value: dyn_ee,
            tolerance: tolerance::DYNAMIC_POSITION,
            unit: "m",
        },
        Check {
            name: "torques: Kane against M(q) qdd + h(q, qd), relative".into(),
            value: tau_diff,
            tolerance: tolerance::TORQUE_RELATIVE,
            unit: "",
        },
    ];
    if task.rows.iter().any(|&r| r >= 3) {
        checks.insert(
            1,
            Check {
                name: "kinematic replay: orientation".into(),
                value: max(kinematic_orientation_error.iter().copied()),
                tolerance: tolerance::KINEMATIC_ORIENTATION,
                unit: "rad",
            },
        );
    }
    Ok(Replay {
        kinematic_error,
        kinematic_orientation_error,
        midpoint_error,
        q: replay_q,
        qd: replay_qd,
        qdd: replay_qdd,
        ee,
        tau_mass_matrix: tau_mm,
        steps: integrator.accepted,
        rejected: integrator.rejected,
        checks,
    })
}

/// Dormand-Prince 5(4) with error control (the pair behind MATLAB's ode45), fixed to reach the
/// end of each interval exactly.
struct DormandPrince {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    next: Vec<f64>,
    accepted: usize,
    rejected: usize,
}

const RTOL: f64 = 1e-11;
const ATOL: f64 = 1e-12;

impl DormandPrince {
    fn new(dim: usize) -> DormandPrince {
        DormandPrince {
            k: std::array::from_fn(|_| vec![0.0; dim]),
            tmp: vec![0.0; dim],
            next: vec![0.0; dim],
            accepted: 0,
            rejected: 0,
        }
    }

    /// Integrates `x` from `t0` to `t1`; returns the step size to try next.
    fn advance<F>(&mut self, x: &mut [f64], t0: f64, t1: f64, mut h: f64, data: &mut Data, f: &mut F) -> Result<f64>
    where
        F: FnMut(f64, &[f64], &mut [f64], &mut Data) -> Result<()>,
    {
        const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
        const A: [[f64; 6]; 7] = [
            [0.0; 6],
            [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
            [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
            [
                19372.0 / 6561.0,
                -25360.0 / 2187.0,
                64448.0 / 6561.0,
                -212.0 / 729.0,
                0.0,
                0.0,
            ],
            [
                9017.0 / 3168.0,
                -355.0 / 33.0,
                46732.0 / 5247.0,
                49.0 / 176.0,
                -5103.0 / 18656.0,
                0.0,
            ],
            [
                35.0 / 384.0,
                0.0,
                500.0 / 1113.0,
                125.0 / 192.0,
                -2187.0 / 6784.0,
                11.0 / 84.0,
            ],
        ];
        // Fifth-order weights are A[6]; the error is their difference from the fourth order.
        const E: [f64; 7] = [
            71.0 / 57600.0,
            0.0,
            -71.0 / 16695.0,
            71.0 / 1920.0,
            -17253.0 / 339200.0,
            22.0 / 525.0,
            -1.0 / 40.0,
        ];
        let dim = x.len();
        let mut t = t0;
        let mut proposal = h;
        while t < t1 - 1e-14 * t1.abs().max(1.0) {
            let last = t + h >= t1;
            let step = if last { t1 - t } else { h };
            f(t, x, &mut self.k[0], data)?;
            for s in 1..7 {
                for i in 0..dim {
                    let mut acc = 0.0;
                    for (r, a) in A[s].iter().enumerate().take(s) {
                        acc += a * self.k[r][i];
                    }
                    self.tmp[i] = x[i] + step * acc;
                }
                let (done, rest) = self.k.split_at_mut(s);
                let _ = done;
                f(t + C[s] * step, &self.tmp, &mut rest[0], data)?;
            }
            // tmp now holds the fifth-order solution (stage 7 is evaluated at it).
            let mut err = 0.0;
            for i in 0..dim {
                let mut e = 0.0;
                for (r, w) in E.iter().enumerate() {
                    e += w * self.k[r][i];
                }
                let sc = ATOL + RTOL * x[i].abs().max(self.tmp[i].abs());
                err += (step * e / sc).powi(2);
            }
            let err = (err / dim as f64).sqrt();
            if !err.is_finite() {
                return Err(Error::Check(format!("the dynamic replay diverged at t = {t:.4} s")));
            }
            let factor = (0.9 * err.powf(-0.2)).clamp(0.2, 5.0);
            if err <= 1.0 {
                self.next.copy_from_slice(&self.tmp);
                x.copy_from_slice(&self.next);
                t += step;
                self.accepted += 1;
                if !last {
                    h = step * factor;
                }
                proposal = if last { h.max(step * factor) } else { h };
            } else {
                self.rejected += 1;
                h = step * factor;
                if h < 1e-12 {
                    return Err(Error::Check(format!(
                        "the dynamic replay needs steps below 1e-12 s at t = {t:.4} s"
                    )));
                }
            }
        }
        Ok(proposal)
    }
}

/// The pass/fail lines a person reads, with the replay's largest joint errors.
pub fn text(task: &Task, sol: &Solution, replay: &Replay) -> String {
    use std::fmt::Write;
    let n = sol.nv;
    let mut s = String::new();
    let _ = writeln!(s, "verification of {} ({} samples):", task.name, sol.len());
    for c in &replay.checks {
        let _ = writeln!(
            s,
            "  {} {:<66} {:.3e} {} (tolerance {:.0e})",
            if c.passed() { "pass" } else { "FAIL" },
            c.name,
            c.value,
            c.unit,
            c.tolerance
        );
    }
    let _ = writeln!(s, "  dynamic replay, largest differences from the solution per joint:");
    for (j, d) in task.model.dofs.iter().enumerate() {
        let diff = |a: &[f64], b: &[f64]| max((0..sol.len()).map(|k| (a[k * n + j] - b[k * n + j]).abs()));
        let (unit, vunit, aunit) = if d.kind.is_rotational() {
            ("rad", "rad/s", "rad/s^2")
        } else {
            ("m", "m/s", "m/s^2")
        };
        let _ = writeln!(
            s,
            "    {:<20} angle {:.3e} {unit}, velocity {:.3e} {vunit}, acceleration {:.3e} {aunit}",
            d.name,
            diff(&sol.q, &replay.q),
            diff(&sol.qd, &replay.qd),
            diff(&sol.qdd, &replay.qdd)
        );
    }
    let _ = writeln!(
        s,
        "  adaptive integrator: {} steps accepted, {} rejected; {}",
        replay.steps,
        replay.rejected,
        if replay.passed() {
            "all checks passed"
        } else {
            "some checks FAILED"
        }
    );
    s
}

/// The checks and replay errors as JSON.
pub fn json(replay: &Replay) -> serde_json::Value {
    let checks: Vec<serde_json::Value> = replay
        .checks
        .iter()
        .map(|c| serde_json::json!({"name": c.name, "value": c.value, "tolerance": c.tolerance, "unit": c.unit, "passed": c.passed()}))
        .collect();
    serde_json::json!({
        "passed": replay.passed(),
        "checks": checks,
        "midpoint_error": replay.midpoint_error,
        "integrator": {"accepted": replay.steps, "rejected": replay.rejected, "rtol": RTOL, "atol": ATOL},
    })
}

/// The replays sample by sample as CSV: the dynamic replay's joint states, accelerations and
/// end-effector trace, the kinematic replay's error, and the mass-matrix torques.
pub fn replay_csv(task: &Task, sol: &Solution, replay: &Replay) -> String {
    use std::fmt::Write;
    let n = sol.nv;
    let mut s = String::from("time");
    for prefix in ["replay_q", "replay_qd", "replay_qdd", "tau_mass_matrix"] {
        for d in &task.model.dofs {
            let _ = write!(s, ",{prefix}.{}", d.name);
        }
    }
    s.push_str(",replay_ee.x,replay_ee.y,replay_ee.z,kinematic_error\n");
    let mut buf = zmij::Buffer::new();
    let push = crate::output::push_number;
    for k in 0..sol.len() {
        push(&mut s, &mut buf, sol.time[k]);
        for arr in [&replay.q, &replay.qd, &replay.qdd, &replay.tau_mass_matrix] {
            for &v in &arr[k * n..(k + 1) * n] {
                s.push(',');
                push(&mut s, &mut buf, v);
            }
        }
        let e = replay.ee[k];
        for v in [e.x, e.y, e.z, replay.kinematic_error[k]] {
            s.push(',');
            push(&mut s, &mut buf, v);
        }
        s.push('\n');
    }
    s
}
