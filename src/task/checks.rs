//! Checks of a task's values that need more than one key, or the model: units of the right kind,
//! enough joints for the rows, initial values inside the limits, a path that stays in the
//! controlled axes and is finite, and the warnings for likely slips.

use std::collections::BTreeMap;

use super::paths::Start;
use super::raw::{PathFile, TaskFile};
use super::reader::Reader;
use super::ROW_NAMES;
use crate::error::Result;
use crate::ik::path::Path;
use crate::multibody::model::{JointKind, Model};
use crate::units::{Dim, Quantity};

/// Refuses a unit of the wrong kind: a length written in degrees, a time in millimetres, a gain
/// with any unit. Joint values take an angle for rotational joints and a length for prismatic
/// ones.
pub(crate) fn check_units(raw: &TaskFile, model: &Model, r: &Reader) -> Result<()> {
    let each3 = |key: &str, a: &Option<[Quantity; 3]>, want: Dim| -> Result<()> {
        a.iter().flatten().try_for_each(|q| expect(key, q, want, r))
    };
    let each = |pairs: &[(&str, &Option<Quantity>, Dim)]| -> Result<()> {
        pairs
            .iter()
            .try_for_each(|(key, q, want)| q.as_ref().map_or(Ok(()), |q| expect(key, q, *want, r)))
    };
    expect("duration", &raw.duration, Dim::Time, r)?;
    expect("rate", &raw.rate, Dim::Rate, r)?;
    each3("gravity", &raw.gravity, Dim::Plain)?;
    for (joint, q) in &raw.initial {
        let want = match model.dof(joint).map(|k| model.dofs[k].kind) {
            Some(JointKind::Prismatic) => Dim::Length,
            _ => Dim::Angle,
        };
        expect(joint, q, want, r)?;
    }
    each(&[
        ("feedback", &raw.feedback, Dim::Plain),
        ("replay_window", &raw.replay_window, Dim::Time),
        ("step_tolerance", &raw.step_tolerance, Dim::Plain),
        ("max_path_error", &raw.max_path_error, Dim::Length),
    ])?;
    for e in raw.end_effectors.iter().flatten() {
        if let Some(q) = &e.weight {
            expect("weight", q, Dim::Plain, r)?;
        }
    }
    let red = &raw.redundancy;
    each(&[
        ("damping", &red.damping, Dim::Plain),
        ("threshold", &red.threshold, Dim::Plain),
        ("posture", &red.posture, Dim::Plain),
        ("joint_limits", &red.joint_limits, Dim::Plain),
    ])?;
    for (joint, q) in &red.weights {
        expect(joint, q, Dim::Plain, r)?;
    }
    for l in &raw.loads {
        each3("force", &l.force, Dim::Plain)?;
        each3("moment", &l.moment, Dim::Plain)?;
    }
    Ok(())
}

/// The units of the keys inside `path`.
pub(crate) fn check_path_units(p: &PathFile, r: &Reader) -> Result<()> {
    let each3 = |key: &str, a: &Option<[Quantity; 3]>, want: Dim| -> Result<()> {
        a.iter().flatten().try_for_each(|q| expect(key, q, want, r))
    };
    if let Some(q) = &p.radius {
        expect("radius", q, Dim::Length, r)?;
    }
    if let Some(q) = &p.period {
        expect("period", q, Dim::Time, r)?;
    }
    each3("to", &p.to, Dim::Length)?;
    each3("by", &p.by, Dim::Length)?;
    each3("orientation", &p.orientation, Dim::Angle)?;
    each3("rotate", &p.rotate, Dim::Angle)?;
    for w in p.points.iter().flatten() {
        expect("time", &w.time, Dim::Time, r)?;
        each3("to", &w.to, Dim::Length)?;
        each3("by", &w.by, Dim::Length)?;
        each3("orientation", &w.orientation, Dim::Angle)?;
        each3("rotate", &w.rotate, Dim::Angle)?;
    }
    Ok(())
}

