//! `evasolve sweep` and `evasolve sweep-merge`: the arguments into a [`crate::sweep`] study,
//! a progress bar on a terminal, the files written together at the end (an interrupted sweep
//! writes nothing), and what is printed.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::error::{Error, Result};
use crate::plot::sweep as pictures;
use crate::sweep::table::{self, Meta};
use crate::sweep::{self, find, range, Grid, Row, Shard, Study};
use crate::units::Dim;
use crate::util::io::Batch;

/// What `sweep` was given.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    pub vary: Vec<String>,
    pub find: Option<String>,
    pub tolerance: Option<String>,
    pub output: Option<PathBuf>,
    pub jobs: usize,
    pub shard: Option<String>,
    /// Every variant solved in full (`--no-reuse`).
    pub no_reuse: bool,
}

/// Runs `evasolve sweep`.
pub fn sweep_command(task: &Path, options: &SweepOptions) -> Result<()> {
    let mut study = Study::load(task)?;
    study.reuse = !options.no_reuse;
    super::warn_or_refuse(&study.model, &study.task.robot_file.display().to_string(), false)?;
    for w in &study.task.warnings {
        eprintln!("warning: {w}");
    }
    let dir = options
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}-sweep", study.task.name)));
    if let Some(f) = &options.find {
        return find_command(&study, f, options.tolerance.as_deref(), &dir);
    }
    if options.vary.is_empty() {
        return Err(Error::input(
            "",
            "sweep",
            "nothing to vary: give --vary KEY=RANGE (one or more) or --find KEY=a..b",
        ));
    }
    let mut axes = Vec::with_capacity(options.vary.len());
    for v in &options.vary {
        let (key, r) = range::split_assignment(v, "--vary")?;
        axes.push(sweep::parse_range(key, r)?);
    }
    let grid = Grid::new(axes)?;
    let keys = study.keys(&grid)?;
    let mut units = Vec::with_capacity(keys.len());
    for (axis, key) in grid.axes.iter().zip(&keys) {
        units.push(pictures::unit_of_dim(check_units(&study, axis, key)?).to_string());
    }
    let shard = options.shard.as_deref().map(Shard::parse).transpose()?;
    let mut meta = Meta {
        task: study.file.clone(),
        hash: table::hash(&study, &grid),
        keys: grid.keys().iter().map(|k| k.to_string()).collect(),
        values: grid.axes.iter().map(|a| a.values.clone()).collect(),
        units,
        joints: study.joints(),
        variants: grid.len(),
        shard,
        warnings: Vec::new(),
    };
    let part = shard.unwrap_or(Shard::whole());
    let count = part.variants(grid.len()).count();
    let threads = sweep::threads(options.jobs);
    let bar = progress_bar(count);
    let start = Instant::now();
    let rows = sweep::run(&study, &grid, &keys, part, options.jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    meta.warnings = sweep::warnings::collect(&rows);
    write(&dir, &meta, &rows)?;
    print_warnings(&meta);
    out!("{}", summary(&meta, &rows));
    outln!(
        "{count} variants in {seconds:.2} s ({:.0} variants/s) on {threads} thread(s)",
        count as f64 / seconds.max(1e-9)
    );
    outln!("wrote {}", dir.display());
    Ok(())
}

/// The unit kind of an axis, refusing values in a unit the key does not take; a warning when
/// the values carry no unit but the task writes the key with one.
fn check_units(study: &Study, axis: &sweep::Axis, key: &sweep::Key) -> Result<Dim> {
    let dim = sweep::portable::axis_dim(study, axis, key)?;
    if axis.dim == Dim::Plain && key.dim != Dim::Plain {
        eprintln!(
            "warning: --vary {}: the values carry no unit, so they are SI ({}); the task writes this key with a unit",
            key.name,
            pictures::unit_of_dim(key.dim)
        );
    }
    Ok(dim)
}

