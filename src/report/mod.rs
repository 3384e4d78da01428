//! Results of a solve: the trajectory CSV, the JSON summary with extremes and limit margins, and
//! the table in the style of the paper's Tables 2 and 3 (degrees for people, radians in files).

// The file writing once lived here; kept for outside code.
#[doc(hidden)]
pub use crate::util::io as output;

use std::fmt::Write;

use serde_json::{json, Value};

mod contacts;
pub mod root;
pub mod task_record;

use crate::assess::feasibility::{Judged, Verdict};
use crate::multibody::model::{Dof, JointKind};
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

/// Which limit a violation crosses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limited {
    /// The joint value above its upper position limit.
    Upper,
    /// The joint value below its lower position limit.
    Lower,
    /// The joint velocity's magnitude above the velocity limit.
    Velocity,
    /// The effort (`tau + suit`) beyond the joint's capacity on the side used (the URDF
    /// effort limit, symmetric, when the task gives no capacity).
    Effort,
}

impl Limited {
    fn name(self) -> &'static str {
        match self {
            Limited::Upper => "upper",
            Limited::Lower => "lower",
            Limited::Velocity => "velocity",
            Limited::Effort => "effort",
        }
    }
}

/// One broken limit of one joint over the run: where it was first crossed, how far and when it
/// was worst, and how long the joint stayed beyond it (crossings interpolated linearly between
/// samples).
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    pub limited: Limited,
    /// The limit (rad or m; rad/s or m/s; N m or N).
    pub limit: f64,
    /// The value at its worst (signed for the position limits and the effort, a magnitude for
    /// the velocity).
    pub worst: f64,
    pub worst_time: f64,
    /// When the limit was first crossed (s).
    pub first_time: f64,
    /// Total time beyond the limit (s).
    pub time_outside: f64,
    /// The sentence for people (degrees for rotational joints).
    pub message: String,
}

/// A limit that could not be checked, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Unchecked {
    pub limited: Limited,
    pub reason: &'static str,
}

/// One joint's extremes, limits, the violations found and the limits it has none of.
#[derive(Debug, Clone)]
pub struct JointSummary {
    pub name: String,
    pub kind: JointKind,
    pub q: Extremes,
    pub qd: Extremes,
    pub qdd: Extremes,
    pub tau: Extremes,
    /// The efforts `tau + suit` the muscles supply.
    pub effort: Extremes,
    pub violations: Vec<Violation>,
    pub unchecked: Vec<Unchecked>,
}

/// Limits are broken when exceeded by more than this (rad, m, N m or N, relative to 1).
const LIMIT_SLACK: f64 = 1e-9;

/// Extremes and limit checks of every joint.
pub fn summarise(task: &Task, sol: &Solution) -> Vec<JointSummary> {
    let (_, effort) = crate::assess::feasibility::efforts(sol, &task.suit);
    summarise_with(task, sol, &effort)
}

/// [`summarise`] with the efforts (`tau + suit`, samples x nv) given, as the verdict has them.
pub fn summarise_with(task: &Task, sol: &Solution, effort: &[f64]) -> Vec<JointSummary> {
    task.model
        .dofs
        .iter()
        .enumerate()
        .skip(task.model.base_dofs)
        .map(|(j, d)| {
            let column = |values: &[f64]| -> Vec<f64> { (0..sol.len()).map(|k| values[k * sol.nv + j]).collect() };
            let q = Extremes::of(&sol.q, sol.nv, j, &sol.time);
            let qd = Extremes::of(&sol.qd, sol.nv, j, &sol.time);
            let qdd = Extremes::of(&sol.qdd, sol.nv, j, &sol.time);
            let tau = Extremes::of(&sol.tau, sol.nv, j, &sol.time);
            let efforts = Extremes::of(effort, sol.nv, j, &sol.time);
            let mut violations = Vec::new();
            let mut unchecked = Vec::new();
            if d.has_position_limits() {
                let qs = column(&sol.q);
                violations.extend(crossing(d, Limited::Upper, d.upper, &qs, &sol.time));
                violations.extend(crossing(d, Limited::Lower, d.lower, &qs, &sol.time));
            } else {
                let reason = match d.kind {
                    JointKind::Continuous => "a continuous joint has no position limits",
                    _ => "the URDF gives no finite position limits",
                };
                unchecked.push(Unchecked {
                    limited: Limited::Upper,
                    reason,
                });
            }
            match d.velocity {
                Some(limit) => violations.extend(crossing(d, Limited::Velocity, limit, &column(&sol.qd), &sol.time)),
                None => unchecked.push(Unchecked {
                    limited: Limited::Velocity,
                    reason: "the URDF gives no velocity limit (velocity 0 or none)",
                }),
            }
            match &task.capacity.joints[j] {
                Some(_) => violations.extend(effort_crossing(
                    task,
                    j,
                    &column(effort),
                    (&column(&sol.q), &column(&sol.qd)),
                    &sol.time,
                )),
                None => unchecked.push(Unchecked {
                    limited: Limited::Effort,
                    reason: "no capacity given and the URDF gives no effort limit (effort 0 or none)",
                }),
            }
            JointSummary {
                name: d.name.clone(),
                kind: d.kind,
                q,
                qd,
                qdd,
                tau,
                effort: efforts,
                violations,
                unchecked,
            }
        })
        .collect()
}

/// A value with three significant digits and its unit (degrees for a rotational joint's angle).
fn show(kind: JointKind, limited: Limited, v: f64) -> String {
    let (v, unit) = match (limited, kind.is_rotational()) {
        (Limited::Upper | Limited::Lower, true) => (v.to_degrees(), "deg"),
        (Limited::Upper | Limited::Lower, false) => (v, "m"),
        (Limited::Velocity, true) => (v, "rad/s"),
        (Limited::Velocity, false) => (v, "m/s"),
        (Limited::Effort, true) => (v, "N m"),
        (Limited::Effort, false) => (v, "N"),
    };
    format!("{} {unit}", crate::util::fmt::significant(v))
}

