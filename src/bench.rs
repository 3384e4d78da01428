//! `evasolve bench`: per-call timings of the engines and of one solver step on any URDF, with
//! the same definitions as the Pinocchio speed anchor so the two can be run side by side.
//!
//! Inputs cycle through 128 precomputed random states within the joint limits (nothing can be
//! constant-folded); each algorithm is calibrated to about `target_ms` per repetition and run in
//! round-robin repetitions; the median and minimum per-call times are reported.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::{Matrix6, Matrix6xX, Vector3, Vector6};
use serde_json::{json, Value};

use crate::dynamics;
use crate::error::{Error, Result};
use crate::kane::{self, Loads};
use crate::kinematics::{self, Data};
use crate::path::Path;
use crate::redundancy::Resolver;
use crate::spatial::{rotation_log, Pose};
use crate::task::{Acceleration, Method, Task};
use crate::tree::Model;

/// SplitMix64: a small seeded generator for reproducible benchmark inputs.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// `n` values uniform in [lo, hi).
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// Random joint values within the limits, or in [-pi, pi] where there are none.
    pub fn joint_values(&mut self, model: &Model) -> Vec<f64> {
        model
            .dofs
            .iter()
            .map(|d| {
                if d.has_position_limits() && d.lower < d.upper {
                    self.uniform(d.lower, d.upper)
                } else {
                    self.uniform(-std::f64::consts::PI, std::f64::consts::PI)
                }
            })
            .collect()
    }
}

/// One algorithm's timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    pub name: &'static str,
    pub median_ns: f64,
    pub min_ns: f64,
}

/// Settings of a benchmark run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Task rows of the Jacobian for `ikid_step` and `solve_step`, indices into x y z rx ry rz.
    pub rows: Vec<usize>,
    pub repetitions: usize,
    pub target_ms: f64,
}

/// Parses `vx,vy,vz,wx,wy,wz` (or `x,y,z,rx,ry,rz`) into row indices.
pub fn parse_rows(s: &str) -> Result<Vec<usize>> {
    let mut rows = Vec::new();
    for name in s.split(',').map(str::trim) {
        let r = match name {
            "vx" | "x" => 0,
            "vy" | "y" => 1,
            "vz" | "z" => 2,
            "wx" | "rx" => 3,
            "wy" | "ry" => 4,
            "wz" | "rz" => 5,
            other => {
                return Err(Error::input(
                    "",
                    "--rows",
                    format!("unknown row '{other}' (use vx,vy,vz,wx,wy,wz)"),
                ))
            }
        };
        if rows.contains(&r) {
            return Err(Error::input("", "--rows", format!("row '{name}' given twice")));
        }
        rows.push(r);
    }
    rows.sort_unstable();
    Ok(rows)
}

const SLOTS: usize = 128;

struct Inputs {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    a: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
    target: Vec<Pose>,
}

fn inputs(model: &Model, frame: usize, loads: &Loads) -> Inputs {
    let mut rng = Rng::new(42);
    let n = model.nv();
    let mut data = Data::new(model);
    let mut ins = Inputs {
        q: vec![],
        v: vec![],
        a: vec![],
        tau: vec![],
        target: vec![],
    };
    for _ in 0..SLOTS {
        let q = rng.joint_values(model);
        let v: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let a: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let mut tau = vec![0.0; n];
        kane::inverse_dynamics(model, &mut data, &q, &v, &a, loads, &mut tau);
        let qt = rng.joint_values(model);
        kinematics::positions(model, &mut data, &qt);
        ins.target.push(kinematics::frame_pose(model, &data, frame));
        ins.q.push(q);
        ins.v.push(v);
        ins.a.push(a);
        ins.tau.push(tau);
    }
    ins
}

