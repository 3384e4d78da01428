//! `evasolve solve`: the task over time. At every output sample the redundancy resolver gives
//! the joint velocities and their exact derivative, Kane's method the torques; between samples
//! the joint velocities are integrated on `substeps` internal steps by the fourth-order
//! two-derivative Runge-Kutta method (Chan and Tsai, "On explicit two-derivative Runge-Kutta
//! methods", Numer. Algorithms 53, 2010), which uses that exact derivative: two evaluations of
//! velocity and acceleration per step, the first shared with the sample.

use nalgebra::{Matrix3, Vector3};

use crate::algorithm::kane;
use crate::algorithm::kinematics::{self, Data};
use crate::error::{Error, Result};
use crate::ik::path::Target;
use crate::ik::priority::MultiResolver;
use crate::ik::redundancy::{Evaluation, Failure, Resolver, StepInfo};
use crate::task::{Acceleration, Method, Task};

pub mod contacts;
mod least_effort;
pub mod recorded;
pub mod reuse;
pub mod steered;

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
    /// With several end-effectors, each one's achieved and commanded positions and errors, in
    /// the task's order (empty with one). `ee` and `target` above are then the first one's,
    /// and `position_error` and `orientation_error` those the `max_path_error` stop applies
    /// to: the worst over all under `redundancy.tasks: stacked`, the first one's under
    /// `ordered`.
    pub effectors: Vec<Track>,
    /// With a grasp, each hand's wrench on the payload (force, moment about the hand frame's
    /// origin, world axes), samples x hands; empty without.
    pub grip: Vec<nalgebra::Vector6<f64>>,
    /// With contacts, each contact's wrench from the world on its link (force, then for a weld
    /// the moment about the link origin, world axes), samples x contact rows; empty without.
    pub contact: Vec<f64>,
    /// Integration steps taken between the samples (rejected ones not counted), and the most
    /// taken between two samples.
    pub steps: usize,
    pub most_substeps: usize,
}

