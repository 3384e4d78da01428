//! The `evasolve` command line: argument structs, one function per command, the whole
//! `solve`/`verify` job with its files and plots, and the human-facing text.
//!
//! This is the binary's side of the crate, not part of the library's API: it may change from
//! one release to the next. Programs use the types at the crate root instead.

/// `println!` to standard output that ends quietly on a closed pipe (`| head`) and returns
/// any other write error from the enclosing function.
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::cli::print_all(format!("{}\n", format_args!($($t)*)).as_bytes())?
    };
}

/// `print!` to standard output, as [`outln!`].
macro_rules! out {
    ($($t:tt)*) => {
        $crate::cli::print_all(format!($($t)*).as_bytes())?
    };
}

pub mod args;
pub mod bench;
pub mod dynamics;
pub mod inspect;
pub mod job_bench;
pub mod opensim;
pub mod run;
pub mod sweep;

use std::path::{Path, PathBuf};

pub use args::{Cli, Command, TaskArgs};

use crate::error::{Error, Result};

/// Runs one parsed command line; what it prints goes to standard output, the error (if any) is
/// for `main` to print.
pub fn execute(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Inspect { robot, json, strict } => inspect_command(&robot, json, strict),
        Command::Solve { args, strict, verify } => solve_command(args, verify, strict),
        Command::Verify { args, strict } => solve_command(args, true, strict),
        Command::Bench {
            robot,
            frame,
            rows,
            reps,
            target_ms,
            json,
            job,
            rate,
        } => match (job, robot, frame) {
            (Some(job), _, _) => job_bench_command(&job, rate, reps),
            (None, Some(robot), Some(frame)) => bench_command(&robot, &frame, &rows, reps, target_ms, json),
            _ => Err(Error::input("", "bench", "give a URDF and --frame, or --job TASK.yaml")),
        },
        Command::Dynamics {
            files,
            task,
            gravity,
            output,
            strict,
        } => dynamics_command(&files, task.as_deref(), gravity.as_deref(), output, strict),
        Command::Model { body, output } => model_command(&body, &output),
        Command::Sweep {
            task,
            vary,
            find,
            tolerance,
            output,
            jobs,
            shard,
            no_reuse,
        } => sweep::sweep_command(
            &task,
            &sweep::SweepOptions {
                vary,
                find,
                tolerance,
                output,
                jobs,
                shard,
                no_reuse,
            },
        ),
        Command::SweepMerge { dirs, output } => sweep::merge_command(&dirs, &output),
        Command::Pose { robot, set, json } => pose_command(&robot, set.as_deref(), json),
        Command::Reach {
            robot,
            frame,
            to,
            rows,
            near,
            json,
        } => reach_command(&robot, &frame, &to, &rows, near.as_deref(), json),
    }
}

fn model_command(body: &Path, output: &Path) -> Result<()> {
    let robot = crate::human::model(body, output)?;
    outln!(
        "wrote {} ({} links, {} joints, {:.4} kg)",
        output.display(),
        robot.links.len(),
        robot.joints.len(),
        robot.total_mass()
    );
    Ok(())
}

fn pose_command(robot: &Path, set: Option<&str>, json: bool) -> Result<()> {
    let pose = crate::ik::pose::run(robot, set.unwrap_or(""))?;
    if json {
        outln!("{}", pretty(&pose.json()));
    } else {
        out!("{}", pose.text());
    }
    Ok(())
}

fn reach_command(robot: &Path, frame: &str, to: &str, rows: &str, near: Option<&str>, json: bool) -> Result<()> {
    let reached = crate::ik::reach::run(robot, frame, to, rows, near.unwrap_or(""))?;
    if json {
        outln!("{}", pretty(&reached.json()));
    } else {
        out!("{}", reached.text());
    }
    match reached.failure() {
        Some(failed) => Err(Error::Check(failed)),
        None => Ok(()),
    }
}

/// Reads a robot for a command: its warnings go to stderr, or with `strict` the first is the
/// error (exit 2).
fn robot(path: &Path, strict: bool) -> Result<crate::multibody::model::Model> {
    let model = crate::parsers::urdf::load(path)?;
    warn_or_refuse(&model, &path.display().to_string(), strict)?;
    Ok(model)
}