/// Times `body(slot)`: calibrated to about `target_ms` per repetition; returns per-call ns of
/// each repetition.
fn time(body: &mut dyn FnMut(usize), opts: &Options) -> Vec<f64> {
    let mut iters = 64usize;
    loop {
        let t0 = Instant::now();
        for k in 0..iters {
            body(k % SLOTS);
        }
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        if ms > opts.target_ms / 4.0 || iters > 1 << 30 {
            iters = ((iters as f64 * opts.target_ms / ms.max(1e-3)) as usize).max(64);
            break;
        }
        iters *= 4;
    }
    (0..opts.repetitions)
        .map(|_| {
            let t0 = Instant::now();
            for k in 0..iters {
                body(k % SLOTS);
            }
            t0.elapsed().as_secs_f64() * 1e9 / iters as f64
        })
        .collect()
}

/// A task for `solve_step`: the frame moves along a line from its pose at the first input,
/// damped least squares (damping up to 0.05 below a singular value of 1e-3), consistent
/// accelerations, one sub-step per sample.
fn bench_task(model: &Model, frame: usize, rows: &[usize], q0: &[f64], loads: &Loads) -> Task {
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let start = kinematics::frame_pose(model, &data, frame).pos;
    Task {
        name: "bench".into(),
        file: "bench".into(),
        robot_file: Default::default(),
        model: model.clone(),
        frame,
        loads: loads.clone(),
        duration: 1.0,
        rate: 1000.0,
        q0: q0.to_vec(),
        path: Path::Line {
            start,
            end: start + Vector3::new(0.05, 0.03, 0.02),
            duration: 1.0,
            turn: Vector3::zeros(),
        },
        rows: rows.to_vec(),
        method: Method::Damped {
            max: 0.05,
            threshold: 1e-3,
        },
        weights: vec![1.0; model.nv()],
        posture_gain: 0.0,
        limit_gain: 0.0,
        feedback: 10.0,
        acceleration: Acceleration::Consistent,
        substeps: 1,
        max_path_error: f64::INFINITY,
        replay_window: None,
    }
}