/// One end-effector's trace over the samples, when a task has several.
#[derive(Debug, Clone, Default)]
pub struct Track {
    pub link: String,
    pub ee: Vec<Vector3<f64>>,
    pub target: Vec<Vector3<f64>>,
    pub position_error: Vec<f64>,
    pub orientation_error: Vec<f64>,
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
fn reach(task: &Task, frame: usize, data: &Data) -> (Vector3<f64>, f64) {
    let model = &task.model;
    let frame = &model.frames[frame];
    let mut total = frame.offset.pos.norm();
    let mut anchor = Vector3::zeros();
    let mut next = frame.body;
    while let Some(i) = next {
        let b = &model.bodies[i];
        if b.kind == crate::multibody::model::JointKind::Prismatic {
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

/// The chain's joints: the degrees of freedom that move the controlled frame.
pub fn chain_joints(task: &Task) -> usize {
    let model = &task.model;
    let mut dofs: Vec<usize> = kinematics::chain_to(model, task.frame)
        .iter()
        .map(|&i| model.bodies[i].dof)
        .collect();
    dofs.sort_unstable();
    dofs.dedup();
    dofs.len()
}

/// What the user can change near a singular posture, for the method in use: `damped` for the
/// others; under `damped`, its own settings, a posture goal or another start (with the
/// smallest singular value at the start, `start_sigma`, when known).
pub fn singularity_hint(task: &Task, start_sigma: f64) -> String {
    match task.method {
        Method::Damped { max, threshold } => {
            let start = if start_sigma.is_finite() {
                format!(" (smallest singular value at the start {start_sigma:.2e})")
            } else {
                String::new()
            };
            format!(
                "under damped, raise max_path_error (now {:.1e}), change redundancy damping (now {max}) or threshold (now {threshold}), add a posture goal (redundancy: {{posture: 1}}), or start further from the singular posture{start}",
                task.max_path_error
            )
        }
        _ => "try redundancy: {method: damped}".to_string(),
    }
}

fn failure_error(task: &Task, t: f64, f: Failure, start_sigma: f64) -> Error {
    let sigma = match f {
        Failure::Singular { sigma } => sigma,
        Failure::JointLimit { joint, value, .. } => return limit_error(task, t, joint, value),
    };
    let unmoved = task
        .effectors
        .iter()
        .find_map(|e| crate::task::checks::unmoved_row(&task.model, e.frame, &e.rows, &task.q0));
    if let Some(msg) = unmoved {
        return Error::input(&task.file, "key 'task_space'", msg);
    }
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
            "singular posture{s}: the task rows cannot be moved independently; {}",
            singularity_hint(task, start_sigma)
        ),
    }
}

/// `limits: keep`: the task cannot go on within the limits at `t`, `joint` being at `value`.
fn limit_error(task: &Task, t: f64, joint: usize, value: f64) -> Error {
    let d = &task.model.dofs[joint];
    let (side, limit) = if (value - d.lower).abs() <= (value - d.upper).abs() {
        ("lower", d.lower)
    } else {
        ("upper", d.upper)
    };
    let unit = |x: f64| match d.kind {
        crate::multibody::model::JointKind::Prismatic => format!("{x:.4} m"),
        _ => format!("{:.3} deg", x.to_degrees()),
    };
    Error::JointLimit {
        file: task.file.clone(),
        time: t,
        joint: d.name.clone(),
        msg: format!(
            "joint '{}' is held by its {side} limit {} (it is at {}) and the other joints cannot carry the task without it: the task cannot be done within the joint limits (limits: keep); change the path or the start posture, or solve with limits: report to see how far past the limit it goes",
            d.name,
            unit(limit),
            unit(value)
        ),
    }
}

/// `limits: keep`: the checks of a solved sample against the limits. A joint past a limit by
/// more than [`crate::ik::joint_limits::TOLERANCE`] stops the solve, and so does any other failure
/// of the sample while a joint is held near its limit (factor below 1 %): the limit is the cause.
fn check_limits(task: &Task, held: Option<(usize, f64)>, t: f64, q: &[f64], checked: Result<()>) -> Result<()> {
    if task.limits != crate::ik::joint_limits::LimitMode::Keep {
        return checked;
    }
    for (k, d) in task.model.dofs.iter().enumerate() {
        if let Some(z) = crate::ik::joint_limits::Zone::new(d.kind, d.lower, d.upper) {
            if z.excess(q[k]) > crate::ik::joint_limits::TOLERANCE {
                return Err(limit_error(task, t, k, q[k]));
            }
        }
    }
    match (checked, held) {
        (Err(_), Some((k, f))) if f < 0.01 => Err(limit_error(task, t, k, q[k])),
        (c, _) => c,
    }
}

/// The task's rows against the joints that can move them: more rows than joints can never be
/// realised.
fn check_rows(task: &Task) -> Result<()> {
    let (m, n) = (task.rows.len(), chain_joints(task));
    if m > n {
        let link = &task.model.frames[task.frame].name;
        return Err(Error::input(
            &task.file,
            "task_space",
            format!(
                "the chain from the root to '{link}' has {n} joint(s) for {m} task rows: remove rows from task_space or choose an end-effector with more joints above it"
            ),
        ));
    }
    Ok(())
}

/// A warning when, under `damped`, the start posture is within the damping threshold of a
/// singular posture, with the smallest singular value there: the damping is on from the start
/// and the path error may grow. `None` when it is clear, for the other methods (whose solve
/// stops at a singular posture with its own message), or when the start cannot be evaluated.
pub fn start_warning(task: &Task) -> Option<String> {
    let Method::Damped { threshold, .. } = task.method else {
        return None;
    };
    let model = &task.model;
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
    let mut resolver = task.resolver();
    let mut qd = vec![0.0; model.nv()];
    let target = task.path.at(0.0, &rot0);
    let sigma = match resolver.velocity(model, &mut data, &task.q0, &target, Evaluation::Sample, &mut qd) {
        Ok(info) => info.sigma_min,
        Err(Failure::Singular { sigma } | Failure::JointLimit { sigma, .. }) => sigma,
    };
    (sigma < threshold).then(|| {
        format!(
            "{}: the start posture is near a singular posture (smallest singular value {sigma:.2e}, below the damping threshold {threshold}): the damping acts from the start and the path error may exceed max_path_error; {}",
            task.file,
            singularity_hint(task, sigma)
        )
    })
}

/// Solves `task` over its whole duration.
pub fn solve(task: &Task) -> Result<Solution> {
    solve_observed(task, &mut |_, _| std::ops::ControlFlow::Continue(()))
}

/// Samples solved between two calls of the observer of [`solve_observed`].
const OBSERVED_BLOCK: usize = 256;

/// Refuses a path that leaves the chain's reach, before any integration.
fn check_reach(task: &Task, data: &Data, rot0: &Matrix3<f64>, samples: usize) -> Result<()> {
    for (i, e) in task.effectors.iter().enumerate() {
        // The first end-effector's path is the task's own, held from the solve's `rot0`.
        let (path, rot0) = if i == 0 { (&task.path, rot0) } else { (&e.path, &e.rot0) };
        check_reach_of(task, e.frame, path, &e.rows, data, rot0, samples)?;
    }
    Ok(())
}

fn check_reach_of(
    task: &Task,
    frame: usize,
    path: &crate::ik::path::Path,
    rows: &[usize],
    data: &Data,
    rot0: &Matrix3<f64>,
    samples: usize,
) -> Result<()> {
    let (anchor, radius) = reach(task, frame, data);
    let several = task.effectors.len() > 1;
    for k in 0..samples {
        let t = k as f64 / task.rate;
        let p = path.at(t, rot0).pos;
        let mut d2 = 0.0;
        for &r in rows.iter().filter(|&&r| r < 3) {
            d2 += (p[r] - anchor[r]) * (p[r] - anchor[r]);
        }
        if d2.sqrt() > radius * (1.0 + 1e-9) {
            return Err(Error::OutOfReach {
                file: task.file.clone(),
                time: t,
                distance: d2.sqrt(),
                reach: radius,
                msg: format!(
                    "{}target [{:.4}, {:.4}, {:.4}] m is out of reach: {:.4} m from the chain's first joint, which reaches {:.4} m at most",
                    if several { format!("'{}': ", task.model.frames[frame].name) } else { String::new() },
                    p.x, p.y, p.z, d2.sqrt(), radius
                ),
            });
        }
    }
    Ok(())
}

/// The joint state at the current sample and the integrator's scratch.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    f0: Vec<f64>,
    g0: Vec<f64>,
    fy: Vec<f64>,
    gy: Vec<f64>,
    qt: Vec<f64>,
    /// The sample's joint values and consistent acceleration, where a rejected step restarts.
    q_start: Vec<f64>,
    g_sample: Vec<f64>,
    /// Sub-steps of the next step between samples, of the last one, and the steps taken so far.
    substeps: usize,
    substeps_taken: usize,
    steps: usize,
    /// Smallest singular value at the start, for hints.
    start_sigma: f64,
    /// With a grasp, the hands' wrenches on the payload at the sample.
    grip: Vec<nalgebra::Vector6<f64>>,
    /// With contacts, the split's workspace, the contacts' wrenches at the sample and what
    /// they could not hold (relative).
    work: Option<contacts::ContactWork>,
    contact: Vec<f64>,
    unbalanced: f64,
}

impl State {
    fn new(task: &Task) -> State {
        let n = task.model.nv();
        let work = contacts::ContactWork::new(task);
        let z = || vec![0.0; n];
        State {
            q: task.q0.clone(),
            qd: z(),
            qdd: z(),
            tau: z(),
            f0: z(),
            g0: z(),
            fy: z(),
            gy: z(),
            qt: z(),
            q_start: z(),
            g_sample: z(),
            substeps: task.substeps,
            substeps_taken: 0,
            steps: 0,
            start_sigma: f64::NAN,
            grip: vec![nalgebra::Vector6::zeros(); task.grasp.as_ref().map_or(0, |g| g.hands.len())],
            contact: vec![0.0; work.as_ref().map_or(0, |w| w.rows())],
            work,
            unbalanced: 0.0,
        }
    }
}

impl Solution {
    fn with_capacity(n: usize, samples: usize) -> Solution {
        Solution {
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
            effectors: Vec::new(),
            grip: Vec::new(),
            contact: Vec::new(),
            steps: 0,
            most_substeps: 0,
        }
    }

