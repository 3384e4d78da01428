//! The checked [`Task`] from the file's mappings: one function per group of keys, in the order
//! a reader of the file meets them. Every route to a task (a file, YAML text against a loaded
//! model, a YAML document, the [`TaskBuilder`](super::TaskBuilder)) ends here.

use std::path::PathBuf;

use nalgebra::Vector3;

use super::checks;
use super::paths::{build_path, vec3, Start};
use super::raw::{PathFile, RedundancyFile, TaskFile};
use super::reader::Reader;
use super::{Acceleration, Effector, Method, Overrides, Task, Tasks, ROW_NAMES};
use crate::algorithm::kane::{Loads, Wrench};
use crate::algorithm::kinematics::{self, Data};
use crate::error::{Error, Result};
use crate::multibody::model::Model;
use crate::util::suggest::did_you_mean;

/// Checks `raw` and builds the task; `model` is loaded from `raw.robot` when not given.
pub(crate) fn build(
    raw: TaskFile,
    r: &Reader,
    model: Option<Model>,
    overrides: &Overrides,
    stem: &str,
) -> Result<Task> {
    let (robot_file, model) = robot(&raw, r, model)?;
    let mut payload_warnings = Vec::new();
    let model = super::payload::apply(raw.payload.as_ref(), model, r, &mut payload_warnings)?;
    let base = super::base::read(&raw, &model, r)?;
    let model = super::base::apply(&base, &raw, model, r)?;
    let specs = effector_specs(&raw, r)?;
    checks::check_units(&raw, &model, r)?;
    let (duration, rate) = timing(&raw, overrides, r)?;
    let q0 = initial(&raw, &model, r)?;
    let tasks = tasks_of(&raw.redundancy, r)?;
    let (mut effectors, mut warnings) = effectors(&specs, &model, &q0, duration, r)?;
    warnings.extend(payload_warnings);
    let grasp = match &raw.grasp {
        Some(g) => Some(super::grasp::read(g, &model, &q0, duration, r)?),
        None => None,
    };
    if let Some(g) = &grasp {
        super::grasp::add_hands(g, &model, &q0, &mut effectors, r)?;
    }
    if tasks == Tasks::Stacked {
        checks::check_stacked_rows(&model, &effectors, r)?;
    }
    let loads = loads(&raw, &model, r)?;
    let first = &effectors[0];
    let (frame, path, rows) = (first.frame, first.path.clone(), first.rows.clone());
    let mut contacts = super::contacts::read(&raw.contacts, &model, r)?;
    super::base::attach(&base, &raw, &model, &effectors, &mut contacts, r)?;
    let contact_split = super::contacts::criterion(raw.contact_split.as_deref(), r)?;
    if !contacts.is_empty() && grasp.is_some() {
        return Err(r.bad(
            "contacts",
            "contacts with a grasp are not supported yet; hold the payload with payload: instead",
        ));
    }
    super::contacts::hold(&contacts, &model, &q0, duration, &mut effectors, r)?;

    let (method, weights) = redundancy(&raw.redundancy, &model, r)?;
    let (posture_gain, limit_gain) = null_space_gains(&raw.redundancy, r)?;
    let limits = limit_mode(&raw.redundancy, r)?;
    if limits == crate::ik::joint_limits::LimitMode::Keep && tasks == Tasks::Ordered && effectors.len() > 1 {
        return Err(r.bad(
            "limits",
            "limits: keep works with several end_effectors under redundancy: {tasks: stacked}, not under tasks: ordered",
        ));
    }
    let options = options(&raw, duration, rate, r)?;
    if tasks == Tasks::Ordered && effectors.len() > 1 && options.acceleration == Acceleration::Paper {
        return Err(r.bad(
            "acceleration",
            "acceleration: paper is Eq. 16 of one task; under redundancy: {tasks: ordered} use acceleration: consistent",
        ));
    }
    let (capacity, suit, interfaces) = super::strength::read(&raw, &model, r)?;
    warnings.extend(capacity.mismatch.clone());
    let acc = options.acceleration;
    super::effort_checks::check(&method, &model, &capacity, effectors.len(), acc, r)?;
    let clearance = super::clearance::read(raw.clearance.as_ref(), &model, r)?;
    let view_up = super::view::read(raw.view.as_ref(), r)?;
    let cx = super::optimize::Context {
        model: &model,
        capacity: &capacity,
        method: &method,
        effectors: effectors.len(),
        contacts: contacts.len() + usize::from(grasp.is_some()),
    };
    let optimize = super::optimize::read(raw.optimize.as_ref(), &cx, r)?;
    Ok(Task {
        name: raw.name.unwrap_or_else(|| stem.to_string()),
        file: r.file.to_string(),
        robot_file,
        model,
        frame,
        loads,
        duration,
        rate,
        q0,
        path,
        rows,
        effectors,
        tasks,
        method,
        weights,
        posture_gain,
        limit_gain,
        limits,
        feedback: options.feedback,
        acceleration: options.acceleration,
        substeps: options.substeps,
        step_tolerance: options.step_tolerance,
        max_path_error: options.max_path_error,
        replay_window: options.replay_window,
        capacity,
        suit,
        interfaces,
        grasp,
        contacts,
        contact_split,
        clearance,
        view_up,
        optimize,
        warnings,
    })
}

