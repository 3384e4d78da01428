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

use crate::algorithm::kane::{self, Loads};
use crate::algorithm::kinematics::{self, Data};
use crate::error::{Error, Result};
use crate::multibody::model::Model;
use crate::multibody::sampling::Rng;
use crate::spatial::{rotation_log, Pose};
use crate::task::builder::TaskBuilder;
use crate::task::{Method, Task};

/// One algorithm's timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    pub name: &'static str,
    pub median_ns: f64,
    pub min_ns: f64,
}

/// Settings of a benchmark run.
#[derive(Debug, Clone)]
pub struct BenchOptions {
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
                    format!(
                        "unknown row '{other}'{} (use vx,vy,vz,wx,wy,wz)",
                        crate::util::suggest::suggest(other, &["vx", "vy", "vz", "wx", "wy", "wz"])
                    ),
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
fn time(body: &mut dyn FnMut(usize), opts: &BenchOptions) -> Vec<f64> {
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

/// A task for `solve_step`: the frame moves along a line (on the controlled position rows) from
/// its pose at the first input, damped least squares (damping up to 0.05 below a singular value
/// of 1e-3), consistent accelerations, one sub-step per sample.
fn bench_task(model: &Model, frame: usize, rows: &[usize], q0: &[f64], loads: &Loads) -> Result<Task> {
    let mut b = TaskBuilder::new(model, &model.frames[frame].name);
    b.name("bench").duration(1.0).rate(1000.0).rows(rows);
    let mut by = [0.05, 0.03, 0.02];
    for (r, x) in by.iter_mut().enumerate() {
        if !rows.contains(&r) {
            *x = 0.0;
        }
    }
    b.line_by(by, Some(1.0)).method(&Method::Damped {
        max: 0.05,
        threshold: 1e-3,
    });
    b.feedback(10.0).substeps(1).max_path_error(1e9);
    for (d, &q) in model.dofs.iter().zip(q0) {
        b.initial(&d.name, q);
    }
    b.gravity(loads.gravity.into());
    b.build()
}

/// Sorted per-call samples as a timing.
fn timing(name: &'static str, mut samples: Vec<f64>) -> Timing {
    samples.sort_by(f64::total_cmp);
    Timing {
        name,
        median_ns: samples[samples.len() / 2],
        min_ns: samples[0],
    }
}

/// Runs every benchmark on `model` for frame `frame`.
pub fn run(model: &Model, frame: usize, opts: &BenchOptions) -> Result<Vec<Timing>> {
    if model.nv() == 0 {
        return Err(Error::input(
            &model.name,
            "",
            "the robot has no degrees of freedom to time",
        ));
    }
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    let ins = inputs(model, frame, &loads);
    let mut data = Data::new(model);
    let mut out = vec![0.0; model.nv()];
    // Forward dynamics must work on this robot before it is timed.
    crate::algorithm::forward_dynamics::forward_dynamics(
        model,
        &mut data,
        &ins.q[0],
        &ins.v[0],
        &ins.tau[0],
        &loads,
        &mut out,
    )?;
    let mut results = engines(model, &ins, &loads, opts);
    let chain = kinematics::chain_to(model, frame);
    results.push(timing("jac", time(&mut jacobian(model, frame, &chain, &ins), opts)));
    results.push(timing(
        "ikid_step",
        time(&mut ikid_step(model, frame, &chain, &opts.rows, &ins, &loads), opts),
    ));
    let mut step = solve_step(model, frame, &opts.rows, &ins, &loads)?;
    results.push(timing("solve_step", time(&mut step, opts)));
    Ok(results)
}

/// `id`, `fd`, `mass` and `fk2`: the engines over every body.
fn engines(model: &Model, ins: &Inputs, loads: &Loads, opts: &BenchOptions) -> Vec<Timing> {
    let n = model.nv();
    let mut data = Data::new(model);
    let mut out = vec![0.0; n];
    let id = time(
        &mut |i| {
            kane::inverse_dynamics(model, &mut data, &ins.q[i], &ins.v[i], &ins.a[i], loads, &mut out);
            black_box(out[0]);
        },
        opts,
    );
    let fd = time(
        &mut |i| {
            let (q, v, tau) = (&ins.q[i], &ins.v[i], &ins.tau[i]);
            let r = crate::algorithm::forward_dynamics::forward_dynamics(model, &mut data, q, v, tau, loads, &mut out);
            black_box((r.is_ok(), out[0]));
        },
        opts,
    );
    let mass = time(
        &mut |i| {
            crate::algorithm::mass_matrix::mass_matrix(model, &mut data, &ins.q[i]);
            black_box(data.mass[(0, n - 1)]);
        },
        opts,
    );
    let fk2 = time(
        &mut |i| {
            kinematics::accelerations(model, &mut data, &ins.q[i], &ins.v[i], &ins.a[i]);
            black_box(data.acc[model.bodies.len() - 1].x);
        },
        opts,
    );
    vec![
        timing("id", id),
        timing("fd", fd),
        timing("mass", mass),
        timing("fk2", fk2),
    ]
}

/// `jac`: the frame Jacobian, placing the frame's chain only (as Pinocchio's jac_frame).
fn jacobian<'a>(model: &'a Model, frame: usize, chain: &'a [usize], ins: &'a Inputs) -> impl FnMut(usize) + 'a {
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(model.nv());
    move |i| {
        kinematics::positions_of_chain(model, &mut data, &ins.q[i], chain);
        kinematics::frame_jacobian(model, &data, frame, &mut jac);
        black_box(jac[(0, 0)]);
    }
}

