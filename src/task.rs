//! Task files (YAML): the robot, the controlled link, the path, the task-space rows and the
//! redundancy resolution. Every key is documented in the README; unknown keys are refused with
//! their name and line.

use std::collections::BTreeMap;
use std::path::{Path as FsPath, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::kane::{Loads, Wrench};
use crate::kinematics::{self, Data};
use crate::model::Model;
use crate::path::{Path, Spline};
use crate::spatial::rpy_matrix;

/// A number that may carry a unit: `0.5`, `30 deg`, `0.5 rad`, `12 mm`... Angles are stored in
/// radians, lengths in metres; the unit's kind is kept so that a length given in degrees (or a
/// time in millimetres) is refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity(pub f64, pub Dim);

/// What kind of unit a quantity was written with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// A plain number.
    Plain,
    /// `deg` or `rad`.
    Angle,
    /// `m`, `cm` or `mm`.
    Length,
}

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Quantity;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or a number with a unit such as `30 deg`")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<Quantity, E> {
                if v.is_finite() {
                    Ok(Quantity(v, Dim::Plain))
                } else {
                    Err(E::custom(format!("{v} is not a finite number")))
                }
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<Quantity, E> {
                Ok(Quantity(v as f64, Dim::Plain))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<Quantity, E> {
                Ok(Quantity(v as f64, Dim::Plain))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> std::result::Result<Quantity, E> {
                parse_quantity(s).map(|(v, d)| Quantity(v, d)).map_err(E::custom)
            }
        }
        d.deserialize_any(V)
    }
}