/// The violation of `limit` by the samples `values` over `time`, if any: for [`Limited::Upper`]
/// the values above it, [`Limited::Lower`] below it, otherwise magnitudes above it.
fn crossing(d: &Dof, limited: Limited, limit: f64, values: &[f64], time: &[f64]) -> Option<Violation> {
    // How far each sample is beyond the limit (positive outside).
    let beyond = |v: f64| match limited {
        Limited::Upper => v - limit,
        Limited::Lower => limit - v,
        Limited::Velocity | Limited::Effort => v.abs() - limit,
    };
    let slack = match limited {
        Limited::Upper | Limited::Lower => LIMIT_SLACK,
        _ => LIMIT_SLACK * limit.abs().max(1.0),
    };
    let series: Vec<f64> = values.iter().map(|&v| beyond(v)).collect();
    let x = crate::assess::feasibility::excursion(&series, time, slack)?;
    let (worst_k, first_time, outside) = (x.worst, x.first_time, x.time_outside);
    let worst = match limited {
        Limited::Upper | Limited::Lower => values[worst_k],
        _ => values[worst_k].abs(),
    };
    let what = match limited {
        Limited::Upper => format!("above its upper limit {}", show(d.kind, limited, limit)),
        Limited::Lower => format!("below its lower limit {}", show(d.kind, limited, limit)),
        Limited::Velocity => format!("velocity beyond its limit {}", show(d.kind, limited, limit)),
        Limited::Effort => format!("effort beyond its limit {}", show(d.kind, limited, limit)),
    };
    let message = format!(
        "{what} by {} at worst ({} at t = {:.3} s); first at t = {first_time:.3} s, {:.3} s beyond it in all",
        show(d.kind, limited, beyond(values[worst_k])),
        show(d.kind, limited, worst),
        time[worst_k],
        outside
    );
    Some(Violation {
        limited,
        limit,
        worst,
        worst_time: time[worst_k],
        first_time,
        time_outside: outside,
        message,
    })
}

/// The violation of joint `j`'s capacity by its efforts `e` (at joint values and rates `q`,
/// `qd`), if any: how far each effort is beyond the bound of its side (N m or N).
fn effort_crossing(task: &Task, j: usize, e: &[f64], (q, qd): (&[f64], &[f64]), time: &[f64]) -> Option<Violation> {
    let d = &task.model.dofs[j];
    let bounds: Vec<(f64, f64)> = q
        .iter()
        .zip(qd)
        .map(|(&v, &w)| task.capacity.at_rate(j, v, w).expect("a capacity"))
        .collect();
    let series: Vec<f64> = e
        .iter()
        .zip(&bounds)
        .map(|(&v, &(lo, hi))| (v - hi).max(lo - v))
        .collect();
    let scale = bounds.iter().fold(1.0f64, |a, &(lo, hi)| a.max(lo.abs()).max(hi.abs()));
    let x = crate::assess::feasibility::excursion(&series, time, LIMIT_SLACK * scale)?;
    let k = x.worst;
    let limit = if e[k] >= 0.0 { bounds[k].1 } else { bounds[k].0 };
    let source = match task.capacity.joints[j].as_ref().map(|c| c.source) {
        Some("effort") => "effort limit",
        _ => "capacity",
    };
    let message = format!(
        "effort beyond its {source} {} by {} at worst ({} at t = {:.3} s); first at t = {:.3} s, {:.3} s beyond it in all",
        show(d.kind, Limited::Effort, limit),
        show(d.kind, Limited::Effort, series[k]),
        show(d.kind, Limited::Effort, e[k]),
        time[k],
        x.first_time,
        x.time_outside
    );
    Some(Violation {
        limited: Limited::Effort,
        limit,
        worst: e[k],
        worst_time: time[k],
        first_time: x.first_time,
        time_outside: x.time_outside,
        message,
    })
}

/// The trajectory as CSV: time, q, qd, qdd, tau per joint, achieved end-effector position, path
/// errors, then the suit's torques, the efforts, the base reaction and the named interface loads
/// (README: "trajectory.csv"). Radians, metres, seconds, N m, N.
pub fn trajectory_csv(task: &Task, sol: &Solution) -> String {
    let mut rows = RowMaker::new(task);
    let mut values = Vec::with_capacity(sol.len() * rows.width());
    for k in 0..sol.len() {
        rows.push(sol, k, &mut values);
    }
    let mut s = csv_header(task);
    format_rows(&values, rows.width(), &mut s);
    s
}

/// The header line of the trajectory CSV.
pub fn csv_header(task: &Task) -> String {
    let mut s = String::from("time");
    let joints = &task.model.dofs[task.model.joint_dofs()];
    for prefix in ["q", "qd", "qdd", "tau"] {
        for d in joints {
            let _ = write!(s, ",{prefix}.{}", d.name);
        }
    }
    if task.effectors.len() > 1 {
        for e in &task.effectors {
            let l = &e.link;
            let _ = write!(s, ",ee.{l}.x,ee.{l}.y,ee.{l}.z,path_error.{l},orientation_error.{l}");
        }
    } else {
        s.push_str(",ee.x,ee.y,ee.z,path_error,orientation_error");
    }
    for prefix in ["suit", "effort"] {
        for d in joints {
            let _ = write!(s, ",{prefix}.{}", d.name);
        }
    }
    let wrench = ["fx", "fy", "fz", "mx", "my", "mz"];
    for c in wrench {
        let _ = write!(s, ",base.{c}");
    }
    for name in &task.interfaces.names {
        for c in wrench {
            let _ = write!(s, ",load.{name}.{c}");
        }
    }
    for h in task.grasp.iter().flat_map(|g| &g.hands) {
        let name = &task.model.frames[h.frame].name;
        for c in wrench {
            let _ = write!(s, ",grip.{name}.{c}");
        }
    }
    for c in &task.contacts {
        for w in &wrench[..c.kind.rows()] {
            let _ = write!(s, ",contact.{}.{w}", c.link);
        }
    }
    if task.model.is_free() {
        for c in root::COLUMNS {
            let _ = write!(s, ",{c}");
        }
    }
    s.push('\n');
    s
}

