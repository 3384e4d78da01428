//! Results of a solve: the trajectory CSV, the JSON summary with extremes and limit margins, and
//! the table in the style of the paper's Tables 2 and 3 (degrees for people, radians in files).

use std::fmt::Write;

use serde_json::{json, Value};

use crate::model::{Dof, JointKind};
use crate::solve::Solution;
use crate::task::{Acceleration, Method, Task};

/// Extremes of one joint quantity over the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    pub min: f64,
    pub min_time: f64,
    pub max: f64,
    pub max_time: f64,
}

impl Extremes {
    fn of(values: &[f64], nv: usize, j: usize, time: &[f64]) -> Extremes {
        let mut e = Extremes {
            min: f64::INFINITY,
            min_time: 0.0,
            max: f64::NEG_INFINITY,
            max_time: 0.0,
        };
        for (k, &t) in time.iter().enumerate() {
            let v = values[k * nv + j];
            if v < e.min {
                e.min = v;
                e.min_time = t;
            }
            if v > e.max {
                e.max = v;
                e.max_time = t;
            }
        }
        e
    }

    /// Largest magnitude.
    pub fn peak(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }

    fn json(&self) -> Value {
        json!({"min": self.min, "min_time": self.min_time, "max": self.max, "max_time": self.max_time})
    }
}

/// One joint's extremes, limits and the violations found.
#[derive(Debug, Clone)]
pub struct JointSummary {
    pub name: String,
    pub kind: JointKind,
    pub q: Extremes,
    pub qd: Extremes,
    pub qdd: Extremes,
    pub tau: Extremes,
    pub violations: Vec<String>,
}

/// Limits are broken when exceeded by more than this (rad, m, N m or N, relative to 1).
const LIMIT_SLACK: f64 = 1e-9;

/// Extremes and limit checks of every joint.
pub fn summarise(task: &Task, sol: &Solution) -> Vec<JointSummary> {
    task.model
        .dofs
        .iter()
        .enumerate()
        .map(|(j, d)| {
            let q = Extremes::of(&sol.q, sol.nv, j, &sol.time);
            let qd = Extremes::of(&sol.qd, sol.nv, j, &sol.time);
            let qdd = Extremes::of(&sol.qdd, sol.nv, j, &sol.time);
            let tau = Extremes::of(&sol.tau, sol.nv, j, &sol.time);
            let violations = violations(d, &q, &qd, &tau);
            JointSummary {
                name: d.name.clone(),
                kind: d.kind,
                q,
                qd,
                qdd,
                tau,
                violations,
            }
        })
        .collect()
}

fn show(kind: JointKind, v: f64) -> String {
    match kind {
        JointKind::Prismatic => format!("{v:.4} m"),
        _ => format!("{:.2} deg", v.to_degrees()),
    }
}

fn violations(d: &Dof, q: &Extremes, qd: &Extremes, tau: &Extremes) -> Vec<String> {
    let mut v = Vec::new();
    if d.has_position_limits() {
        if q.max > d.upper + LIMIT_SLACK {
            v.push(format!(
                "above its upper limit {} by {} at t = {:.3} s",
                show(d.kind, d.upper),
                show(d.kind, q.max - d.upper),
                q.max_time
            ));
        }
        if q.min < d.lower - LIMIT_SLACK {
            v.push(format!(
                "below its lower limit {} by {} at t = {:.3} s",
                show(d.kind, d.lower),
                show(d.kind, d.lower - q.min),
                q.min_time
            ));
        }
    }
    if let Some(limit) = d.velocity {
        if qd.peak() > limit * (1.0 + LIMIT_SLACK) {
            let t = if qd.max.abs() >= qd.min.abs() {
                qd.max_time
            } else {
                qd.min_time
            };
            v.push(format!(
                "velocity {:.4} exceeds its limit {limit} at t = {t:.3} s",
                qd.peak()
            ));
        }
    }
    if let Some(limit) = d.effort {
        if tau.peak() > limit * (1.0 + LIMIT_SLACK) {
            let t = if tau.max.abs() >= tau.min.abs() {
                tau.max_time
            } else {
                tau.min_time
            };
            v.push(format!(
                "effort {:.3} exceeds its limit {limit} at t = {t:.3} s",
                tau.peak()
            ));
        }
    }
    v
}

/// The trajectory as CSV: time, q, qd, qdd, tau per joint, achieved end-effector position, path
/// errors. Radians, metres, seconds, N m.
pub fn trajectory_csv(task: &Task, sol: &Solution) -> String {
    csv_header(task) + &csv_rows(sol, 0..sol.len())
}

/// The header line of the trajectory CSV.
pub fn csv_header(task: &Task) -> String {
    let mut s = String::from("time");
    for prefix in ["q", "qd", "qdd", "tau"] {
        for d in &task.model.dofs {
            let _ = write!(s, ",{prefix}.{}", d.name);
        }
    }
    s.push_str(",ee.x,ee.y,ee.z,path_error,orientation_error\n");
    s
}