/// Parses `30 deg`, `30deg`, `30°`, `0.5 rad`, `0.5`, `12 mm`, `1.2 m`: the value in radians or
/// metres and the kind of unit.
pub fn parse_quantity(s: &str) -> std::result::Result<(f64, Dim), String> {
    let t = s.trim();
    // The number ends where a character that cannot be part of it starts (an exponent `e`
    // followed by a digit or sign belongs to the number).
    let bytes: Vec<char> = t.chars().collect();
    let mut split = bytes.len();
    for (i, &c) in bytes.iter().enumerate() {
        let exponent = (c == 'e' || c == 'E')
            && i > 0
            && bytes
                .get(i + 1)
                .is_some_and(|n| n.is_ascii_digit() || *n == '-' || *n == '+');
        if !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+' || exponent) {
            split = i;
            break;
        }
    }
    let num: String = bytes[..split].iter().collect();
    let unit: String = bytes[split..].iter().collect();
    let value: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number (write e.g. 0.5, 30 deg or 0.5 rad)"))?;
    let (factor, dim) = match unit.trim() {
        "" => (1.0, Dim::Plain),
        "rad" => (1.0, Dim::Angle),
        "deg" | "°" => (std::f64::consts::PI / 180.0, Dim::Angle),
        "m" => (1.0, Dim::Length),
        "mm" => (1e-3, Dim::Length),
        "cm" => (1e-2, Dim::Length),
        other => return Err(format!("unknown unit '{other}' in '{s}' (use deg, rad, m, cm or mm)")),
    };
    if !value.is_finite() {
        return Err(format!("'{s}' is not a finite number"));
    }
    Ok((value * factor, dim))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    robot: String,
    end_effector: String,
    name: Option<String>,
    gravity: Option<[Quantity; 3]>,
    duration: Quantity,
    rate: Quantity,
    #[serde(default)]
    initial: BTreeMap<String, Quantity>,
    path: PathFile,
    task_space: Vec<String>,
    #[serde(default)]
    redundancy: RedundancyFile,
    feedback: Option<Quantity>,
    acceleration: Option<String>,
    substeps: Option<usize>,
    #[serde(default)]
    loads: Vec<LoadFile>,
    max_path_error: Option<Quantity>,
    replay_window: Option<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PathFile {
    kind: String,
    radius: Option<Quantity>,
    period: Option<Quantity>,
    plane: Option<serde_yaml::Value>,
    direction: Option<String>,
    to: Option<[Quantity; 3]>,
    by: Option<[Quantity; 3]>,
    orientation: Option<[Quantity; 3]>,
    rotate: Option<[Quantity; 3]>,
    points: Option<Vec<WaypointFile>>,
    file: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WaypointFile {
    time: Quantity,
    to: Option<[Quantity; 3]>,
    by: Option<[Quantity; 3]>,
    orientation: Option<[Quantity; 3]>,
    rotate: Option<[Quantity; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RedundancyFile {
    method: Option<String>,
    damping: Option<Quantity>,
    threshold: Option<Quantity>,
    #[serde(default)]
    weights: BTreeMap<String, Quantity>,
    posture: Option<Quantity>,
    joint_limits: Option<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LoadFile {
    link: String,
    #[serde(default)]
    force: Option<[Quantity; 3]>,
    #[serde(default)]
    moment: Option<[Quantity; 3]>,
}

/// How the joint velocities are chosen among all that realise the task velocity (Eq. 15).
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// `qd = J+ v`: the least joint velocity, the paper's choice.
    MinNorm,
    /// Damped least squares, damping `lambda^2 = max^2 (1 - (sigma/threshold)^2)` below the
    /// threshold singular value, zero above it.
    Damped { max: f64, threshold: f64 },
    /// Least `qd^T W qd` for a positive diagonal W (a large weight makes a joint move less).
    Weighted,
}

/// Which joint accelerations go to the torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acceleration {
    /// The exact time derivative of the solved joint velocities.
    Consistent,
    /// The paper's Eq. 16 with phi-dot from the null-space goals only:
    /// `J+ (v-dot - J-dot qd) + (I - J+ J) z-dot`.
    Paper,
}

/// A task ready to solve.
#[derive(Debug, Clone)]
pub struct Task {
    /// Short name (the file stem unless `name` is given), used for the results folder.
    pub name: String,
    /// The task file, as given.
    pub file: String,
    pub robot_file: PathBuf,
    pub model: Model,
    /// The controlled frame.
    pub frame: usize,
    pub loads: Loads,
    pub duration: f64,
    pub rate: f64,
    pub q0: Vec<f64>,
    pub path: Path,
    /// The task-space rows, indices into `[x, y, z, rx, ry, rz]`.
    pub rows: Vec<usize>,
    pub method: Method,
    /// Per-joint weights (1 unless `weighted`).
    pub weights: Vec<f64>,
    pub posture_gain: f64,
    pub limit_gain: f64,
    /// Closed-loop gain on the task error (1/s); 0 for open loop.
    pub feedback: f64,
    pub acceleration: Acceleration,
    /// Integration sub-steps per output sample.
    pub substeps: usize,
    /// Largest path error tolerated before the solve stops as unreachable (m).
    pub max_path_error: f64,
    /// Length of the dynamic replay's windows (s), each restarting from the solved state; `None`
    /// lets `verify` choose it from the measured open-loop growth rate.
    pub replay_window: Option<f64>,
}

/// Row names of the task space, in order.
pub const ROW_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The line of the first `key:` at or after line `from` (1-based), for messages about keys whose
/// value parsed but is wrong.
fn line_of(text: &str, key: &str, from: usize) -> Option<usize> {
    let is_name = |c: char| c.is_alphanumeric() || c == '_' || c == '-' || c == '.';
    text.lines()
        .enumerate()
        .skip(from.saturating_sub(1))
        .find_map(|(i, line)| {
            let code = line.split('#').next().unwrap_or("");
            code.match_indices(key).find_map(|(at, _)| {
                let before = code[..at].chars().next_back();
                let after = code[at + key.len()..].trim_start();
                let starts = before.is_none_or(|c| !is_name(c) && c != '\'' && c != '"');
                (starts && after.starts_with(':')).then_some(i + 1)
            })
        })
}

/// What may replace a task file's own values (the command line's `--rate`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// Output samples per second in place of `rate`.
    pub rate: Option<f64>,
}

/// Reads and checks the task file at `path`.
pub fn load(path: &FsPath) -> Result<Task> {
    load_with(path, &Overrides::default())
}

/// [`load`] with some of the file's values replaced; the replaced values are checked as the
/// file's would be (and what depends on them, such as the default `substeps`, follows).
pub fn load_with(path: &FsPath, overrides: &Overrides) -> Result<Task> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        let why = match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_string(),
            _ => format!("cannot read the file ({e})"),
        };
        Error::input(&file, "", why)
    })?;
    let dir = path.parent().map(FsPath::to_path_buf).unwrap_or_default();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "task".into());
    parse_with(&text, &file, &dir, &stem, overrides)
}

/// Parses task text; `file` names it in messages, `dir` resolves relative paths.
pub fn parse(text: &str, file: &str, dir: &FsPath, stem: &str) -> Result<Task> {
    parse_with(text, file, dir, stem, &Overrides::default())
}