/// The numbers of trajectory rows: the solution's own values, then what Kane's pass at the
/// sample gives besides the torques (the base reaction and the interface loads) and the suit's
/// torques with the efforts. Its scratch is allocated once, so a streamed solve stays within a
/// fixed allocation.
#[derive(Debug, Clone)]
pub struct RowMaker {
    model: crate::multibody::model::Model,
    /// The task's loads and the payload's push back on the hands.
    loads: crate::assess::grip_loads::GripLoads,
    suit: crate::human::suit::Suit,
    interfaces: crate::algorithm::interface_loads::Interfaces,
    data: crate::multibody::data::Data,
    tau: Vec<f64>,
    wrenches: Vec<crate::algorithm::interface_loads::Wrench>,
    /// The base reaction of every row made, kept for the verdict, the plots and the animation
    /// (reserved for the task's samples, so the streamed solve does not grow it).
    base: Vec<crate::algorithm::interface_loads::Wrench>,
    /// Number of end-effectors (five columns each).
    effectors: usize,
    /// Contact rows (`contact.<link>.*` columns).
    contact_rows: usize,
}

impl RowMaker {
    /// Rows of `task`'s trajectory.
    pub fn new(task: &Task) -> RowMaker {
        RowMaker {
            model: task.model.clone(),
            loads: crate::assess::grip_loads::GripLoads::of_task(task),
            suit: task.suit.clone(),
            interfaces: task.interfaces.clone(),
            data: crate::multibody::data::Data::new(&task.model),
            tau: vec![0.0; task.model.nv()],
            wrenches: vec![crate::algorithm::interface_loads::Wrench::default(); task.interfaces.len()],
            base: Vec::with_capacity(crate::solve::sample_count(task).min(1 << 22)),
            effectors: task.effectors.len(),
            contact_rows: task.contacts.iter().map(|c| c.kind.rows()).sum(),
        }
    }

    /// The base reactions of the rows made so far, in order (taken: the maker keeps none).
    pub fn take_base(&mut self) -> Vec<crate::algorithm::interface_loads::Wrench> {
        std::mem::take(&mut self.base)
    }

    /// Numbers in one row.
    pub fn width(&self) -> usize {
        let joints = self.model.joint_dofs().len();
        let root = if self.model.is_free() { root::COLUMNS.len() } else { 0 };
        6 * joints
            + 1
            + 5 * self.effectors
            + 6
            + 6 * self.interfaces.len()
            + 6 * self.loads.hands()
            + self.contact_rows
            + root
    }

    /// Appends the numbers of sample `k` of `sol` to `out` in the CSV's column order.
    pub fn push(&mut self, sol: &Solution, k: usize, out: &mut Vec<f64>) {
        let n = sol.nv;
        let nb = self.model.base_dofs;
        out.push(sol.time[k]);
        for arr in [&sol.q, &sol.qd, &sol.qdd, &sol.tau] {
            out.extend_from_slice(&arr[k * n + nb..(k + 1) * n]);
        }
        if sol.effectors.is_empty() {
            let e = sol.ee[k];
            out.extend_from_slice(&[e.x, e.y, e.z, sol.position_error[k], sol.orientation_error[k]]);
        }
        for t in &sol.effectors {
            let e = t.ee[k];
            out.extend_from_slice(&[e.x, e.y, e.z, t.position_error[k], t.orientation_error[k]]);
        }
        let (q, qd, qdd) = (
            &sol.q[k * n..(k + 1) * n],
            &sol.qd[k * n..(k + 1) * n],
            &sol.qdd[k * n..(k + 1) * n],
        );
        let start = out.len();
        out.extend((nb..n).map(|d| self.suit.torque(d, q[d], qd[d])));
        for d in nb..n {
            out.push(sol.tau[k * n + d] + out[start + d - nb]);
        }
        let grip = self.loads.grip_of(sol, k);
        let loads = self.loads.set_sample(sol, k);
        crate::algorithm::kane::inverse_dynamics(&self.model, &mut self.data, q, qd, qdd, loads, &mut self.tau);
        let base = self
            .interfaces
            .compute(&self.model, &self.data, loads, &mut self.wrenches);
        for w in std::iter::once(&base).chain(&self.wrenches) {
            out.extend_from_slice(&[w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z]);
        }
        self.base.push(base);
        for w in grip {
            out.extend_from_slice(w.as_slice());
        }
        out.extend_from_slice(&sol.contact[k * self.contact_rows..(k + 1) * self.contact_rows]);
        if self.model.is_free() {
            root::push(&self.model, &mut self.data, q, qd, qdd, out);
        }
    }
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
            crate::util::fmt::push_number(out, &mut buf, v);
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
    rows: RowMaker,
    width: usize,
    block: Vec<f64>,
    sender: Option<std::sync::mpsc::SyncSender<Vec<f64>>>,
    /// Blocks the thread has written, sent back to be filled again: after the first few, no
    /// block is allocated.
    recycled: std::sync::mpsc::Receiver<Vec<f64>>,
    /// A block could not be handed over: the thread stopped on a write error.
    stopped: bool,
    thread: Option<std::thread::JoinHandle<crate::Result<crate::util::io::AtomicFile>>>,
}

/// Rows per block handed to the writing thread.
const BLOCK_ROWS: usize = 512;