/// The robot: the model given, or the URDF named by `robot` (relative to the task's folder).
fn robot(raw: &TaskFile, r: &Reader, model: Option<Model>) -> Result<(PathBuf, Model)> {
    let robot_file = raw.robot.as_ref().map(|f| r.dir.join(f)).unwrap_or_default();
    if let Some(model) = model {
        return Ok((robot_file, model));
    }
    let Some(robot) = &raw.robot else {
        return Err(Error::input(
            r.file,
            "",
            "missing field `robot` (the URDF file, relative to the task file)",
        ));
    };
    if !robot_file.exists() {
        return Err(r.bad(
            "robot",
            format!(
                "robot file '{}' does not exist (paths are relative to the task file)",
                r.dir.join(robot).display()
            ),
        ));
    }
    Ok((robot_file.clone(), crate::parsers::urdf::load(&robot_file)?))
}

/// The controlled frame: a link that some joint moves.
fn end_effector(model: &Model, name: &str, key: &str, r: &Reader) -> Result<usize> {
    let frame = model.frame(name).ok_or_else(|| {
        let hint = did_you_mean(model.closest_frame(name));
        r.bad(key, format!("robot '{}' has no link '{name}'{hint}", model.name))
    })?;
    if model.frames[frame].body.is_none() {
        return Err(r.bad(key, format!("link '{name}' is fixed to the base: no joint moves it")));
    }
    Ok(frame)
}

/// One controlled link as the file gives it, from either form.
struct Spec<'f> {
    link: &'f str,
    path: &'f PathFile,
    task_space: &'f [String],
    weight: Option<f64>,
    /// The line of its `link:` (list form, when the text has lines).
    line: Option<usize>,
    /// The key that names the link, for messages.
    key: &'static str,
}

/// The controlled links: `end_effector` with `path` and `task_space`, or the `end_effectors`
/// list; exactly one of the two forms.
fn effector_specs<'f>(raw: &'f TaskFile, r: &Reader) -> Result<Vec<Spec<'f>>> {
    let list = match (&raw.end_effector, &raw.end_effectors) {
        (Some(_), Some(_)) => {
            return Err(r.bad(
                "end_effectors",
                "give 'end_effector' (one link, with 'path' and 'task_space') or 'end_effectors' (a list of {link, path, task_space}), not both",
            ))
        }
        (None, None) if raw.grasp.is_some() => return Ok(Vec::new()),
        (None, None) => {
            return Err(Error::input(
                r.file,
                "",
                "missing field `end_effector` (the controlled link; or `end_effectors`, a list of {link, path, task_space})",
            ))
        }
        (Some(one), None) => return single_spec(raw, one, r).map(|s| vec![s]),
        (None, Some(list)) => list,
    };
    if list.is_empty() {
        return Err(r.bad(
            "end_effectors",
            "end_effectors is empty: list at least one {link, path, task_space}",
        ));
    }
    for (key, given) in [("path", raw.path.is_some()), ("task_space", raw.task_space.is_some())] {
        if given {
            return Err(r.bad(
                key,
                format!("with end_effectors, '{key}' goes inside each entry, not at the top level"),
            ));
        }
    }
    Ok(list
        .iter()
        .enumerate()
        .map(|(k, e)| Spec {
            link: &e.link,
            path: &e.path,
            task_space: &e.task_space,
            weight: e.weight.map(|q| q.0),
            line: r.entry_line(k),
            key: "link",
        })
        .collect())
}

