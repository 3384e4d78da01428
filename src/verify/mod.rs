//! `evasolve verify`: the paper's ADAMS check (Section 4, Figs. 7-12) done with numbers, one
//! module per check.
//!
//! 1. [`kinematic`] replay: the solved q(t) drives the model; the end-effector is compared with
//!    the commanded path over the task's controlled rows at every sample and at the midpoints.
//! 2. [`dynamic`] replay: forward dynamics under the solved torques, integrated by the adaptive
//!    [`dormand_prince`] method, restarted from the solved state in windows that the measured
//!    open-loop [`growth`] rate chooses (or `replay_window`).
//! 3. Cross-algorithm [`torques`]: Kane's torques against M(q) qdd + h(q, qd) at every sample.
//!
//! A grasp task's dynamic replay is the closed chain's ([`closed_chain`]), a contact task's the
//! forward dynamics with its contacts as constraints ([`contact_replay`]).
//!
//! Every check that can run runs: when forward dynamics is impossible (a moving body with no
//! mass, a singular mass matrix) the dynamic replay is reported as not run, with the reason.

pub mod closed_chain;
pub mod contact_replay;
pub mod damping;
pub mod dormand_prince;
pub mod dynamic;
pub mod free_base;
pub mod growth;
pub mod interpolation;
pub mod jumps;
pub mod kinematic;
mod report;
pub mod torques;

use nalgebra::Vector3;

pub use growth::{Window, WindowSource};
pub use kinematic::KinematicReplay;
pub use report::{json, replay_csv, text};

use crate::algorithm::kinematics::{self, Data};
use crate::error::Result;
use crate::solve::Solution;
use crate::task::Task;

/// One pass/fail line, or a check that could not run.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    pub name: String,
    pub value: f64,
    pub tolerance: f64,
    pub unit: &'static str,
    /// Why the check could not run (then `value` means nothing).
    pub not_run: Option<String>,
    /// What made a failed check fail, when it is known (a damped solve's own departure from the
    /// path, [`damping`]).
    pub cause: Option<String>,
}

impl Check {
    fn measured(name: impl Into<String>, value: f64, tolerance: f64, unit: &'static str) -> Check {
        Check {
            name: name.into(),
            value,
            tolerance,
            unit,
            not_run: None,
            cause: None,
        }
    }

    /// True when the check ran and the value is within the tolerance.
    pub fn passed(&self) -> bool {
        self.ran() && self.value <= self.tolerance
    }

    /// True when the check ran.
    pub fn ran(&self) -> bool {
        self.not_run.is_none()
    }

    /// True when the check ran and failed.
    pub fn failed(&self) -> bool {
        self.ran() && !self.passed()
    }
}

/// Tolerances of the checks (README: "Verification").
pub mod tolerance {
    /// Kinematic replay, end-effector position at samples and midpoints (m).
    pub const KINEMATIC_POSITION: f64 = 1e-6;
    /// Kinematic replay, orientation at samples and midpoints (rad).
    pub const KINEMATIC_ORIENTATION: f64 = 1e-6;
    /// Dynamic replay, end-effector position over the whole run (m).
    pub const DYNAMIC_POSITION: f64 = 1e-4;
    /// Kane against M qdd + h, relative to the largest torque.
    pub const TORQUE_RELATIVE: f64 = 1e-9;
    /// Closed-chain replay of a grasp: the payload's orientation over the whole run (rad).
    pub const PAYLOAD_ORIENTATION: f64 = 1e-4;
    /// Closed-chain replay: each hand from its grasp frame, position (m) and orientation (rad).
    pub const LOOP_POSITION: f64 = 1e-6;
    pub const LOOP_ORIENTATION: f64 = 1e-6;
    /// Closed-chain replay: the hand wrenches (multipliers) against the solve's split, relative
    /// to the largest hand wrench (the multipliers follow the replayed state, which drifts by up
    /// to `DYNAMIC_POSITION`).
    pub const GRIP_RELATIVE: f64 = 1e-4;
}

/// Everything the checks found, sample by sample, for the report and the plots.
#[derive(Debug, Clone)]
pub struct Replay {
    pub kinematic: KinematicReplay,
    /// Whether the dynamic replay ran; when not, `q`, `qd`, `qdd` and `ee` are empty.
    pub dynamic_ran: bool,
    /// Dynamic replay: joint states and accelerations at the samples (flat, samples x nv).
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// End-effector trace of the dynamic replay.
    pub ee: Vec<Vector3<f64>>,
    /// The replay window and the open-loop growth rate behind it (when it could be measured).
    pub window: Option<Window>,
    /// Torques by the mass-matrix route, M qdd + h (flat).
    pub tau_mass_matrix: Vec<f64>,
    /// Integrator work: accepted and rejected steps.
    pub steps: usize,
    pub rejected: usize,
    pub checks: Vec<Check>,
    /// What the user can change when a check failed.
    pub hints: Vec<String>,
}

