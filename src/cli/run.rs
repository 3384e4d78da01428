//! The whole job behind `solve` and `verify`: read the task, solve, optionally verify, write
//! every output file, and say what happened. `main` only prints what this returns.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::report::{self, JointSummary};
use crate::solve::{self, Solution};
use crate::task::{self, Acceleration, Task};
use crate::util::io as output;
use crate::verify::{self, Replay};

/// A prepared file's thread ended: preparing a file does not panic.
const JOINED: &str = "preparing a file does not panic";

/// What a run produced.
#[derive(Debug)]
pub struct Outcome {
    pub task: Task,
    pub solution: Solution,
    pub joints: Vec<JointSummary>,
    pub replay: Option<Replay>,
    /// The feasibility verdict: efforts against capacities, angles, rates, the base reaction.
    pub assessment: crate::assess::feasibility::Assessment,
    pub dir: PathBuf,
    /// The text to print.
    pub text: String,
}

impl Outcome {
    /// Number of joint limit violations.
    pub fn violations(&self) -> usize {
        self.joints.iter().map(|j| j.violations.len()).sum()
    }

    /// `NOT FEASIBLE: ...` (the verdict's headline) when the task is not feasible.
    pub fn not_feasible(&self) -> Option<String> {
        let v = &self.assessment.verdict;
        (!v.feasible).then(|| v.headline())
    }

    /// A one-line description of the failed verification checks, if any failed.
    pub fn failed_checks(&self) -> Option<String> {
        let replay = self.replay.as_ref()?;
        let failed: Vec<String> = replay
            .checks
            .iter()
            .filter(|c| c.failed())
            .map(|c| match &c.cause {
                Some(cause) => format!("{} (cause: {cause})", c.name),
                None => c.name.clone(),
            })
            .collect();
        (!failed.is_empty()).then(|| format!("verification failed: {}", failed.join("; ")))
    }

    /// A one-line description of the verification checks that could not run, if any.
    pub fn checks_not_run(&self) -> Option<String> {
        let replay = self.replay.as_ref()?;
        let names: Vec<&str> = replay.not_run().map(|c| c.name.as_str()).collect();
        (!names.is_empty()).then(|| format!("verification incomplete (--strict): not run: {}", names.join("; ")))
    }
}

/// What the command line may change of a task, and what to do besides solving.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder; default `results/<task name>`.
    pub output: Option<PathBuf>,
    /// Acceleration mode in place of the task's: `consistent` or `paper`.
    pub acceleration: Option<String>,
    /// Output samples per second in place of the task's `rate`.
    pub rate: Option<f64>,
    /// Verify the solution (kinematic and dynamic replay, torques by a second algorithm).
    pub verify: bool,
    /// Leave out `animation.html`.
    pub no_animation: bool,
    /// Refuse a robot file with warnings instead of printing them.
    pub strict_robot: bool,
}

/// The joints the task moved most, for a run that broke a limit: why those joints went far.
fn velocity_share_line(task: &Task, sol: &Solution) -> String {
    let top: Vec<String> = sol
        .velocity_share(task.model.base_dofs)
        .iter()
        .filter(|&&(j, _)| j >= task.model.base_dofs)
        .take(3)
        .map(|&(j, share)| format!("{} {:.0} %", task.model.dofs[j].name, 100.0 * share))
        .collect();
    format!(
        "joints the task used most (share of the integral of qd^2, what the resolver minimises): {}\n",
        top.join(", ")
    )
}

/// Under `limits: report`, the joint that goes furthest past a position limit, with a hint to
/// try `limits: keep`, which holds every joint within its limits and lets the others take over.
fn limits_hint(task: &Task, sol: &Solution) -> Option<String> {
    if task.limits != crate::ik::joint_limits::LimitMode::Report {
        return None;
    }
    let n = sol.nv;
    let mut worst: Option<(f64, usize, f64)> = None;
    for (k, q) in sol.q.chunks(n).enumerate() {
        for (d, dof) in task.model.dofs.iter().enumerate() {
            let past = (dof.lower - q[d]).max(q[d] - dof.upper);
            if dof.has_position_limits() && past > 1e-9 && worst.is_none_or(|w| past > w.0) {
                worst = Some((past, d, sol.time[k]));
            }
        }
    }
    let (past, d, t) = worst?;
    let dof = &task.model.dofs[d];
    let by = if dof.kind == crate::multibody::model::JointKind::Prismatic {
        format!("{} m", crate::util::fmt::significant(past))
    } else {
        format!("{} deg", crate::util::fmt::significant(past.to_degrees()))
    };
    Some(format!(
        "hint: joint '{}' goes {by} past its limits (furthest at t = {t:.2} s) under limits: report; \
         set `limits: keep` in {} to hold every joint within its limits while the other joints carry the task\n",
        dof.name, task.file
    ))
}