impl TrajectoryWriter {
    /// Opens the temporary file for `path` and writes the header of `task`'s trajectory.
    pub fn start(path: &std::path::Path, task: &Task) -> crate::Result<TrajectoryWriter> {
        let mut file = crate::util::io::AtomicFile::create(path)?;
        file.write(csv_header(task).as_bytes())?;
        let rows = RowMaker::new(task);
        let width = rows.width();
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
            rows,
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
            self.rows.push(sol, k, &mut self.block);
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

    /// The base reactions of the rows pushed so far ([`RowMaker::take_base`]), so that the
    /// verdict, the plots and the animation need no Kane pass of their own.
    pub fn take_base(&mut self) -> Vec<crate::algorithm::interface_loads::Wrench> {
        self.rows.take_base()
    }

    /// Writes what is queued and returns the complete file, not yet renamed into place.
    pub fn finish(mut self) -> crate::Result<crate::util::io::AtomicFile> {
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

/// Below the table: one line per violation, and the joints that have no effort or velocity
/// limit (nothing checked there), with the reason.
fn limit_notes(joints: &[JointSummary], s: &mut String) {
    for j in joints {
        for v in &j.violations {
            let _ = writeln!(s, "  ! {} {}", j.name, v.message);
        }
    }
    for limited in [Limited::Effort, Limited::Velocity] {
        let without: Vec<&str> = joints
            .iter()
            .filter(|j| j.unchecked.iter().any(|u| u.limited == limited))
            .map(|j| j.name.as_str())
            .collect();
        if let (Some(first), false) = (
            joints.iter().find(|j| without.contains(&j.name.as_str())),
            without.is_empty(),
        ) {
            let reason = first
                .unchecked
                .iter()
                .find(|u| u.limited == limited)
                .map_or("", |u| u.reason);
            let _ = writeln!(
                s,
                "  no {} limit, not checked: {}: {reason}",
                limited.name(),
                without.join(", ")
            );
        }
    }
}

/// The robot file's warnings (non-physical inertia, limits that look like degrees, ...) as JSON
/// objects: kind, element, name, line and message.
pub fn model_warnings_json(model: &crate::multibody::model::Model) -> Value {
    model
        .warnings
        .iter()
        .map(|w| json!({"kind": w.kind.name(), "element": w.element, "name": w.name, "line": w.line, "message": w.message}))
        .collect()
}

/// How the solve integrated: the step control's tolerance (null with a fixed `substeps`), the
/// steps taken between samples and the most between two samples.
fn integration_json(task: &Task, sol: &Solution) -> Value {
    json!({
        "step_tolerance": task.step_tolerance,
        "steps": sol.steps,
        "most_substeps": sol.most_substeps,
    })
}

/// The payloads the task set on top of the robot file (its `payload` key), as JSON objects:
/// link, the link it is fixed to (`null` when it replaced a link's inertial), mass (kg), centre
/// of mass (m) and inertia about it (kg m^2) in the link frame, box sides (m, `null` without a
/// box) and the mass it replaced (kg).
pub fn payloads_json(model: &crate::multibody::model::Model) -> Value {
    model
        .payloads
        .iter()
        .map(|p| {
            let (c, t) = (p.inertia.com, p.inertia.tensor);
            json!({
                "link": p.link, "attached_to": p.attached_to, "mass": p.inertia.mass, "com": [c.x, c.y, c.z],
                "inertia": {"ixx": t[(0, 0)], "iyy": t[(1, 1)], "izz": t[(2, 2)], "ixy": t[(0, 1)], "ixz": t[(0, 2)], "iyz": t[(1, 2)]},
                "box": p.size, "replaced_mass": p.replaced_mass(),
            })
        })
        .collect()
}

/// One line per task payload for the table: `payload 'payload': 300 kg, box 1 x 0.8 x 0.9 m,
/// in place of the robot file's 1201.4 kg`.
fn payload_lines(model: &crate::multibody::model::Model, s: &mut String) {
    for p in &model.payloads {
        let shape = match p.size {
            Some([a, b, c]) => format!("box {a} x {b} x {c} m"),
            None => {
                let t = p.inertia.tensor;
                format!("inertia diag {:.4} {:.4} {:.4} kg m^2", t[(0, 0)], t[(1, 1)], t[(2, 2)])
            }
        };
        let how = match (&p.attached_to, p.replaced_mass()) {
            (Some(parent), _) => format!("a new link fixed to '{parent}'"),
            (None, Some(m)) => format!("in place of the robot file's {m} kg"),
            (None, None) => String::new(),
        };
        let _ = writeln!(s, "payload '{}' (task): {} kg, {shape}, {how}", p.link, p.inertia.mass);
    }
}

fn method_name(m: &Method) -> &'static str {
    match m {
        Method::MinNorm => "min-norm",
        Method::Damped { .. } => "damped",
        Method::Weighted => "weighted",
        Method::LeastEffort { .. } => "least-effort",
    }
}

/// The summary as JSON: run facts, the verdict, per-joint extremes with their times, limits and
/// margins. Computes the verdict (with a Kane pass per sample for the base reaction); a caller
/// that has it uses [`summary_json_with`].
pub fn summary_json(task: &Task, sol: &Solution, joints: &[JointSummary]) -> Value {
    let assessment = crate::assess::feasibility::assess_task(task, sol, None);
    summary_json_with(task, sol, joints, &assessment.verdict)
}

/// [`summary_json`] with the verdict given.
pub fn summary_json_with(task: &Task, sol: &Solution, joints: &[JointSummary], verdict: &Verdict) -> Value {
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, &b| a.max(b));
    let rows: Vec<&str> = task.rows.iter().map(|&r| crate::task::ROW_NAMES[r]).collect();
    let list: Vec<Value> = joints
        .iter()
        .zip(&task.model.dofs[task.model.joint_dofs()])
        .enumerate()
        .map(|(i, (j, d))| {
            let i = i + task.model.base_dofs;
            let lim = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
            let violations: Vec<Value> = j
                .violations
                .iter()
                .map(|v| {
                    json!({
                        "limit": v.limited.name(), "limit_value": v.limit, "worst": v.worst,
                        "worst_time": v.worst_time, "first_time": v.first_time,
                        "time_outside": v.time_outside, "message": v.message,
                    })
                })
                .collect();
            let unchecked: Vec<Value> = j
                .unchecked
                .iter()
                .map(|u| json!({"limit": u.limited.name(), "check": "no limit", "reason": u.reason}))
                .collect();
            let (q, qd, qdd, tau) = if d.kind.is_rotational() {
                ("rad", "rad/s", "rad/s^2", "N m")
            } else {
                ("m", "m/s", "m/s^2", "N")
            };
            json!({
                "name": j.name,
                "type": j.kind.urdf_name(),
                "units": {"q": q, "qd": qd, "qdd": qdd, "tau": tau, "effort": tau, "time": "s"},
                "q": j.q.json(), "qd": j.qd.json(), "qdd": j.qdd.json(), "tau": j.tau.json(),
                "effort": j.effort.json(),
                "limits": {"lower": lim(d.lower), "upper": lim(d.upper), "effort": d.effort, "velocity": d.velocity},
                "capacity": capacity_json(task, i),
                "margins": {
                    "lower": if d.has_position_limits() { json!(j.q.min - d.lower) } else { Value::Null },
                    "upper": if d.has_position_limits() { json!(d.upper - j.q.max) } else { Value::Null },
                    "effort": effort_distance(task, sol, i),
                    "velocity": d.velocity.map(|v| v - j.qd.peak()),
                },
                "violations": violations,
                "unchecked": unchecked,
            })
        })
        .collect();
    let mut summary = json!({
        "task": task.name,
        "task_file": task.file,
        "robot": task.model.name,
        "robot_file": task.robot_file.display().to_string(),
        "payloads": payloads_json(&task.model),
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
        "feasible": verdict.feasible,
        "verdict": verdict.status.key(),
        "limiting": limiting_json(task, verdict),
        "joint_margins": joint_margins_json(task, verdict),
        "base": base_json(task, verdict),
        "end_effectors": effectors_json(task, sol),
        "joints": list,
        "robot_warnings": model_warnings_json(&task.model),
        "task_warnings": task.warnings,
        "units": {
            "duration": "s", "rate": "1/s", "feedback": "1/s", "max_path_error": "m",
            "max_orientation_error": "rad", "sigma_min": "m/rad (position rows) or 1 (rotation rows), per unit joint rate",
            "sigma_min_time": "s", "max_damping": "same as sigma_min, squared",
            "joints": "per joint, in joints[].units",
            "limiting": "each item's unit in limiting[].unit", "joint_margins": "each margin's unit beside it",
            "base": "in base.units",
        },
    });
    // Beyond the macro's recursion limit in place: the map keeps its keys sorted anyway.
    summary["integration"] = integration_json(task, sol);
    summary["grip"] = grip_json(task, sol);
    summary["free_base"] = root::drift_json(&task.model, sol);
    summary["headline"] = json!(verdict.headline());
    summary["unjudged"] = unjudged_json(verdict);
    summary["waived"] = waived_json(verdict);
    summary["clearance"] = crate::report::clearance_json(verdict);
    summary["units"]["grip"] = json!("in grip.units");
    summary["units"]["clearance"] = json!("m");
    summary
}

/// One hand's wrench on a grasped payload over the run: the largest force and moment
/// magnitudes with the first time each is reached, and the mean force vector (world axes).
#[derive(Debug, Clone, PartialEq)]
pub struct GripPeaks {
    /// The hand's frame name.
    pub hand: String,
    /// Largest |f| (N) and its time (s).
    pub force: (f64, f64),
    /// Largest |m| (N m, about the hand frame's origin) and its time (s).
    pub moment: (f64, f64),
    /// The force averaged over the samples (N, world axes).
    pub mean_force: [f64; 3],
}

/// Each grasping hand's [`GripPeaks`], from the wrenches the solve stored in `sol.grip` (the
/// trajectory's `grip.<hand>.*` columns); empty for a task without a grasp.
pub fn grip_peaks(task: &Task, sol: &Solution) -> Vec<GripPeaks> {
    let Some(g) = &task.grasp else {
        return Vec::new();
    };
    let k = g.hands.len();
    let samples = sol.grip.len() / k.max(1);
    let mut out = Vec::with_capacity(k);
    for (i, h) in g.hands.iter().enumerate() {
        let mut p = GripPeaks {
            hand: task.model.frames[h.frame].name.clone(),
            force: (0.0, sol.time.first().copied().unwrap_or(0.0)),
            moment: (0.0, sol.time.first().copied().unwrap_or(0.0)),
            mean_force: [0.0; 3],
        };
        for s in 0..samples {
            let w = &sol.grip[s * k + i];
            let (f, m) = (w.fixed_rows::<3>(0).norm(), w.fixed_rows::<3>(3).norm());
            if f > p.force.0 {
                p.force = (f, sol.time[s]);
            }
            if m > p.moment.0 {
                p.moment = (m, sol.time[s]);
            }
            for (c, sum) in p.mean_force.iter_mut().enumerate() {
                *sum += w[c];
            }
        }
        let n = samples.max(1) as f64;
        p.mean_force.iter_mut().for_each(|c| *c /= n);
        out.push(p);
    }
    out
}

/// The `grip` entry of the summary: per hand the peak force and moment magnitudes with their
/// times and the mean force vector, with the units; `null` for a task without a grasp.
fn grip_json(task: &Task, sol: &Solution) -> Value {
    if task.grasp.is_none() {
        return Value::Null;
    }
    let hands: Vec<Value> = grip_peaks(task, sol)
        .iter()
        .map(|p| {
            json!({
                "hand": p.hand,
                "peak_force": {"value": p.force.0, "time": p.force.1},
                "peak_moment": {"value": p.moment.0, "time": p.moment.1},
                "mean_force": p.mean_force,
            })
        })
        .collect();
    json!({
        "hands": hands,
        "wrench": "each hand's wrench on the payload: world axes, moment about the hand frame's origin",
        "units": {"peak_force": "N", "peak_moment": "N m", "mean_force": "N", "time": "s"},
    })
}

/// One line per grasping hand for the table: `grip 'left_hand': peak force 40.1 N at t = 1.250
/// s, peak moment 2.31 N m at t = 0.500 s, mean force [0.12, 0.00, 29.43] N`.
fn grip_lines(task: &Task, sol: &Solution, s: &mut String) {
    for p in grip_peaks(task, sol) {
        let [x, y, z] = p.mean_force;
        let _ = writeln!(
            s,
            "grip '{}': peak force {:.4} N at t = {:.3} s, peak moment {:.4} N m at t = {:.3} s, mean force [{x:.4}, {y:.4}, {z:.4}] N",
            p.hand, p.force.0, p.force.1, p.moment.0, p.moment.1
        );
    }
}

/// The units of joint `d`'s values, rates and torques: (`rad`, `rad/s`, `N m`) or (`m`, `m/s`, `N`).
fn units_of(task: &Task, d: usize) -> (&'static str, &'static str, &'static str) {
    if task.model.dofs[d].kind.is_rotational() {
        ("rad", "rad/s", "N m")
    } else {
        ("m", "m/s", "N")
    }
}

/// Joint `d`'s capacity as JSON: `{lower, upper, source, unit}` (numbers, or `{angle, value}`
/// tables), null without one.
fn capacity_json(task: &Task, d: usize) -> Value {
    let Some(c) = &task.capacity.joints[d] else {
        return Value::Null;
    };
    let bound = |b: &crate::human::capacity::Bound| match b {
        crate::human::capacity::Bound::Constant(v) => json!(v),
        crate::human::capacity::Bound::Table { angle, value } => json!({"angle": angle, "value": value}),
        crate::human::capacity::Bound::Curve(c) => json!({
            "model": "anderson-2007", "peak": c.peak, "c2": c.c2, "c3": c.c3, "c4": c.c4, "c5": c.c5,
            "sign": c.sign, "offset": c.offset,
        }),
    };
    json!({"lower": bound(&c.lower), "upper": bound(&c.upper), "source": c.source, "unit": units_of(task, d).2})
}

/// The smallest distance of joint `d`'s effort to its capacity over the run, on the side used
/// (N m or N; negative: beyond), null without a capacity.
fn effort_distance(task: &Task, sol: &Solution, d: usize) -> Value {
    task.capacity.joints[d].as_ref().map_or(Value::Null, |_| {
        let n = sol.nv;
        let m = (0..sol.len())
            .map(|k| {
                let e = sol.tau[k * n + d] + task.suit.torque(d, sol.q[k * n + d], sol.qd[k * n + d]);
                let (lo, hi) = task
                    .capacity
                    .at_rate(d, sol.q[k * n + d], sol.qd[k * n + d])
                    .expect("a capacity");
                (hi - e).min(e - lo)
            })
            .fold(f64::INFINITY, f64::min);
        json!(m)
    })
}

/// The payload's clearance from the body: whether it was judged (and why not), the smallest
/// signed distance (m, negative: penetration) with its segment, payload and time, the links left
/// out and those whose shape is the box of their inertia; `null` without a payload.
pub fn clearance_json(verdict: &Verdict) -> Value {
    let Some(c) = &verdict.clearance else {
        return Value::Null;
    };
    let closest = c.closest.as_ref();
    json!({
        "judged": c.not_judged.is_none() && !c.waived,
        "waived": c.waived,
        "reason": c.not_judged,
        "min_m": closest.map(|x| x.distance),
        "segment": closest.map(|x| x.segment.clone()),
        "payload": closest.map(|x| x.payload.clone()),
        "time": closest.map(|x| x.time),
        "excluded": c.excluded,
        "estimated": c.estimated,
        "skipped": c.skipped,
    })
}

/// What the verdict could not judge: per joint and item (`effort`, `angle`), the reason.
fn unjudged_json(verdict: &Verdict) -> Value {
    verdict
        .unjudged
        .iter()
        .map(|u| json!({"joint": u.joint, "item": u.what.name(), "reason": u.reason}))
        .collect()
}

/// What the crew or task file waived: per joint and item, the reason given.
fn waived_json(verdict: &Verdict) -> Value {
    verdict
        .waived
        .iter()
        .map(|w| json!({"joint": w.joint, "item": w.what.name(), "reason": w.reason}))
        .collect()
}

/// The verdict's failing items with their units.
fn limiting_json(task: &Task, verdict: &Verdict) -> Value {
    verdict
        .limiting
        .iter()
        .map(|l| {
            let dof = task.model.dof(&l.item);
            let unit = match (l.quantity, dof) {
                ("angle", Some(d)) => units_of(task, d).0,
                ("velocity", Some(d)) => units_of(task, d).1,
                ("clearance", _) => "m",
                _ => "%",
            };
            let kind = match (l.quantity, dof) {
                ("clearance", _) => "segment",
                (_, Some(_)) => "joint",
                _ => "interface",
            };
            json!({
                "item": l.item, "kind": kind,
                "quantity": l.quantity, "margin": l.margin, "unit": unit,
                "first_time": l.first_time, "duration": l.duration, "time_unit": "s", "message": l.message,
            })
        })
        .collect()
}

/// Per joint: the effort margin (% of the capacity on the side used, with the effort and the
/// capacity at the worst instant), the angle margin to the nearer limit and the velocity
/// margin, each at its worst instant; null where the joint has no such limit.
fn joint_margins_json(task: &Task, verdict: &Verdict) -> Value {
    verdict
        .joints
        .iter()
        .enumerate()
        .map(|(d, m)| {
            let (q, qd, tau) = units_of(task, d);
            let effort = m.effort_pct.map(|p| {
                json!({"margin": p, "unit": "%", "effort": m.effort_worst, "capacity": m.capacity_worst,
                       "torque_unit": tau, "time": m.effort_time, "source": m.capacity_source})
            });
            let angle = m.angle.map(|a| json!({"margin": a, "unit": q, "time": m.angle_time}));
            let velocity = m
                .velocity
                .map(|v| json!({"margin": v, "unit": qd, "time": m.velocity_time}));
            json!({"joint": m.name, "effort": effort, "angle": angle, "velocity": velocity})
        })
        .collect()
}

/// The base reaction's peaks, limits and margins.
fn base_json(task: &Task, verdict: &Verdict) -> Value {
    let Some(b) = &verdict.base else {
        return Value::Null;
    };
    json!({
        "force": {"peak": b.force, "time": b.force_time, "limit": task.capacity.base_force, "margin": b.force_pct},
        "moment": {"peak": b.moment, "time": b.moment_time, "limit": task.capacity.base_moment, "margin": b.moment_pct},
        "units": {"force": "N", "moment": "N m (about the root link's origin)", "time": "s", "margin": "%"},
    })
}

/// With several end-effectors, each one's rows and largest errors (and whether the
/// `max_path_error` stop applied to it), with `redundancy.tasks`; `null` with one.
fn effectors_json(task: &Task, sol: &Solution) -> Value {
    if sol.effectors.is_empty() {
        return Value::Null;
    }
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, &b| a.max(b));
    let ordered = task.tasks == crate::task::Tasks::Ordered;
    let list: Vec<Value> = sol
        .effectors
        .iter()
        .zip(&task.effectors)
        .enumerate()
        .map(|(k, (t, e))| {
            json!({
                "link": t.link,
                "task_space": e.rows.iter().map(|&r| crate::task::ROW_NAMES[r]).collect::<Vec<_>>(),
                "weight": e.weight,
                "priority": if ordered { json!(k + 1) } else { Value::Null },
                "max_path_error": max(&t.position_error),
                "max_orientation_error": max(&t.orientation_error),
                "stops_at_max_path_error": !ordered || k == 0,
            })
        })
        .collect();
    json!({"tasks": if ordered { "ordered" } else { "stacked" }, "list": list})
}