/// [`parse`] with some of the file's values replaced.
pub fn parse_with(text: &str, file: &str, dir: &FsPath, stem: &str, overrides: &Overrides) -> Result<Task> {
    let raw: TaskFile = serde_yaml::from_str(text).map_err(|e| {
        let place = e
            .location()
            .map(|l| format!("line {}, column {}", l.line(), l.column()))
            .unwrap_or_default();
        let msg = e.to_string();
        // serde_yaml appends " at line N column M": the place already says it.
        let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
        Error::input(file, place, msg)
    })?;
    let bad = |key: &str, msg: String| -> Error {
        let place = match line_of(text, key, 1) {
            Some(l) => format!("line {l}, key '{key}'"),
            None => format!("key '{key}'"),
        };
        Error::input(file, place, msg)
    };
    let robot_file = dir.join(&raw.robot);
    if !robot_file.exists() {
        return Err(bad(
            "robot",
            format!(
                "robot file '{}' does not exist (paths are relative to the task file)",
                robot_file.display()
            ),
        ));
    }
    let model = crate::urdf::load(&robot_file)?;
    let frame = model.frame(&raw.end_effector).ok_or_else(|| {
        let hint = crate::model::did_you_mean(model.closest_frame(&raw.end_effector));
        bad(
            "end_effector",
            format!("robot '{}' has no link '{}'{hint}", model.name, raw.end_effector),
        )
    })?;
    if model.frames[frame].body.is_none() {
        return Err(bad(
            "end_effector",
            format!("link '{}' is fixed to the base: no joint moves it", raw.end_effector),
        ));
    }
    check_units(&raw, &model, &bad)?;
    let duration = raw.duration.0;
    if duration <= 0.0 {
        return Err(bad("duration", format!("duration must be positive, not {duration}")));
    }
    let rate = overrides.rate.unwrap_or(raw.rate.0);
    // A rate given on the command line is blamed there, not on the file's line.
    let bad_rate = |msg: String| -> Error {
        if overrides.rate.is_some() {
            Error::input("", "--rate", msg)
        } else {
            bad("rate", msg)
        }
    };
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(bad_rate(format!("rate must be a positive number, not {rate}")));
    }
    if !(1.0 / rate).is_finite() {
        return Err(bad_rate(format!(
            "rate {rate:e} is too small: one sample period is not a number"
        )));
    }
    if duration * rate > 5e7 {
        return Err(bad_rate(format!(
            "{} samples is more than evasolve writes (50 million)",
            duration * rate
        )));
    }
    let n = model.nv();
    let mut q0 = vec![0.0; n];
    for (joint, value) in &raw.initial {
        let Some(k) = model.dof(joint) else {
            let hint = crate::model::did_you_mean(model.closest_dof(joint));
            return Err(bad(
                joint,
                format!(
                    "'initial' names joint '{joint}', which is not a degree of freedom of '{}'{hint}",
                    model.name
                ),
            ));
        };
        q0[k] = value.0;
    }
    let mut rows = Vec::new();
    for r in &raw.task_space {
        let Some(k) = ROW_NAMES.iter().position(|n| n == r) else {
            return Err(bad(
                "task_space",
                format!("unknown task-space row '{r}' (use x, y, z, rx, ry, rz)"),
            ));
        };
        if rows.contains(&k) {
            return Err(bad("task_space", format!("row '{r}' is listed twice")));
        }
        rows.push(k);
    }
    if rows.is_empty() {
        return Err(bad(
            "task_space",
            "task_space is empty: list at least one of x, y, z, rx, ry, rz".into(),
        ));
    }
    rows.sort_unstable();
    let gravity = raw
        .gravity
        .map_or(Vector3::zeros(), |g| Vector3::new(g[0].0, g[1].0, g[2].0));
    let mut loads = Loads::gravity(gravity);
    for l in &raw.loads {
        let f = model.frame(&l.link).ok_or_else(|| {
            let hint = crate::model::did_you_mean(model.closest_frame(&l.link));
            bad(
                "link",
                format!("'loads' names link '{}', which the robot does not have{hint}", l.link),
            )
        })?;
        let v = |a: &Option<[Quantity; 3]>| a.map_or(Vector3::zeros(), |a| Vector3::new(a[0].0, a[1].0, a[2].0));
        loads.external.push(Wrench {
            frame: f,
            force: v(&l.force),
            moment: v(&l.moment),
        });
    }

    // The initial pose resolves the path's relative parts.
    let mut data = Data::new(&model);
    kinematics::positions(&model, &mut data, &q0);
    let pose0 = kinematics::frame_pose(&model, &data, frame);
    let path = build_path(&raw.path, pose0.pos, &pose0.rot, duration, text, file, dir, &bad)?;
    check_path_finite(&path, &pose0.rot, duration, &bad)?;

    let red = &raw.redundancy;
    let method = match red.method.as_deref().unwrap_or("min-norm") {
        "min-norm" => MinNormOnly::check(red, &bad)?,
        "damped" => {
            let max = red.damping.map_or(0.05, |q| q.0);
            let threshold = red.threshold.map_or(0.05, |q| q.0);
            if max < 0.0 || threshold <= 0.0 {
                return Err(bad("damping", "damping must be >= 0 and threshold > 0".into()));
            }
            Method::Damped { max, threshold }
        }
        "weighted" => Method::Weighted,
        other => {
            return Err(bad(
                "method",
                format!("unknown redundancy method '{other}' (use min-norm, damped or weighted)"),
            ))
        }
    };
    let mut weights = vec![1.0; n];
    if !red.weights.is_empty() && method != Method::Weighted {
        return Err(bad("weights", "'weights' needs method: weighted".into()));
    }
    for (joint, w) in &red.weights {
        let k = model.dof(joint).ok_or_else(|| {
            let hint = crate::model::did_you_mean(model.closest_dof(joint));
            bad(
                joint,
                format!("'weights' names joint '{joint}', which is not a degree of freedom{hint}"),
            )
        })?;
        if w.0 <= 0.0 {
            return Err(bad(joint, format!("weight of '{joint}' must be positive, not {}", w.0)));
        }
        weights[k] = w.0;
    }
    let posture_gain = red.posture.map_or(0.0, |q| q.0);
    let limit_gain = red.joint_limits.map_or(0.0, |q| q.0);
    if posture_gain < 0.0 || limit_gain < 0.0 {
        return Err(bad("posture", "null-space gains must be >= 0".into()));
    }
    let feedback = raw.feedback.map_or(10.0, |q| q.0);
    if feedback < 0.0 {
        return Err(bad("feedback", format!("feedback gain must be >= 0, not {feedback}")));
    }
    let acceleration = match raw.acceleration.as_deref().unwrap_or("consistent") {
        "consistent" => Acceleration::Consistent,
        "paper" => Acceleration::Paper,
        other => {
            return Err(bad(
                "acceleration",
                format!("unknown acceleration '{other}' (use consistent or paper)"),
            ))
        }
    };
    let substeps = match raw.substeps {
        Some(0) => return Err(bad("substeps", "substeps must be at least 1".into())),
        Some(s) => s,
        // Internal steps of at most 5 ms.
        None => ((1.0 / rate) / 0.005).ceil().max(1.0) as usize,
    };
    // A low rate over a long duration means as many 5 ms steps as the duration holds (a rate of
    // 1e-9 over 1e10 s would integrate for ever); a large `substeps` that many per sample.
    let steps = (duration * rate + 1e-9).floor() * substeps as f64;
    if steps > 1e9 {
        let msg =
            format!("{steps:.3e} integration steps (duration x rate x substeps) is more than evasolve runs (1e9)");
        return Err(if raw.substeps.is_some() {
            bad("substeps", msg)
        } else {
            bad_rate(msg)
        });
    }
    let max_path_error = raw.max_path_error.map_or(1e-3, |q| q.0);
    if max_path_error <= 0.0 {
        return Err(bad(
            "max_path_error",
            format!("max_path_error must be positive, not {max_path_error}"),
        ));
    }
    let replay_window = raw.replay_window.map(|q| q.0);
    if let Some(replay_window) = replay_window.filter(|&w| w <= 0.0) {
        return Err(bad(
            "replay_window",
            format!("replay_window must be positive, not {replay_window}"),
        ));
    }
    Ok(Task {
        name: raw.name.unwrap_or_else(|| stem.to_string()),
        file: file.to_string(),
        robot_file,
        model,
        frame,
        loads,
        duration,
        rate,
        q0,
        path,
        rows,
        method,
        weights,
        posture_gain,
        limit_gain,
        feedback,
        acceleration,
        substeps,
        max_path_error,
        replay_window,
    })
}