/// A progress bar on standard error when it is a terminal, hidden otherwise.
fn progress_bar(count: usize) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(count as u64);
    // indicatif's own {per_sec} prints four decimals (162.9568/s); three digits are what the
    // eye needs.
    let style = indicatif::ProgressStyle::with_template("{bar:40.cyan/blue} {pos}/{len} variants, {rate}, {eta} left")
        .map(|s| {
            s.with_key(
                "rate",
                |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{}/s", crate::util::fmt::rounded(state.per_sec(), 3));
                },
            )
        })
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// Writes `sweep.csv`, `sweep.json` and (for a whole sweep) its pictures into `dir`, together.
fn write(dir: &Path, meta: &Meta, rows: &[Row]) -> Result<()> {
    let mut files = Batch::default();
    let csv = table::csv(&meta.keys, &meta.joints, rows);
    files.push(crate::util::io::prepare(&dir.join("sweep.csv"), csv.as_bytes())?);
    files.push(crate::util::io::prepare(
        &dir.join("sweep.json"),
        table::meta_json(meta, rows).as_bytes(),
    )?);
    if meta.shard.is_none() {
        for (name, svg) in pictures::draw(meta, rows)? {
            files.push(crate::util::io::prepare(&dir.join(name), svg.as_bytes())?);
        }
    }
    files.commit()
}

/// The variants' own warnings on standard error, one line per group.
fn print_warnings(meta: &Meta) {
    for w in &meta.warnings {
        eprintln!("{}", w.line());
    }
}

/// How many variants were solved, feasible and failed, and the first failure.
fn summary(meta: &Meta, rows: &[Row]) -> String {
    let ok = rows.iter().filter(|r| r.outcome.is_ok()).count();
    let feasible = rows
        .iter()
        .filter(|r| r.outcome.as_ref().is_ok_and(|m| m.feasible))
        .count();
    let mut s = match meta.shard {
        Some(sh) => format!(
            "shard {}/{}: {} of the {} variants of {}\n",
            sh.index,
            sh.count,
            rows.len(),
            meta.variants,
            meta.keys.join(" x ")
        ),
        None => format!("{} variants of {}\n", meta.variants, meta.keys.join(" x ")),
    };
    let undetermined = rows
        .iter()
        .filter(|r| {
            r.outcome
                .as_ref()
                .is_ok_and(|m| m.status == crate::assess::feasibility::Status::Undetermined)
        })
        .count();
    s.push_str(&format!(
        "{ok} solved ({feasible} feasible, {} not, {undetermined} undetermined), {} failed\n",
        ok - feasible - undetermined,
        rows.len() - ok
    ));
    if let Some(m) = rows.iter().find_map(|r| {
        r.outcome
            .as_ref()
            .ok()
            .filter(|m| m.status == crate::assess::feasibility::Status::Undetermined)
    }) {
        s.push_str(&format!("undetermined: not judged: {}\n", m.unjudged.join(", ")));
    }
    if let Some((r, e)) = rows.iter().find_map(|r| r.outcome.as_ref().err().map(|e| (r, e))) {
        s.push_str(&format!("first failure, variant {}: {e}\n", r.variant));
    }
    s
}

/// `--find KEY=a..b`.
fn find_command(study: &Study, spec: &str, tolerance: Option<&str>, dir: &Path) -> Result<()> {
    let (name, interval) = range::split_assignment(spec, "--find")?;
    let key = study.key(name)?;
    let (a, b, given) = find::parse_interval(name, interval)?;
    let tolerance = find::parse_tolerance(tolerance, a, b)?;
    let dim = study.dim_of(&key, given);
    let boundary = find::find(study, &key, a, b, tolerance, dim)?;
    crate::util::io::write_atomic(&dir.join("find.json"), boundary.json(&study.file).as_bytes())?;
    out!("{}", boundary.text());
    outln!("wrote {}", dir.join("find.json").display());
    Ok(())
}

/// Runs `evasolve sweep-merge`.
pub fn merge_command(dirs: &[PathBuf], output: &Path) -> Result<()> {
    let dirs: Vec<&Path> = dirs.iter().map(PathBuf::as_path).collect();
    let (meta, rows) = table::merge(&dirs)?;
    write(output, &meta, &rows)?;
    print_warnings(&meta);
    out!("{}", summary(&meta, &rows));
    outln!("merged {} shard(s); wrote {}", dirs.len(), output.display());
    Ok(())
}