/// `end-effector 'hand'`, or `end-effectors 'a', 'b' (stacked)`.
fn effector_words(task: &Task) -> String {
    if task.effectors.len() < 2 {
        return format!("end-effector '{}'", task.model.frames[task.frame].name);
    }
    let names: Vec<String> = task.effectors.iter().map(|e| format!("'{}'", e.link)).collect();
    let how = match task.tasks {
        crate::task::Tasks::Stacked => "stacked",
        crate::task::Tasks::Ordered => "ordered, first first",
    };
    format!("end-effectors {} ({how})", names.join(", "))
}

/// The table a person reads: the verdict on its first line, angle ranges against limits (Table
/// 2), torques and efforts against the capacities (Table 3), each joint's margins, and the base
/// reaction; degrees for revolute joints. Computes the verdict; a caller that has it uses
/// [`table_with`].
pub fn table(task: &Task, sol: &Solution, joints: &[JointSummary]) -> String {
    let assessment = crate::assess::feasibility::assess_task(task, sol, None);
    table_with(task, sol, joints, &assessment.verdict)
}

/// [`table`] with the verdict given.
pub fn table_with(task: &Task, sol: &Solution, joints: &[JointSummary], verdict: &Verdict) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", verdict.headline());
    let _ = writeln!(
        s,
        "{} on '{}': {} samples over {} s, {} ({} accelerations), {}",
        task.name,
        task.model.name,
        sol.len(),
        task.duration,
        method_name(&task.method),
        match task.acceleration {
            Acceleration::Consistent => "consistent",
            Acceleration::Paper => "paper",
        },
        effector_words(task)
    );
    payload_lines(&task.model, &mut s);
    let width = task
        .model
        .dofs
        .iter()
        .map(|d| d.name.len() + 6)
        .max()
        .unwrap_or(0)
        .max(16);
    ranges_table(task, joints, width, &mut s);
    limit_notes(joints, &mut s);
    margins_block(task, verdict, width, &mut s);
    base_line(task, verdict, &mut s);
    s.push_str(&root::drift_lines(&task.model, sol));
    if let Some(c) = &verdict.clearance {
        let _ = writeln!(s, "{}", c.line());
    }
    grip_lines(task, sol, &mut s);
    contacts::lines(task, sol, &mut s);
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, &b| a.max(b));
    let _ = writeln!(
        s,
        "\nlargest path error {:.3e} m, orientation error {:.3e} rad; smallest singular value {:.4} at t = {:.3} s",
        max(&sol.position_error),
        max(&sol.orientation_error),
        sol.sigma_min,
        sol.sigma_min_time
    );
    for (k, t) in sol.effectors.iter().enumerate() {
        let lower = task.tasks == crate::task::Tasks::Ordered && k > 0;
        let _ = writeln!(
            s,
            "  {:<20} path error {:.3e} m, orientation error {:.3e} rad{}",
            format!("'{}'", t.link),
            max(&t.position_error),
            max(&t.orientation_error),
            if lower {
                format!(" (priority {}: what the tasks above leave)", k + 1)
            } else {
                String::new()
            }
        );
    }
    s
}