/// `min-norm` takes no damping or threshold.
struct MinNormOnly;

impl MinNormOnly {
    fn check(red: &RedundancyFile, bad: &dyn Fn(&str, String) -> Error) -> Result<Method> {
        if red.damping.is_some() || red.threshold.is_some() {
            return Err(bad("damping", "'damping' and 'threshold' need method: damped".into()));
        }
        Ok(Method::MinNorm)
    }
}

fn vec3(a: &[Quantity; 3]) -> Vector3<f64> {
    Vector3::new(a[0].0, a[1].0, a[2].0)
}

/// The target of `path` (position, orientation and their rates) is a finite number at its breaks
/// and on a fine grid over the run: values so large that the interpolation overflows (a waypoint
/// at 1e308 m) are refused here rather than met as NaN during the solve.
fn check_path_finite(
    path: &Path,
    rot0: &Matrix3<f64>,
    duration: f64,
    bad: &dyn Fn(&str, String) -> Error,
) -> Result<()> {
    const GRID: usize = 256;
    let grid = (0..=GRID).map(|k| duration * k as f64 / GRID as f64);
    for t in path
        .breaks()
        .into_iter()
        .filter(|t| (0.0..=duration).contains(t))
        .chain(grid)
    {
        let g = path.at(t, rot0);
        let finite = [g.pos, g.vel, g.acc, g.omega, g.alpha]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
            && g.rot.iter().all(|x| x.is_finite());
        if !finite {
            return Err(bad(
                "path",
                format!("the path's target at t = {t:.4} s is not a finite number (a value far too large?)"),
            ));
        }
    }
    Ok(())
}

