//! Criterion bench of one solver sample of a payload held with both hands against the same
//! carry in one hand: the stacked resolution of all the end-effectors' rows (velocity and
//! consistent acceleration), Kane's torques, the grip split with its `sum_i J_i^T w_i`, and one
//! further integration stage. `two_hand_spartan` has 18 rows (two hands and the held left
//! foot), `two_hand_spartan_one_hand` 12 (the right hand holding the payload link, the foot).

use std::path::PathBuf;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector6;

use evasolve::algorithm::kinematics::Data;
use evasolve::ik::redundancy::Evaluation;
use evasolve::task::Acceleration;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn grasp_sample(c: &mut Criterion) {
    let mut g = c.benchmark_group("grasp_sample");
    for name in ["two_hand_spartan", "two_hand_spartan_one_hand", "two_hand_box"] {
        let task = evasolve::task::load(&root().join(format!("tasks/{name}.yaml"))).expect("task");
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        let mut resolver = task.multi_resolver();
        let (mut qd, mut qdd, mut tau, mut k) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let hands = task.grasp.as_ref().map_or(0, |g| g.hands.len());
        let mut grip = vec![Vector6::zeros(); hands];
        let mut t = 0.0;
        g.bench_function(name, |b| {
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
                if let Some(grasp) = &task.grasp {
                    grasp.grip(t, &task.loads.gravity, &mut grip);
                    grasp.add_torques(model, &data, &grip, &mut tau);
                }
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

criterion_group!(benches, grasp_sample);
criterion_main!(benches);