/// The single form: `end_effector` a link name, with `path` and `task_space` at the top level.
fn single_spec<'f>(raw: &'f TaskFile, one: &'f serde_yaml::Value, r: &Reader) -> Result<Spec<'f>> {
    let link = match one {
        serde_yaml::Value::String(s) => s.as_str(),
        serde_yaml::Value::Sequence(_) => {
            return Err(r.bad(
                "end_effector",
                "end_effector names one link; for several use end_effectors: [{link: left_hand, path: {...}, task_space: [x, y, z]}, {link: right_hand, ...}]",
            ))
        }
        _ => return Err(r.bad("end_effector", "end_effector must be a link name")),
    };
    let missing = |key: &str| Error::input(r.file, "", format!("missing field `{key}` (with end_effector: {link})"));
    Ok(Spec {
        link,
        path: raw.path.as_ref().ok_or_else(|| missing("path"))?,
        task_space: raw.task_space.as_deref().ok_or_else(|| missing("task_space"))?,
        weight: None,
        line: None,
        key: "end_effector",
    })
}

/// Each controlled link checked and its path resolved against its own initial pose, with the
/// paths' warnings.
fn effectors(
    specs: &[Spec],
    model: &Model,
    q0: &[f64],
    duration: f64,
    r: &Reader,
) -> Result<(Vec<Effector>, Vec<String>)> {
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let mut out: Vec<Effector> = Vec::with_capacity(specs.len());
    let mut warnings = Vec::new();
    for (k, spec) in specs.iter().enumerate() {
        let r = &r.entry(spec.line);
        let frame = end_effector(model, spec.link, spec.key, r)?;
        if let Some(j) = out.iter().position(|e| e.frame == frame) {
            return Err(r.bad(
                "link",
                format!(
                    "entries {} and {} both control link '{}': give each link once, with all its rows in one task_space",
                    j + 1,
                    k + 1,
                    spec.link
                ),
            ));
        }
        let weight = spec.weight.unwrap_or(1.0);
        if !(weight > 0.0 && weight.is_finite()) {
            return Err(r.bad(
                "weight",
                format!("weight of '{}' must be positive, not {weight}", spec.link),
            ));
        }
        let rows = rows(spec.task_space, r)?;
        checks::check_rows_fit_chain(model, frame, &rows, r)?;
        checks::check_path_units(spec.path, r)?;
        let pose0 = kinematics::frame_pose(model, &data, frame);
        let start = Start {
            pos: pose0.pos,
            rot: pose0.rot,
            duration,
        };
        let path = build_path(spec.path, &start, r)?;
        checks::check_path_finite(&path, &start, r)?;
        checks::check_path_axes(&path, spec.path, &start, &rows, r)?;
        warnings.extend(checks::path_warnings(spec.path, duration, r));
        out.push(Effector {
            link: spec.link.to_string(),
            frame,
            path,
            rot0: pose0.rot,
            rows,
            weight,
        });
    }
    Ok((out, warnings))
}

