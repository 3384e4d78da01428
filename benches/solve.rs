//! Criterion benches of the whole job and of one solver step: the paper's task at 1 kHz output
//! (20,001 samples) as the `solve` command runs it (read the task and robot, solve, Kane torques,
//! the CSV written alongside, summary and plots), its parts (parse + solve + CSV in memory; the
//! solve alone), one output sample of `solve` per robot, and one with `limits: report` and `keep`.

use std::path::PathBuf;

use criterion::{black_box, criterion_group, criterion_main, Criterion};

use evasolve::algorithm::kinematics::{self, Data};
use evasolve::solve::{sample, stage};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The paper's task at `rate` samples per second, written beside the bundled one.
fn paper_task(rate: u32) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).expect("bundled task");
    let text = text.replace("rate: 100 ", &format!("rate: {rate} "));
    let dir = std::env::temp_dir().join("evasolve-bench");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let robots = root().join("robots");
    let text = text.replace("../robots", &robots.display().to_string());
    let path = dir.join(format!("spartan_circle_{rate}.yaml"));
    std::fs::write(&path, text).expect("write task");
    path
}

fn whole_solve(c: &mut Criterion) {
    let path = paper_task(1000);
    let mut g = c.benchmark_group("whole");
    g.sample_size(20);
    g.bench_function("spartan_circle_1khz_parse_solve_csv", |b| {
        b.iter(|| {
            let task = evasolve::task::load(&path).expect("task");
            let sol = evasolve::solve::solve(&task).expect("solve");
            black_box(evasolve::report::trajectory_csv(&task, &sol).len())
        })
    });
    // The `solve` command's whole job as main runs it: read, solve with the trajectory streamed
    // to disk on a second thread, summary, the six plots.
    let options = evasolve::cli::run::RunOptions {
        output: Some(std::env::temp_dir().join("evasolve-bench").join("out")),
        ..Default::default()
    };
    g.bench_function("spartan_circle_1khz_command", |b| {
        b.iter(|| black_box(evasolve::cli::run::solve(&path, &options).expect("run").solution.len()))
    });
    g.bench_function("spartan_circle_1khz_solve_only", |b| {
        let task = evasolve::task::load(&path).expect("task");
        b.iter(|| black_box(evasolve::solve::solve(&task).expect("solve").len()))
    });
    g.finish();
}

/// One output sample of `solve` as it runs (velocity with the singular value, consistent
/// acceleration, torques, and the further integration stage), on each bundled task's robot.
fn solver_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("solver_step");
    for name in [
        "spartan_circle",
        "arm7_orientation_held",
        "twin_arm_reach",
        "payload_transfer",
    ] {
        let task = evasolve::task::load(&root().join(format!("tasks/{name}.yaml"))).expect("task");
        let model = &task.model;
        let mut data = Data::new(model);
        let mut resolver = task.resolver();
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let n = model.nv();
        let (mut qd, mut qdd, mut tau, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = 0.0;
        g.bench_function(name, |b| {
            b.iter(|| {
                t = (t + 1e-3) % task.duration;
                let target = task.path.at(t, &rot0);
                let q = &task.q0;
                sample(&task, &mut resolver, &mut data, q, &target, &mut qd, &mut qdd, &mut tau).expect("sample");
                stage(&task, &mut resolver, &mut data, q, &target, &mut k, &mut qdd).expect("stage");
                black_box((tau[0], k[0]))
            })
        });
    }
    g.finish();
}