impl Replay {
    /// True when every check that ran passed.
    pub fn passed(&self) -> bool {
        !self.checks.iter().any(Check::failed)
    }

    /// The checks that could not run.
    pub fn not_run(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.ran())
    }
}

/// Runs every check that can run on a solved task.
pub fn verify(task: &Task, sol: &Solution) -> Result<Replay> {
    let model = &task.model;
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
    let kinematic = kinematic::replay(task, sol, &mut data, &rot0);
    let (mut tau_mass_matrix, mut tau_diff) = torques::mass_matrix_torques(task, sol, &mut data);
    if task.grasp.is_some() {
        closed_chain::add_grip_torques(task, sol, &mut data, &mut tau_mass_matrix);
        tau_diff = torques::relative_difference(&sol.tau, &tau_mass_matrix);
    }
    if !task.contacts.is_empty() {
        torques::remove_contact_torques(task, sol, &mut data, &mut tau_mass_matrix);
        tau_diff = torques::relative_difference(&sol.tau, &tau_mass_matrix);
    }
    let dynamic = dynamic_check(task, sol, &mut data);
    let mut checks = kinematic_checks(task, &kinematic);
    checks.extend(kinematic::effector_checks(task, sol, &kinematic));
    // A damped solve that left the path itself: the kinematic replay finds its departure again.
    if let Some(d) = damping::departure(task, sol) {
        for c in checks.iter_mut().filter(|c| c.failed()) {
            c.cause = Some(d.cause());
        }
    }
    checks.push(dynamic.check);
    checks.extend(dynamic.extra);
    checks.push(Check::measured(
        if task.grasp.is_some() {
            "torques: Kane + sum J_i^T w_i against M(q) qdd + h(q, qd) + sum J_i^T w_i, relative"
        } else if !task.contacts.is_empty() {
            "torques: the contact split against M(q) qdd + h(q, qd) - sum J_c^T lambda_c, relative"
        } else {
            "torques: Kane against M(q) qdd + h(q, qd), relative"
        },
        tau_diff,
        tolerance::TORQUE_RELATIVE,
        "",
    ));
    let dynamic_ran = dynamic.replay.is_some();
    let replay = dynamic.replay.unwrap_or_default();
    // Contacts push on the body: its momentum is conserved only without them.
    if model.is_free() && task.contacts.is_empty() {
        checks.push(free_base::momentum_check(task, &replay.q, &replay.qd, &mut data));
    }
    Ok(Replay {
        kinematic,
        dynamic_ran,
        q: replay.q,
        qd: replay.qd,
        qdd: replay.qdd,
        ee: replay.ee,
        window: dynamic.window,
        tau_mass_matrix,
        steps: replay.steps,
        rejected: replay.rejected,
        checks,
        hints: dynamic.hints,
    })
}

/// The kinematic replay's checks over the controlled rows: position when the task has position
/// rows, orientation when it has rotational rows (samples and midpoints).
fn kinematic_checks(task: &Task, k: &KinematicReplay) -> Vec<Check> {
    let worst = |v: &[f64], mid: f64| v.iter().fold(mid, |a, &b| a.max(b));
    let mut checks = Vec::new();
    if task.effectors.len() > 1 {
        // Each end-effector is checked on its own ([`kinematic::effector_checks`]).
        return checks;
    }
    if task.rows.iter().any(|&r| r < 3) {
        checks.push(Check::measured(
            "kinematic replay: end-effector position at samples and midpoints",
            worst(&k.position_error, k.midpoint_position_error),
            tolerance::KINEMATIC_POSITION,
            "m",
        ));
    }
    if task.rows.iter().any(|&r| r >= 3) {
        checks.push(Check::measured(
            "kinematic replay: orientation (controlled rows) at samples and midpoints",
            worst(&k.orientation_error, k.midpoint_orientation_error),
            tolerance::KINEMATIC_ORIENTATION,
            "rad",
        ));
    }
    checks
}

/// The dynamic replay's check, what it replayed, its window and its hints.
struct DynamicCheck {
    check: Check,
    replay: Option<dynamic::DynamicReplay>,
    window: Option<Window>,
    hints: Vec<String>,
    /// A grasp's closed-chain checks beyond the first.
    extra: Vec<Check>,
}