/// Degrees (and `deg`) for a rotational joint, metres otherwise.
fn angle_scale(d: &Dof) -> (f64, &'static str) {
    if d.kind.is_rotational() {
        (180.0 / std::f64::consts::PI, "deg")
    } else {
        (1.0, "m")
    }
}

/// The capacity cell: `lower / upper`, `+-effort URDF` for the symmetric fallback, `by angle`
/// for a table, `no limit`.
fn capacity_cell(task: &Task, d: usize) -> String {
    use crate::human::capacity::Bound;
    match &task.capacity.joints[d] {
        None => "no limit".into(),
        Some(c) => match (&c.lower, &c.upper) {
            (Bound::Constant(l), Bound::Constant(u)) if c.source == "effort" => format!("{l:.1} / {u:.1} URDF"),
            (Bound::Constant(l), Bound::Constant(u)) => format!("{l:.1} / {u:.1}"),
            (Bound::Curve(l), Bound::Curve(u)) => format!("{:.1} / {:.1} peak, by angle and rate", l.peak, u.peak),
            _ => "by angle".into(),
        },
    }
}

/// The joints' angle ranges against their limits and their torques (and efforts, when the suit
/// adds anything) against their capacities.
fn ranges_table(task: &Task, joints: &[JointSummary], width: usize, s: &mut String) {
    let suit = !task.suit.is_empty();
    let efforts = if suit {
        format!(" {:>11} {:>11}", "effort min", "effort max")
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "\n{:<width$} {:>10} {:>10} {:>10} {:>10}  {:>11} {:>11}{efforts}  capacity",
        "joint", "min", "max", "lower", "upper", "torque min", "torque max"
    );
    for (i, (j, d)) in joints.iter().zip(&task.model.dofs[task.model.joint_dofs()]).enumerate() {
        let i = i + task.model.base_dofs;
        let (conv, unit) = angle_scale(d);
        let lim = |x: f64| {
            if x.is_finite() {
                format!("{:.2}", x * conv)
            } else {
                "-".into()
            }
        };
        let efforts = if suit {
            format!(" {:>11.3} {:>11.3}", j.effort.min, j.effort.max)
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "{:<width$} {:>10.2} {:>10.2} {:>10} {:>10}  {:>11.3} {:>11.3}{efforts}  {}",
            format!("{} ({unit})", j.name),
            j.q.min * conv,
            j.q.max * conv,
            lim(d.lower),
            lim(d.upper),
            j.tau.min,
            j.tau.max,
            capacity_cell(task, i)
        );
    }
}