/// `q` is a plain number or of kind `want`; the message lists the units `key` takes.
fn expect(key: &str, q: &Quantity, want: Dim, r: &Reader) -> Result<()> {
    if q.1 == Dim::Plain || q.1 == want {
        return Ok(());
    }
    let got = if want == Dim::Plain { "a unit" } else { q.1.noun() };
    Err(r.bad(key, format!("'{key}' is given with {got}; it takes {}", want.takes())))
}

/// The degrees of freedom that move `frame`: those of the joints on its chain to the root, a
/// mimic joint counted with the joint it copies.
/// Under `redundancy.tasks: stacked`, all the end-effectors' rows against the joints that move
/// any of them: more rows than joints can never all be realised at once.
pub(crate) fn check_stacked_rows(model: &Model, effectors: &[super::Effector], r: &Reader) -> Result<()> {
    if effectors.len() < 2 {
        return Ok(());
    }
    let mut dofs: Vec<usize> = effectors.iter().flat_map(|e| chain_dofs(model, e.frame)).collect();
    dofs.sort_unstable();
    dofs.dedup();
    let m: usize = effectors.iter().map(|e| e.rows.len()).sum();
    if m <= dofs.len() {
        return Ok(());
    }
    let links: Vec<&str> = effectors.iter().map(|e| e.link.as_str()).collect();
    Err(r.bad(
        "end_effectors",
        format!(
            "the {} end-effectors [{}] have {m} task rows in all, but the chains from the root '{}' to them have {} joints: \
             stacked rows can never all be met; remove rows, or use redundancy: {{tasks: ordered}} to let the later end-effectors give way",
            effectors.len(),
            links.join(", "),
            model.root,
            dofs.len()
        ),
    ))
}

pub(crate) fn chain_dofs(model: &Model, frame: usize) -> Vec<usize> {
    let mut dofs = Vec::new();
    let mut body = model.frames[frame].body;
    while let Some(b) = body {
        if !dofs.contains(&model.bodies[b].dof) {
            dofs.push(model.bodies[b].dof);
        }
        body = model.bodies[b].parent;
    }
    dofs
}

/// More task rows than the degrees of freedom that move the end-effector can never be followed:
/// the task Jacobian has rank at most that number at every posture.
pub(crate) fn check_rows_fit_chain(model: &Model, frame: usize, rows: &[usize], r: &Reader) -> Result<()> {
    let n = chain_dofs(model, frame).len();
    if rows.len() <= n {
        return Ok(());
    }
    let names: Vec<&str> = rows.iter().map(|&k| ROW_NAMES[k]).collect();
    Err(r.bad(
        "task_space",
        format!(
            "the chain from the root '{}' to the end-effector '{}' has {n} joint{} for {} task rows [{}]: \
             it cannot follow more rows than it has joints; control at most {n} rows",
            model.root,
            model.frames[frame].name,
            if n == 1 { "" } else { "s" },
            rows.len(),
            names.join(", ")
        ),
    ))
}

/// A row of `task_space` that no joint moves, said as the message of a singular solve: a row
/// whose Jacobian row is zero at the initial posture and at three postures around it (every
/// joint turned by up to 0.5 rad or moved by up to 0.05 m), such as `z` on a planar chain. Such
/// a row makes the task Jacobian singular at every posture; under `damped` it is merely never
/// followed, so it is named when the solve fails rather than refused when the task is read.
pub fn unmoved_row(model: &Model, frame: usize, rows: &[usize], q0: &[f64]) -> Option<String> {
    let n = model.nv();
    let mut data = crate::multibody::data::Data::new(model);
    let mut jac = nalgebra::Matrix6xX::zeros(n);
    let mut moved = [false; 6];
    for probe in 0..4 {
        let q: Vec<f64> = (0..n)
            .map(|j| {
                q0[j]
                    + if probe == 0 {
                        0.0
                    } else {
                        0.5 * ((probe * 7 + j * 3) as f64).sin() * step(model, j)
                    }
            })
            .collect();
        crate::algorithm::kinematics::positions(model, &mut data, &q);
        crate::algorithm::kinematics::frame_jacobian(model, &data, frame, &mut jac);
        for (k, m) in moved.iter_mut().enumerate() {
            *m |= jac.row(k).amax() > 1e-12;
        }
    }
    let &k = rows.iter().find(|&&k| !moved[k])?;
    let what = if k < 3 { "moves" } else { "turns" };
    let along = if k < 3 { "along" } else { "about" };
    Some(format!(
        "no joint of the chain from the root '{}' {what} the end-effector '{}' {along} {} (task_space lists '{}'): remove '{}' from task_space",
        model.root,
        model.frames[frame].name,
        ["x", "y", "z"][k % 3],
        ROW_NAMES[k],
        ROW_NAMES[k]
    ))
}