fn build_path(
    p: &PathFile,
    start: Vector3<f64>,
    rot0: &Matrix3<f64>,
    duration: f64,
    text: &str,
    file: &str,
    dir: &FsPath,
    bad: &dyn Fn(&str, String) -> Error,
) -> Result<Path> {
    let allowed: &[&str] = match p.kind.as_str() {
        "circle" => &["radius", "period", "plane", "direction"],
        "line" => &["to", "by", "orientation", "rotate", "period"],
        "waypoints" => &["points"],
        "samples" => &["file"],
        other => {
            return Err(bad(
                "kind",
                format!("unknown path kind '{other}' (use circle, line, waypoints or samples)"),
            ))
        }
    };
    let given = [
        ("radius", p.radius.is_some()),
        ("period", p.period.is_some()),
        ("plane", p.plane.is_some()),
        ("direction", p.direction.is_some()),
        ("to", p.to.is_some()),
        ("by", p.by.is_some()),
        ("orientation", p.orientation.is_some()),
        ("rotate", p.rotate.is_some()),
        ("points", p.points.is_some()),
        ("file", p.file.is_some()),
    ];
    for (key, present) in given {
        if present && !allowed.contains(&key) {
            return Err(bad(key, format!("'{key}' does not belong to a '{}' path", p.kind)));
        }
    }
    let from_path = line_of(text, "path", 1).unwrap_or(1);
    let bad_in_path = |key: &str, msg: String| -> Error {
        match line_of(text, key, from_path) {
            Some(l) => Error::input(file, format!("line {l}, key '{key}'"), msg),
            None => bad(key, msg),
        }
    };
    match p.kind.as_str() {
        "circle" => {
            let radius = p
                .radius
                .ok_or_else(|| bad_in_path("kind", "a circle needs 'radius'".into()))?
                .0;
            if radius <= 0.0 {
                return Err(bad_in_path("radius", format!("radius must be positive, not {radius}")));
            }
            let period = p.period.map_or(duration, |q| q.0);
            if period <= 0.0 {
                return Err(bad_in_path("period", format!("period must be positive, not {period}")));
            }
            let (u, v) = plane_axes(p.plane.as_ref()).map_err(|m| bad_in_path("plane", m))?;
            let sign = match p.direction.as_deref().unwrap_or("ccw") {
                "ccw" => 1.0,
                "cw" => -1.0,
                other => {
                    return Err(bad_in_path(
                        "direction",
                        format!("unknown direction '{other}' (use ccw or cw)"),
                    ))
                }
            };
            Ok(Path::Circle {
                start,
                radius,
                omega: sign * 2.0 * std::f64::consts::PI / period,
                u,
                v,
            })
        }
        "line" => {
            let end = match (&p.to, &p.by) {
                (Some(to), None) => vec3(to),
                (None, Some(by)) => start + vec3(by),
                _ => {
                    return Err(bad_in_path(
                        "kind",
                        "a line needs exactly one of 'to' (a point) or 'by' (an offset)".into(),
                    ))
                }
            };
            let time = p.period.map_or(duration, |q| q.0);
            if time <= 0.0 {
                return Err(bad_in_path("period", format!("period must be positive, not {time}")));
            }
            let turn = match (&p.orientation, &p.rotate) {
                (None, None) => Vector3::zeros(),
                (Some(rpy), None) => turn_to(rpy_matrix([rpy[0].0, rpy[1].0, rpy[2].0]), rot0)
                    .map_err(|m| bad_in_path("orientation", m))?,
                (None, Some(r)) => checked_turn(vec3(r)).map_err(|m| bad_in_path("rotate", m))?,
                (Some(_), Some(_)) => {
                    return Err(bad_in_path("rotate", "give 'orientation' or 'rotate', not both".into()))
                }
            };
            Ok(Path::Line {
                start,
                end,
                duration: time,
                turn,
            })
        }
        "waypoints" => {
            let points = p.points.as_ref().expect("checked above");
            let mut times = vec![0.0];
            let mut pts = vec![start];
            let mut turns = vec![Vector3::zeros()];
            let oriented = points.iter().any(|w| w.orientation.is_some() || w.rotate.is_some());
            for (k, w) in points.iter().enumerate() {
                let t = w.time.0;
                let prev = *times.last().expect("non-empty");
                if t < prev || (t == prev && k > 0) || t < 0.0 {
                    return Err(bad_in_path(
                        "time",
                        format!(
                            "waypoint {} has time {t} s, not after the previous one ({prev} s)",
                            k + 1
                        ),
                    ));
                }
                let target = match (&w.to, &w.by) {
                    (Some(to), None) => vec3(to),
                    (None, Some(by)) => start + vec3(by),
                    _ => {
                        return Err(bad_in_path(
                            "points",
                            format!("waypoint {} needs exactly one of 'to' or 'by'", k + 1),
                        ))
                    }
                };
                if t == 0.0 {
                    if (target - start).norm() > 1e-9 {
                        return Err(bad_in_path(
                            "time",
                            format!("waypoint {} at time 0 is not the initial end-effector position", k + 1),
                        ));
                    }
                    continue;
                }
                let turn = match (&w.orientation, &w.rotate) {
                    (Some(rpy), None) => turn_to(rpy_matrix([rpy[0].0, rpy[1].0, rpy[2].0]), rot0)
                        .map_err(|m| bad_in_path("orientation", format!("waypoint {}: {m}", k + 1)))?,
                    (None, Some(r)) => {
                        checked_turn(vec3(r)).map_err(|m| bad_in_path("rotate", format!("waypoint {}: {m}", k + 1)))?
                    }
                    (None, None) => *turns.last().expect("non-empty"),
                    (Some(_), Some(_)) => {
                        return Err(bad_in_path(
                            "rotate",
                            format!("waypoint {} gives both 'orientation' and 'rotate'", k + 1),
                        ))
                    }
                };
                times.push(t);
                pts.push(target);
                turns.push(turn);
            }
            if times.len() < 2 {
                return Err(bad_in_path(
                    "points",
                    "waypoints need at least one point after time 0".into(),
                ));
            }
            let turn = oriented.then(|| Spline::new(times.clone(), turns));
            Ok(Path::Spline {
                pos: Spline::new(times, pts),
                turn,
            })
        }
        "samples" => {
            let name = p.file.as_ref().expect("checked above");
            let csv = dir.join(name);
            let (times, pts, turns) = read_samples(&csv, start, rot0)?;
            let turn = turns.map(|t| Spline::new(times.clone(), t));
            Ok(Path::Spline {
                pos: Spline::new(times, pts),
                turn,
            })
        }
        _ => unreachable!("kind checked above"),
    }
}

