//! One task and what a sweep of it reads once: the task text and its document, the robot, the
//! crew and suit files (put in the document in place of their names) and the samples files of
//! its paths (kept parsed), so no variant reads a file. Each variant is the document with its keys set, built
//! through [`task::from_value`] against the loaded robot, solved as `solve` solves it, and
//! judged by the feasibility verdict ([`feasibility::assess`]).

use std::path::{Path, PathBuf};

use serde_yaml::Value;

use std::sync::Arc;

use super::keys::{self, Class, Key};
use super::range::Grid;
use super::reuse::{Buffers, Motion};
use crate::algorithm::interface_loads::Wrench;
use crate::assess::feasibility::{self, Verdict};
use crate::error::{Error, Result};
use crate::multibody::model::Model;
use crate::solve::Solution;
use crate::task::{self, Task};
use crate::units::{dim_of_key, Dim};

/// A task file ready to be swept.
#[derive(Debug, Clone)]
pub struct Study {
    /// The task file as named, for messages.
    pub file: String,
    /// Its text, for the sweep's hash.
    pub text: String,
    /// Its folder, where its relative paths start.
    pub dir: PathBuf,
    /// The robot, read once.
    pub model: Model,
    /// The robot file's text, for the sweep's hash (empty when it cannot be read again).
    pub robot_text: String,
    /// The task as given (checked: it builds).
    pub task: Task,
    /// The task document, crew and suit files in place of their names.
    pub(super) doc: Value,
    /// The document with the files in place, as YAML, for the sweep's hash.
    pub doc_text: String,
    /// The task's original document, for the keys' checks (a key into a file is named so).
    pub(super) original: Value,
    /// The samples files the task's paths name, read once for every variant.
    pub(super) samples: task::SampleFiles,
    /// The warnings of the document as it is, built as the variants are (their texts name keys,
    /// not lines): a variant's warning among them is not its own.
    pub(super) base_warnings: Vec<String>,
    /// Whether variants reuse the motion of others that share their motion keys (on unless
    /// set off: `evasolve sweep --no-reuse`, and the tests' reference of full solves).
    pub reuse: bool,
}

/// What one variant gave: its numbers, or the one line of its error.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// `status == Status::Feasible`.
    pub feasible: bool,
    /// Which of the three verdicts.
    pub status: feasibility::Status,
    /// What could not be judged, `joint item` (`hip effort`, `ankle_inversion angle`).
    pub unjudged: Vec<String>,
    /// The failing items, `joint quantity` (`knee effort`, `base force`), worst first.
    pub limiting: Vec<String>,
    /// The item with the smallest margin, feasible or not (`knee effort`).
    pub tightest: Option<String>,
    /// The smallest margin over every item checked, in % ([`margin_pct`]).
    pub min_margin_pct: Option<f64>,
    /// Per joint: the largest |tau| over time (N m or N).
    pub peak_tau: Vec<f64>,
    /// Per joint: the largest |tau + suit| over time.
    pub peak_effort: Vec<f64>,
    /// Per joint: the capacity's magnitude on the side and at the angle of the peak effort.
    pub peak_capacity: Vec<Option<f64>>,
    /// Per joint: the effort margin (%) at its worst instant.
    pub effort_margin_pct: Vec<Option<f64>>,
    /// The largest position error over the run (m).
    pub max_path_error: f64,
    /// The smallest clearance between the payload and the body (m, negative: penetration)
    /// and the segment, when judged ([`crate::assess::clearance`]).
    pub clearance: Option<(f64, String)>,
}

/// One row of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub variant: usize,
    pub values: Vec<f64>,
    pub outcome: std::result::Result<Metrics, String>,
    /// The warnings of the variant's task that the task as written does not give (not in
    /// `sweep.csv`: `sweep.json` holds them grouped, see [`super::warnings`]).
    pub warnings: Vec<String>,
}

/// A thread's own copy of the document, the motion it solved or was given last (see
/// [`Study::evaluate`]) and the buffers of reused variants.
#[derive(Debug, Clone)]
pub struct Scratch {
    doc: Value,
    motion: Option<Arc<Motion>>,
    buffers: Buffers,
}