/// The size of a probe's change of coordinate `j`: 1 rad for a turning joint, 0.1 m for a
/// sliding one.
fn step(model: &Model, j: usize) -> f64 {
    match model.dofs.get(j).map(|d| d.kind) {
        Some(JointKind::Prismatic) => 0.1,
        _ => 1.0,
    }
}

/// Each joint value in `initial` lies within the joint's limits. A plain number above 2 pi on a
/// rotational joint was most likely meant in degrees, and the message says how to write that.
pub(crate) fn check_initial_limits(model: &Model, initial: &BTreeMap<String, Quantity>, r: &Reader) -> Result<()> {
    for (joint, q) in initial {
        let Some(k) = model.dof(joint) else { continue };
        let d = &model.dofs[k];
        if !d.has_position_limits() || (d.lower..=d.upper).contains(&q.0) {
            continue;
        }
        let msg = if d.kind.is_rotational() {
            let deg = [q.0, d.lower, d.upper].map(f64::to_degrees);
            let digits = digits_to_tell(deg[0], &deg[1..], 1);
            let mut msg = format!(
                "initial value of '{joint}' is {:.digits$} deg, outside its limits [{:.digits$}, {:.digits$}] deg",
                deg[0], deg[1], deg[2]
            );
            if q.1 == Dim::Plain && q.0.abs() > std::f64::consts::TAU {
                msg += &format!("; a plain number is read in radians: for degrees write `{} deg`", q.0);
            }
            msg
        } else {
            let digits = digits_to_tell(q.0, &[d.lower, d.upper], 3);
            format!(
                "initial value of '{joint}' is {:.digits$} m, outside its limits [{:.digits$}, {:.digits$}] m",
                q.0, d.lower, d.upper
            )
        };
        return Err(r.bad(joint, msg));
    }
    Ok(())
}

/// Decimals (`least` to 9) enough for `value` to print differently from each of `others`.
pub(crate) fn digits_to_tell(value: f64, others: &[f64], least: usize) -> usize {
    (least..=9)
        .find(|&d| others.iter().all(|o| format!("{value:.d$}") != format!("{o:.d$}")))
        .unwrap_or(9)
}

/// Times at which a path is sampled for checks: its breaks in the run and a fine grid.
fn check_times(path: &Path, duration: f64) -> impl Iterator<Item = f64> {
    const GRID: usize = 256;
    let grid = (0..=GRID).map(move |k| duration * k as f64 / GRID as f64);
    path.breaks()
        .into_iter()
        .filter(move |t| (0.0..=duration).contains(t))
        .chain(grid)
}

/// The target of `path` (position, orientation and their rates) is a finite number at its breaks
/// and on a fine grid over the run: values so large that the interpolation overflows (a waypoint
/// at 1e308 m) are refused here rather than met as NaN during the solve.
pub(crate) fn check_path_finite(path: &Path, start: &Start, r: &Reader) -> Result<()> {
    for t in check_times(path, start.duration) {
        let g = path.at(t, &start.rot);
        let finite = [g.pos, g.vel, g.acc, g.omega, g.alpha]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
            && g.rot.iter().all(|x| x.is_finite());
        if !finite {
            return Err(r.bad(
                "path",
                format!("the path's target at t = {t:.4} s is not a finite number (a value far too large?)"),
            ));
        }
    }
    Ok(())
}

/// How far the path moves (m) or turns (rad) along an axis before it counts as moving there.
const AXIS_TOLERANCE: f64 = 1e-6;