/// `ikid_step`, as the Pinocchio anchor defines it: the chain's poses and frame Jacobian, the
/// pose error to a random target, one damped pseudo-inverse step `J^T (J J^T + 1e-6 I)^-1 e`
/// by Cholesky, and the inverse dynamics at the new posture.
fn ikid_step<'a>(
    model: &'a Model,
    frame: usize,
    chain: &'a [usize],
    rows: &'a [usize],
    ins: &'a Inputs,
    loads: &'a Loads,
) -> impl FnMut(usize) + 'a {
    let n = model.nv();
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(n);
    let (mut qn, mut out) = (vec![0.0; n], vec![0.0; n]);
    move |i| {
        let t = (i * 7 + 3) % SLOTS;
        kinematics::positions_of_chain(model, &mut data, &ins.q[i], chain);
        kinematics::frame_jacobian(model, &data, frame, &mut jac);
        let pose = kinematics::frame_pose(model, &data, frame);
        let dp = ins.target[t].pos - pose.pos;
        let dr = if rows.len() == 6 {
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
                let s: f64 = (0..n).map(|k| jac[(ra, k)] * jac[(rb, k)]).sum();
                a[(r, c)] = s + if r == c { 1e-6 } else { 0.0 };
            }
        }
        let y = nalgebra::Cholesky::new(a).map(|c| c.solve(&e)).unwrap_or_default();
        for k in 0..n {
            let s: f64 = rows.iter().enumerate().map(|(r, &ra)| jac[(ra, k)] * y[r]).sum();
            qn[k] = ins.q[i][k] + s;
        }
        kane::inverse_dynamics(model, &mut data, &qn, &ins.v[i], &ins.a[i], loads, &mut out);
        black_box(out[0]);
    }
}

/// `solve_step`: one output sample of `solve` at one sub-step: velocity with the singular
/// value, consistent acceleration, torques, and the further integration stage.
fn solve_step<'a>(
    model: &'a Model,
    frame: usize,
    rows: &[usize],
    ins: &'a Inputs,
    loads: &Loads,
) -> Result<impl FnMut(usize) + 'a> {
    let n = model.nv();
    let task = bench_task(model, frame, rows, &ins.q[0], loads)?;
    let mut resolver = task.resolver();
    let mut data = Data::new(model);
    let (mut qd, mut qdd, mut qn, mut out) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    Ok(move |i: usize| {
        let t = (i as f64 / SLOTS as f64) * 0.9;
        let target = task.path.at(t, &ins.target[0].rot);
        let q = &ins.q[i];
        let _ = crate::solve::sample(&task, &mut resolver, &mut data, q, &target, &mut qd, &mut qdd, &mut out);
        let _ = crate::solve::stage(&task, &mut resolver, &mut data, q, &target, &mut qn, &mut qdd);
        black_box((out[0], qn[0]));
    })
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