impl Scratch {
    /// The motion this scratch holds, for other threads' scratch ([`Study::scratch_with`]).
    pub fn motion(&self) -> Option<Arc<Motion>> {
        self.motion.clone()
    }
}

impl Study {
    /// Reads the task file at `path` and its robot (and crew and suit files) once, and checks
    /// that the task builds as it is.
    pub fn load(path: &Path) -> Result<Study> {
        let task = task::load(path)?;
        let (file, text) = crate::util::io::read_text(path)?;
        if task.optimize.is_some() {
            // Each variant would be solved without the optimisation: an envelope of another
            // motion than `evasolve solve` gives. Refused until sweeps take it.
            return Err(Error::input(
                &file,
                text.lines()
                    .position(|l| l.starts_with("optimize:"))
                    .map_or_else(|| "key 'optimize'".to_string(), |k| format!("line {}, key 'optimize'", k + 1)),
                "sweeps and --find do not take `optimize` yet (each variant would be solved without it): remove it to sweep the task's own method",
            ));
        }
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let original: Value = serde_yaml::from_str(&text)
            .map_err(|e| Error::input(&file, "", format!("cannot be read as YAML ({e})")))?;
        let doc = inline_files(&original, &dir)?;
        let doc_text = serde_yaml::to_string(&doc).unwrap_or_default();
        let robot_text = std::fs::read_to_string(&task.robot_file).unwrap_or_default();
        let samples = task::SampleFiles::of_document(&doc, &dir);
        let base_warnings = task::from_value_with(&doc, &file, &dir, Some(&task.model), &samples)?.warnings;
        Ok(Study {
            file,
            text,
            dir,
            model: task.model.clone(),
            robot_text,
            task,
            doc,
            doc_text,
            original,
            samples,
            base_warnings,
            reuse: true,
        })
    }

    /// Checks the key `name` against the task.
    pub fn key(&self, name: &str) -> Result<Key> {
        keys::resolve(&self.original, name, &self.file)?;
        keys::resolve(&self.doc, name, &self.file)
    }

    /// The keys of `grid`, checked.
    pub fn keys(&self, grid: &Grid) -> Result<Vec<Key>> {
        grid.axes.iter().map(|a| self.key(&a.key)).collect()
    }

    /// The unit kind of `key`'s values: as the range was written (`given`), else as the task
    /// writes the key, else by the key's name (`period` a time, `initial.<joint>` the joint's).
    pub fn dim_of(&self, key: &Key, given: Dim) -> Dim {
        if given != Dim::Plain {
            return given;
        }
        if key.dim != Dim::Plain {
            return key.dim;
        }
        let parts: Vec<&str> = key.name.split('.').collect();
        if let ["initial", joint] = parts.as_slice() {
            if let Some(d) = self.model.dof(joint) {
                return if self.model.dofs[d].kind.is_rotational() {
                    Dim::Angle
                } else {
                    Dim::Length
                };
            }
        }
        parts
            .iter()
            .rev()
            .find(|p| p.parse::<usize>().is_err())
            .and_then(|p| dim_of_key(p))
            .unwrap_or(Dim::Plain)
    }

