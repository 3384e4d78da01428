//! The constrained replay of a payload held by several hands: forward dynamics of the robot and
//! the free payload under the solved torques, each hand rigidly attached to the payload,
//! independent of the solver's split of the payload's wrench.
//!
//! With `w_i` the wrench hand i exerts on the payload (force, moment about the grasp point
//! `c + r_i`, `r_i = R offset_i`), the robot's equations `M qdd + h = tau - sum_i J_i^T w_i`
//! ([`crate::algorithm::mass_matrix`]), the payload's Newton-Euler equations
//! `diag(m, R I R^T) [a_c; alpha] + [-m g; w x I w] = sum_i G_i w_i`, and the loop
//! constraints at acceleration level (hand i's classical acceleration and angular
//! acceleration equal those of its grasp point), stabilised by Baumgarte's method,
//! `e'' + 2 beta e' + beta^2 e = 0`, form one symmetric system
//!
//! ```text
//! [ M    0    J^T ] [qdd]   [ tau - h                               ]
//! [ 0    Mp  -G   ] [ V']  = [ [m g; -w x I w]                       ]
//! [ J   -G^T  0   ] [ w ]   [ -Jd qd + [w x (w x r_i); 0] - 2 beta e' - beta^2 e ]
//! ```
//!
//! solved by LU at every stage of the adaptive [`super::dormand_prince`] integration, the
//! torques between samples by the same Hermite interpolation as the tree replay. The state is
//! `q, qd`, the payload's centre of mass, its orientation (a unit quaternion) and its velocity
//! and angular velocity (world axes). The multipliers `w` are the replayed hand wrenches.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Quaternion, UnitQuaternion, Vector3, Vector6};

use super::dormand_prince::DormandPrince;
use super::dynamic::Stop;
use super::interpolation::TorqueSpline;
use super::{tolerance, Check};
use crate::algorithm::kane::Loads;
use crate::algorithm::kinematics::{self, Data};
use crate::algorithm::mass_matrix;
use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::multibody::model::Model;
use crate::solve::Solution;
use crate::spatial::{rotation_log, skew};
use crate::task::Task;

/// Baumgarte's rate (1/s): a loop error decays as `(1 + beta t) e^(-beta t)`.
pub const BAUMGARTE: f64 = 20.0;

/// The solved motion the replay reads: sample times, joint states and torques (flat,
/// samples x nv) and the solve's hand wrenches (samples x hands).
pub struct Solved<'a> {
    pub time: &'a [f64],
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub tau: &'a [f64],
    pub grip: &'a [Vector6<f64>],
}

/// What the constrained replay found.
#[derive(Debug, Clone, Default)]
pub struct ClosedChainReplay {
    /// The payload's centre of mass at the samples.
    pub com: Vec<Vector3<f64>>,
    /// The replayed hand wrenches (the multipliers) at the samples (samples x hands).
    pub grip: Vec<Vector6<f64>>,
    /// Joint states and accelerations at the samples (flat, samples x nv), and the first
    /// hand's position.
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub ee: Vec<Vector3<f64>>,
    /// Largest distance of the payload's centre of mass from its path (m), and the largest
    /// angle between its axes and the path's (rad).
    pub payload_position_error: f64,
    pub payload_orientation_error: f64,
    /// Largest distance of a hand from its grasp point (m) and angle from its grasp frame (rad).
    pub loop_position_error: f64,
    pub loop_orientation_error: f64,
    /// Largest difference between the replayed and the solved hand wrenches, relative to the
    /// largest solved one.
    pub grip_error: f64,
    pub steps: usize,
    pub rejected: usize,
}

/// Scratch of one right-hand side.
struct Scratch {
    tau: Vec<f64>,
    h: Vec<f64>,
    jac: Vec<Matrix6xX<f64>>,
    kkt: DMatrix<f64>,
    rhs: DVector<f64>,
}

/// The closed chain: the robot, its loads and the grasp.
pub struct ClosedChain<'a> {
    pub model: &'a Model,
    pub loads: &'a Loads,
    pub grasp: &'a Grasp,
}

/// Payload pose and velocity read from the state's tail.
struct PayloadState {
    c: Vector3<f64>,
    rot: Matrix3<f64>,
    v: Vector3<f64>,
    w: Vector3<f64>,
}

fn payload_state(x: &[f64]) -> PayloadState {
    let q = UnitQuaternion::from_quaternion(Quaternion::new(x[3], x[4], x[5], x[6]));
    PayloadState {
        c: Vector3::new(x[0], x[1], x[2]),
        rot: *q.to_rotation_matrix().matrix(),
        v: Vector3::new(x[7], x[8], x[9]),
        w: Vector3::new(x[10], x[11], x[12]),
    }
}