/// One output sample of the two-hand task (`tasks/two_arm_reach.yaml`, 9 rows on 13 joints),
/// stacked and ordered, and of the same robot with its left hand alone (6 rows, the
/// one-end-effector resolver): the ratio is the cost of the second hand.
fn two_hand_step(c: &mut Criterion) {
    use evasolve::ik::redundancy::Evaluation;
    use evasolve::task::Acceleration;
    let mut g = c.benchmark_group("two_hand_step");
    let file = root().join("tasks/two_arm_reach.yaml");
    let text = std::fs::read_to_string(&file).expect("task");
    let dir = root().join("tasks");
    let one_hand = text.split("end_effectors:").next().expect("head").to_string()
        + "end_effector: left_hand\npath: { kind: line, by: [0.10, 0.05, 0.08] }\ntask_space: [x, y, z, rx, ry, rz]\n"
        + "redundancy: { method: min-norm, posture: 0.5 }\n";
    let task = evasolve::task::parse(&one_hand, "one_hand.yaml", &dir, "one_hand").expect("task");
    {
        let model = &task.model;
        let mut data = Data::new(model);
        let mut resolver = task.resolver();
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let n = model.nv();
        let (mut qd, mut qdd, mut tau, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = 0.0;
        g.bench_function("one_hand", |b| {
            b.iter(|| {
                t = (t + 1e-3) % task.duration;
                let target = task.path.at(t, &rot0);
                let q = &task.q0;
                sample(&task, &mut resolver, &mut data, q, &target, &mut qd, &mut qdd, &mut tau).expect("sample");
                stage(&task, &mut resolver, &mut data, q, &target, &mut k, &mut qdd).expect("stage");
                black_box((tau[0], k[0]))
            })
        });
    }
    for how in ["stacked", "ordered"] {
        let text = text.replace("tasks: stacked", &format!("tasks: {how}"));
        let task = evasolve::task::parse(&text, "two_hands.yaml", &dir, "two_hands").expect("task");
        let model = &task.model;
        let mut data = Data::new(model);
        let mut resolver = task.multi_resolver();
        let n = model.nv();
        let (mut qd, mut qdd, mut tau, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = 0.0;
        g.bench_function(format!("two_hands_{how}"), |b| {
            b.iter(|| {
                t = (t + 1e-3) % task.duration;
                let q = &task.q0;
                resolver
                    .velocity(model, &mut data, q, t, Evaluation::Sample, &mut qd)
                    .expect("sample");
                resolver.acceleration(model, &mut data, &qd, Acceleration::Consistent, &mut qdd);
                evasolve::algorithm::kane::inverse_dynamics_at_poses(
                    model,
                    &mut data,
                    &qd,
                    &qdd,
                    &task.loads,
                    &mut tau,
                );
                resolver
                    .velocity(model, &mut data, q, t, Evaluation::Stage, &mut k)
                    .expect("stage");
                resolver.acceleration(model, &mut data, &k, Acceleration::Consistent, &mut qdd);
                black_box((tau[0], k[0]))
            })
        });
    }
    g.finish();
}

/// One output sample of the paper's task (as in `solver_step`) with `limits: report` (the
/// default) and `limits: keep` (the limit factors, pushes and their rates on top), on a posture
/// with the elbow and the wrist inside their limit zones.
fn limits_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("limits_step");
    for name in ["spartan_circle", "spartan_circle_keep"] {
        let task = evasolve::task::load(&root().join(format!("tasks/{name}.yaml"))).expect("task");
        let model = &task.model;
        let mut data = Data::new(model);
        let mut resolver = task.resolver();
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let n = model.nv();
        let (mut qd, mut qdd, mut tau, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut q = task.q0.clone();
        q[model.dof("elbow").expect("elbow")] -= 2f64.to_radians();
        q[model.dof("wrist").expect("wrist")] += 1f64.to_radians();
        let mut t = 0.0;
        g.bench_function(name, |b| {
            b.iter(|| {
                t = (t + 1e-3) % task.duration;
                let target = task.path.at(t, &rot0);
                sample(
                    &task,
                    &mut resolver,
                    &mut data,
                    &q,
                    &target,
                    &mut qd,
                    &mut qdd,
                    &mut tau,
                )
                .expect("sample");
                stage(&task, &mut resolver, &mut data, &q, &target, &mut k, &mut qdd).expect("stage");
                black_box((tau[0], k[0]))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, whole_solve, solver_step, two_hand_step, limits_step);
criterion_main!(benches);
