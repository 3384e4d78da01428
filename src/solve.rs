//! `evasolve solve`: the task over time. At every output sample the redundancy resolver gives
//! the joint velocities and their exact derivative, Kane's method the torques; between samples
//! the joint velocities are integrated on `substeps` internal steps by the fourth-order
//! two-derivative Runge-Kutta method (Chan and Tsai, "On explicit two-derivative Runge-Kutta
//! methods", Numer. Algorithms 53, 2010), which uses that exact derivative: two evaluations of
//! velocity and acceleration per step, the first shared with the sample.

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::kane;
use crate::kinematics::{self, Data};
use crate::path::Target;
use crate::redundancy::{Evaluation, Failure, Resolver, StepInfo};
use crate::task::{Acceleration, Task};

/// The solved motion, sample by sample. Joint arrays are flat, `samples x nv`, row-major.
#[derive(Debug, Clone)]
pub struct Solution {
    pub nv: usize,
    pub time: Vec<f64>,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub tau: Vec<f64>,
    /// Achieved end-effector position.
    pub ee: Vec<Vector3<f64>>,
    /// Commanded end-effector position.
    pub target: Vec<Vector3<f64>>,
    /// Error over the selected position rows (m) and rotation rows (rad).
    pub position_error: Vec<f64>,
    pub orientation_error: Vec<f64>,
    /// Smallest singular value of the task Jacobian over the run, and when.
    pub sigma_min: f64,
    pub sigma_min_time: f64,
    /// Largest damping lambda^2 used (damped method).
    pub max_damping: f64,
}

impl Solution {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Joint values of sample `k`.
    pub fn q_at(&self, k: usize) -> &[f64] {
        &self.q[k * self.nv..(k + 1) * self.nv]
    }
}

/// Number of output samples of a task: one at t = 0 and one every 1/rate up to the duration.
pub fn sample_count(task: &Task) -> usize {
    (task.duration * task.rate + 1e-9).floor() as usize + 1
}

/// The farthest the controlled frame can be from the first joint of its chain: the sum of the
/// offsets along the chain plus the prismatic travel. A target beyond it is out of reach.
fn reach(task: &Task, data: &Data) -> (Vector3<f64>, f64) {
    let model = &task.model;
    let frame = &model.frames[task.frame];
    let mut total = frame.offset.pos.norm();
    let mut anchor = Vector3::zeros();
    let mut next = frame.body;
    while let Some(i) = next {
        let b = &model.bodies[i];
        if b.kind == crate::model::JointKind::Prismatic {
            let d = &model.dofs[b.dof];
            total += (b.scale * d.lower + b.offset)
                .abs()
                .max((b.scale * d.upper + b.offset).abs());
        }
        match b.parent {
            Some(_) => total += b.origin.pos.norm(),
            None => anchor = data.pose[i].pos,
        }
        next = b.parent;
    }
    (anchor, total)
}

fn failure_error(task: &Task, t: f64, f: Failure) -> Error {
    let Failure::Singular { sigma } = f;
    let s = if sigma.is_finite() {
        format!(" (smallest singular value {sigma:.2e})")
    } else {
        String::new()
    };
    Error::Singular {
        file: task.file.clone(),
        time: t,
        sigma,
        msg: format!(
            "singular posture{s}: the task rows cannot be moved independently; min-norm cannot pass it, use redundancy: {{method: damped}}"
        ),
    }
}

/// Solves `task` over its whole duration.
pub fn solve(task: &Task) -> Result<Solution> {
    solve_observed(task, &mut |_, _| std::ops::ControlFlow::Continue(()))
}

/// Samples solved between two calls of the observer of [`solve_observed`].
const OBSERVED_BLOCK: usize = 256;

