//! The `evasolve` command line: parses arguments, calls the library, prints.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use evasolve::Error;

#[derive(Parser)]
#[command(
    name = "evasolve",
    version,
    about = "Redundant inverse kinematics and Kane inverse dynamics from URDF"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the kinematic tree, lumped masses and degrees of freedom of a URDF.
    Inspect {
        /// The URDF file.
        robot: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Solve a task: joint angles, velocities, accelerations and torques over time.
    Solve {
        /// The task file (YAML).
        task: PathBuf,
        /// Output folder; default results/<task name>.
        #[arg(short = 'o', long, value_name = "DIR")]
        output: Option<PathBuf>,
        /// Exit with code 1 when any joint limit is broken.
        #[arg(long)]
        strict: bool,
        /// Also verify the solution (as `evasolve verify`).
        #[arg(long)]
        verify: bool,
        /// Override the task's acceleration: consistent or paper.
        #[arg(long, value_name = "MODE")]
        acceleration: Option<String>,
        /// Override the task's rate (output samples per second).
        #[arg(long, value_name = "HZ")]
        rate: Option<f64>,
    },
    /// Solve a task, then replay it kinematically and under forward dynamics and compare.
    Verify {
        /// The task file (YAML).
        task: PathBuf,
        /// Output folder; default results/<task name>.
        #[arg(short = 'o', long, value_name = "DIR")]
        output: Option<PathBuf>,
        /// Exit with code 1 when a check could not run (e.g. no forward dynamics).
        #[arg(long)]
        strict: bool,
        /// Override the task's acceleration: consistent or paper.
        #[arg(long, value_name = "MODE")]
        acceleration: Option<String>,
        /// Override the task's rate (output samples per second).
        #[arg(long, value_name = "HZ")]
        rate: Option<f64>,
    },
    /// Time the engines and one solver step on a URDF (ns per call, median and minimum).
    Bench {
        /// The URDF file.
        robot: PathBuf,
        /// The frame (URDF link) for the Jacobian and the solver step.
        #[arg(long, value_name = "LINK")]
        frame: String,
        /// Task rows for ikid_step and solve_step, e.g. vx,vy,wz; default all six.
        #[arg(long, value_name = "ROWS", default_value = "vx,vy,vz,wx,wy,wz")]
        rows: String,
        /// Repetitions (the median is over these).
        #[arg(long, default_value_t = 11)]
        reps: usize,
        /// Milliseconds per repetition.
        #[arg(long, default_value_t = 15.0)]
        target_ms: f64,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Inverse dynamics of a motion: joint torques for every row of a CSV of q, qd, qdd.
    Dynamics {
        /// The URDF file.
        robot: PathBuf,
        /// CSV with a header: q.<joint> per degree of freedom, qd.<joint> and qdd.<joint> (or a
        /// time column to differentiate q), in any order.
        motion: PathBuf,
        /// Gravity in world axes (m/s^2), e.g. 0,0,-9.81; default 0,0,0 (microgravity).
        #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true)]
        gravity: Option<String>,
        /// Write the table to this file (atomically) instead of standard output.
        #[arg(short = 'o', long, value_name = "OUT.csv")]
        output: Option<PathBuf>,
    },
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Inspect { robot, json } => {
            let model = evasolve::urdf::load(&robot)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&evasolve::inspect::json(&model)).expect("JSON of plain values")
                );
            } else {
                print!("{}", evasolve::inspect::text(&model));
            }
        }
        Command::Solve {
            task,
            output,
            strict,
            verify,
            acceleration,
            rate,
        } => {
            let options = evasolve::run::Options {
                output,
                acceleration,
                rate,
                verify,
            };
            let outcome = evasolve::run::solve(&task, &options)?;
            print!("{}", outcome.text);
            let broken = outcome.violations();
            if let Some(failed) = outcome.failed_checks() {
                return Err(Error::Check(failed));
            }
            if strict && broken > 0 {
                return Err(Error::Check(format!("{broken} joint limit violation(s) (--strict)")));
            }
        }
        Command::Verify {
            task,
            output,
            strict,
            acceleration,
            rate,
        } => {
            let options = evasolve::run::Options {
                output,
                acceleration,
                rate,
                verify: true,
            };
            let outcome = evasolve::run::solve(&task, &options)?;
            print!("{}", outcome.text);
            if let Some(failed) = outcome.failed_checks() {
                return Err(Error::Check(failed));
            }
            if let Some(not_run) = outcome.checks_not_run().filter(|_| strict) {
                return Err(Error::Check(not_run));
            }
        }
        Command::Bench {
            robot,
            frame,
            rows,
            reps,
            target_ms,
            json,
        } => {
            let model = evasolve::urdf::load(&robot)?;
            let f = model.frame(&frame).ok_or_else(|| {
                let hint = evasolve::tree::did_you_mean(model.closest_frame(&frame));
                Error::input(
                    robot.display().to_string(),
                    "--frame",
                    format!("no link '{frame}'{hint}"),
                )
            })?;
            if reps == 0 || target_ms.is_nan() || target_ms <= 0.0 {
                return Err(Error::input("", "--reps/--target-ms", "must be positive"));
            }
            let opts = evasolve::bench::Options {
                rows: evasolve::bench::parse_rows(&rows)?,
                repetitions: reps,
                target_ms,
            };
            let timings = evasolve::bench::run(&model, f, &opts)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&evasolve::bench::json(&model, &timings)).expect("JSON")
                );
            } else {
                print!("{}", evasolve::bench::text(&model, &timings));
            }
        }
        Command::Dynamics {
            robot,
            motion,
            gravity,
            output,
        } => {
            let gravity = gravity
                .as_deref()
                .map(evasolve::motion::parse_gravity)
                .transpose()?
                .unwrap_or_else(nalgebra::Vector3::zeros);
            let csv = evasolve::motion::run(&robot, &motion, gravity)?.to_csv();
            match output {
                Some(path) => evasolve::output::write_atomic(&path, csv.as_bytes())?,
                None => {
                    let written = std::io::Write::write_all(&mut std::io::stdout().lock(), csv.as_bytes());
                    if let Err(e) = written.and_then(|()| std::io::Write::flush(&mut std::io::stdout())) {
                        if e.kind() != std::io::ErrorKind::BrokenPipe {
                            return Err(Error::input("", "standard output", format!("cannot write ({e})")));
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    evasolve::output::remove_temporaries_on_interrupt();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
