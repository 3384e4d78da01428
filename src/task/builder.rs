//! Tasks built in memory, from a loaded [`Model`] and values, for programs that vary one value
//! and solve again without files. The builder writes the same YAML document a task file holds
//! and builds it through [`from_value`](super::from_value), so a task from the builder passes
//! exactly the checks a task file does and fails with the same messages (placed by key).
//!
//! ```
//! use evasolve::task::TaskBuilder;
//!
//! // A planar arm of two 0.5 m links turning about z, its tip a point mass.
//! let urdf = r#"<robot name="two">
//!   <link name="base"/>
//!   <link name="upper"><inertial><origin xyz="0.25 0 0"/><mass value="1"/>
//!     <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
//!   <link name="fore"><inertial><origin xyz="0.25 0 0"/><mass value="1"/>
//!     <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
//!   <link name="tip"/>
//!   <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
//!     <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
//!   <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
//!     <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
//!   <joint name="hand" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
//! </robot>"#;
//! let model = evasolve::parsers::urdf::parse(urdf, "two.urdf").unwrap();
//!
//! // Elbow at 90 degrees, the tip at (0.5, 0.5); move it 0.1 m along -x in 1 s.
//! let mut task = TaskBuilder::new(&model, "tip");
//! task.duration(1.0)
//!     .rate(100.0)
//!     .initial("elbow", 90f64.to_radians())
//!     .line_by([-0.1, 0.0, 0.0], None)
//!     .task_space(&["x", "y"]);
//! for elbow_deg in [90.0, 60.0] {
//!     task.initial("elbow", f64::to_radians(elbow_deg));
//!     let solution = evasolve::solve::solve(&task.build().unwrap()).unwrap();
//!     // The tip ends 0.1 m to the left of where it started, and the two joints there agree
//!     // with the closed-form inverse kinematics of the two-link arm: the elbow angle from the
//!     // distance to the shoulder (law of cosines).
//!     let (start, end) = (solution.ee[0], *solution.ee.last().unwrap());
//!     assert!((end - start - nalgebra::Vector3::new(-0.1, 0.0, 0.0)).norm() < 1e-6);
//!     let q = solution.q_at(solution.len() - 1);
//!     let cos_elbow = (end.x * end.x + end.y * end.y - 0.5) / 0.5;
//!     assert!((q[1].cos() - cos_elbow).abs() < 1e-6, "elbow {} vs {}", q[1].cos(), cos_elbow);
//! }
//! ```

use std::path::{Path as FsPath, PathBuf};

use serde_yaml::{Mapping, Value};

use super::{Acceleration, Method, Task};
use crate::error::{Error, Result};
use crate::multibody::model::Model;

/// A task in memory: a loaded model and the task file's keys, set one by one. Values are SI
/// numbers (radians, metres, seconds, hertz); [`set`](TaskBuilder::set) takes any key as YAML.
#[derive(Debug, Clone)]
pub struct TaskBuilder {
    model: Model,
    doc: Value,
    name: String,
    dir: PathBuf,
}

impl TaskBuilder {
    /// A task on `model` controlling the link `end_effector`, named `task`, with relative paths
    /// (a samples file) resolved in the current folder. `duration`, `rate`, the path and
    /// `task_space` must be set before [`build`](TaskBuilder::build).
    pub fn new(model: &Model, end_effector: &str) -> TaskBuilder {
        let mut doc = Value::Mapping(Mapping::new());
        put(&mut doc, &["end_effector"], end_effector.into());
        TaskBuilder {
            model: model.clone(),
            doc,
            name: "task".into(),
            dir: PathBuf::from("."),
        }
    }

    /// The checked task, as from a file with these keys.
    pub fn build(&self) -> Result<Task> {
        super::from_value(&self.doc, &self.name, &self.dir, Some(&self.model))
    }

    /// The YAML document the builder holds: what a task file with these values would say.
    pub fn document(&self) -> &Value {
        &self.doc
    }

    /// Sets any key, dotted for nested ones (`path.radius`, `initial.knee`,
    /// `redundancy.method`), to a YAML value (`"30 deg"`, `0.1`, a mapping...).
    pub fn set(&mut self, key: &str, value: impl Into<Value>) -> Result<&mut Self> {
        set_key(&mut self.doc, key, value.into())?;
        Ok(self)
    }

    /// The task's name (its results folder), also naming it in messages.
    pub fn name(&mut self, name: &str) -> &mut Self {
        self.name = name.into();
        put(&mut self.doc, &["name"], name.into());
        self
    }

    /// The folder relative paths (a samples file) are resolved in.
    pub fn dir(&mut self, dir: &FsPath) -> &mut Self {
        self.dir = dir.to_path_buf();
        self
    }

    /// The controlled link.
    pub fn end_effector(&mut self, link: &str) -> &mut Self {
        self.put(&["end_effector"], link.into())
    }

    /// Length of the run (s).
    pub fn duration(&mut self, seconds: f64) -> &mut Self {
        self.put(&["duration"], seconds.into())
    }

