//! The constrained replay of a task with contacts: forward dynamics of the robot under the
//! solved joint torques with every contact a constraint, independent of the solver's split of
//! the load between the joints and the contacts.
//!
//! Contact c holds its link where it is at t = 0 (a `weld` its pose, six rows; a `point` its
//! origin, three rows). With `J` the contacts' stacked rows of the link Jacobians (world axes,
//! linear rows at the link origin) and `λ` their wrenches (the world's on the links, as the
//! `contact.<link>.*` columns), the equations of motion `M qdd + h = τ + Jᵀ λ`
//! ([`crate::algorithm::mass_matrix`]) and the constraints at acceleration level, stabilised
//! by Baumgarte's method as the grasp replay ([`super::closed_chain`]),
//! `J qdd + J̇ qd = −2 β ė − β² e` (e: the link's position error and the rotation vector
//! `log(R R₀ᵀ)`, ė their rates), form one system
//!
//! ```text
//! [ M  −Jᵀ ] [qdd]   [ τ − h                     ]
//! [ J   0  ] [ λ ] = [ −J̇ qd − 2 β ė − β² e       ]
//! ```
//!
//! solved by LU at every stage of the adaptive [`super::dormand_prince`] integration, the
//! torques between samples by the same Hermite interpolation as the tree replay. Given τ (and
//! `J` of full row rank) it has one solution, so the multipliers are the contact wrenches the
//! torques imply, whatever split the solve chose: they are compared with the solve's λ. On a
//! free base τ is zero on the six base coordinates, so the contacts alone hold the body; on a
//! fixed base the root weld is not a coordinate and holds what the contacts do not.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3, Vector6};

use super::closed_chain::BAUMGARTE;
use super::dormand_prince::DormandPrince;
use super::dynamic::{DynamicReplay, Stop};
use super::interpolation::TorqueSpline;
use super::{tolerance, Check};
use crate::algorithm::kinematics::{self, Data};
use crate::algorithm::mass_matrix;
use crate::error::{Error, Result};
use crate::solve::Solution;
use crate::spatial::rotation_log;
use crate::task::Task;

/// What the constrained replay found.
#[derive(Debug, Clone, Default)]
pub struct ContactReplay {
    /// Joint states, accelerations and the task's end-effector, at the samples.
    pub replay: DynamicReplay,
    /// The replayed contact wrenches (the multipliers), samples x contact rows.
    pub lambda: Vec<f64>,
    /// Largest distance of a contact link from where it is held (m), and the largest angle of a
    /// welded link from its held attitude (rad).
    pub loop_position_error: f64,
    pub loop_orientation_error: f64,
    /// Largest difference between the replayed and the solved contact wrenches at a sample,
    /// relative to the largest solved one (norms over each sample's rows).
    pub lambda_error: f64,
}

/// One held link: its frame, its rows (3 or 6) and where it is held.
struct Held {
    frame: usize,
    rows: usize,
    pos: Vector3<f64>,
    rot: Matrix3<f64>,
}

/// The system's scratch, allocated once per replay.
struct Scratch {
    tau: Vec<f64>,
    h: Vec<f64>,
    jac: Matrix6xX<f64>,
    kkt: DMatrix<f64>,
    rhs: DVector<f64>,
}

/// The task's robot, loads and held links.
struct Constrained<'a> {
    task: &'a Task,
    held: Vec<Held>,
    rows: usize,
}