    /// The joints' names, in the model's order.
    pub fn joints(&self) -> Vec<String> {
        self.model.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// A scratch for one thread.
    pub fn scratch(&self) -> Scratch {
        self.scratch_with(None)
    }

    /// A scratch for one thread that starts with `motion` (another scratch's, [`Scratch::motion`]).
    pub fn scratch_with(&self, motion: Option<Arc<Motion>>) -> Scratch {
        Scratch {
            doc: self.doc.clone(),
            motion,
            buffers: Buffers::default(),
        }
    }

    /// What `key` can change in this task ([`Key::classify`]); every key changes the motion
    /// when reuse is off ([`Study::reuse`]).
    pub fn class(&self, key: &Key) -> Class {
        if self.reuse {
            key.classify(&self.task).0
        } else {
            Class::Motion
        }
    }

    /// The bits of the values of `keys` that change the motion: variants with the same
    /// signature share their motion.
    pub fn signature(&self, keys: &[Key], values: &[f64]) -> Vec<u64> {
        keys.iter()
            .zip(values)
            .filter(|(k, _)| self.class(k) == Class::Motion)
            .map(|(_, v)| v.to_bits())
            .collect()
    }

    /// The task with `keys` set to `values`, built as a task file with those values would be.
    pub fn variant_task(&self, scratch: &mut Scratch, keys: &[Key], values: &[f64]) -> Result<Task> {
        for (k, &v) in keys.iter().zip(values) {
            k.set(&mut scratch.doc, v);
        }
        task::from_value_with(&scratch.doc, &self.file, &self.dir, Some(&self.model), &self.samples)
    }

    /// Solves and judges one variant. A variant whose keys that change the motion
    /// ([`Class::Motion`]) have the values of the motion the scratch holds takes that motion
    /// (solved once per thread, or handed over by [`super::run`]) with its torques the same,
    /// from the payloads' regressor or from Kane's pass ([`super::reuse`]), and its clearance
    /// kept per payload shape: what its own solve would give, to the last bit.
    pub fn evaluate(&self, scratch: &mut Scratch, keys: &[Key], variant: usize, values: &[f64]) -> Row {
        let signature = self.signature(keys, values);
        let (outcome, warnings) = match self.variant_task(scratch, keys, values) {
            Err(e) => (Err(e.to_string()), Vec::new()),
            Ok(mut task) => {
                let mut warnings = self.own_warnings(&mut task);
                let outcome = self.judge(scratch, keys, task, values, signature, &mut warnings);
                (outcome.map_err(|e| e.to_string()), warnings)
            }
        };
        Row {
            variant,
            values: values.to_vec(),
            outcome,
            warnings,
        }
    }

    /// Solves `task` (or reuses the scratch's motion when its `signature` is that motion's) and
    /// judges it; a damped motion that leaves its path beyond verify's tolerance adds the
    /// solve's own warning to `warnings` ([`crate::verify::damping::departure`]).
    fn judge(
        &self,
        scratch: &mut Scratch,
        keys: &[Key],
        task: Task,
        values: &[f64],
        signature: Vec<u64>,
        warnings: &mut Vec<String>,
    ) -> Result<Metrics> {
        let mut departed = |task: &Task, sol: &Solution| {
            if let Some(d) = crate::verify::damping::departure(task, sol) {
                warnings.push(d.warning(task));
            }
        };
        if !self.reuse {
            let sol = crate::solve::solve(&task)?;
            departed(&task, &sol);
            return Ok(self.metrics(&task, &sol, &sol.tau, None));
        }
        if let Some(motion) = scratch.motion.clone().filter(|m| m.signature == signature) {
            if let Some(metrics) = self.reused(scratch, keys, &task, values, &motion) {
                departed(&task, &motion.sol);
                return Ok(metrics);
            }
        }
        let sol = crate::solve::solve(&task)?;
        departed(&task, &sol);
        let motion = Motion::new(signature, values, task, sol);
        let clearance = motion.clearance(&motion.task);
        let metrics = self.metrics(&motion.task, &motion.sol, &motion.sol.tau, Some(clearance));
        scratch.motion = Some(motion);
        Ok(metrics)
    }

    /// The metrics of `task`, a variant of `motion` (same motion keys), from that motion:
    /// `None` when its own solve must decide (its torques are not finite, or its contacts
    /// cannot hold them, which the solve refuses).
    fn reused(
        &self,
        scratch: &mut Scratch,
        keys: &[Key],
        task: &Task,
        values: &[f64],
        motion: &Motion,
    ) -> Option<Metrics> {
        let mut torques_differ = false;
        let mut payload_only = task.contacts.is_empty();
        for ((k, v), w) in keys.iter().zip(values).zip(&motion.values) {
            if v.to_bits() != w.to_bits() && self.class(k) == Class::Dynamics {
                torques_differ = true;
                payload_only &= k.name.starts_with("payload.");
            }
        }
        let clearance = motion.clearance(task);
        let cap = &task.capacity;
        // The row from the candidates alone: no contacts, no base limits (their items read
        // every sample's loads).
        let by_candidates = task.contacts.is_empty() && cap.base_force.is_none() && cap.base_moment.is_none();
        if !torques_differ {
            if by_candidates {
                super::reuse::same_torques(motion, task, &mut scratch.buffers);
                return Some(self.reused_metrics(task, motion, &scratch.buffers, clearance));
            }
            return Some(self.metrics(task, &motion.sol, &motion.sol.tau, Some(clearance)));
        }
        if payload_only && super::reuse::regressed_torques(motion, task, &mut scratch.buffers) {
            if by_candidates {
                return Some(self.reused_metrics(task, motion, &scratch.buffers, clearance));
            }
            let tau = std::mem::take(&mut scratch.buffers.tau);
            let metrics = self.metrics(task, &motion.sol, &tau, Some(clearance));
            scratch.buffers.tau = tau;
            return Some(metrics);
        }
        let mut sol = motion.sol.clone();
        let unbalanced = crate::solve::retorque(task, &mut sol);
        if unbalanced > crate::solve::UNBALANCED || sol.tau.iter().any(|t| !t.is_finite()) {
            return None;
        }
        Some(self.metrics(task, &sol, &sol.tau, Some(clearance)))
    }

    /// The row of `task`, a variant of `motion`, from the torques in `buf` (exact at its
    /// candidates, [`super::reuse`]): [`Study::metrics`] where every extreme over time is taken
    /// over the candidates, which hold every sample an extreme can be at, and the angle and
    /// rate items are the motion's. The same numbers, to the last bit, as [`Study::metrics`] on
    /// the variant's own solve (`tests/it/sweep_reuse.rs` compares every column).
    fn reused_metrics(&self, task: &Task, motion: &Motion, buf: &Buffers, clearance: super::reuse::Judged) -> Metrics {
        let sol = &motion.sol;
        let model = &task.model;
        let n = sol.nv;
        let (tau, cands) = (&buf.tau, &buf.candidates);
        // As feasibility::efforts: tau + suit.
        let effort = |k: usize, d: usize| {
            let i = k * n + d;
            tau[i] + task.suit.torque(d, sol.q[i], sol.qd[i])
        };
        let kinematic = motion.kinematic_verdict();
        let mut joints = kinematic.joints.clone();
        let mut limiting = Vec::new();
        let (mut peak_tau, mut peak_effort, mut peak_capacity) = (Vec::new(), Vec::new(), Vec::new());
        for d in 0..n {
            peak_tau.push(cands.iter().map(|&k| tau[k * n + d].abs()).fold(0.0, f64::max));
            peak_effort.push(cands.iter().map(|&k| effort(k, d).abs()).fold(0.0, f64::max));
            // The last sample of the largest |effort|, as `max_by` takes it.
            let mut at = cands.first().copied().unwrap_or(0);
            for &k in cands {
                if effort(k, d).abs().total_cmp(&effort(at, d).abs()).is_ge() {
                    at = k;
                }
            }
            let e = effort(at, d);
            let i = at * n + d;
            peak_capacity.push(task.capacity.at_rate(d, sol.q[i], sol.qd[i]).map(|(lo, hi)| {
                if e >= 0.0 {
                    hi.abs()
                } else {
                    lo.abs()
                }
            }));
            if d < model.base_dofs {
                continue;
            }
            let j = &mut joints[d - model.base_dofs];
            j.capacity_source = task.capacity.joints[d].as_ref().map(|c| c.source);
            j.effort_pct = task.capacity.joints[d].as_ref().map(|_| {
                cands
                    .iter()
                    .map(|&k| {
                        let i = k * n + d;
                        let (lo, hi) = task
                            .capacity
                            .at_rate(d, sol.q[i], sol.qd[i])
                            .expect("a joint with a capacity");
                        feasibility::effort_margin_at(effort(k, d), lo, hi).0
                    })
                    .fold(f64::INFINITY, f64::min)
            });
            // The verdict's items of this joint in its order: effort (beyond by more than the
            // excursion's slack), then the motion's angle and rate.
            if j.effort_pct.is_some_and(|p| -p > 1e-9) {
                limiting.push(format!("{} effort", j.name));
            }
            for l in kinematic
                .limiting
                .iter()
                .filter(|l| l.item == j.name && l.quantity != "effort")
            {
                limiting.push(format!("{} {}", l.item, l.quantity));
            }
        }
        let (unjudged, waived) = feasibility::coverage(model, &task.capacity);
        let mut status = if !limiting.is_empty() {
            feasibility::Status::NotFeasible
        } else if !unjudged.is_empty() {
            feasibility::Status::Undetermined
        } else {
            feasibility::Status::Feasible
        };
        let mut closest = None;
        if let Some((c, penetrations)) = clearance {
            limiting.extend(penetrations.iter().map(|p| format!("{} clearance", p.segment)));
            if !limiting.is_empty() {
                status = feasibility::Status::NotFeasible;
            } else if c.not_judged.is_some() && status == feasibility::Status::Feasible {
                status = feasibility::Status::Undetermined;
            }
            closest = c.closest.as_ref().map(|c| (c.distance, c.segment.clone()));
        }
        let verdict = Verdict {
            feasible: status == feasibility::Status::Feasible,
            status,
            unjudged,
            waived,
            joints,
            limiting: Vec::new(),
            min_effort_margin_pct: None,
            base: None,
            clearance: None,
        };
        let margins = margin_pct(task, &verdict, None);
        let tightest = margins
            .iter()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(item, _)| item.clone());
        Metrics {
            feasible: verdict.feasible,
            status,
            unjudged: verdict
                .unjudged
                .iter()
                .map(|u| format!("{} {}", u.joint, u.what.name()))
                .collect(),
            limiting,
            tightest,
            min_margin_pct: margins.iter().map(|m| m.1).reduce(f64::min),
            peak_tau,
            peak_effort,
            peak_capacity,
            effort_margin_pct: verdict.joints.iter().map(|j| j.effort_pct).collect(),
            max_path_error: sol.position_error.iter().copied().fold(0.0, f64::max),
            clearance: closest,
        }
    }