/// The path moves or turns only along the controlled task-space axes: a component along another
/// axis would be dropped without a word. The largest excursion along each uncontrolled axis over
/// the run is measured on the check grid (position from the start, rotation vector of R R0^T).
pub(crate) fn check_path_axes(path: &Path, p: &PathFile, start: &Start, rows: &[usize], r: &Reader) -> Result<()> {
    let mut most = [0.0f64; 6];
    for t in check_times(path, start.duration) {
        let g = path.at(t, &start.rot);
        let psi = crate::spatial::rotation_log(&(g.rot * start.rot.transpose()));
        for a in 0..3 {
            most[a] = most[a].max((g.pos[a] - start.pos[a]).abs());
            most[a + 3] = most[a + 3].max(psi[a].abs());
        }
    }
    let controlled: Vec<&str> = rows.iter().map(|&k| ROW_NAMES[k]).collect();
    let Some(a) = (0..6).find(|&a| !rows.contains(&a) && most[a] > AXIS_TOLERANCE) else {
        return Ok(());
    };
    let (what, amount) = if a < 3 {
        ("moves the end-effector along", format!("{:.4} m", most[a]))
    } else {
        (
            "turns the end-effector about",
            format!("{:.3} deg", most[a].to_degrees()),
        )
    };
    Err(r.bad_in_path(
        axis_key(p, a >= 3),
        format!(
            "the path {what} {} by up to {amount}, but task_space [{}] does not control '{}': \
             add '{}' to task_space or keep the path in the controlled axes",
            ["x", "y", "z"][a % 3],
            controlled.join(", "),
            ROW_NAMES[a],
            ROW_NAMES[a]
        ),
    ))
}

/// The key of `path` that gives its motion (or its turn): where a message about its axes points.
fn axis_key(p: &PathFile, turn: bool) -> &'static str {
    match p.kind.as_str() {
        "circle" if p.plane.is_some() => "plane",
        "circle" => "kind",
        "line" if turn && p.orientation.is_some() => "orientation",
        "line" if turn => "rotate",
        "line" if p.to.is_some() => "to",
        "line" => "by",
        "waypoints" => "points",
        _ => "file",
    }
}

/// Likely slips that do not stop the task: a period longer than the run (the circle is not
/// closed, the line does not arrive), a waypoint after the end of the run.
pub(crate) fn path_warnings(p: &PathFile, duration: f64, r: &Reader) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(period) = p.period.map(|q| q.0).filter(|&t| t > duration) {
        let what = match p.kind.as_str() {
            "circle" => format!("the circle is {:.0}% done when the run ends", 100.0 * duration / period),
            _ => "the line is still moving when the run ends".to_string(),
        };
        warnings.push(r.warn_in_path(
            "period",
            format!("period {period} s is longer than duration {duration} s: {what}"),
        ));
    }
    if let Some(last) = p.points.iter().flatten().map(|w| w.time.0).reduce(f64::max) {
        if last > duration {
            warnings.push(r.warn_in_path(
                "points",
                format!("the last waypoint is at {last} s, after the end of the run ({duration} s)"),
            ));
        }
    }
    warnings
}

/// The units of the keys inside `grasp`.
pub(crate) fn check_grasp_units(g: &super::raw::GraspFile, r: &Reader) -> Result<()> {
    let each3 = |key: &str, a: &Option<[Quantity; 3]>, want: Dim| -> Result<()> {
        a.iter().flatten().try_for_each(|q| expect(key, q, want, r))
    };
    let p = &g.payload;
    if let Some(q) = &p.mass {
        expect("mass", q, Dim::Mass, r)?;
    }
    each3("box", &p.sides, Dim::Length)?;
    each3("offset", &p.offset, Dim::Length)?;
    each3("rpy", &p.rpy, Dim::Angle)?;
    each3("orientation", &p.orientation, Dim::Angle)?;
    each3("rotate", &p.rotate, Dim::Angle)?;
    if let Some(q) = &g.squeeze {
        expect("squeeze", q, Dim::Plain, r)?;
    }
    for q in g.weights.values() {
        expect("weights", q, Dim::Plain, r)?;
    }
    check_path_units(&p.path, r)
}