/// The CSV lines of samples `rows`.
pub fn csv_rows(sol: &Solution, rows: std::ops::Range<usize>) -> String {
    let width = row_width(sol.nv);
    let mut s = String::with_capacity(rows.len() * width * 20);
    let mut values = Vec::with_capacity(width);
    for k in rows {
        values.clear();
        row_values(sol, k, &mut values);
        format_rows(&values, width, &mut s);
    }
    s
}

/// Numbers in one trajectory CSV row: time, q, qd, qdd, tau, the end-effector position and the
/// two path errors.
pub fn row_width(nv: usize) -> usize {
    4 * nv + 6
}

/// Appends the numbers of sample `k` to `out` in the CSV's column order.
pub fn row_values(sol: &Solution, k: usize, out: &mut Vec<f64>) {
    let n = sol.nv;
    out.push(sol.time[k]);
    for arr in [&sol.q, &sol.qd, &sol.qdd, &sol.tau] {
        out.extend_from_slice(&arr[k * n..(k + 1) * n]);
    }
    let e = sol.ee[k];
    out.extend_from_slice(&[e.x, e.y, e.z, sol.position_error[k], sol.orientation_error[k]]);
}

/// Appends CSV lines of `width` numbers each, taken from `values` row after row.
pub fn format_rows(values: &[f64], width: usize, out: &mut String) {
    out.reserve(values.len() * 20);
    let mut buf = zmij::Buffer::new();
    for row in values.chunks_exact(width) {
        for (i, &v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            crate::output::push_number(out, &mut buf, v);
        }
        out.push('\n');
    }
}

/// Writes `trajectory.csv` while the solve runs: blocks of rows go to a thread of their own,
/// which formats them and appends them to the file under its temporary name, so a long run's
/// number formatting and file writing take the other core instead of following the solve.
/// [`TrajectoryWriter::finish`] hands back the complete file to be committed with the others;
/// dropped unfinished (a failed solve), it leaves nothing behind.
#[derive(Debug)]
pub struct TrajectoryWriter {
    width: usize,
    block: Vec<f64>,
    sender: Option<std::sync::mpsc::SyncSender<Vec<f64>>>,
    /// Blocks the thread has written, sent back to be filled again: after the first few, no
    /// block is allocated.
    recycled: std::sync::mpsc::Receiver<Vec<f64>>,
    /// A block could not be handed over: the thread stopped on a write error.
    stopped: bool,
    thread: Option<std::thread::JoinHandle<crate::Result<crate::output::AtomicFile>>>,
}

/// Rows per block handed to the writing thread.
const BLOCK_ROWS: usize = 512;

impl TrajectoryWriter {
    /// Opens the temporary file for `path` and writes the header of `task`'s trajectory.
    pub fn start(path: &std::path::Path, task: &Task) -> crate::Result<TrajectoryWriter> {
        let mut file = crate::output::AtomicFile::create(path)?;
        file.write(csv_header(task).as_bytes())?;
        let width = row_width(task.model.nv());
        let (sender, receiver) = std::sync::mpsc::sync_channel::<Vec<f64>>(16);
        // Bounded (so preallocated) and never full: at most 16 queued blocks, one being written
        // and one being filled exist before one comes back.
        let (give_back, recycled) = std::sync::mpsc::sync_channel::<Vec<f64>>(32);
        let thread = std::thread::spawn(move || {
            let mut text = String::new();
            for mut block in receiver {
                text.clear();
                format_rows(&block, width, &mut text);
                file.write(text.as_bytes())?;
                block.clear();
                // The writer may be gone already (finished or dropped): the block is then freed.
                let _ = give_back.send(block);
            }
            Ok(file)
        });
        Ok(TrajectoryWriter {
            width,
            block: Vec::with_capacity(BLOCK_ROWS * width),
            sender: Some(sender),
            recycled,
            stopped: false,
            thread: Some(thread),
        })
    }

    /// Queues samples `rows` of `sol`; `Break` once a write has failed (there is no point
    /// solving on: [`TrajectoryWriter::finish`] reports the error).
    pub fn push(&mut self, sol: &Solution, rows: std::ops::Range<usize>) -> std::ops::ControlFlow<()> {
        for k in rows {
            row_values(sol, k, &mut self.block);
            if self.block.len() >= BLOCK_ROWS * self.width {
                self.send();
            }
        }
        if self.stopped {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    }

    fn send(&mut self) {
        let empty = self
            .recycled
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(BLOCK_ROWS * self.width));
        let block = std::mem::replace(&mut self.block, empty);
        if let Some(sender) = &self.sender {
            // A closed channel means the thread stopped on a write error, which finish() reports.
            self.stopped |= sender.send(block).is_err();
        }
    }

    /// Writes what is queued and returns the complete file, not yet renamed into place.
    pub fn finish(mut self) -> crate::Result<crate::output::AtomicFile> {
        if !self.block.is_empty() {
            self.send();
        }
        self.sender = None;
        let thread = self.thread.take().expect("finished once");
        thread.join().expect("the CSV thread does not panic")
    }
}