/// [`solve`], handing `observe` every block of samples as soon as it is solved (the solution so
/// far and the range of new samples), so that writing can run alongside; the blocks cover every
/// sample once, in order, when the solve succeeds. `observe` returning `Break` stops the solve
/// with an error.
pub fn solve_observed(
    task: &Task,
    observe: &mut dyn FnMut(&Solution, std::ops::Range<usize>) -> std::ops::ControlFlow<()>,
) -> Result<Solution> {
    let model = &task.model;
    let n = model.nv();
    let samples = sample_count(task);
    let dt = 1.0 / task.rate;
    let h = dt / task.substeps as f64;
    let mut data = Data::new(model);
    let mut resolver = Resolver::new(task);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;

    // Out of reach: checked on the commanded path before any integration.
    let (anchor, radius) = reach(task, &data);
    for k in 0..samples {
        let t = k as f64 * dt;
        let p = task.path.at(t, &rot0).pos;
        let mut d2 = 0.0;
        for &r in task.rows.iter().filter(|&&r| r < 3) {
            d2 += (p[r] - anchor[r]) * (p[r] - anchor[r]);
        }
        if d2.sqrt() > radius * (1.0 + 1e-9) {
            return Err(Error::OutOfReach {
                file: task.file.clone(),
                time: t,
                distance: d2.sqrt(),
                reach: radius,
                msg: format!(
                    "target [{:.4}, {:.4}, {:.4}] m is out of reach: {:.4} m from the chain's first joint, which reaches {:.4} m at most",
                    p.x, p.y, p.z, d2.sqrt(), radius
                ),
            });
        }
    }

    let mut sol = Solution {
        nv: n,
        time: Vec::with_capacity(samples),
        q: Vec::with_capacity(samples * n),
        qd: Vec::with_capacity(samples * n),
        qdd: Vec::with_capacity(samples * n),
        tau: Vec::with_capacity(samples * n),
        ee: Vec::with_capacity(samples),
        target: Vec::with_capacity(samples),
        position_error: Vec::with_capacity(samples),
        orientation_error: Vec::with_capacity(samples),
        sigma_min: f64::INFINITY,
        sigma_min_time: 0.0,
        max_damping: 0.0,
    };
    let mut q = task.q0.clone();
    let mut qd = vec![0.0; n];
    let mut qdd = vec![0.0; n];
    let mut tau = vec![0.0; n];
    let (mut f0, mut g0, mut fy, mut gy, mut qt) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..samples {
        let t = k as f64 * dt;
        let target = task.path.at(t, &rot0);
        let info = sample(task, &mut resolver, &mut data, &q, &target, &mut qd, &mut qdd, &mut tau)
            .map_err(|f| failure_error(task, t, f))?;
        let ee = kinematics::frame_position(model, &data, task.frame);
        let finite = q.iter().chain(&qd).chain(&qdd).chain(&tau).all(|x| x.is_finite());
        if !finite {
            return Err(Error::Diverged {
                file: task.file.clone(),
                time: t,
                msg: "the solve diverged (a joint value, velocity, acceleration or torque is not finite); try redundancy: {method: damped}".into(),
            });
        }
        if info.position_error > task.max_path_error || info.orientation_error > 10.0 * task.max_path_error {
            return Err(Error::PathDeparture {
                file: task.file.clone(),
                time: t,
                position: info.position_error,
                orientation: info.orientation_error,
                msg: format!(
                    "the end-effector is {:.3e} m ({:.3e} rad) from the target, more than max_path_error {:.1e}: the target is out of reach or the posture is singular (smallest singular value {:.2e}); try redundancy: {{method: damped}}",
                    info.position_error, info.orientation_error, task.max_path_error, info.sigma_min
                ),
            });
        }
        if info.sigma_min < sol.sigma_min {
            sol.sigma_min = info.sigma_min;
            sol.sigma_min_time = t;
        }
        sol.max_damping = sol.max_damping.max(info.damping);
        sol.time.push(t);
        sol.q.extend_from_slice(&q);
        sol.qd.extend_from_slice(&qd);
        sol.qdd.extend_from_slice(&qdd);
        sol.tau.extend_from_slice(&tau);
        sol.ee.push(ee);
        sol.target.push(target.pos);
        sol.position_error.push(info.position_error);
        sol.orientation_error.push(info.orientation_error);
        if ((k + 1) % OBSERVED_BLOCK == 0 || k + 1 == samples)
            && observe(&sol, (k + 1 - (k % OBSERVED_BLOCK + 1))..k + 1).is_break()
        {
            return Err(Error::input(
                &task.file,
                format!("t = {t:.4} s"),
                "the solve was stopped",
            ));
        }
        if k + 1 == samples {
            break;
        }
        // Sub-steps to the next sample by the two-derivative Runge-Kutta method of order four:
        // with f = qd and g = qdd (the consistent acceleration, the exact time derivative of
        // qd along the motion),
        //   Y = q + h/2 f(q) + h^2/8 g(q),   q+ = q + h f(q) + h^2/6 (g(q) + 2 g(Y)),
        // two evaluations of (f, g) per step where RK4 needs four of f; the first reuses the
        // sample's.
        f0.copy_from_slice(&qd);
        if task.acceleration == Acceleration::Consistent {
            g0.copy_from_slice(&qdd);
        } else {
            // The output is the paper's acceleration; integration needs the exact one.
            resolver.acceleration(model, &mut data, &q, &qd, &target, Acceleration::Consistent, &mut g0);
        }
        for s in 0..task.substeps {
            let t0 = t + s as f64 * h;
            if s > 0 {
                let tg = task.path.at(t0, &rot0);
                eval(task, &mut resolver, &mut data, &q, &tg, &mut f0, &mut g0, t0)?;
            }
            for j in 0..n {
                qt[j] = q[j] + 0.5 * h * f0[j] + h * h / 8.0 * g0[j];
            }
            let tg = task.path.at(t0 + 0.5 * h, &rot0);
            eval(task, &mut resolver, &mut data, &qt, &tg, &mut fy, &mut gy, t0)?;
            for j in 0..n {
                q[j] += h * f0[j] + h * h / 6.0 * (g0[j] + 2.0 * gy[j]);
            }
        }
    }
    Ok(sol)
}