/// Each joint's margins at its worst instant: effort in % of the capacity on the side used
/// (with that effort and capacity), the angle to the nearer limit, the velocity; `no limit`
/// where the joint has none, `LIMIT` at the end of a row with a failing item.
fn margins_block(task: &Task, verdict: &Verdict, width: usize, s: &mut String) {
    let _ = writeln!(
        s,
        "\nmargins at the worst instant (negative: beyond; margin = 100 % less the effort's share of the capacity on the side used)\n{:<width$} {:>10} {:>10} {:>11} {:>8}  {:>12} {:>8}  {:>14}",
        "joint", "margin", "effort", "capacity", "at t (s)", "angle margin", "at t (s)", "speed margin"
    );
    for (m, d) in verdict.joints.iter().zip(&task.model.dofs[task.model.joint_dofs()]) {
        let torque = if d.kind.is_rotational() { "N m" } else { "N" };
        let (conv, unit) = angle_scale(d);
        let effort = match m.effort_pct {
            Some(p) => format!(
                "{:>8.1} % {:>10} {:>11} {:>8.2}",
                p,
                format!("{:.2}", m.effort_worst),
                format!("{:.1} {torque}", m.capacity_worst),
                m.effort_time
            ),
            None => format!(
                "{:>10} {:>10} {:>11} {:>8}",
                unjudged_cell(verdict, &m.name, Judged::Effort),
                "",
                "",
                ""
            ),
        };
        let angle = match m.angle {
            Some(a) => format!(
                "{:>12} {:>8.2}",
                format!("{} {unit}", crate::util::fmt::significant(a * conv)),
                m.angle_time
            ),
            None => format!("{:>12} {:>8}", unjudged_cell(verdict, &m.name, Judged::Angle), ""),
        };
        let velocity = match m.velocity {
            Some(v) => format!("{} {unit}/s", crate::util::fmt::significant(v * conv)),
            None => "no limit".into(),
        };
        let flag = if verdict.limiting.iter().any(|l| l.item == m.name) {
            "  LIMIT"
        } else {
            ""
        };
        let _ = writeln!(s, "{:<width$} {effort}  {angle}  {velocity:>14}{flag}", m.name);
    }
}