    fn push(&mut self, t: f64, st: &State, ee: Vector3<f64>, target: &Target, info: &StepInfo) {
        if info.sigma_min < self.sigma_min {
            self.sigma_min = info.sigma_min;
            self.sigma_min_time = t;
        }
        self.max_damping = self.max_damping.max(info.damping);
        self.time.push(t);
        self.q.extend_from_slice(&st.q);
        self.qd.extend_from_slice(&st.qd);
        self.qdd.extend_from_slice(&st.qdd);
        self.tau.extend_from_slice(&st.tau);
        self.ee.push(ee);
        self.target.push(target.pos);
        self.position_error.push(info.position_error);
        self.orientation_error.push(info.orientation_error);
        self.grip.extend_from_slice(&st.grip);
        self.contact.extend_from_slice(&st.contact);
    }

    /// Each joint's share of the integral of qd^2 over the run (what min-norm minimises), the
    /// largest first: which joints the task used most. The first `skip` degrees of freedom (a
    /// free base's coordinates, [`crate::multibody::model::Model::base_dofs`]) are left out.
    pub fn velocity_share(&self, skip: usize) -> Vec<(usize, f64)> {
        let n = self.nv;
        let mut sum = vec![0.0; n];
        for k in 0..self.len() {
            for (j, s) in sum.iter_mut().enumerate().skip(skip) {
                *s += self.qd[k * n + j] * self.qd[k * n + j];
            }
        }
        let total: f64 = sum.iter().sum();
        let mut share: Vec<(usize, f64)> = sum
            .iter()
            .enumerate()
            .map(|(j, &s)| (j, if total > 0.0 { s / total } else { 0.0 }))
            .collect();
        share.sort_by(|a, b| b.1.total_cmp(&a.1));
        share
    }
}

/// The largest angle between the target and the achieved orientation that rotational rows
/// accept (rad, 172 deg): beyond it the rotation vector log(R_d R^T) nears its wrap at 180 deg,
/// where its components jump.
const MAX_ROTATION_ANGLE: f64 = 3.0;

/// The checks of a solved sample: finite values, and the path error within `max_path_error`.
fn check_sample(task: &Task, t: f64, st: &State, info: &StepInfo) -> Result<()> {
    let finite =
        st.q.iter()
            .chain(&st.qd)
            .chain(&st.qdd)
            .chain(&st.tau)
            .all(|x| x.is_finite());
    if !finite {
        return Err(Error::Diverged {
            file: task.file.clone(),
            time: t,
            msg: format!(
                "the solve diverged (a joint value, velocity, acceleration or torque is not finite); {}",
                singularity_hint(task, st.start_sigma)
            ),
        });
    }
    if task.model.is_free() {
        crate::multibody::base::check_chart(&st.q).map_err(|msg| Error::Diverged {
            file: task.file.clone(),
            time: t,
            msg,
        })?;
    }
    if info.rotation_angle > MAX_ROTATION_ANGLE {
        return Err(Error::PathDeparture {
            file: task.file.clone(),
            time: t,
            position: info.position_error,
            orientation: info.rotation_angle,
            msg: format!(
                "the end-effector is turned {:.1} deg from the target orientation (the rotation components the task does not control included): the rotation vector that the rotational rows hold wraps at 180 deg; control more of rx, ry, rz, or add a posture goal (redundancy: {{posture: 1}})",
                info.rotation_angle.to_degrees()
            ),
        });
    }
    if info.position_error > task.max_path_error || info.orientation_error > 10.0 * task.max_path_error {
        return Err(Error::PathDeparture {
            file: task.file.clone(),
            time: t,
            position: info.position_error,
            orientation: info.orientation_error,
            msg: format!(
                "the end-effector is {:.3e} m ({:.3e} rad) from the target, more than max_path_error {:.1e}: the target is out of reach or the posture is singular (smallest singular value {:.2e}); {}",
                info.position_error,
                info.orientation_error,
                task.max_path_error,
                info.sigma_min,
                singularity_hint(task, st.start_sigma)
            ),
        });
    }
    Ok(())
}

/// [`solve`], handing `observe` every block of samples as soon as it is solved (the solution so
/// far and the range of new samples), so that writing can run alongside; the blocks cover every
/// sample once, in order, when the solve succeeds. `observe` returning `Break` stops the solve
/// with an error.
pub fn solve_observed(
    task: &Task,
    observe: &mut dyn FnMut(&Solution, std::ops::Range<usize>) -> std::ops::ControlFlow<()>,
) -> Result<Solution> {
    let model = &task.model;
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
    if task.effectors.len() > 1 {
        let mut many = Many(task.multi_resolver());
        return run(task, &mut many, &mut data, &rot0, observe);
    }
    if let Method::LeastEffort { null_damping } = task.method {
        let mut effortful = least_effort::Effortful::new(task, rot0, null_damping);
        return run(task, &mut effortful, &mut data, &rot0, observe);
    }
    let mut one = One {
        resolver: task.resolver(),
        target: task.path.at(0.0, &rot0),
        rot0,
    };
    run(task, &mut one, &mut data, &rot0, observe)
}

/// What the integrator asks of a resolver, at a sample and between samples: one
/// end-effector's ([`Resolver`], on its path's target) or several's ([`MultiResolver`]).
trait Stepper {
    /// Velocities, accelerations (the task's kind) and torques at the sample at `t`.
    fn sample(
        &mut self,
        task: &Task,
        data: &mut Data,
        t: f64,
        st: &mut State,
    ) -> std::result::Result<StepInfo, Failure>;
    /// The consistent acceleration at the sample just evaluated, into `st.g0`.
    fn consistent(&mut self, task: &Task, data: &mut Data, st: &mut State);
    /// Velocities and consistent accelerations at an integration stage.
    #[allow(clippy::too_many_arguments)]
    fn stage(
        &mut self,
        task: &Task,
        data: &mut Data,
        q: &[f64],
        t: f64,
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> std::result::Result<StepInfo, Failure>;
    /// Appends the sample just evaluated to `sol`.
    fn record(&self, task: &Task, data: &Data, t: f64, st: &State, info: &StepInfo, sol: &mut Solution);
    /// `limits: keep`: the joint held nearest its limit at the last evaluation, with its limit
    /// factor ([`Resolver::most_held`]).
    fn most_held(&self) -> Option<(usize, f64)> {
        None
    }
    /// A state integrated next to the joint values (least-effort's extra goal): an interval
    /// between samples begins (keep where it may restart), is taken again after a rejected
    /// step control, and a sub-step of length `h` is taken. No state by default.
    fn interval_begin(&mut self) {}
    fn interval_restart(&mut self) {}
    fn step_taken(&mut self, _h: f64) {}
}

/// One end-effector: the resolver and the target of the last sample.
struct One {
    resolver: Resolver,
    rot0: Matrix3<f64>,
    target: Target,
}

impl Stepper for One {
    fn sample(
        &mut self,
        task: &Task,
        data: &mut Data,
        t: f64,
        st: &mut State,
    ) -> std::result::Result<StepInfo, Failure> {
        self.target = task.path.at(t, &self.rot0);
        let r = &mut self.resolver;
        sample(task, r, data, &st.q, &self.target, &mut st.qd, &mut st.qdd, &mut st.tau)
    }

