//! `evasolve bench --job TASK.yaml`: where the time of the whole `solve` job goes. Each phase
//! (load, solve, Kane's loads pass, the verdict, every output file) is run on its own and timed,
//! then the whole job end to end (what `evasolve solve` does, every output written), in
//! round-robin repetitions; medians are reported, with the end to end's ratio to the solve alone.
//!
//! The phases run one after the other here, so their sum is the job's cost on one core; the job
//! itself overlaps them on threads, so its wall time is lower on an idle machine.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::run::{self, RunOptions};
use crate::error::{Error, Result};
use crate::report;
use crate::solve::{self, Solution};
use crate::task::{self, Task};
use crate::util::io::AtomicFile;

/// One phase's median and minimum over the repetitions, milliseconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub name: &'static str,
    pub median_ms: f64,
    pub min_ms: f64,
}

/// The phases, in the job's order, the last one `end to end`.
pub fn run(path: &Path, rate: Option<f64>, repetitions: usize) -> Result<Vec<Phase>> {
    let overrides = task::Overrides { rate };
    let dir = scratch_dir()?;
    let mut samples: Vec<(&'static str, Vec<f64>)> = Vec::new();
    let mut record = |name: &'static str, ms: f64| match samples.iter_mut().find(|s| s.0 == name) {
        Some(s) => s.1.push(ms),
        None => samples.push((name, vec![ms])),
    };
    let options = RunOptions {
        output: Some(dir.join("job")),
        rate,
        ..RunOptions::default()
    };
    for _ in 0..repetitions {
        let task = timed(&mut record, "load", || task::load_with(path, &overrides))?;
        let sol = timed(&mut record, "solve", || solve::solve(&task))?;
        let base = timed(&mut record, "kane (loads, base reaction)", || Ok(loads(&task, &sol)))?;
        let assessment = timed(&mut record, "verdict", || {
            Ok(crate::assess::feasibility::assess_task(&task, &sol, Some(base.clone())))
        })?;
        outputs(&mut record, &dir, &task, &sol, &assessment)?;
        let outcome = timed(&mut record, "end to end (evasolve solve)", || {
            run::solve(path, &options)
        })?;
        drop(outcome);
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(samples
        .into_iter()
        .map(|(name, mut ms)| {
            ms.sort_by(f64::total_cmp);
            Phase {
                name,
                median_ms: ms[ms.len() / 2],
                min_ms: ms[0],
            }
        })
        .collect())
}

/// A folder of this process's own for the files the phases write (removed uncommitted).
fn scratch_dir() -> Result<PathBuf> {
    let dir = std::env::temp_dir().join(format!("evasolve-bench-job-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::input(dir.display().to_string(), "", format!("cannot create the folder ({e})")))?;
    Ok(dir)
}

fn timed<T>(
    record: &mut impl FnMut(&'static str, f64),
    name: &'static str,
    f: impl FnOnce() -> Result<T>,
) -> Result<T> {
    let start = Instant::now();
    let out = std::hint::black_box(f()?);
    record(name, start.elapsed().as_secs_f64() * 1e3);
    Ok(out)
}

/// Kane's pass for the trajectory's loads columns: base reaction, interface loads, suit torques.
fn loads(task: &Task, sol: &Solution) -> Vec<crate::algorithm::interface_loads::Wrench> {
    let mut rows = report::RowMaker::new(task);
    let mut row = Vec::with_capacity(rows.width());
    for k in 0..sol.len() {
        row.clear();
        rows.push(sol, k, &mut row);
    }
    rows.take_base()
}

/// Every output file on its own, prepared under a temporary name and dropped uncommitted.
fn outputs(
    record: &mut impl FnMut(&'static str, f64),
    dir: &Path,
    task: &Task,
    sol: &Solution,
    assessment: &crate::assess::feasibility::Assessment,
) -> Result<()> {
    timed(record, "trajectory.csv", || {
        let mut rows = report::RowMaker::new(task);
        let mut values = Vec::with_capacity(rows.width() * sol.len());
        for k in 0..sol.len() {
            rows.push(sol, k, &mut values);
        }
        let mut text = report::csv_header(task);
        report::format_rows(&values, rows.width(), &mut text);
        crate::util::io::prepare(&dir.join("trajectory.csv"), text.as_bytes())
    })?;
    timed(record, "summary.json", || {
        let joints = report::summarise_with(task, sol, &assessment.effort);
        let json = report::summary_json_with(task, sol, &joints, &assessment.verdict);
        let text = serde_json::to_string_pretty(&json).expect("JSON of plain values");
        crate::util::io::prepare(&dir.join("summary.json"), text.as_bytes())
    })?;
    let plots = dir.join("plots");
    timed(record, "plots (solve)", || {
        crate::plot::solve::solve_plots(&plots, task, sol)
    })?;
    timed(record, "plots (feasibility)", || {
        crate::plot::feasibility::plots(&plots, task, sol, assessment)
    })?;
    timed(record, "motion.mot", || {
        crate::util::io::prepare(
            &dir.join("motion.mot"),
            super::opensim::motion_mot(task, sol).as_bytes(),
        )
    })?;
    timed(record, "torques.sto", || {
        crate::util::io::prepare(
            &dir.join("torques.sto"),
            super::opensim::torques_sto(task, sol).as_bytes(),
        )
    })?;
    timed(record, "animation.html", || -> Result<AtomicFile> {
        let forces: Vec<nalgebra::Vector3<f64>> = assessment.base.iter().map(|w| w.force).collect();
        crate::animation::prepare_with_base(
            &dir.join("animation.html"),
            task,
            sol,
            None,
            &forces,
            &assessment.effort,
            &assessment.verdict,
        )
    })?;
    Ok(())
}

/// The table: one line per phase, then the end to end's ratio to the solve alone.
pub fn text(path: &Path, rate: Option<f64>, phases: &[Phase]) -> String {
    let mut s = format!(
        "job {}{}: median (min) ms over the repetitions\n",
        path.display(),
        rate.map(|r| format!(" at {r} Hz")).unwrap_or_default()
    );
    let median = |name: &str| phases.iter().find(|p| p.name.starts_with(name)).map(|p| p.median_ms);
    for p in phases {
        s.push_str(&format!("  {:<30} {:>9.2} ({:.2})\n", p.name, p.median_ms, p.min_ms));
    }
    if let (Some(solve), Some(job)) = (median("solve"), median("end to end")) {
        s.push_str(&format!(
            "end to end / solve alone = {:.2} (writing and the rest: {:.2} × the solve)\n",
            job / solve,
            (job - solve) / solve
        ));
    }
    s
}