    /// Output samples per second.
    pub fn rate(&mut self, hertz: f64) -> &mut Self {
        self.put(&["rate"], hertz.into())
    }

    /// The value of joint `joint` at t = 0 (rad or m).
    pub fn initial(&mut self, joint: &str, value: f64) -> &mut Self {
        self.put(&["initial", joint], value.into())
    }

    /// Gravity in world axes (m/s^2).
    pub fn gravity(&mut self, g: [f64; 3]) -> &mut Self {
        self.put(&["gravity"], triple(g))
    }

    /// The controlled rows, by name: `x`, `y`, `z`, `rx`, `ry`, `rz`.
    pub fn task_space(&mut self, rows: &[&str]) -> &mut Self {
        let rows = rows.iter().map(|&r| Value::from(r)).collect();
        self.put(&["task_space"], Value::Sequence(rows))
    }

    /// The controlled rows by index into [`ROW_NAMES`](super::ROW_NAMES) (0-2 position, 3-5
    /// orientation); an index beyond 5 is refused when the task is built.
    pub fn rows(&mut self, rows: &[usize]) -> &mut Self {
        let rows = rows
            .iter()
            .map(|&k| {
                Value::from(
                    super::ROW_NAMES
                        .get(k)
                        .map_or_else(|| format!("row {k}"), |n| n.to_string()),
                )
            })
            .collect();
        self.put(&["task_space"], Value::Sequence(rows))
    }

    /// The path, as the mapping a task file's `path` holds (`kind: circle`, ...).
    pub fn path(&mut self, path: Value) -> &mut Self {
        self.put(&["path"], path)
    }

    /// A circle of `radius` (m) in the plane `plane` (`xy`, `zx`...), one turn per `period` (s;
    /// the duration when `None`), counter-clockwise.
    pub fn circle(&mut self, radius: f64, period: Option<f64>, plane: &str) -> &mut Self {
        let mut p = path_of("circle");
        put(&mut p, &["radius"], radius.into());
        put(&mut p, &["plane"], plane.into());
        if let Some(t) = period {
            put(&mut p, &["period"], t.into());
        }
        self.path(p)
    }

    /// A minimum-jerk line by the offset `by` (m) in `period` (s; the duration when `None`).
    pub fn line_by(&mut self, by: [f64; 3], period: Option<f64>) -> &mut Self {
        let mut p = path_of("line");
        put(&mut p, &["by"], triple(by));
        if let Some(t) = period {
            put(&mut p, &["period"], t.into());
        }
        self.path(p)
    }

    /// Waypoints `(time, offset from the start)` (s, m) through a clamped spline.
    pub fn waypoints_by(&mut self, points: &[(f64, [f64; 3])]) -> &mut Self {
        let mut p = path_of("waypoints");
        let points = points
            .iter()
            .map(|&(t, by)| {
                let mut w = Value::Mapping(Mapping::new());
                put(&mut w, &["time"], t.into());
                put(&mut w, &["by"], triple(by));
                w
            })
            .collect();
        put(&mut p, &["points"], Value::Sequence(points));
        self.path(p)
    }

    /// The redundancy method (and, for `Damped`, its damping and threshold).
    pub fn method(&mut self, method: &Method) -> &mut Self {
        let red = self.doc.get_mut("redundancy").and_then(Value::as_mapping_mut);
        if let Some(red) = red {
            red.remove("damping");
            red.remove("threshold");
            red.remove("null_damping");
        }
        match method {
            Method::MinNorm => self.put(&["redundancy", "method"], "min-norm".into()),
            Method::Weighted => self.put(&["redundancy", "method"], "weighted".into()),
            Method::Damped { max, threshold } => self
                .put(&["redundancy", "method"], "damped".into())
                .put(&["redundancy", "damping"], (*max).into())
                .put(&["redundancy", "threshold"], (*threshold).into()),
            Method::LeastEffort { null_damping } => self
                .put(&["redundancy", "method"], "least-effort".into())
                .put(&["redundancy", "null_damping"], (*null_damping).into()),
        }
    }

    /// The weight of joint `joint` under `Method::Weighted`.
    pub fn weight(&mut self, joint: &str, w: f64) -> &mut Self {
        self.put(&["redundancy", "weights", joint], w.into())
    }

    /// The null-space gain (1/s) pulling the joints back to their initial values.
    pub fn posture_gain(&mut self, k: f64) -> &mut Self {
        self.put(&["redundancy", "posture"], k.into())
    }

    /// The null-space gain (1/s) pulling limited joints to the middle of their range.
    pub fn limit_gain(&mut self, k: f64) -> &mut Self {
        self.put(&["redundancy", "joint_limits"], k.into())
    }

    /// Whether the resolution keeps the joints within their limits (`redundancy.limits`).
    pub fn limits(&mut self, mode: crate::ik::joint_limits::LimitMode) -> &mut Self {
        let value = match mode {
            crate::ik::joint_limits::LimitMode::Keep => "keep",
            crate::ik::joint_limits::LimitMode::Report => "report",
        };
        self.put(&["redundancy", "limits"], value.into())
    }