impl Drop for TrajectoryWriter {
    fn drop(&mut self) {
        // Close the channel and wait, so the temporary file is gone before the caller goes on.
        self.sender = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn method_name(m: &Method) -> &'static str {
    match m {
        Method::MinNorm => "min-norm",
        Method::Damped { .. } => "damped",
        Method::Weighted => "weighted",
    }
}

/// The summary as JSON: run facts, per-joint extremes with their times, limits and margins.
pub fn summary_json(task: &Task, sol: &Solution, joints: &[JointSummary]) -> Value {
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, &b| a.max(b));
    let rows: Vec<&str> = task.rows.iter().map(|&r| crate::task::ROW_NAMES[r]).collect();
    let list: Vec<Value> = joints
        .iter()
        .zip(&task.model.dofs)
        .map(|(j, d)| {
            let lim = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
            json!({
                "name": j.name,
                "type": j.kind.urdf_name(),
                "q": j.q.json(), "qd": j.qd.json(), "qdd": j.qdd.json(), "tau": j.tau.json(),
                "limits": {"lower": lim(d.lower), "upper": lim(d.upper), "effort": d.effort, "velocity": d.velocity},
                "margins": {
                    "lower": if d.has_position_limits() { json!(j.q.min - d.lower) } else { Value::Null },
                    "upper": if d.has_position_limits() { json!(d.upper - j.q.max) } else { Value::Null },
                    "effort": d.effort.map(|e| e - j.tau.peak()),
                    "velocity": d.velocity.map(|v| v - j.qd.peak()),
                },
                "violations": j.violations,
            })
        })
        .collect();
    json!({
        "task": task.name,
        "task_file": task.file,
        "robot": task.model.name,
        "robot_file": task.robot_file.display().to_string(),
        "end_effector": task.model.frames[task.frame].name,
        "task_space": rows,
        "method": method_name(&task.method),
        "acceleration": match task.acceleration { Acceleration::Consistent => "consistent", Acceleration::Paper => "paper" },
        "feedback": task.feedback,
        "duration": task.duration,
        "rate": task.rate,
        "substeps": task.substeps,
        "samples": sol.len(),
        "max_path_error": max(&sol.position_error),
        "max_orientation_error": max(&sol.orientation_error),
        "sigma_min": {"value": sol.sigma_min, "time": sol.sigma_min_time},
        "max_damping": sol.max_damping,
        "violations": joints.iter().map(|j| j.violations.len()).sum::<usize>(),
        "joints": list,
    })
}

/// The table a person reads: angle ranges against limits (Table 2) and torque extremes against
/// effort limits (Table 3), degrees for revolute joints, each violation flagged.
pub fn table(task: &Task, sol: &Solution, joints: &[JointSummary]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} on '{}': {} samples over {} s, {} ({} accelerations), end-effector '{}'",
        task.name,
        task.model.name,
        sol.len(),
        task.duration,
        method_name(&task.method),
        match task.acceleration {
            Acceleration::Consistent => "consistent",
            Acceleration::Paper => "paper",
        },
        task.model.frames[task.frame].name
    );
    let width = task
        .model
        .dofs
        .iter()
        .map(|d| d.name.len() + 6)
        .max()
        .unwrap_or(0)
        .max(16);
    let _ = writeln!(
        s,
        "\n{:<width$} {:>10} {:>10} {:>10} {:>10}  {:>11} {:>11} {:>9}  check",
        "joint", "min", "max", "lower", "upper", "torque min", "torque max", "effort"
    );
    for (j, d) in joints.iter().zip(&task.model.dofs) {
        let (conv, unit) = if d.kind.is_rotational() {
            (180.0 / std::f64::consts::PI, "deg")
        } else {
            (1.0, "m")
        };
        let lim = |x: f64| {
            if x.is_finite() {
                format!("{:.2}", x * conv)
            } else {
                "-".into()
            }
        };
        let _ = writeln!(
            s,
            "{:<width$} {:>10.2} {:>10.2} {:>10} {:>10}  {:>11.3} {:>11.3} {:>9}  {}",
            format!("{} ({unit})", j.name),
            j.q.min * conv,
            j.q.max * conv,
            lim(d.lower),
            lim(d.upper),
            j.tau.min,
            j.tau.max,
            d.effort.map_or("-".into(), |e| format!("{e:.1}")),
            if j.violations.is_empty() {
                "ok".to_string()
            } else {
                "LIMIT".to_string()
            }
        );
    }
    for j in joints {
        for v in &j.violations {
            let _ = writeln!(s, "  ! {} {v}", j.name);
        }
    }
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, &b| a.max(b));
    let _ = writeln!(
        s,
        "\nlargest path error {:.3e} m, orientation error {:.3e} rad; smallest singular value {:.4} at t = {:.3} s",
        max(&sol.position_error),
        max(&sol.orientation_error),
        sol.sigma_min,
        sol.sigma_min_time
    );
    s
}