/// Runs every benchmark on `model` for frame `frame`.
pub fn run(model: &Model, frame: usize, opts: &Options) -> Result<Vec<Timing>> {
    if model.nv() == 0 {
        return Err(Error::input(
            &model.name,
            "",
            "the robot has no degrees of freedom to time",
        ));
    }
    let n = model.nv();
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    let ins = inputs(model, frame, &loads);
    let mut data = Data::new(model);
    let mut out = vec![0.0; n];
    // Forward dynamics must work on this robot before it is timed.
    dynamics::forward_dynamics(model, &mut data, &ins.q[0], &ins.v[0], &ins.tau[0], &loads, &mut out)?;
    let mut jac = Matrix6xX::zeros(n);
    let mut qn = vec![0.0; n];
    let rows = opts.rows.clone();
    let task = bench_task(model, frame, &rows, &ins.q[0], &loads);
    let mut resolver = Resolver::new(&task);
    let mut qd = vec![0.0; n];
    let mut qdd = vec![0.0; n];
    let mut results = Vec::new();
    let mut record = |name: &'static str, samples: Vec<f64>| {
        let mut s = samples;
        s.sort_by(f64::total_cmp);
        results.push(Timing {
            name,
            median_ns: s[s.len() / 2],
            min_ns: s[0],
        });
    };

    record(
        "id",
        time(
            &mut |i| {
                kane::inverse_dynamics(model, &mut data, &ins.q[i], &ins.v[i], &ins.a[i], &loads, &mut out);
                black_box(out[0]);
            },
            opts,
        ),
    );
    record(
        "fd",
        time(
            &mut |i| {
                let r =
                    dynamics::forward_dynamics(model, &mut data, &ins.q[i], &ins.v[i], &ins.tau[i], &loads, &mut out);
                black_box((r.is_ok(), out[0]));
            },
            opts,
        ),
    );
    record(
        "mass",
        time(
            &mut |i| {
                dynamics::mass_matrix(model, &mut data, &ins.q[i]);
                black_box(data.mass[(0, n - 1)]);
            },
            opts,
        ),
    );
    record(
        "fk2",
        time(
            &mut |i| {
                kinematics::accelerations(model, &mut data, &ins.q[i], &ins.v[i], &ins.a[i]);
                black_box(data.acc[model.bodies.len() - 1].x);
            },
            opts,
        ),
    );
    // The Jacobian needs the poses of the frame's chain only (as Pinocchio's jac_frame).
    let chain = kinematics::chain_to(model, frame);
    record(
        "jac",
        time(
            &mut |i| {
                kinematics::positions_of_chain(model, &mut data, &ins.q[i], &chain);
                kinematics::frame_jacobian(model, &data, frame, &mut jac);
                black_box(jac[(0, 0)]);
            },
            opts,
        ),
    );
    let m = rows.len();
    record(
        "ikid_step",
        time(
            &mut |i| {
                let t = (i * 7 + 3) % SLOTS;
                kinematics::positions_of_chain(model, &mut data, &ins.q[i], &chain);
                kinematics::frame_jacobian(model, &data, frame, &mut jac);
                let pose = kinematics::frame_pose(model, &data, frame);
                let dp = ins.target[t].pos - pose.pos;
                let dr = if m == 6 {
                    rotation_log(&(ins.target[t].rot * pose.rot.transpose()))
                } else {
                    Vector3::zeros()
                };
                let full = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
                let mut a = Matrix6::identity();
                let mut e = Vector6::zeros();
                for (r, &ra) in rows.iter().enumerate() {
                    e[r] = full[ra];
                    for (c, &rb) in rows.iter().enumerate() {
                        let mut s = 0.0;
                        for k in 0..n {
                            s += jac[(ra, k)] * jac[(rb, k)];
                        }
                        a[(r, c)] = s + if r == c { 1e-6 } else { 0.0 };
                    }
                }
                let y = nalgebra::Cholesky::new(a).map(|c| c.solve(&e)).unwrap_or_default();
                for k in 0..n {
                    let mut s = 0.0;
                    for (r, &ra) in rows.iter().enumerate() {
                        s += jac[(ra, k)] * y[r];
                    }
                    qn[k] = ins.q[i][k] + s;
                }
                kane::inverse_dynamics(model, &mut data, &qn, &ins.v[i], &ins.a[i], &loads, &mut out);
                black_box(out[0]);
            },
            opts,
        ),
    );
    record(
        "solve_step",
        time(
            &mut |i| {
                let t = (i as f64 / SLOTS as f64) * 0.9;
                let target = task.path.at(t, &ins.target[0].rot);
                // One output sample at one sub-step: velocity with the singular value,
                // consistent acceleration, torques, and the further integration stage.
                let _ = crate::solve::sample(
                    &task,
                    &mut resolver,
                    &mut data,
                    &ins.q[i],
                    &target,
                    &mut qd,
                    &mut qdd,
                    &mut out,
                );
                let _ = crate::solve::stage(&task, &mut resolver, &mut data, &ins.q[i], &target, &mut qn, &mut qdd);
                black_box((out[0], qn[0]));
            },
            opts,
        ),
    );
    Ok(results)
}

/// One line per algorithm.
pub fn text(model: &Model, timings: &[Timing]) -> String {
    let mut s = format!("{} ({} degrees of freedom), ns per call:\n", model.name, model.nv());
    for t in timings {
        s.push_str(&format!(
            "  {:<11} median {:>10.1}  min {:>10.1}\n",
            t.name, t.median_ns, t.min_ns
        ));
    }
    s
}

/// The timings as JSON.
pub fn json(model: &Model, timings: &[Timing]) -> Value {
    json!({
        "robot": model.name,
        "nv": model.nv(),
        "timings": timings.iter().map(|t| json!({"name": t.name, "median_ns": t.median_ns, "min_ns": t.min_ns})).collect::<Vec<_>>(),
    })
}