/// Solves the task file at `path` with `options`, writes every output file and says what
/// happened.
pub fn solve(path: &Path, options: &RunOptions) -> Result<Outcome> {
    let overrides = task::Overrides { rate: options.rate };
    let mut task = task::load_with(path, &overrides)?;
    crate::cli::warn_or_refuse(
        &task.model,
        &task.robot_file.display().to_string(),
        options.strict_robot,
    )?;
    if let Some(mismatch) = task.capacity.mismatch.as_ref().filter(|_| options.strict_robot) {
        return Err(Error::input("", "--strict", format!("refused: {mismatch}")));
    }
    for w in &task.warnings {
        eprintln!("warning: {w}");
    }
    match options.acceleration.as_deref() {
        None => {}
        Some("consistent") => task.acceleration = Acceleration::Consistent,
        Some("paper") => task.acceleration = Acceleration::Paper,
        Some(other) => {
            return Err(Error::input(
                "",
                "--acceleration",
                format!(
                    "unknown acceleration '{other}'{} (use consistent or paper)",
                    crate::util::suggest::suggest(other, &["consistent", "paper"])
                ),
            ))
        }
    }
    let verify = options.verify;
    let dir = options
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&task.name));
    // The trajectory is formatted and written under a temporary name while the solve runs; it
    // and every other file are put in place only when the whole run has succeeded. A failed
    // write stops the solve; its error is the one to report.
    if let Some(warning) = solve::start_warning(&task) {
        eprintln!("warning: {warning}");
    }
    let mut writer = report::TrajectoryWriter::start(&dir.join("trajectory.csv"), &task)?;
    // With `optimize:`, the optimiser's many solves come first; the best motion is then solved
    // with the task's own settings and written like any other.
    let mut optimized = None;
    let solved = if task.optimize.is_some() {
        crate::optimize::solve_optimized(&task, &mut |sol, rows| writer.push(sol, rows)).map(|(sol, outcome, best)| {
            optimized = Some((outcome.text(&task, &best), outcome.json(&task, &best)));
            sol
        })
    } else {
        solve::solve_observed(&task, &mut |sol, rows| writer.push(sol, rows))
    };
    let base = writer.take_base();
    let solution = match solved {
        Ok(solution) => solution,
        // A write error stopped the solve: that error is the one to report.
        Err(e) => {
            writer.finish()?;
            return Err(e);
        }
    };
    if let Some(departure) = verify::damping::departure(&task, &solution) {
        eprintln!("warning: {}", departure.warning(&task));
    }
    let replay = if verify {
        Some(verify::verify(&task, &solution)?)
    } else {
        None
    };
    // What does not depend on the verdict (the solve's plots, the OpenSim and verification
    // files) is prepared on threads of its own while this one judges; the feasibility plots, the
    // page and the summary with the table, which show the verdict, follow it, on three threads.
    let (assessment, joints, text, summary, plots, feasibility, page, others) = std::thread::scope(|scope| {
        let plots = scope.spawn(|| crate::plot::solve::solve_plots(&dir.join("plots"), &task, &solution));
        let others = scope.spawn(|| other_files(&dir, &task, &solution, replay.as_ref()));
        let assessment = crate::assess::feasibility::assess_task(&task, &solution, Some(base));
        let (feasibility, page, (joints, summary, text)) = std::thread::scope(|inner| {
            let feasibility =
                inner.spawn(|| crate::plot::feasibility::plots(&dir.join("plots"), &task, &solution, &assessment));
            let summary = inner.spawn(|| {
                let joints = report::summarise_with(&task, &solution, &assessment.effort);
                let (summary, text) =
                    summary_and_table(&dir, &task, &solution, &joints, &assessment, optimized.as_ref());
                (joints, summary, text)
            });
            let page = animation_page(&dir, &task, &solution, replay.as_ref(), &assessment, options);
            (feasibility.join().expect(JOINED), page, summary.join().expect(JOINED))
        });
        let plots = plots.join().expect(JOINED);
        let others = others.join().expect(JOINED);
        (assessment, joints, text, summary, plots, feasibility, page, others)
    });
    let (others, verify_text) = others?;
    let mut text = text;
    text.push_str(&verify_text);
    // The trajectory's rows are still being formatted on the writer's thread while the other
    // files are prepared: it is waited for only now.
    let mut files = output::Batch::default();
    files.push(writer.finish()?);
    files.push(summary?);
    files.extend(plots?);
    files.extend(feasibility?);
    files.extend(others);
    files.extend(page?);
    files.commit()?;
    text.push_str(&format!("wrote {}\n", dir.display()));
    Ok(Outcome {
        task,
        solution,
        joints,
        replay,
        assessment,
        dir,
        text,
    })
}

