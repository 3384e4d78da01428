//! The command line's arguments (clap): one variant per command, the options `solve` and
//! `verify` share in one flattened struct.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "evasolve",
    version,
    about = "Redundant inverse kinematics and Kane inverse dynamics from URDF"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// What `solve` and `verify` both take.
#[derive(Args, Debug, Clone)]
pub struct TaskArgs {
    /// The task file (YAML).
    pub task: PathBuf,
    /// Output folder; default `results/<task name>`.
    #[arg(short = 'o', long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Override the task's acceleration: consistent or paper.
    #[arg(long, value_name = "MODE")]
    pub acceleration: Option<String>,
    /// Override the task's rate (output samples per second).
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// Do not write animation.html.
    #[arg(long)]
    pub no_animation: bool,
}

#[derive(Subcommand)]
pub enum Command {
    /// Print the kinematic tree, lumped masses and degrees of freedom of a URDF.
    Inspect {
        /// The URDF file.
        robot: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Refuse a robot file with warnings (non-physical inertia, limits that look like
        /// degrees, joints held fixed, mimics ignored), exit 2.
        #[arg(long)]
        strict: bool,
    },
    /// Solve a task: joint angles, velocities, accelerations and torques over time.
    Solve {
        #[command(flatten)]
        args: TaskArgs,
        /// Exit with code 1 when the task is not feasible (a joint outside its range, beyond its
        /// velocity limit or its capacity, the base beyond its limits); with --verify, also
        /// when a check could not run.
        #[arg(long)]
        strict: bool,
        /// Also verify the solution (as `evasolve verify`).
        #[arg(long)]
        verify: bool,
    },
    /// Solve a task, then replay it kinematically and under forward dynamics and compare.
    Verify {
        #[command(flatten)]
        args: TaskArgs,
        /// Exit with code 1 when a check could not run (e.g. no forward dynamics) or the task
        /// is not feasible.
        #[arg(long)]
        strict: bool,
    },
    /// Time the engines and one solver step on a URDF (ns per call, median and minimum).
    Bench {
        /// The URDF file (not with --job).
        #[arg(required_unless_present = "job")]
        robot: Option<PathBuf>,
        /// The frame (URDF link) for the Jacobian and the solver step.
        #[arg(long, value_name = "LINK", required_unless_present = "job")]
        frame: Option<String>,
        /// Time the whole `solve` job of a task instead, phase by phase: load, solve, Kane's
        /// loads, the verdict, each output file, and end to end.
        #[arg(long, value_name = "TASK.yaml", conflicts_with_all = ["robot", "frame"])]
        job: Option<PathBuf>,
        /// With --job: output samples per second in place of the task's `rate`.
        #[arg(long, value_name = "HZ", requires = "job")]
        rate: Option<f64>,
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
    /// Build a commented URDF from a body file (anthropometry or segments, suit, payload).
    Model {
        /// The body file (YAML).
        body: PathBuf,
        /// The URDF to write (atomically).
        #[arg(short = 'o', long, value_name = "ROBOT.urdf")]
        output: PathBuf,
    },
    /// Print every frame's position and roll-pitch-yaw, the centre of mass and the total mass.
    Pose {
        /// The URDF file.
        robot: PathBuf,
        /// Joint values, e.g. knee=47deg,hip=-52deg (others 0).
        #[arg(long, value_name = "J=V,...", allow_hyphen_values = true)]
        set: Option<String>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Find a posture within the joint limits that puts a frame at a target point.
    Reach {
        /// The URDF file.
        robot: PathBuf,
        /// The frame (URDF link) to place.
        #[arg(long, value_name = "LINK")]
        frame: String,
        /// The target point in world axes (m), e.g. 0.6,1.2,0.
        #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
        to: String,
        /// The rows to match, e.g. x,y; default x,y,z.
        #[arg(long, value_name = "ROWS", default_value = "x,y,z")]
        rows: String,
        /// A posture to start from and stay near, e.g. knee=40deg,hip=-50deg.
        #[arg(long, value_name = "J=V,...", allow_hyphen_values = true)]
        near: Option<String>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Solve many variants of a task (a grid of values of its keys) on every core, or bisect
    /// one key for the feasibility boundary.
    Sweep {
        /// The task file (YAML).
        task: PathBuf,
        /// A key and its values: KEY=a..b:n, KEY=a..b:n:log or KEY=a,b,c (units as the task
        /// takes them, e.g. initial.knee=40deg..50deg:11); several make the full grid.
        #[arg(long = "vary", value_name = "KEY=RANGE", allow_hyphen_values = true)]
        vary: Vec<String>,
        /// Bisect KEY between a and b for the feasibility boundary; writes DIR/find.json.
        #[arg(long, value_name = "KEY=a..b", conflicts_with_all = ["vary", "shard"], allow_hyphen_values = true)]
        find: Option<String>,
        /// Width of the interval --find stops at (default a thousandth of the range).
        #[arg(long, value_name = "STEP", requires = "find")]
        tolerance: Option<String>,
        /// Output folder; default `results/<task name>-sweep`.
        #[arg(short = 'o', long, value_name = "DIR")]
        output: Option<PathBuf>,
        /// Threads (0: one per core).
        #[arg(long, default_value_t = 0, value_name = "N")]
        jobs: usize,
        /// Solve only the variants whose index is K modulo N (a job array's task K of N).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Solve every variant in full, without reusing the motion of variants that differ
        /// only in keys that cannot change it (the same rows, slower: for checking).
        #[arg(long)]
        no_reuse: bool,
    },
    /// Join the folders of a sharded sweep into the files the unsharded sweep writes.
    SweepMerge {
        /// The shards' folders (each with sweep.csv and sweep.json).
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(short = 'o', long, value_name = "DIR")]
        output: PathBuf,
    },
    /// Inverse dynamics of a motion: joint torques for every row of a CSV of q, qd, qdd.
    Dynamics {
        /// The URDF file, then the motion: a CSV with a header (`q.<joint>` per degree of freedom,
        /// `qd.<joint>` and `qdd.<joint>` or a time column to differentiate q, in any order), or an
        /// OpenSim .mot/.sto. With --task, the motion alone (the task names the robot).
        #[arg(required = true, num_args = 1..=2, value_name = "ROBOT.urdf MOTION")]
        files: Vec<PathBuf>,
        /// The task the motion was solved for: its robot with its payloads and free base, its
        /// gravity, loads, grasp, contacts and suit apply, so that a solve's motion gives back its
        /// torques.
        #[arg(long, value_name = "TASK.yaml", conflicts_with = "gravity")]
        task: Option<PathBuf>,
        /// Gravity in world axes (m/s^2), e.g. 0,0,-9.81; default 0,0,0 (microgravity).
        #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true)]
        gravity: Option<String>,
        /// Write the table to this file (atomically) instead of standard output.
        #[arg(short = 'o', long, value_name = "OUT.csv")]
        output: Option<PathBuf>,
        /// Refuse a robot file with warnings, exit 2.
        #[arg(long)]
        strict: bool,
    },
}