/// One output sample at `(q, target)`: the joint velocities (with the smallest singular value),
/// their consistent derivative and Kane's torques, one forward pass of poses shared by all
/// three. Leaves in `data` the kinematics of every body at the sample.
pub fn sample(
    task: &Task,
    resolver: &mut Resolver,
    data: &mut Data,
    q: &[f64],
    target: &Target,
    qd: &mut [f64],
    qdd: &mut [f64],
    tau: &mut [f64],
) -> std::result::Result<StepInfo, Failure> {
    let model = &task.model;
    let info = resolver.velocity(model, data, q, target, Evaluation::Sample, qd)?;
    resolver.acceleration(model, data, q, qd, target, task.acceleration, qdd);
    kane::inverse_dynamics_at_poses(model, data, qd, qdd, &task.loads, tau);
    Ok(info)
}

/// The joint velocities and their consistent acceleration at an integration stage between
/// samples (only the controlled chain is placed).
pub fn stage(
    task: &Task,
    resolver: &mut Resolver,
    data: &mut Data,
    q: &[f64],
    target: &Target,
    qd: &mut [f64],
    qdd: &mut [f64],
) -> std::result::Result<StepInfo, Failure> {
    let info = resolver.velocity(&task.model, data, q, target, Evaluation::Stage, qd)?;
    resolver.acceleration(&task.model, data, q, qd, target, Acceleration::Consistent, qdd);
    Ok(info)
}

fn eval(
    task: &Task,
    resolver: &mut Resolver,
    data: &mut Data,
    q: &[f64],
    target: &Target,
    qd: &mut [f64],
    qdd: &mut [f64],
    t: f64,
) -> Result<()> {
    stage(task, resolver, data, q, target, qd, qdd)
        .map(|_| ())
        .map_err(|f| failure_error(task, t, f))
}