/// `redundancy.tasks`: `stacked` (default) or `ordered`.
fn tasks_of(red: &RedundancyFile, r: &Reader) -> Result<Tasks> {
    match red.tasks.as_deref().unwrap_or("stacked") {
        "stacked" => Ok(Tasks::Stacked),
        "ordered" => Ok(Tasks::Ordered),
        other => Err(r.bad(
            "tasks",
            format!(
                "unknown redundancy tasks '{other}'{} (use stacked or ordered)",
                crate::util::suggest::suggest(other, &["stacked", "ordered"])
            ),
        )),
    }
}

/// `duration` and `rate` (or `--rate`), with the number of samples evasolve writes.
fn timing(raw: &TaskFile, overrides: &Overrides, r: &Reader) -> Result<(f64, f64)> {
    let duration = raw.duration.0;
    if duration <= 0.0 {
        return Err(r.bad("duration", format!("duration must be positive, not {duration}")));
    }
    let rate = overrides.rate.unwrap_or(raw.rate.0);
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(r.bad_rate(format!("rate must be a positive number, not {rate}")));
    }
    if !(1.0 / rate).is_finite() {
        return Err(r.bad_rate(format!("rate {rate:e} is too small: one sample period is not a number")));
    }
    if duration * rate > 5e7 {
        return Err(r.bad_rate(format!(
            "{} samples is more than evasolve writes (50 million)",
            duration * rate
        )));
    }
    Ok((duration, rate))
}

/// Joint values at t = 0 by joint name (others 0), each within its joint's limits.
fn initial(raw: &TaskFile, model: &Model, r: &Reader) -> Result<Vec<f64>> {
    let mut q0 = vec![0.0; model.nv()];
    for (joint, value) in &raw.initial {
        let Some(k) = model.dof(joint) else {
            let hint = did_you_mean(model.closest_dof(joint));
            return Err(r.bad(
                joint,
                format!(
                    "'initial' names joint '{joint}', which is not a degree of freedom of '{}'{hint}",
                    model.name
                ),
            ));
        };
        q0[k] = value.0;
    }
    checks::check_initial_limits(model, &raw.initial, r)?;
    Ok(q0)
}

/// The task-space rows, indices into [`ROW_NAMES`], sorted.
fn rows(names: &[String], r: &Reader) -> Result<Vec<usize>> {
    let mut rows = Vec::new();
    for name in names {
        let Some(k) = ROW_NAMES.iter().position(|n| n == name) else {
            return Err(r.bad(
                "task_space",
                format!(
                    "unknown task-space row '{name}'{} (use x, y, z, rx, ry, rz)",
                    crate::util::suggest::suggest(name, &ROW_NAMES)
                ),
            ));
        };
        if rows.contains(&k) {
            return Err(r.bad("task_space", format!("row '{name}' is listed twice")));
        }
        rows.push(k);
    }
    if rows.is_empty() {
        return Err(r.bad(
            "task_space",
            "task_space is empty: list at least one of x, y, z, rx, ry, rz",
        ));
    }
    rows.sort_unstable();
    Ok(rows)
}

/// Gravity and the constant external wrenches.
fn loads(raw: &TaskFile, model: &Model, r: &Reader) -> Result<Loads> {
    let gravity = raw.gravity.as_ref().map_or(Vector3::zeros(), vec3);
    let mut loads = Loads::gravity(gravity);
    for l in &raw.loads {
        let frame = model.frame(&l.link).ok_or_else(|| {
            let hint = did_you_mean(model.closest_frame(&l.link));
            r.bad(
                "link",
                format!("'loads' names link '{}', which the robot does not have{hint}", l.link),
            )
        })?;
        loads.external.push(Wrench {
            frame,
            force: l.force.as_ref().map_or(Vector3::zeros(), vec3),
            moment: l.moment.as_ref().map_or(Vector3::zeros(), vec3),
        });
    }
    Ok(loads)
}