    /// The warnings of a variant's task that the task as written does not give (taken from it).
    fn own_warnings(&self, task: &mut Task) -> Vec<String> {
        let mut warnings = std::mem::take(&mut task.warnings);
        warnings.retain(|w| !self.base_warnings.contains(w));
        warnings
    }

    /// The base reaction at every sample (moment about the root link's origin), when the
    /// capacity limits the base.
    fn base_reaction(&self, task: &Task, sol: &Solution) -> Option<Vec<Wrench>> {
        let cap = &task.capacity;
        if cap.base_force.is_none() && cap.base_moment.is_none() {
            return None;
        }
        Some(crate::assess::feasibility::base_reactions(task, sol))
    }

    /// The row's numbers from a solution of `task`'s motion with the torques `tau` (the
    /// solution's own, or a reused motion's for this task) and, when already judged, the
    /// clearance.
    fn metrics(&self, task: &Task, sol: &Solution, tau: &[f64], clearance: Option<super::reuse::Judged>) -> Metrics {
        let n = sol.nv;
        // As feasibility::efforts: tau + suit.
        let effort: Vec<f64> = (0..tau.len())
            .map(|i| tau[i] + task.suit.torque(i % n, sol.q[i], sol.qd[i]))
            .collect();
        let base = self.base_reaction(task, sol);
        let mut verdict = feasibility::assess(&task.model, sol, &effort, &task.capacity, base.as_deref());
        match clearance {
            Some(c) => feasibility::add_task_judgements_with(task, sol, c, &mut verdict),
            None => feasibility::add_task_judgements(task, sol, &mut verdict),
        }
        let peak = |v: &[f64], d: usize| (0..sol.len()).map(|k| v[k * n + d].abs()).fold(0.0, f64::max);
        let mut peak_capacity = Vec::with_capacity(n);
        for d in 0..n {
            let k = (0..sol.len())
                .max_by(|&a, &b| effort[a * n + d].abs().total_cmp(&effort[b * n + d].abs()))
                .unwrap_or(0);
            let e = effort[k * n + d];
            peak_capacity.push(
                task.capacity
                    .at_rate(d, sol.q[k * n + d], sol.qd[k * n + d])
                    .map(|(lo, hi)| if e >= 0.0 { hi.abs() } else { lo.abs() }),
            );
        }
        let margins = margin_pct(task, &verdict, base.as_deref());
        let tightest = margins
            .iter()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(item, _)| item.clone());
        Metrics {
            feasible: verdict.feasible,
            status: verdict.status,
            unjudged: verdict
                .unjudged
                .iter()
                .map(|u| format!("{} {}", u.joint, u.what.name()))
                .collect(),
            limiting: verdict
                .limiting
                .iter()
                .map(|l| format!("{} {}", l.item, l.quantity))
                .collect(),
            tightest,
            min_margin_pct: margins.iter().map(|m| m.1).reduce(f64::min),
            peak_tau: (0..n).map(|d| peak(tau, d)).collect(),
            peak_effort: (0..n).map(|d| peak(&effort, d)).collect(),
            peak_capacity,
            effort_margin_pct: verdict.joints.iter().map(|j| j.effort_pct).collect(),
            max_path_error: sol.position_error.iter().copied().fold(0.0, f64::max),
            clearance: verdict
                .clearance
                .as_ref()
                .and_then(|c| c.closest.as_ref())
                .map(|c| (c.distance, c.segment.clone())),
        }
    }
}