impl ClosedChain<'_> {
    fn hands(&self) -> usize {
        self.grasp.hands.len()
    }

    fn scratch(&self) -> Scratch {
        let (n, k) = (self.model.nv(), self.hands());
        let dim = n + 6 + 6 * k;
        Scratch {
            tau: vec![0.0; n],
            h: vec![0.0; n],
            jac: vec![Matrix6xX::zeros(n); k],
            kkt: DMatrix::zeros(dim, dim),
            rhs: DVector::zeros(dim),
        }
    }

    /// Loop errors of hand `i` at the payload state `p`, on the kinematics in `data`: position
    /// and orientation, and their rates.
    fn loop_error(&self, data: &Data, p: &PayloadState, i: usize) -> (Vector6<f64>, Vector6<f64>) {
        let hand = &self.grasp.hands[i];
        let pose = kinematics::frame_pose(self.model, data, hand.frame);
        let (vh, wh) = kinematics::frame_velocity(self.model, data, hand.frame);
        let r = p.rot * hand.offset;
        let dp = pose.pos - (p.c + r);
        let dr = rotation_log(&(pose.rot * (p.rot * hand.rot).transpose()));
        let dv = vh - (p.v + p.w.cross(&r));
        let dw = wh - p.w;
        (
            Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z),
            Vector6::new(dv.x, dv.y, dv.z, dw.x, dw.y, dw.z),
        )
    }

    /// The state's rate at torques `s.tau`, and the hand wrenches into `grip`.
    fn rates(
        &self,
        x: &[f64],
        dx: &mut [f64],
        grip: &mut [Vector6<f64>],
        data: &mut Data,
        s: &mut Scratch,
    ) -> Result<()> {
        let model = self.model;
        let (n, k) = (model.nv(), self.hands());
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        let p = payload_state(&x[2 * n..]);
        let pay = &self.grasp.payload;
        mass_matrix::mass_matrix(model, data, q);
        // Leaves in data the poses, velocities and the accelerations at qdd = 0.
        mass_matrix::bias_forces(model, data, q, qd, self.loads, &mut s.h);
        s.kkt.fill(0.0);
        s.kkt.view_mut((0, 0), (n, n)).copy_from(&data.mass);
        for j in 0..n {
            s.rhs[j] = s.tau[j] - s.h[j];
        }
        let inertia = p.rot * pay.inertia * p.rot.transpose();
        for a in 0..3 {
            s.kkt[(n + a, n + a)] = pay.mass;
            for b in 0..3 {
                s.kkt[(n + 3 + a, n + 3 + b)] = inertia[(a, b)];
            }
        }
        let gyro = p.w.cross(&(inertia * p.w));
        for a in 0..3 {
            s.rhs[n + a] = pay.mass * self.loads.gravity[a];
            s.rhs[n + 3 + a] = -gyro[a];
        }
        for i in 0..k {
            self.constraint_rows(data, &p, i, s);
        }
        let sol = s
            .kkt
            .clone()
            .lu()
            .solve(&s.rhs)
            .ok_or_else(|| Error::Check("the closed chain's constraint system is singular".into()))?;
        dx[..n].copy_from_slice(qd);
        dx[n..2 * n].copy_from_slice(&sol.as_slice()[..n]);
        let t = &mut dx[2 * n..];
        t[..3].copy_from_slice(p.v.as_slice());
        // q' = 1/2 (0, w) q, world angular velocity.
        let quat = Quaternion::new(x[2 * n + 3], x[2 * n + 4], x[2 * n + 5], x[2 * n + 6]);
        let qdot = Quaternion::from_parts(0.0, p.w) * quat * 0.5;
        t[3] = qdot.w;
        t[4] = qdot.i;
        t[5] = qdot.j;
        t[6] = qdot.k;
        t[7..13].copy_from_slice(&sol.as_slice()[n..n + 6]);
        for (i, g) in grip.iter_mut().enumerate() {
            *g = Vector6::from_column_slice(&sol.as_slice()[n + 6 + 6 * i..n + 12 + 6 * i]);
        }
        Ok(())
    }

    /// Hand `i`'s rows of the system (module documentation) on the kinematics in `data`: its
    /// Jacobian and `-G_i^T` in the constraint rows, `-G_i` in the payload's columns, and the
    /// loop's acceleration bias with Baumgarte's terms on the right.
    fn constraint_rows(&self, data: &Data, p: &PayloadState, i: usize, s: &mut Scratch) {
        let (model, n) = (self.model, self.model.nv());
        let hand = &self.grasp.hands[i];
        kinematics::frame_jacobian(model, data, hand.frame, &mut s.jac[i]);
        let row = n + 6 + 6 * i;
        s.kkt.view_mut((row, 0), (6, n)).copy_from(&s.jac[i]);
        s.kkt.view_mut((0, row), (n, 6)).copy_from(&s.jac[i].transpose());
        // -G_i^T in the constraint rows and -G_i in the payload's, G_i = [I 0; [r]x I].
        let r = p.rot * hand.offset;
        let sr = skew(&r);
        for a in 0..6 {
            s.kkt[(row + a, n + a)] = -1.0;
            s.kkt[(n + a, row + a)] = -1.0;
        }
        for a in 0..3 {
            for b in 0..3 {
                s.kkt[(n + 3 + a, row + b)] = -sr[(a, b)];
                s.kkt[(row + b, n + 3 + a)] = -sr[(a, b)];
            }
        }
        let (bias, bias_ang) = kinematics::frame_acceleration(model, data, hand.frame);
        let (e, ed) = self.loop_error(data, p, i);
        let centripetal = p.w.cross(&p.w.cross(&r));
        for a in 0..3 {
            s.rhs[row + a] = -bias[a] + centripetal[a];
            s.rhs[row + 3 + a] = -bias_ang[a];
        }
        for a in 0..6 {
            s.rhs[row + a] -= 2.0 * BAUMGARTE * ed[a] + BAUMGARTE * BAUMGARTE * e[a];
        }
    }

    /// The solved state of sample `k` (joints from `solved`, the payload from its path).
    fn restart(&self, solved: &Solved, k: usize, x: &mut [f64]) {
        let n = self.model.nv();
        x[..n].copy_from_slice(&solved.q[k * n..(k + 1) * n]);
        x[n..2 * n].copy_from_slice(&solved.qd[k * n..(k + 1) * n]);
        let pay = &self.grasp.payload;
        let m = pay.path.at(solved.time[k], &pay.rot0);
        let quat = UnitQuaternion::from_matrix(&m.rot);
        let t = &mut x[2 * n..];
        t[..3].copy_from_slice(m.pos.as_slice());
        t[3] = quat.w;
        t[4] = quat.i;
        t[5] = quat.j;
        t[6] = quat.k;
        t[7..10].copy_from_slice(m.vel.as_slice());
        t[10..13].copy_from_slice(m.omega.as_slice());
    }

    /// Replays `solved` under its torques, restarting from the solved state every `window`
    /// samples; `breaks` are the payload path's (the torques have kinks there).
    pub fn replay(
        &self,
        solved: &Solved,
        window: usize,
        data: &mut Data,
    ) -> std::result::Result<ClosedChainReplay, Stop> {
        let (n, k, len) = (self.model.nv(), self.hands(), solved.time.len());
        if len < 2 {
            return Err(Stop::Impossible("it needs at least two samples".into()));
        }
        let dt = solved.time[1] - solved.time[0];
        let spline = TorqueSpline::new(solved.tau, n, solved.time, dt, &self.grasp.payload.path.breaks());
        let dim = 2 * n + 13;
        let mut x = vec![0.0; dim];
        self.restart(solved, 0, &mut x);
        let mut s = self.scratch();
        let mut stage_grip = vec![Vector6::zeros(); k];
        let mut grip = vec![Vector6::zeros(); k];
        let mut rhs = |t: f64, x: &[f64], dx: &mut [f64], data: &mut Data| -> Result<()> {
            spline.at(solved.tau, t, &mut s.tau);
            self.rates(x, dx, &mut stage_grip, data, &mut s)
        };
        let stop = |e: Error| match e {
            Error::Check(msg) => Stop::Diverged(msg),
            other => Stop::Impossible(other.to_string()),
        };
        let mut out = ClosedChainReplay::default();
        let mut integrator = DormandPrince::new(dim);
        let mut step = dt.min(1e-3);
        let mut dx = vec![0.0; dim];
        let mut sc = self.scratch();
        let peak = solved.grip.iter().fold(0.0f64, |a, w| a.max(w.norm())).max(1e-300);
        for j in 0..len {
            let t = solved.time[j];
            if j > 0 {
                step = integrator
                    .advance(&mut x, solved.time[j - 1], t, step, data, &mut rhs)
                    .map_err(stop)?;
            }
            spline.at(solved.tau, t, &mut sc.tau);
            self.rates(&x, &mut dx, &mut grip, data, &mut sc).map_err(stop)?;
            self.record(solved, j, &x, &dx, &grip, data, peak, &mut out);
            if j > 0 && j % window == 0 {
                self.restart(solved, j, &mut x);
            }
        }
        out.steps = integrator.accepted;
        out.rejected = integrator.rejected;
        Ok(out)
    }

    /// The sample's errors into `out` (`data` holds the kinematics of the state `x`).
    fn record(
        &self,
        solved: &Solved,
        j: usize,
        x: &[f64],
        dx: &[f64],
        grip: &[Vector6<f64>],
        data: &Data,
        peak: f64,
        out: &mut ClosedChainReplay,
    ) {
        let (n, k) = (self.model.nv(), self.hands());
        out.q.extend_from_slice(&x[..n]);
        out.qd.extend_from_slice(&x[n..2 * n]);
        out.qdd.extend_from_slice(&dx[n..2 * n]);
        out.ee
            .push(kinematics::frame_position(self.model, data, self.grasp.hands[0].frame));
        let p = payload_state(&x[2 * n..]);
        let pay = &self.grasp.payload;
        let m = pay.path.at(solved.time[j], &pay.rot0);
        out.payload_position_error = out.payload_position_error.max((p.c - m.pos).norm());
        let turn = rotation_log(&(p.rot * m.rot.transpose())).norm();
        out.payload_orientation_error = out.payload_orientation_error.max(turn);
        for i in 0..k {
            let (e, _) = self.loop_error(data, &p, i);
            out.loop_position_error = out.loop_position_error.max(e.fixed_rows::<3>(0).norm());
            out.loop_orientation_error = out.loop_orientation_error.max(e.fixed_rows::<3>(3).norm());
            let diff = (grip[i] - solved.grip[j * k + i]).norm() / peak;
            out.grip_error = out.grip_error.max(diff);
        }
        out.com.push(p.c);
        out.grip.extend_from_slice(grip);
    }
}