    fn consistent(&mut self, task: &Task, data: &mut Data, st: &mut State) {
        let (q, qd) = (&st.q, &st.qd);
        let mode = Acceleration::Consistent;
        self.resolver
            .acceleration(&task.model, data, q, qd, &self.target, mode, &mut st.g0);
    }

    fn stage(
        &mut self,
        task: &Task,
        data: &mut Data,
        q: &[f64],
        t: f64,
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> std::result::Result<StepInfo, Failure> {
        let tg = task.path.at(t, &self.rot0);
        stage(task, &mut self.resolver, data, q, &tg, qd, qdd)
    }

    fn record(&self, task: &Task, data: &Data, t: f64, st: &State, info: &StepInfo, sol: &mut Solution) {
        let ee = kinematics::frame_position(&task.model, data, task.frame);
        sol.push(t, st, ee, &self.target, info);
    }

    fn most_held(&self) -> Option<(usize, f64)> {
        self.resolver.most_held()
    }
}

/// Several end-effectors ([`crate::ik::priority`]).
struct Many(MultiResolver);

impl Stepper for Many {
    fn sample(
        &mut self,
        task: &Task,
        data: &mut Data,
        t: f64,
        st: &mut State,
    ) -> std::result::Result<StepInfo, Failure> {
        let model = &task.model;
        let info = self.0.velocity(model, data, &st.q, t, Evaluation::Sample, &mut st.qd)?;
        self.0.acceleration(model, data, &st.qd, task.acceleration, &mut st.qdd);
        kane::inverse_dynamics_at_poses(model, data, &st.qd, &st.qdd, &task.loads, &mut st.tau);
        grasp_torques(task, data, t, st);
        if let Some(w) = &mut st.work {
            st.unbalanced = w.apply(task, data, &st.q, &st.qd, &mut st.tau);
            st.contact.copy_from_slice(&w.split.lambda);
        }
        Ok(info)
    }

