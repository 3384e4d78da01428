//! The per-sample work of `redundancy: {method: least-effort}` allocates nothing: the
//! resolver's velocity with the extra goal, the least-effort acceleration (mass matrix,
//! torques, Newton steps on the effort sides), counted by the counting allocator.

use crate::common;

use common::alloc::allocations;
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::ik::least_effort::{LeastEffort, Strength};
use evasolve::ik::redundancy::Evaluation;
use evasolve::task::Method;

#[test]
fn a_least_effort_sample_allocates_nothing() {
    for red in [
        "{ method: least-effort }",
        "{ method: least-effort, limits: keep, null_damping: 0 }",
    ] {
        let task = common::bundled("spartan_circle", |t| {
            t.replace("redundancy: { method: min-norm }", &format!("redundancy: {red}"))
        });
        let Method::LeastEffort { null_damping } = task.method else {
            panic!()
        };
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let mut r = task.resolver();
        let mut effort = LeastEffort::new(model, null_damping, &task.capacity);
        let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
        let w: Vec<f64> = (0..n).map(|k| 0.01 * k as f64).collect();
        let mut step = |t: f64| {
            let target = task.path.at(t, &rot0);
            r.set_extra_goal(&w);
            r.velocity(model, &mut data, &task.q0, &target, Evaluation::Sample, &mut qd)
                .unwrap();
            let strength = Strength {
                capacity: &task.capacity,
                suit: &task.suit,
                loads: &task.loads,
            };
            effort.accelerate(model, &mut data, &mut r, &task.q0, &qd, &target, strength, &mut qdd);
        };
        step(0.0);
        let before = allocations();
        for k in 0..50 {
            step(k as f64 * 0.4);
        }
        assert_eq!(allocations() - before, 0, "{red}: the least-effort sample allocated");
        assert!(qdd.iter().all(|x| x.is_finite()));
    }
}