fn dynamic_check(task: &Task, sol: &Solution, data: &mut Data) -> DynamicCheck {
    let name = "dynamic replay: end-effector position";
    let not_run = |why: String, window: Option<Window>| DynamicCheck {
        check: Check {
            not_run: Some(why),
            ..Check::measured(name, 0.0, tolerance::DYNAMIC_POSITION, "m")
        },
        replay: None,
        window,
        hints: Vec::new(),
        extra: Vec::new(),
    };
    if sol.len() < 2 {
        return not_run("it needs at least two samples (duration x rate >= 1)".into(), None);
    }
    let growth = if task.contacts.is_empty() {
        growth::open_loop_growth(task, sol, data)
    } else {
        contact_replay::growth(task, sol, data)
    };
    let (growth, when) = match growth {
        Ok(g) => g,
        Err(e) => return not_run(format!("forward dynamics is impossible: {e}"), None),
    };
    let window = Window::choose(task, sol.len(), growth, when);
    if task.grasp.is_some() {
        return grasp_check(task, sol, window, data);
    }
    if !task.contacts.is_empty() {
        return contact_check(task, sol, window, data);
    }
    let mut window = window;
    let mut hints = Vec::new();
    let (value, replay) = loop {
        match dynamic::replay(task, sol, window.samples, data) {
            Ok(r) => match dynamic::end_effector_error(sol, &r) {
                e if e.is_finite() => break (e, Some(r)),
                _ => hints.push(diverged(
                    task,
                    &window,
                    "the replayed end-effector is not a finite number",
                )),
            },
            Err(dynamic::Stop::Impossible(why)) => {
                return not_run(format!("forward dynamics is impossible: {why}"), Some(window))
            }
            Err(dynamic::Stop::Diverged(why)) => hints.push(diverged(task, &window, &why)),
        }
        // A diverged replay is tried again in windows of one sample (restarted from the solved
        // state at every sample); when even those diverge the check is not run, never inf.
        if window.samples == 1 {
            let why = hints.pop().unwrap_or_default();
            let mut out = not_run(why, Some(window));
            out.hints = hints;
            return out;
        }
        window = window.with_samples(1, task.rate);
    };
    let name = if window.single {
        name.to_string()
    } else {
        format!("{name} (windows of {:.4} s)", window.seconds)
    };
    let check = Check::measured(name, value, tolerance::DYNAMIC_POSITION, "m");
    if check.failed() {
        hints.push(replay_hint(task, sol, &window));
    }
    DynamicCheck {
        check,
        replay,
        window: Some(window),
        hints,
        extra: Vec::new(),
    }
}

/// A grasp task's dynamic checks: the closed chain replayed ([`closed_chain`]) in the windows
/// the robot's own open-loop growth chooses (or `replay_window`).
fn grasp_check(task: &Task, sol: &Solution, window: Window, data: &mut Data) -> DynamicCheck {
    constrained_check(
        task,
        sol,
        window,
        "closed-chain replay: payload centre of mass on its path",
        "forward dynamics of the closed chain is impossible",
        || {
            closed_chain::checks(task, sol, window.samples, data).map(|(checks, r)| {
                let replay = dynamic::DynamicReplay {
                    q: r.q,
                    qd: r.qd,
                    qdd: r.qdd,
                    ee: r.ee,
                    steps: r.steps,
                    rejected: r.rejected,
                };
                (checks, replay)
            })
        },
    )
}

/// A contact task's dynamic checks: forward dynamics with the contacts as constraints
/// ([`contact_replay`]) in the windows the robot's open-loop growth chooses (or `replay_window`).
fn contact_check(task: &Task, sol: &Solution, window: Window, data: &mut Data) -> DynamicCheck {
    constrained_check(
        task,
        sol,
        window,
        "constrained replay (contacts as constraints): end-effector position",
        "forward dynamics with the contacts as constraints is impossible",
        || contact_replay::checks(task, sol, window.samples, data).map(|(checks, r)| (checks, r.replay)),
    )
}

