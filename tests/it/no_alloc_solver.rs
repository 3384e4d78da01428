//! The per-sample work of `solve` allocates nothing: target evaluation, the resolver's velocity
//! and consistent or paper acceleration, and Kane's torques, counted by a global allocator that
//! tallies allocations made on this test's thread.

use crate::common;

use evasolve::algorithm::kinematics::{self, Data};
use evasolve::task::Acceleration;
use std::path::PathBuf;

use common::alloc::allocations;

#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 64]);
    assert!(allocations() > before, "the counting allocator missed an allocation");
    drop(v);
}

#[test]
fn a_solver_sample_allocates_nothing() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    for name in [
        "spartan_circle",
        "payload_transfer",
        "arm7_orientation_held",
        "arm7_turn_waypoints",
        "twin_arm_reach",
        // `limits: keep`: the limit factors, pushes and their rates.
        "spartan_circle_keep",
        "paper_push_keep",
    ] {
        let task = evasolve::task::load(&root.join(format!("tasks/{name}.yaml"))).unwrap();
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        let mut resolver = task.resolver();
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let (mut qd, mut qdd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut step = |t: f64| {
            let target = task.path.at(t, &rot0);
            evasolve::solve::sample(
                &task,
                &mut resolver,
                &mut data,
                &task.q0,
                &target,
                &mut qd,
                &mut qdd,
                &mut tau,
            )
            .unwrap();
            resolver.acceleration(model, &mut data, &task.q0, &qd, &target, Acceleration::Paper, &mut qdd);
            evasolve::solve::stage(&task, &mut resolver, &mut data, &task.q0, &target, &mut qd, &mut qdd).unwrap();
        };
        step(0.0);
        let before = allocations();
        for k in 0..50 {
            step(k as f64 * task.duration / 50.0);
        }
        assert_eq!(allocations() - before, 0, "{name}: the per-sample path allocated");
        assert!(tau.iter().all(|x| x.is_finite()));
    }
}

/// A whole solve with its trajectory streamed to the writing thread allocates a fixed number of
/// times on the solving thread, however long the run: the solution's arrays once, and at most
/// the few blocks in flight to the writer, which come back to be refilled.
#[test]
fn a_streamed_solve_allocates_a_fixed_amount_whatever_its_length() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root.join("tasks/spartan_circle.yaml")).unwrap();
    let text = text.replace("../robots", &root.join("robots").display().to_string());
    let mut counts = Vec::new();
    for rate in [100, 5000] {
        let path = tmp.path().join(format!("circle_{rate}.yaml"));
        std::fs::write(&path, text.replace("rate: 100 ", &format!("rate: {rate} "))).unwrap();
        let task = evasolve::task::load(&path).unwrap();
        let out = tmp.path().join(format!("out_{rate}/trajectory.csv"));
        let mut writer = evasolve::report::TrajectoryWriter::start(&out, &task).unwrap();
        let before = allocations();
        let sol = evasolve::solve::solve_observed(&task, &mut |sol, rows| writer.push(sol, rows)).unwrap();
        counts.push(allocations() - before);
        assert_eq!(sol.len(), 20 * rate + 1);
        writer.finish().unwrap().commit().unwrap();
        let lines = std::fs::read_to_string(&out).unwrap().lines().count();
        assert_eq!(lines, 20 * rate + 2);
    }
    // 100,001 samples are 196 blocks of 512 rows: one allocation per block would show here.
    assert!(
        counts[1] <= counts[0] + 20,
        "allocations at 100 Hz and 5 kHz: {counts:?}"
    );
}

/// The several-end-effector resolver allocates nothing per sample either: both hands stacked,
/// ordered, and ordered with the paper's acceleration refused (consistent only), and stacked
/// under `limits: keep` (plain and damped, whose eigenvector iterates on) at a posture inside
/// the limit zones.
#[test]
fn a_two_hand_sample_allocates_nothing() {
    use evasolve::ik::redundancy::Evaluation;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let damped = std::fs::read_to_string(root.join("tasks/two_arm_reach.yaml"))
        .unwrap()
        .replace("method: min-norm", "method: damped, damping: 0.1, threshold: 0.5");
    let damped_keep = std::fs::read_to_string(root.join("tasks/two_arm_reach_keep.yaml"))
        .unwrap()
        .replace("method: min-norm", "method: damped, damping: 0.3, threshold: 2");
    let tasks = [
        evasolve::task::load(&root.join("tasks/two_arm_reach.yaml")).unwrap(),
        evasolve::task::load(&root.join("tasks/two_arm_ordered.yaml")).unwrap(),
        evasolve::task::parse(&damped, "damped.yaml", &root.join("tasks"), "damped").unwrap(),
        evasolve::task::load(&root.join("tasks/two_arm_reach_keep.yaml")).unwrap(),
        evasolve::task::parse(&damped_keep, "damped_keep.yaml", &root.join("tasks"), "damped_keep").unwrap(),
    ];
    for task in &tasks {
        let model = &task.model;
        let n = model.nv();
        let mut q = task.q0.clone();
        if task.limits == evasolve::ik::joint_limits::LimitMode::Keep {
            // The left wrist roll and the right shoulder roll inside their zones.
            q[model.dof("left_wrist_roll").unwrap()] = 0.55;
            q[model.dof("right_shoulder_roll").unwrap()] = -0.4;
        }
        let q = &q;
        let mut data = Data::new(model);
        let mut resolver = task.multi_resolver();
        let (mut qd, mut qdd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut step = |t: f64| {
            resolver
                .velocity(model, &mut data, q, t, Evaluation::Sample, &mut qd)
                .unwrap();
            resolver.acceleration(model, &mut data, &qd, Acceleration::Consistent, &mut qdd);
            evasolve::algorithm::kane::inverse_dynamics_at_poses(model, &mut data, &qd, &qdd, &task.loads, &mut tau);
            resolver.acceleration(model, &mut data, &qd, Acceleration::Paper, &mut qdd);
            resolver
                .velocity(model, &mut data, q, t, Evaluation::Stage, &mut qd)
                .unwrap();
            resolver.acceleration(model, &mut data, &qd, Acceleration::Consistent, &mut qdd);
        };
        step(0.0);
        let before = allocations();
        for k in 0..50 {
            step(k as f64 * task.duration / 50.0);
        }
        assert_eq!(
            allocations() - before,
            0,
            "{}: the per-sample path allocated",
            task.name
        );
        assert!(tau.iter().all(|x| x.is_finite()));
    }
}