/// Every item's margin in %, so that one number says how close the motion is and its sign
/// says whether it is feasible: effort `100 (1 - |effort| / capacity)`; angle the distance to
/// the nearer limit over half the range; velocity `100 (1 - |qd| / limit)`; base force and
/// moment `100 (1 - |f| / F)`. Each is negative exactly when the verdict fails the item.
pub fn margin_pct(task: &Task, verdict: &Verdict, base: Option<&[Wrench]>) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (j, dof) in verdict.joints.iter().zip(&task.model.dofs[task.model.joint_dofs()]) {
        if let Some(p) = j.effort_pct {
            out.push((format!("{} effort", j.name), p));
        }
        if let Some(a) = j.angle {
            let half = 0.5 * (dof.upper - dof.lower);
            if half > 0.0 {
                out.push((format!("{} angle", j.name), 100.0 * a / half));
            }
        }
        if let (Some(v), Some(limit)) = (j.velocity, dof.velocity) {
            out.push((format!("{} velocity", j.name), 100.0 * v / limit));
        }
    }
    if let Some(base) = base {
        let largest = |f: fn(&Wrench) -> f64| base.iter().map(f).fold(0.0, f64::max);
        if let Some(limit) = task.capacity.base_force {
            out.push(("base force".into(), 100.0 * (1.0 - largest(|w| w.force.norm()) / limit)));
        }
        if let Some(limit) = task.capacity.base_moment {
            out.push((
                "base moment".into(),
                100.0 * (1.0 - largest(|w| w.moment.norm()) / limit),
            ));
        }
    }
    out
}

/// `doc` with the crew and suit files it names (`capacity`, `suit`, relative to `dir`) put in
/// place of their names, so that it reads no file but its robot and samples files.
pub fn inline_files(doc: &Value, dir: &Path) -> Result<Value> {
    let mut doc = doc.clone();
    for key in ["capacity", "suit"] {
        if let Some(Value::String(name)) = doc.get(key) {
            let (_, _, value) = crate::human::capacity::read_yaml(&dir.join(name), key)?;
            doc[key] = value;
        }
    }
    Ok(doc)
}