    /// A constant external wrench on `link` (N, N m; world axes, moment about the link origin).
    pub fn load(&mut self, link: &str, force: [f64; 3], moment: [f64; 3]) -> &mut Self {
        let mut w = Value::Mapping(Mapping::new());
        put(&mut w, &["link"], link.into());
        put(&mut w, &["force"], triple(force));
        put(&mut w, &["moment"], triple(moment));
        let loads = self.doc.get("loads").and_then(Value::as_sequence).cloned();
        let mut loads = loads.unwrap_or_default();
        loads.push(w);
        self.put(&["loads"], Value::Sequence(loads))
    }

    /// Closed-loop gain on the task error (1/s).
    pub fn feedback(&mut self, k: f64) -> &mut Self {
        self.put(&["feedback"], k.into())
    }

    /// Which joint accelerations go to the torques.
    pub fn acceleration(&mut self, a: Acceleration) -> &mut Self {
        let name = match a {
            Acceleration::Consistent => "consistent",
            Acceleration::Paper => "paper",
        };
        self.put(&["acceleration"], name.into())
    }

    /// A fixed number of integration steps per output sample (in place of the step control).
    pub fn substeps(&mut self, n: usize) -> &mut Self {
        self.put(&["substeps"], (n as u64).into())
    }

    /// The step control's tolerance on one integration step's error estimate (rad or m;
    /// without `substeps`).
    pub fn step_tolerance(&mut self, tolerance: f64) -> &mut Self {
        self.put(&["step_tolerance"], tolerance.into())
    }

    /// Largest path error tolerated (m).
    pub fn max_path_error(&mut self, metres: f64) -> &mut Self {
        self.put(&["max_path_error"], metres.into())
    }

    /// Length of the dynamic replay's windows (s), in place of the automatic window.
    pub fn replay_window(&mut self, seconds: f64) -> &mut Self {
        self.put(&["replay_window"], seconds.into())
    }

    fn put(&mut self, keys: &[&str], value: Value) -> &mut Self {
        put(&mut self.doc, keys, value);
        self
    }
}

/// `{kind: KIND}`.
fn path_of(kind: &str) -> Value {
    let mut p = Value::Mapping(Mapping::new());
    put(&mut p, &["kind"], kind.into());
    p
}

fn triple(v: [f64; 3]) -> Value {
    Value::Sequence(v.iter().map(|&x| x.into()).collect())
}

/// Sets `doc[k0][k1]... = value`, making the mappings on the way (replacing a value that is not
/// a mapping).
fn put(doc: &mut Value, keys: &[&str], value: Value) {
    let Some((last, path)) = keys.split_last() else {
        *doc = value;
        return;
    };
    let mut at = doc;
    for k in path {
        if !at.is_mapping() {
            *at = Value::Mapping(Mapping::new());
        }
        let map = at.as_mapping_mut().expect("a mapping");
        at = map.entry((*k).into()).or_insert_with(|| Value::Mapping(Mapping::new()));
    }
    if !at.is_mapping() {
        *at = Value::Mapping(Mapping::new());
    }
    at.as_mapping_mut().expect("a mapping").insert((*last).into(), value);
}

/// Sets the dotted key `key` (`path.radius`, `initial.knee`) of a task document to `value`,
/// making the mappings on the way; a number indexes a list (`payload.1.mass`). Refused when a
/// part of the key is empty, the way passes through a value that is neither (`duration.x`), or
/// an index is past the list's end.
pub fn set_key(doc: &mut Value, key: &str, value: Value) -> Result<()> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(Error::input(
            "",
            format!("key '{key}'"),
            "a dotted key needs a name between dots",
        ));
    }
    let bad = |msg: String| Error::input("", format!("key '{key}'"), msg);
    let mut at: &mut Value = doc;
    let mut rest: &[&str] = &parts;
    // Walk the mappings and lists there are; what is left is made by `put`.
    while let Some((p, tail)) = rest.split_first() {
        let done = parts.len() - rest.len();
        if let Value::Sequence(seq) = at {
            let so_far = parts[..done].join(".");
            let Ok(i) = p.parse::<usize>() else {
                return Err(bad(format!("'{so_far}' is a list: index it by number ('{so_far}.0')")));
            };
            let n = seq.len();
            let Some(item) = seq.get_mut(i) else {
                return Err(bad(format!(
                    "'{so_far}' has {n} entries, numbered from 0: there is no {i}"
                )));
            };
            if tail.is_empty() {
                *item = value;
                return Ok(());
            }
            at = item;
        } else if tail.is_empty() || !at.is_mapping() {
            break;
        } else {
            match at.get(*p) {
                Some(v) if v.is_mapping() || v.is_sequence() => at = at.get_mut(*p).expect("present"),
                Some(_) => return Err(bad(format!("'{}' is not a mapping", parts[..=done].join(".")))),
                None => break,
            }
        }
        rest = tail;
    }
    put(at, rest, value);
    Ok(())
}