impl<'a> Constrained<'a> {
    fn new(task: &'a Task) -> Constrained<'a> {
        // The contacts are the task's first end-effectors, each on a path that never moves.
        let held: Vec<Held> = task
            .contacts
            .iter()
            .zip(&task.effectors)
            .map(|(c, e)| {
                let at = e.path.at(0.0, &e.rot0);
                Held {
                    frame: c.frame,
                    rows: c.kind.rows(),
                    pos: at.pos,
                    rot: at.rot,
                }
            })
            .collect();
        let rows = held.iter().map(|h| h.rows).sum();
        Constrained { task, held, rows }
    }

    fn scratch(&self) -> Scratch {
        let n = self.task.model.nv();
        Scratch {
            tau: vec![0.0; n],
            h: vec![0.0; n],
            jac: Matrix6xX::zeros(n),
            kkt: DMatrix::zeros(n + self.rows, n + self.rows),
            rhs: DVector::zeros(n + self.rows),
        }
    }

    /// Held link `c`'s errors on the kinematics in `data`: position and rotation vector, and
    /// their rates (the link's velocity and angular velocity).
    fn error(&self, data: &Data, c: &Held) -> (Vector6<f64>, Vector6<f64>) {
        let model = &self.task.model;
        let pose = kinematics::frame_pose(model, data, c.frame);
        let (v, w) = kinematics::frame_velocity(model, data, c.frame);
        let dp = pose.pos - c.pos;
        let dr = rotation_log(&(pose.rot * c.rot.transpose()));
        (
            Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z),
            Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z),
        )
    }

    /// The state's rate at torques `s.tau`, the multipliers into `lambda`.
    fn rates(&self, x: &[f64], dx: &mut [f64], lambda: &mut [f64], data: &mut Data, s: &mut Scratch) -> Result<()> {
        let model = &self.task.model;
        let n = model.nv();
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        mass_matrix::mass_matrix(model, data, q);
        // Leaves in data the poses, velocities and the accelerations at qdd = 0 (J̇ qd).
        mass_matrix::bias_forces(model, data, q, qd, &self.task.loads, &mut s.h);
        s.kkt.fill(0.0);
        s.kkt.view_mut((0, 0), (n, n)).copy_from(&data.mass);
        for j in 0..n {
            s.rhs[j] = s.tau[j] - s.h[j];
        }
        let mut row = n;
        for c in &self.held {
            kinematics::frame_jacobian(model, data, c.frame, &mut s.jac);
            let (bias, bias_ang) = kinematics::frame_acceleration(model, data, c.frame);
            let bias = Vector6::new(bias.x, bias.y, bias.z, bias_ang.x, bias_ang.y, bias_ang.z);
            let (e, ed) = self.error(data, c);
            for r in 0..c.rows {
                for j in 0..n {
                    s.kkt[(row + r, j)] = s.jac[(r, j)];
                    s.kkt[(j, row + r)] = -s.jac[(r, j)];
                }
                s.rhs[row + r] = -bias[r] - 2.0 * BAUMGARTE * ed[r] - BAUMGARTE * BAUMGARTE * e[r];
            }
            row += c.rows;
        }
        let sol = s
            .kkt
            .clone()
            .lu()
            .solve(&s.rhs)
            .ok_or_else(|| Error::Check("the contacts' constraint system is singular".into()))?;
        dx[..n].copy_from_slice(qd);
        dx[n..2 * n].copy_from_slice(&sol.as_slice()[..n]);
        lambda.copy_from_slice(&sol.as_slice()[n..]);
        Ok(())
    }

    /// Replays `sol` under its torques, restarting from the solved state every `window` samples.
    fn replay(&self, sol: &Solution, window: usize, data: &mut Data) -> std::result::Result<ContactReplay, Stop> {
        let task = self.task;
        let model = &task.model;
        let (n, m, len) = (model.nv(), self.rows, sol.len());
        if len < 2 {
            return Err(Stop::Impossible("it needs at least two samples".into()));
        }
        let dt = 1.0 / task.rate;
        let spline = TorqueSpline::new(&sol.tau, n, &sol.time, dt, &task.path.breaks());
        let mut x = vec![0.0; 2 * n];
        let restart = |k: usize, x: &mut [f64]| {
            x[..n].copy_from_slice(sol.q_at(k));
            x[n..].copy_from_slice(&sol.qd[k * n..(k + 1) * n]);
        };
        restart(0, &mut x);
        let mut s = self.scratch();
        let mut stage_lambda = vec![0.0; m];
        let mut rhs = |t: f64, x: &[f64], dx: &mut [f64], data: &mut Data| -> Result<()> {
            spline.at(&sol.tau, t, &mut s.tau);
            self.rates(x, dx, &mut stage_lambda, data, &mut s)
        };
        let stop = |e: Error| match e {
            Error::Check(msg) => Stop::Diverged(msg),
            other => Stop::Impossible(other.to_string()),
        };
        let mut out = ContactReplay::default();
        let mut integrator = DormandPrince::new(2 * n);
        let mut step = dt.min(1e-3);
        let mut dx = vec![0.0; 2 * n];
        let mut lambda = vec![0.0; m];
        let mut sc = self.scratch();
        let peak = (0..len)
            .map(|k| norm(&sol.contact[k * m..(k + 1) * m]))
            .fold(0.0f64, f64::max)
            .max(1e-300);
        for k in 0..len {
            let t = sol.time[k];
            if k > 0 {
                step = integrator
                    .advance(&mut x, sol.time[k - 1], t, step, data, &mut rhs)
                    .map_err(stop)?;
            }
            spline.at(&sol.tau, t, &mut sc.tau);
            self.rates(&x, &mut dx, &mut lambda, data, &mut sc).map_err(stop)?;
            if !x.iter().chain(&dx).all(|v| v.is_finite()) {
                return Err(Stop::Diverged(format!(
                    "the replayed state is not finite at t = {t:.4} s"
                )));
            }
            // `data` holds the kinematics of the state x (from the bias pass).
            out.replay.q.extend_from_slice(&x[..n]);
            out.replay.qd.extend_from_slice(&x[n..]);
            out.replay.qdd.extend_from_slice(&dx[n..]);
            out.replay.ee.push(kinematics::frame_position(model, data, task.frame));
            for c in &self.held {
                let (e, _) = self.error(data, c);
                out.loop_position_error = out.loop_position_error.max(e.fixed_rows::<3>(0).norm());
                if c.rows == 6 {
                    out.loop_orientation_error = out.loop_orientation_error.max(e.fixed_rows::<3>(3).norm());
                }
            }
            let solved = &sol.contact[k * m..(k + 1) * m];
            let diff = lambda
                .iter()
                .zip(solved)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            out.lambda_error = out.lambda_error.max(diff / peak);
            out.lambda.extend_from_slice(&lambda);
            if k > 0 && k % window == 0 {
                restart(k, &mut x);
            }
        }
        out.replay.steps = integrator.accepted;
        out.replay.rejected = integrator.rejected;
        Ok(out)
    }
}