/// `redundancy.method` with its parameters, and the per-joint weights.
fn redundancy(red: &RedundancyFile, model: &Model, r: &Reader) -> Result<(Method, Vec<f64>)> {
    let method = match red.method.as_deref().unwrap_or("min-norm") {
        "min-norm" => {
            if red.damping.is_some() || red.threshold.is_some() {
                return Err(r.bad("damping", "'damping' and 'threshold' need method: damped"));
            }
            Method::MinNorm
        }
        "damped" => {
            let max = red.damping.map_or(0.05, |q| q.0);
            let threshold = red.threshold.map_or(0.05, |q| q.0);
            if max < 0.0 || threshold <= 0.0 {
                return Err(r.bad("damping", "damping must be >= 0 and threshold > 0"));
            }
            Method::Damped { max, threshold }
        }
        "weighted" => Method::Weighted,
        "least-effort" => {
            if red.damping.is_some() || red.threshold.is_some() {
                return Err(r.bad(
                    "damping",
                    "'damping' and 'threshold' need method: damped (least-effort's own damping is 'null_damping', 1/s)",
                ));
            }
            let k = red
                .null_damping
                .map_or(crate::ik::least_effort::DEFAULT_NULL_DAMPING, |q| q.0);
            if !(k >= 0.0 && k.is_finite()) {
                return Err(r.bad(
                    "null_damping",
                    format!("null_damping must be a rate >= 0 (1/s), not {k}"),
                ));
            }
            Method::LeastEffort { null_damping: k }
        }
        other => {
            return Err(r.bad(
                "method",
                format!(
                    "unknown redundancy method '{other}'{} (use min-norm, damped, weighted or least-effort)",
                    crate::util::suggest::suggest(other, &["min-norm", "damped", "weighted", "least-effort"])
                ),
            ))
        }
    };
    if red.null_damping.is_some() && !matches!(method, Method::LeastEffort { .. }) {
        return Err(r.bad("null_damping", "'null_damping' needs method: least-effort"));
    }
    let mut weights = vec![1.0; model.nv()];
    if !red.weights.is_empty() && method != Method::Weighted {
        return Err(r.bad("weights", "'weights' needs method: weighted"));
    }
    for (joint, w) in &red.weights {
        let k = model.dof(joint).ok_or_else(|| {
            let hint = did_you_mean(model.closest_dof(joint));
            r.bad(
                joint,
                format!("'weights' names joint '{joint}', which is not a degree of freedom{hint}"),
            )
        })?;
        if w.0 <= 0.0 {
            return Err(r.bad(joint, format!("weight of '{joint}' must be positive, not {}", w.0)));
        }
        weights[k] = w.0;
    }
    Ok((method, weights))
}

/// `redundancy.posture` and `redundancy.joint_limits`, both >= 0.
fn null_space_gains(red: &RedundancyFile, r: &Reader) -> Result<(f64, f64)> {
    let posture_gain = red.posture.map_or(0.0, |q| q.0);
    let limit_gain = red.joint_limits.map_or(0.0, |q| q.0);
    if posture_gain < 0.0 || limit_gain < 0.0 {
        return Err(r.bad("posture", "null-space gains must be >= 0"));
    }
    Ok((posture_gain, limit_gain))
}

/// `redundancy.limits`: `report` (the default) or `keep`.
fn limit_mode(red: &RedundancyFile, r: &Reader) -> Result<crate::ik::joint_limits::LimitMode> {
    use crate::ik::joint_limits::LimitMode;
    match red.limits.as_deref() {
        None | Some("report") => Ok(LimitMode::Report),
        Some("keep") => Ok(LimitMode::Keep),
        Some(other) => Err(r.bad(
            "limits",
            format!(
                "unknown limits '{other}'{} (use keep or report)",
                crate::util::suggest::suggest(other, &["keep", "report"])
            ),
        )),
    }
}

/// The solver's and the replay's settings.
struct Options {
    feedback: f64,
    acceleration: Acceleration,
    substeps: usize,
    step_tolerance: Option<f64>,
    max_path_error: f64,
    replay_window: Option<f64>,
}