/// `waived` or `NOT JUDGED` for a joint's item without a limit.
fn unjudged_cell(verdict: &Verdict, joint: &str, what: Judged) -> &'static str {
    if verdict.waived.iter().any(|w| w.joint == joint && w.what == what) {
        "waived"
    } else {
        "NOT JUDGED"
    }
}

/// The base reaction's peaks (and margins against the foot restraint's limits, when given).
fn base_line(task: &Task, verdict: &Verdict, s: &mut String) {
    // A free base has no weld to the world: its contacts' lines give the loads instead.
    if task.model.is_free() {
        return;
    }
    let Some(b) = &verdict.base else { return };
    let margin = |pct: Option<f64>, limit: Option<f64>, unit: &str| match (pct, limit) {
        (Some(p), Some(l)) => format!(" (limit {l} {unit}, margin {p:.1} %)"),
        _ => " (no limit)".into(),
    };
    let _ = writeln!(
        s,
        "base reaction (world on '{}'): peak force {:.3} N at t = {:.2} s{}, peak moment {:.3} N m at t = {:.2} s{}",
        task.model.root,
        b.force,
        b.force_time,
        margin(b.force_pct, task.capacity.base_force, "N"),
        b.moment,
        b.moment_time,
        margin(b.moment_pct, task.capacity.base_moment, "N m"),
    );
}

#[cfg(test)]
mod tests {
    use crate::util::fmt::significant;

    #[test]
    fn small_amounts_keep_their_size() {
        // A violation of a thousandth of a degree must not print as 0.00.
        assert_eq!(significant(0.000_431), "4.31e-4");
        assert_eq!(significant(0.00431), "0.00431");
        assert_eq!(significant(0.643), "0.643");
        assert_eq!(significant(130.64), "130.64");
        assert_eq!(significant(0.0), "0.00");
        assert_eq!(significant(-2.5), "-2.50");
    }
}