    fn consistent(&mut self, task: &Task, data: &mut Data, st: &mut State) {
        self.0
            .acceleration(&task.model, data, &st.qd, Acceleration::Consistent, &mut st.g0);
    }

    fn stage(
        &mut self,
        task: &Task,
        data: &mut Data,
        q: &[f64],
        t: f64,
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> std::result::Result<StepInfo, Failure> {
        let info = self.0.velocity(&task.model, data, q, t, Evaluation::Stage, qd)?;
        self.0
            .acceleration(&task.model, data, qd, Acceleration::Consistent, qdd);
        Ok(info)
    }

    fn record(&self, task: &Task, data: &Data, t: f64, st: &State, info: &StepInfo, sol: &mut Solution) {
        let rows = &self.0.rows;
        let ee = kinematics::frame_position(&task.model, data, task.frame);
        // The contacts' held rows come first; the task's own first end-effector follows them.
        sol.push(t, st, ee, &rows[task.contacts.len()].target, info);
        if sol.effectors.is_empty() {
            sol.effectors = rows
                .iter()
                .map(|r| Track {
                    link: r.effector.link.clone(),
                    ee: Vec::with_capacity(sol.time.capacity()),
                    target: Vec::with_capacity(sol.time.capacity()),
                    position_error: Vec::with_capacity(sol.time.capacity()),
                    orientation_error: Vec::with_capacity(sol.time.capacity()),
                })
                .collect();
        }
        for (track, (r, (pe, oe))) in sol.effectors.iter_mut().zip(rows.iter().zip(self.0.errors())) {
            track
                .ee
                .push(kinematics::frame_position(&task.model, data, r.effector.frame));
            track.target.push(r.target.pos);
            track.position_error.push(pe);
            track.orientation_error.push(oe);
        }
    }
    fn most_held(&self) -> Option<(usize, f64)> {
        self.0.most_held()
    }
}

/// The solve's loop over the samples, with any resolver.
fn run(
    task: &Task,
    stepper: &mut dyn Stepper,
    data: &mut Data,
    rot0: &Matrix3<f64>,
    observe: &mut dyn FnMut(&Solution, std::ops::Range<usize>) -> std::ops::ControlFlow<()>,
) -> Result<Solution> {
    let model = &task.model;
    let samples = sample_count(task);
    let dt = 1.0 / task.rate;
    check_rows(task)?;
    check_reach(task, data, rot0, samples)?;
    let mut sol = Solution::with_capacity(model.nv(), samples);
    let mut st = State::new(task);
    sol.grip.reserve_exact(samples * st.grip.len());
    sol.contact.reserve_exact(samples * st.contact.len());
    for k in 0..samples {
        let t = k as f64 * dt;
        let info = stepper
            .sample(task, data, t, &mut st)
            .map_err(|f| failure_error(task, t, f, st.start_sigma))?;
        if k == 0 {
            st.start_sigma = info.sigma_min;
        }
        check_limits(task, stepper.most_held(), t, &st.q, check_sample(task, t, &st, &info))?;
        if st.unbalanced > UNBALANCED {
            return Err(unbalanced_error(task, t, st.unbalanced));
        }
        stepper.record(task, data, t, &st, &info, &mut sol);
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
        advance(task, stepper, data, &mut st, t)?;
        sol.most_substeps = sol.most_substeps.max(st.substeps_taken);
    }
    sol.steps = st.steps;
    Ok(sol)
}

/// The largest part of the torques (relative) that the contacts may leave unheld on a free
/// base before the solve stops: the motion then needs a wrench no contact gives.
pub const UNBALANCED: f64 = 1e-6;

/// The solve stops: the contacts cannot hold the motion.
fn unbalanced_error(task: &Task, t: f64, share: f64) -> Error {
    let links: Vec<&str> = task.contacts.iter().map(|c| c.link.as_str()).collect();
    Error::input(
        &task.file,
        format!("t = {t:.4} s, key 'contacts'"),
        format!(
            "the contacts [{}] cannot hold this motion on the free base ({share:.2e} of the torques left unheld): \
             a point contact holds no moment; weld a contact, or add one",
            links.join(", ")
        ),
    )
}

/// The most sub-steps between two samples that the step control takes.
pub const MAX_SUBSTEPS: usize = 1024;

/// From the sample at `t` to the next, on `st.substeps` sub-steps; with a `step_tolerance`, an
/// interval whose largest step error estimate exceeds it is taken again on twice as many
/// sub-steps (up to [`MAX_SUBSTEPS`]), and one far inside it lets the next interval take
/// fewer.
fn advance(task: &Task, stepper: &mut dyn Stepper, data: &mut Data, st: &mut State, t: f64) -> Result<()> {
    if task.acceleration == Acceleration::Consistent {
        st.g_sample.copy_from_slice(&st.qdd);
    } else {
        // The output is the paper's acceleration; integration needs the exact one.
        stepper.consistent(task, data, st);
        st.g_sample.copy_from_slice(&st.g0);
    }
    st.q_start.copy_from_slice(&st.q);
    stepper.interval_begin();
    loop {
        let estimate = substeps(task, stepper, data, st, t)?;
        let Some(tolerance) = task.step_tolerance else {
            st.steps += st.substeps;
            st.substeps_taken = st.substeps;
            return Ok(());
        };
        // A non-finite estimate is the solve diverging, which the sample's checks report.
        if estimate <= tolerance || !estimate.is_finite() || st.substeps >= MAX_SUBSTEPS {
            st.steps += st.substeps;
            st.substeps_taken = st.substeps;
            // Twice the step multiplies a smooth motion's estimate by 16: the next interval
            // takes the fewest sub-steps (halving) whose estimate stays within half the
            // tolerance, so that after a kink in the path it is back to its usual count at once.
            let mut predicted = estimate;
            while st.substeps > 1 && 16.0 * predicted <= 0.5 * tolerance {
                st.substeps /= 2;
                predicted *= 16.0;
            }
            return Ok(());
        }
        st.q.copy_from_slice(&st.q_start);
        stepper.interval_restart();
        st.substeps *= 2;
    }
}

/// `st.substeps` steps of the two-derivative Runge-Kutta method of order four from `st.q` at
/// `t`: with f = qd and g = qdd (the consistent acceleration, the exact time derivative of qd
/// along the motion),
///   Y = q + h/2 f(q) + h^2/8 g(q),   q+ = q + h f(q) + h^2/6 (g(q) + 2 g(Y)),
/// two evaluations of (f, g) per step where RK4 needs four of f; the first step reuses the
/// sample's. Returns the largest error estimate of a step on any joint: the difference from
/// the third-order solution of the same evaluations, q + h f(Y) + h^2/12 (g(Y) - g(q)), that
/// is `|h (f(q) - f(Y)) + h^2/4 (g(q) + g(Y))|`, of order h^4 (h^4/96 times the fourth
/// derivative of q where f does not depend on q): an upper estimate of the order-four step's
/// own error, which is of order h^5.
fn substeps(task: &Task, stepper: &mut dyn Stepper, data: &mut Data, st: &mut State, t: f64) -> Result<f64> {
    let n = task.model.nv();
    let h = (1.0 / task.rate) / st.substeps as f64;
    st.f0.copy_from_slice(&st.qd);
    st.g0.copy_from_slice(&st.g_sample);
    let sigma = st.start_sigma;
    let fail = |t: f64| move |f| failure_error(task, t, f, sigma);
    let mut estimate = 0.0f64;
    for s in 0..st.substeps {
        let t0 = t + s as f64 * h;
        if s > 0 {
            stepper
                .stage(task, data, &st.q, t0, &mut st.f0, &mut st.g0)
                .map_err(fail(t0))?;
        }
        for j in 0..n {
            st.qt[j] = st.q[j] + 0.5 * h * st.f0[j] + h * h / 8.0 * st.g0[j];
        }
        stepper
            .stage(task, data, &st.qt, t0 + 0.5 * h, &mut st.fy, &mut st.gy)
            .map_err(fail(t0))?;
        for j in 0..n {
            st.q[j] += h * st.f0[j] + h * h / 6.0 * (st.g0[j] + 2.0 * st.gy[j]);
            let e = h * (st.f0[j] - st.fy[j]) + 0.25 * h * h * (st.g0[j] + st.gy[j]);
            estimate = estimate.max(e.abs());
        }
        stepper.step_taken(h);
    }
    Ok(estimate)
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

/// Recomputes the torques (and, with a grasp, the hands' wrenches) of `sol` for `task`, whose
/// motion must be `sol`'s: a task that differs from the solved one only in what changes the
/// torques (gravity, loads, payload inertia). The same calls as [`sample`] in the same order,
/// so the numbers are those `task`'s own solve gives, to the last bit. Returns the largest share
/// of the torques the contacts leave unheld (0 without contacts), which the solve refuses above
/// [`UNBALANCED`].
pub fn retorque(task: &Task, sol: &mut Solution) -> f64 {
    let mut unbalanced = 0.0f64;
    let model = &task.model;
    let nv = sol.nv;
    let mut data = Data::new(model);
    let hands = if sol.is_empty() { 0 } else { sol.grip.len() / sol.len() };
    let mut grip = vec![nalgebra::Vector6::zeros(); hands];
    let mut work = contacts::ContactWork::new(task);
    for k in 0..sol.len() {
        let rows = k * nv..(k + 1) * nv;
        kinematics::positions(model, &mut data, &sol.q[rows.clone()]);
        let tau = &mut sol.tau[rows.clone()];
        kane::inverse_dynamics_at_poses(
            model,
            &mut data,
            &sol.qd[rows.clone()],
            &sol.qdd[rows],
            &task.loads,
            tau,
        );
        if let Some(g) = &task.grasp {
            g.grip(sol.time[k], &task.loads.gravity, &mut grip);
            g.add_torques(model, &data, &grip, tau);
            sol.grip[k * hands..(k + 1) * hands].copy_from_slice(&grip);
        }
        if let Some(w) = &mut work {
            let rows = k * nv..(k + 1) * nv;
            let (q, qd) = (&sol.q[rows.clone()], &sol.qd[rows.clone()]);
            unbalanced = unbalanced.max(w.apply(task, &data, q, qd, &mut sol.tau[rows]));
            let m = w.rows();
            sol.contact[k * m..(k + 1) * m].copy_from_slice(&w.split.lambda);
        }
    }
    unbalanced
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

/// With a grasp, the hands' wrenches on the payload at time `t` into `st.grip`, and their share
/// of the torques, `sum_i J_i^T w_i`, added to `st.tau` on the sample's poses in `data`.
fn grasp_torques(task: &Task, data: &Data, t: f64, st: &mut State) {
    if let Some(g) = &task.grasp {
        g.grip(t, &task.loads.gravity, &mut st.grip);
        g.add_torques(&task.model, data, &st.grip, &mut st.tau);
    }
}