fn options(raw: &TaskFile, duration: f64, rate: f64, r: &Reader) -> Result<Options> {
    let feedback = raw.feedback.map_or(10.0, |q| q.0);
    if feedback < 0.0 {
        return Err(r.bad("feedback", format!("feedback gain must be >= 0, not {feedback}")));
    }
    let acceleration = match raw.acceleration.as_deref().unwrap_or("consistent") {
        "consistent" => Acceleration::Consistent,
        "paper" => Acceleration::Paper,
        other => {
            return Err(r.bad(
                "acceleration",
                format!(
                    "unknown acceleration '{other}'{} (use consistent or paper)",
                    crate::util::suggest::suggest(other, &["consistent", "paper"])
                ),
            ))
        }
    };
    let substeps = substeps(raw.substeps, duration, rate, r)?;
    let step_tolerance = step_tolerance(raw, r)?;
    let max_path_error = raw.max_path_error.map_or(1e-3, |q| q.0);
    if max_path_error <= 0.0 {
        return Err(r.bad(
            "max_path_error",
            format!("max_path_error must be positive, not {max_path_error}"),
        ));
    }
    let replay_window = raw.replay_window.map(|q| q.0);
    if let Some(replay_window) = replay_window.filter(|&w| w <= 0.0) {
        return Err(r.bad(
            "replay_window",
            format!("replay_window must be positive, not {replay_window}"),
        ));
    }
    Ok(Options {
        feedback,
        acceleration,
        substeps,
        step_tolerance,
        max_path_error,
        replay_window,
    })
}

/// The longest integration step the solve starts with when the task gives no `substeps` (s).
pub const DEFAULT_STEP: f64 = 0.01;

/// The default `step_tolerance` (rad or m per step): the step's third-order error estimate,
/// which exceeds the fourth-order step's own error by a factor of about one over the step
/// length times the motion's frequency. At this value the paper's task (`tasks/spartan_circle.yaml`) takes one
/// 10 ms step per sample and keeps every joint within about 3e-12 rad of a run at 16 times
/// finer steps, and no bundled task is more than 1e-10 rad off (`tests/it/integration_step.rs`).
pub const DEFAULT_STEP_TOLERANCE: f64 = 1e-9;

/// `step_tolerance`: the given value (positive, and only without `substeps`, which fixes the
/// steps), the default without `substeps`, none with it.
fn step_tolerance(raw: &TaskFile, r: &Reader) -> Result<Option<f64>> {
    match (raw.step_tolerance.as_ref().map(|q| q.0), raw.substeps) {
        (Some(_), Some(_)) => Err(r.bad(
            "step_tolerance",
            "give either substeps (a fixed number of integration steps per sample) or step_tolerance (steps chosen by their error estimate), not both",
        )),
        (Some(t), None) if !(t > 0.0 && t.is_finite()) => {
            Err(r.bad("step_tolerance", format!("step_tolerance must be a positive number, not {t}")))
        }
        (Some(t), None) => Ok(Some(t)),
        (None, Some(_)) => Ok(None),
        (None, None) => Ok(Some(DEFAULT_STEP_TOLERANCE)),
    }
}

/// Integration steps per sample: `substeps`, or steps of at most [`DEFAULT_STEP`].
fn substeps(given: Option<usize>, duration: f64, rate: f64, r: &Reader) -> Result<usize> {
    let substeps = match given {
        Some(0) => return Err(r.bad("substeps", "substeps must be at least 1")),
        Some(s) => s,
        None => ((1.0 / rate) / DEFAULT_STEP - 1e-9).ceil().max(1.0) as usize,
    };
    // A low rate over a long duration means as many default steps as the duration holds (a rate of
    // 1e-9 over 1e10 s would integrate for ever); a large `substeps` that many per sample.
    let steps = (duration * rate + 1e-9).floor() * substeps as f64;
    if steps > 1e9 {
        let msg =
            format!("{steps:.3e} integration steps (duration x rate x substeps) is more than evasolve runs (1e9)");
        return Err(if given.is_some() {
            r.bad("substeps", msg)
        } else {
            r.bad_rate(msg)
        });
    }
    Ok(substeps)
}