/// The checks of a constrained replay `run` (the first is the dynamic check, the others extra),
/// named with the window; `first` names the check reported when the replay stops, `impossible`
/// says why it could not run.
fn constrained_check(
    task: &Task,
    sol: &Solution,
    window: Window,
    first: &str,
    impossible: &str,
    run: impl FnOnce() -> std::result::Result<(Vec<Check>, dynamic::DynamicReplay), dynamic::Stop>,
) -> DynamicCheck {
    let suffix = if window.single {
        String::new()
    } else {
        format!(" (windows of {:.4} s)", window.seconds)
    };
    match run() {
        Ok((mut checks, replay)) => {
            for c in &mut checks {
                c.name.push_str(&suffix);
            }
            let check = checks.remove(0);
            let hints = if checks.iter().chain([&check]).any(Check::failed) {
                vec![replay_hint(task, sol, &window)]
            } else {
                Vec::new()
            };
            DynamicCheck {
                check,
                replay: Some(replay),
                window: Some(window),
                hints,
                extra: checks,
            }
        }
        Err(stop) => {
            let (why, ran) = match stop {
                dynamic::Stop::Impossible(why) => (why, false),
                dynamic::Stop::Diverged(why) => (why, true),
            };
            let mut check = Check::measured(format!("{first}{suffix}"), 0.0, tolerance::DYNAMIC_POSITION, "m");
            check.not_run = Some(if ran {
                diverged(task, &window, &why)
            } else {
                format!("{impossible}: {why}")
            });
            DynamicCheck {
                check,
                replay: None,
                window: Some(window),
                hints: Vec::new(),
                extra: Vec::new(),
            }
        }
    }
}

/// Why a replay in `window` diverged (`why` says where): the forward dynamics are stiff when
/// some moving links have almost no inertia, and those links are named.
fn diverged(task: &Task, window: &Window, why: &str) -> String {
    let light = stiff_links(&task.model);
    let cause = if light.is_empty() {
        String::new()
    } else {
        format!(
            ": the forward dynamics are stiff, links {} have a principal moment of inertia below {STIFF_MOMENT:e} kg m^2",
            light.join(", ")
        )
    };
    format!("{why} (windows of {:.4} s){cause}", window.seconds)
}

/// The principal moment of inertia (kg m^2) below which a moving link makes forward dynamics
/// stiff enough to name.
const STIFF_MOMENT: f64 = 1e-6;

/// Up to four moving links whose smallest principal moment about their centre of mass is
/// below `STIFF_MOMENT` while they have mass, with the moment, smallest first.
pub fn stiff_links(model: &crate::multibody::model::Model) -> Vec<String> {
    let mut light: Vec<(f64, &str)> = model
        .bodies
        .iter()
        .filter(|b| b.inertia.mass > 0.0)
        .map(|b| {
            let least = nalgebra::SymmetricEigen::new(b.inertia.tensor).eigenvalues.min();
            (least, b.link.as_str())
        })
        .filter(|(m, _)| *m < STIFF_MOMENT)
        .collect();
    light.sort_by(|a, b| a.0.total_cmp(&b.0));
    light.iter().take(4).map(|(m, l)| format!("'{l}' ({m:.1e})")).collect()
}

/// What to try when the dynamic replay drifts (README: "Verification").
fn replay_hint(task: &Task, sol: &Solution, window: &Window) -> String {
    let duration = sol.time[sol.len() - 1];
    let automatic = window.automatic(duration);
    if window.source == WindowSource::Task && window.seconds > 1.01 * automatic {
        format!(
            "the open-loop growth is {:.3} /s, so an error grows e^{:.1} over a window of {:.4} s: remove replay_window from {} for the automatic window, or set replay_window: {:.3}",
            window.growth,
            window.growth * window.seconds,
            window.seconds,
            task.file,
            automatic
        )
    } else if let Some(j) = jumps::largest_step(sol) {
        format!(
            "qdd jumps at t = {:.3} s by {:.3e} {} ({}, to the sample at {:.3} s), so the solved torques step there; the open-loop growth ({:.3} /s) explains at most e^{:.1} over a window of {:.4} s, and the error a step makes grows with the window linearly, not exponentially: give the path a continuous acceleration (waypoints and samples end at rest with zero acceleration unless `end: clamped-cubic`) rather than shortening replay_window",
            j.from,
            j.size,
            if task.model.dofs[j.dof].kind == crate::multibody::model::JointKind::Prismatic { "m/s^2" } else { "rad/s^2" },
            task.model.dofs[j.dof].name,
            j.to,
            window.growth,
            window.growth * window.seconds,
            window.seconds,
        )
    } else {
        format!(
            "the open-loop growth ({:.3} /s) explains at most e^{:.1} over a window of {:.4} s, less than this drift: set replay_window: {:.3} to see whether the drift shrinks with the window (the system's growth) or not (the torques do not reproduce the motion)",
            window.growth,
            window.growth * window.seconds,
            window.seconds,
            window.seconds / 4.0
        )
    }
}