/// In-plane axes `(u, v)` of a circle: `xy`, `yz`, `zx`, `xz`... (u the first letter), or a normal
/// vector `[nx, ny, nz]` (u the world x axis projected on the plane, or y if x is normal).
fn plane_axes(plane: Option<&serde_yaml::Value>) -> std::result::Result<(Vector3<f64>, Vector3<f64>), String> {
    let axis = |c: char| match c {
        'x' => Some(Vector3::x()),
        'y' => Some(Vector3::y()),
        'z' => Some(Vector3::z()),
        _ => None,
    };
    match plane {
        None => Ok((Vector3::x(), Vector3::y())),
        Some(serde_yaml::Value::String(s)) => {
            let c: Vec<char> = s.chars().collect();
            match (
                c.len(),
                c.first().and_then(|&a| axis(a)),
                c.get(1).and_then(|&b| axis(b)),
            ) {
                (2, Some(u), Some(v)) if u != v => Ok((u, v)),
                _ => Err(format!(
                    "unknown plane '{s}' (use xy, yz, zx, ... or a normal vector [nx, ny, nz])"
                )),
            }
        }
        Some(serde_yaml::Value::Sequence(seq)) if seq.len() == 3 => {
            let n: Option<Vec<f64>> = seq.iter().map(|v| v.as_f64()).collect();
            let n = n.ok_or("the plane normal must be three numbers")?;
            let n = Vector3::new(n[0], n[1], n[2]);
            if n.iter().any(|x| !x.is_finite()) {
                return Err(format!(
                    "the plane normal [{}, {}, {}] has a NaN or infinite number",
                    n.x, n.y, n.z
                ));
            }
            if n.norm() <= 1e-12 {
                return Err("the plane normal is zero".into());
            }
            // Scaled first, so that a normal such as [1e200, 1e200, 0] does not overflow.
            let n = (n / n.amax()).normalize();
            let mut u = Vector3::x() - n * n.x;
            if u.norm() < 1e-6 {
                u = Vector3::y() - n * n.y;
            }
            let u = u.normalize();
            Ok((u, n.cross(&u)))
        }
        Some(_) => Err("plane must be a name such as xy or a normal vector [nx, ny, nz]".into()),
    }
}