/// Prints `model`'s warnings on stderr, one line each, or refuses the model with `strict`.
pub(crate) fn warn_or_refuse(model: &crate::multibody::model::Model, file: &str, strict: bool) -> Result<()> {
    if strict {
        return crate::parsers::urdf::refuse_warnings(model, file);
    }
    for w in &model.warnings {
        eprintln!("warning: {file}: {w}");
    }
    Ok(())
}

fn inspect_command(path: &Path, json: bool, strict: bool) -> Result<()> {
    let model = robot(path, strict)?;
    if json {
        outln!("{}", pretty(&inspect::json(&model)));
    } else {
        out!("{}", inspect::text(&model));
    }
    Ok(())
}

/// `solve` (with `verify` also the replays) and `verify`.
fn solve_command(args: TaskArgs, verify: bool, strict: bool) -> Result<()> {
    let options = run::RunOptions {
        output: args.output,
        acceleration: args.acceleration,
        rate: args.rate,
        verify,
        no_animation: args.no_animation,
        strict_robot: strict,
    };
    let outcome = run::solve(&args.task, &options)?;
    out!("{}", outcome.text);
    if let Some(failed) = outcome.failed_checks() {
        return Err(Error::Check(failed));
    }
    if let Some(not_run) = outcome.checks_not_run().filter(|_| strict) {
        return Err(Error::Check(not_run));
    }
    if let Some(verdict) = outcome.not_feasible().filter(|_| strict) {
        return Err(Error::Check(format!("{verdict} (--strict)")));
    }
    Ok(())
}

fn job_bench_command(task: &Path, rate: Option<f64>, reps: usize) -> Result<()> {
    if reps == 0 {
        return Err(Error::input("", "--reps", "must be positive"));
    }
    let phases = job_bench::run(task, rate, reps)?;
    print!("{}", job_bench::text(task, rate, &phases));
    Ok(())
}

fn bench_command(robot: &Path, frame: &str, rows: &str, reps: usize, target_ms: f64, json: bool) -> Result<()> {
    let model = crate::parsers::urdf::load(robot)?;
    let f = model.frame(frame).ok_or_else(|| {
        let hint = crate::util::suggest::did_you_mean(model.closest_frame(frame));
        Error::input(
            robot.display().to_string(),
            "--frame",
            format!("no link '{frame}'{hint}"),
        )
    })?;
    if reps == 0 || target_ms.is_nan() || target_ms <= 0.0 {
        return Err(Error::input("", "--reps/--target-ms", "must be positive"));
    }
    let opts = bench::BenchOptions {
        rows: bench::parse_rows(rows)?,
        repetitions: reps,
        target_ms,
    };
    let timings = bench::run(&model, f, &opts)?;
    if json {
        outln!("{}", pretty(&bench::json(&model, &timings)));
    } else {
        out!("{}", bench::text(&model, &timings));
    }
    Ok(())
}

fn dynamics_command(
    files: &[PathBuf],
    task: Option<&Path>,
    gravity: Option<&str>,
    output: Option<PathBuf>,
    strict: bool,
) -> Result<()> {
    let (table, notes) = match (task, files) {
        (Some(task), _) => {
            let task = crate::task::load(task)?;
            let robot_file = task.robot_file.display().to_string();
            warn_or_refuse(&task.model, &robot_file, strict)?;
            let motion = dynamics::task_motion(&task, files)?;
            dynamics::run_task(&task, motion)?
        }
        (None, [robot_path, motion]) => {
            let gravity = gravity
                .map(dynamics::parse_gravity)
                .transpose()?
                .unwrap_or_else(nalgebra::Vector3::zeros);
            let model = robot(robot_path, strict)?;
            dynamics::run(&model, motion, gravity)?
        }
        (None, _) => {
            return Err(Error::input(
                "",
                "dynamics",
                "give the robot and the motion (evasolve dynamics ROBOT.urdf MOTION), or the task and the motion \
                 (evasolve dynamics --task TASK.yaml MOTION)",
            ))
        }
    };
    for note in notes {
        eprintln!("{note}");
    }
    let csv = table.to_csv();
    match output {
        Some(path) => crate::util::io::write_atomic(&path, csv.as_bytes()),
        None => print_all(csv.as_bytes()),
    }
}

/// Writes to standard output; a closed pipe (`| head`) is not an error.
pub(crate) fn print_all(bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Error::input("", "standard output", format!("cannot write ({e})")))
        }
        _ => Ok(()),
    }
}

/// Pretty JSON of plain values.
fn pretty(v: &serde_json::Value) -> String {
    serde_json::to_string_pretty(v).expect("JSON of plain values")
}