/// `summary.json` under a temporary name, and the table a person reads (with what the
/// optimisation bought, and hints when a limit broke).
fn summary_and_table(
    dir: &Path,
    task: &Task,
    solution: &Solution,
    joints: &[JointSummary],
    assessment: &crate::assess::feasibility::Assessment,
    optimized: Option<&(String, serde_json::Value)>,
) -> (Result<output::AtomicFile>, String) {
    let verdict = &assessment.verdict;
    let mut summary = report::summary_json_with(task, solution, joints, verdict);
    if let (Some((_, json)), Some(map)) = (optimized, summary.as_object_mut()) {
        map.insert("optimize".into(), json.clone());
    }
    let summary = serde_json::to_string_pretty(&summary).expect("JSON of plain values");
    let summary = output::prepare(&dir.join("summary.json"), summary.as_bytes());
    let mut text = report::table_with(task, solution, joints, verdict);
    if let Some((line, _)) = optimized {
        text.push_str(line);
    }
    if joints.iter().any(|j| !j.violations.is_empty()) {
        text.push_str(&velocity_share_line(task, solution));
    }
    if let Some(hint) = limits_hint(task, solution) {
        text.push_str(&hint);
    }
    (summary, text)
}

/// The OpenSim files and the verification's files and plots, each under a temporary name, with
/// the verification's text for the report.
fn other_files(
    dir: &Path,
    task: &Task,
    solution: &Solution,
    replay: Option<&Replay>,
) -> Result<(Vec<output::AtomicFile>, String)> {
    let mut files = crate::cli::opensim::prepare(dir, task, solution)?;
    let mut text = String::new();
    if let Some(r) = replay {
        let json = serde_json::to_string_pretty(&verify::json(r)).expect("JSON of plain values");
        files.push(output::prepare(&dir.join("verify.json"), json.as_bytes())?);
        let csv = verify::replay_csv(task, solution, r);
        files.push(output::prepare(&dir.join("replay.csv"), csv.as_bytes())?);
        if r.dynamic_ran {
            files.extend(crate::plot::solve::verify_plots(&dir.join("plots"), task, solution, r)?);
        }
        text.push('\n');
        text.push_str(&verify::text(task, solution, r));
    }
    Ok((files, text))
}

/// The animation page under a temporary name, unless `--no-animation`.
fn animation_page(
    dir: &Path,
    task: &Task,
    solution: &Solution,
    replay: Option<&Replay>,
    assessment: &crate::assess::feasibility::Assessment,
    options: &RunOptions,
) -> Result<Option<output::AtomicFile>> {
    if options.no_animation {
        return Ok(None);
    }
    let forces: Vec<nalgebra::Vector3<f64>> = assessment.base.iter().map(|w| w.force).collect();
    crate::animation::prepare_with_base(
        &dir.join("animation.html"),
        task,
        solution,
        replay,
        &forces,
        &assessment.effort,
        &assessment.verdict,
    )
    .map(Some)
}