/// The rotation vector psi with `exp(psi) R0 = target`, refused beyond 179 degrees, where it
/// would wrap and the spline through it would turn the long way.
fn turn_to(target: Matrix3<f64>, rot0: &Matrix3<f64>) -> std::result::Result<Vector3<f64>, String> {
    checked_turn(crate::spatial::rotation_log(&(target * rot0.transpose())))
}

/// A turn of at most 179 degrees.
fn checked_turn(psi: Vector3<f64>) -> std::result::Result<Vector3<f64>, String> {
    if psi.norm() > 179f64.to_radians() {
        return Err(format!(
            "the orientation is {:.1} deg from the initial one; evasolve follows turns of up to 179 deg",
            psi.norm().to_degrees()
        ));
    }
    Ok(psi)
}

type Samples = (Vec<f64>, Vec<Vector3<f64>>, Option<Vec<Vector3<f64>>>);

/// Reads a samples CSV: header `time,x,y,z`, or `time,x,y,z,roll,pitch,yaw` for an orientation
/// (URDF roll-pitch-yaw, rad), times increasing from 0. The first sample must be the initial
/// pose (within 1 mm and 1 mrad) and is replaced by it exactly.
fn read_samples(csv: &FsPath, start: Vector3<f64>, rot0: &Matrix3<f64>) -> Result<Samples> {
    let file = csv.display().to_string();
    let text = std::fs::read_to_string(csv)
        .map_err(|e| Error::input(&file, "", format!("cannot read the samples file ({e})")))?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let header: Vec<String> = match lines.next() {
        Some((_, h)) => h.split(',').map(|s| s.trim().to_string()).collect(),
        None => {
            return Err(Error::input(
                &file,
                "line 1",
                "empty samples file: expected a header time,x,y,z",
            ));
        }
    };
    let oriented = match header.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["time", "x", "y", "z"] => false,
        ["time", "x", "y", "z", "roll", "pitch", "yaw"] => true,
        _ => {
            return Err(Error::input(
                &file,
                "line 1",
                format!(
                    "header is '{}', expected time,x,y,z or time,x,y,z,roll,pitch,yaw",
                    header.join(",")
                ),
            ))
        }
    };
    let width = header.len();
    let (mut times, mut pts, mut turns) = (Vec::new(), Vec::new(), Vec::new());
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != width {
            return Err(Error::input(
                &file,
                format!("line {}", i + 1),
                format!("{} cells, expected {width}", cells.len()),
            ));
        }
        let mut v = [0.0; 7];
        for (k, c) in cells.iter().enumerate() {
            v[k] = c.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                Error::input(
                    &file,
                    format!("line {}, column '{}'", i + 1, header[k]),
                    format!("'{c}' is not a finite number"),
                )
            })?;
        }
        if let Some(&last) = times.last() {
            if v[0] <= last {
                return Err(Error::input(
                    &file,
                    format!("line {}", i + 1),
                    format!("time {} is not after {last}", v[0]),
                ));
            }
        } else if v[0] != 0.0 {
            return Err(Error::input(
                &file,
                format!("line {}", i + 1),
                "the first sample must be at time 0",
            ));
        }
        times.push(v[0]);
        pts.push(Vector3::new(v[1], v[2], v[3]));
        if oriented {
            let turn = turn_to(rpy_matrix([v[4], v[5], v[6]]), rot0)
                .map_err(|m| Error::input(&file, format!("line {}", i + 1), m))?;
            turns.push(turn);
        }
    }
    if times.len() < 2 {
        return Err(Error::input(&file, "", "a samples file needs at least two samples"));
    }
    if (pts[0] - start).norm() > 1e-3 {
        return Err(Error::input(
            &file,
            "line 2",
            format!(
                "the first sample [{:.4}, {:.4}, {:.4}] is not the initial end-effector position [{:.4}, {:.4}, {:.4}]",
                pts[0].x, pts[0].y, pts[0].z, start.x, start.y, start.z
            ),
        ));
    }
    pts[0] = start;
    if oriented {
        if turns[0].norm() > 1e-3 {
            return Err(Error::input(
                &file,
                "line 2",
                format!(
                    "the first sample's orientation is {:.4} rad from the initial one",
                    turns[0].norm()
                ),
            ));
        }
        turns[0] = Vector3::zeros();
    }
    Ok((times, pts, oriented.then_some(turns)))
}