impl Constrained<'_> {
    /// The largest real part of the eigenvalues of the constrained rates' Jacobian `d x'/d x`
    /// at the solved state of sample `k` under its torques, by central differences.
    fn growth_at(&self, sol: &Solution, k: usize, data: &mut Data) -> Result<f64> {
        let n = self.task.model.nv();
        let mut s = self.scratch();
        s.tau.copy_from_slice(&sol.tau[k * n..(k + 1) * n]);
        let mut x: Vec<f64> = sol.q_at(k).to_vec();
        x.extend_from_slice(&sol.qd[k * n..(k + 1) * n]);
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let (mut plus, mut minus) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        let mut lambda = vec![0.0; self.rows];
        for c in 0..2 * n {
            let x0 = x[c];
            let h = 1e-6 * (1.0 + x0.abs());
            x[c] = x0 + h;
            self.rates(&x, &mut plus, &mut lambda, data, &mut s)?;
            x[c] = x0 - h;
            self.rates(&x, &mut minus, &mut lambda, data, &mut s)?;
            x[c] = x0;
            for i in 0..2 * n {
                a[(i, c)] = (plus[i] - minus[i]) / (2.0 * h);
            }
        }
        Ok(super::growth::largest_real_part(a))
    }
}

/// The open-loop growth rate (1/s) of the constrained dynamics and the time of the sample where
/// it is largest: the largest real part of the eigenvalues of the rates' Jacobian with respect
/// to the state (velocity terms and the contacts included, Baumgarte's stable modes too) at
/// evenly spaced samples. Unlike the tree's measure ([`super::growth::open_loop_growth`], the
/// posture's toppling under gravity alone) it keeps the motion's own terms: a body hanging
/// from a hand in microgravity has no static stiffness, yet its null-space motion under the
/// solved torques drifts away roughly like e^(t / s) (a 10 s replay of
/// `tasks/handrail_tool_move.yaml` in one window drifts 1.5e-5 m, in windows of 0.5 s 1e-9 m).
/// The measure errs on the side of shorter windows.
pub fn growth(task: &Task, sol: &Solution, data: &mut Data) -> Result<(f64, f64)> {
    const PROBES: usize = 9;
    let c = Constrained::new(task);
    let len = sol.len();
    let probes = PROBES.min(len);
    let mut worst = (f64::NEG_INFINITY, 0.0);
    for p in 0..probes {
        let k = if probes > 1 { p * (len - 1) / (probes - 1) } else { 0 };
        let rate = c.growth_at(sol, k, data)?;
        if rate > worst.0 {
            worst = (rate, sol.time[k]);
        }
    }
    Ok((worst.0.max(0.0), worst.1))
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// The constrained replay of a contact task in windows of `window` samples.
pub fn replay(task: &Task, sol: &Solution, window: usize, data: &mut Data) -> std::result::Result<ContactReplay, Stop> {
    Constrained::new(task).replay(sol, window, data)
}

/// The checks of a contact task's constrained replay: the end-effector against the solve's, the
/// contacts held (position, and orientation when one is a weld), and the multipliers against the
/// solve's contact wrenches; with the replay.
pub(crate) fn checks(
    task: &Task,
    sol: &Solution,
    window: usize,
    data: &mut Data,
) -> std::result::Result<(Vec<Check>, ContactReplay), Stop> {
    let r = replay(task, sol, window, data)?;
    let mut checks = vec![
        Check::measured(
            "constrained replay (contacts as constraints): end-effector position",
            super::dynamic::end_effector_error(sol, &r.replay),
            tolerance::DYNAMIC_POSITION,
            "m",
        ),
        Check::measured(
            "constrained replay: contact links where they are held, position",
            r.loop_position_error,
            tolerance::LOOP_POSITION,
            "m",
        ),
    ];
    if task.contacts.iter().any(|c| c.kind.rows() == 6) {
        checks.push(Check::measured(
            "constrained replay: welded contact links where they are held, orientation",
            r.loop_orientation_error,
            tolerance::LOOP_ORIENTATION,
            "rad",
        ));
    }
    checks.push(Check::measured(
        "constrained replay: contact wrenches (multipliers) against the solve's split, relative",
        r.lambda_error,
        tolerance::GRIP_RELATIVE,
        "",
    ));
    Ok((checks, r))
}