/// The closed chain's checks on a solved grasp task, in windows of `window` samples: the payload
/// on its path (position and orientation), the loop closed (each hand on its grasp frame), and
/// the replayed hand wrenches against the solve's; with the replay's joint trace.
pub(crate) fn checks(
    task: &Task,
    sol: &Solution,
    window: usize,
    data: &mut Data,
) -> std::result::Result<(Vec<Check>, ClosedChainReplay), Stop> {
    let grasp = task.grasp.as_ref().expect("a grasp task");
    let chain = ClosedChain {
        model: &task.model,
        loads: &task.loads,
        grasp,
    };
    let solved = Solved {
        time: &sol.time,
        q: &sol.q,
        qd: &sol.qd,
        tau: &sol.tau,
        grip: &sol.grip,
    };
    let r = chain.replay(&solved, window, data)?;
    let checks = vec![
        Check::measured(
            "closed-chain replay: payload centre of mass on its path",
            r.payload_position_error,
            tolerance::DYNAMIC_POSITION,
            "m",
        ),
        Check::measured(
            "closed-chain replay: payload orientation on its path",
            r.payload_orientation_error,
            tolerance::PAYLOAD_ORIENTATION,
            "rad",
        ),
        Check::measured(
            "closed-chain replay: hands on their grasp frames (loop closure), position",
            r.loop_position_error,
            tolerance::LOOP_POSITION,
            "m",
        ),
        Check::measured(
            "closed-chain replay: hands on their grasp frames (loop closure), orientation",
            r.loop_orientation_error,
            tolerance::LOOP_ORIENTATION,
            "rad",
        ),
        Check::measured(
            "closed-chain replay: hand wrenches (multipliers) against the solve's grip, relative",
            r.grip_error,
            tolerance::GRIP_RELATIVE,
            "",
        ),
    ];
    Ok((checks, r))
}

/// Adds each hand's `J_i^T w_i` to the mass-matrix torques `tau_mm` (flat, samples x nv), with
/// the frame Jacobian formed explicitly, for the cross-algorithm torque check of a grasp task.
pub(crate) fn add_grip_torques(task: &Task, sol: &Solution, data: &mut Data, tau_mm: &mut [f64]) {
    let Some(grasp) = &task.grasp else { return };
    let (model, n, k) = (&task.model, task.model.nv(), grasp.hands.len());
    let mut jac = Matrix6xX::zeros(n);
    for s in 0..sol.len() {
        kinematics::positions(model, data, sol.q_at(s));
        for (i, h) in grasp.hands.iter().enumerate() {
            kinematics::frame_jacobian(model, data, h.frame, &mut jac);
            let jt = jac.transpose() * sol.grip[s * k + i];
            for j in 0..n {
                tau_mm[s * n + j] += jt[j];
            }
        }
    }
}