/// Refuses a unit of the wrong kind: a length written in degrees, an angle in millimetres, a
/// time or gain with any unit. Joint values take an angle for rotational joints and a length for
/// prismatic ones.
fn check_units(raw: &TaskFile, model: &Model, bad: &dyn Fn(&str, String) -> Error) -> Result<()> {
    let expect = |key: &str, q: &Quantity, want: Dim| -> Result<()> {
        if q.1 == Dim::Plain || q.1 == want {
            return Ok(());
        }
        let (got, need) = match (q.1, want) {
            (Dim::Angle, Dim::Length) => ("an angle", "a length (m, cm, mm) or a plain number"),
            (Dim::Length, Dim::Angle) => ("a length", "an angle (deg, rad) or a plain number"),
            (_, _) => ("a unit", "a plain number"),
        };
        Err(bad(key, format!("'{key}' is given with {got}; it takes {need}")))
    };
    let each3 = |key: &str, a: &Option<[Quantity; 3]>, want: Dim| -> Result<()> {
        a.iter().flatten().try_for_each(|q| expect(key, q, want))
    };
    expect("duration", &raw.duration, Dim::Plain)?;
    expect("rate", &raw.rate, Dim::Plain)?;
    each3("gravity", &raw.gravity, Dim::Plain)?;
    for (joint, q) in &raw.initial {
        let want = match model.dof(joint).map(|k| model.dofs[k].kind) {
            Some(crate::model::JointKind::Prismatic) => Dim::Length,
            _ => Dim::Angle,
        };
        expect(joint, q, want)?;
    }
    for (key, q) in [("feedback", &raw.feedback), ("replay_window", &raw.replay_window)] {
        if let Some(q) = q {
            expect(key, q, Dim::Plain)?;
        }
    }
    if let Some(q) = &raw.max_path_error {
        expect("max_path_error", q, Dim::Length)?;
    }
    let p = &raw.path;
    if let Some(q) = &p.radius {
        expect("radius", q, Dim::Length)?;
    }
    if let Some(q) = &p.period {
        expect("period", q, Dim::Plain)?;
    }
    each3("to", &p.to, Dim::Length)?;
    each3("by", &p.by, Dim::Length)?;
    each3("orientation", &p.orientation, Dim::Angle)?;
    each3("rotate", &p.rotate, Dim::Angle)?;
    for w in p.points.iter().flatten() {
        expect("time", &w.time, Dim::Plain)?;
        each3("to", &w.to, Dim::Length)?;
        each3("by", &w.by, Dim::Length)?;
        each3("orientation", &w.orientation, Dim::Angle)?;
        each3("rotate", &w.rotate, Dim::Angle)?;
    }
    let r = &raw.redundancy;
    for (key, q) in [
        ("damping", &r.damping),
        ("threshold", &r.threshold),
        ("posture", &r.posture),
        ("joint_limits", &r.joint_limits),
    ] {
        if let Some(q) = q {
            expect(key, q, Dim::Plain)?;
        }
    }
    for (joint, q) in &r.weights {
        expect(joint, q, Dim::Plain)?;
    }
    for l in &raw.loads {
        each3("force", &l.force, Dim::Plain)?;
        each3("moment", &l.moment, Dim::Plain)?;
    }
    Ok(())
}
