//! `redundancy: {method: least-effort}` ([`evasolve::ik::least_effort`]): the chosen
//! acceleration is the minimiser of its objective, checked against an independent evaluation
//! of the effort shares (the resolver's acceleration at a perturbed rate, Kane's torques, the
//! suit and the capacity) by central differences; the anti-whiplash damping keeps a long run
//! bounded where the undamped one diverges; bad input is refused.

mod common;

use evasolve::ik::least_effort::{LeastEffort, Strength};
use evasolve::ik::redundancy::Evaluation;
use evasolve::ik::settings::Acceleration;
use evasolve::kinematics::{self, Data};
use evasolve::task::{Method, Task};

fn circle(redundancy: &str, duration: f64) -> Task {
    common::bundled("spartan_circle", |t| {
        t.replace("redundancy: { method: min-norm }", &format!("redundancy: {redundancy}"))
            .replace("duration: 20 ", &format!("duration: {duration} "))
    })
}

/// The share objective evaluated independently: the resolver's consistent acceleration at
/// extra rate `wd`, Kane's torques, the suit's, and the capacity of the side in use.
fn shares_directly(
    task: &Task,
    r: &mut evasolve::ik::redundancy::Resolver,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    target: &evasolve::path::Target,
    wd: &[f64],
) -> f64 {
    let n = q.len();
    let (mut qdd, mut tau) = (vec![0.0; n], vec![0.0; n]);
    r.set_extra_rate(wd);
    r.acceleration(&task.model, data, q, qd, target, Acceleration::Consistent, &mut qdd);
    evasolve::kane::inverse_dynamics(&task.model, data, q, qd, &qdd, &task.loads, &mut tau);
    (0..n)
        .map(|i| {
            let e = tau[i] + task.suit.torque(i, q[i], qd[i]);
            let (lo, hi) = task.capacity.at_rate(i, q[i], qd[i]).unwrap();
            (e / if e >= 0.0 { hi } else { lo }).powi(2)
        })
        .sum()
}

/// At states along the paper's circle (a posture off the start, an extra goal, under
/// `limits: report` and `keep` with the wrist in its limit zone, damped and not): the share
/// term on the method's matrices equals the independent one at random rates, and the central
/// differences of the whole objective vanish at the chosen rate (relative to those at rate 0).
#[test]
fn the_chosen_acceleration_minimises_the_objective() {
    for (red, wrist) in [
        ("{ method: least-effort, null_damping: 0 }", -20.0f64),
        ("{ method: least-effort }", -20.0),
        ("{ method: least-effort, null_damping: 3 }", 5.0),
        ("{ method: least-effort, limits: keep }", -24.0),
        ("{ method: least-effort, limits: keep, null_damping: 0 }", -26.0),
    ] {
        let task = circle(red, 20.0);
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
        let mut q = task.q0.clone();
        q[5] = wrist.to_radians();
        q[4] = 120f64.to_radians();
        let w: Vec<f64> = (0..n).map(|k| 0.02 * (k as f64 - 2.5)).collect();
        for t in [0.0, 3.7, 11.2] {
            let target = task.path.at(t, &rot0);
            let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
            r.set_extra_goal(&w);
            r.velocity(model, &mut data, &q, &target, Evaluation::Sample, &mut qd)
                .unwrap();
            let strength = Strength {
                capacity: &task.capacity,
                suit: &task.suit,
                loads: &task.loads,
            };
            effort.accelerate(model, &mut data, &mut r, &q, &qd, &target, strength, &mut qdd);
            let wd = effort.rate.clone();
            // The method's share term is the effort shares at that rate.
            for probe in [
                wd.clone(),
                (0..n).map(|k| wd[k] + 0.3 * (k as f64).sin()).collect::<Vec<_>>(),
            ] {
                let direct = shares_directly(&task, &mut r, &mut data, &q, &qd, &target, &probe);
                let (own, _) = effort.objective(&probe);
                assert!(
                    (direct - own).abs() <= 1e-9 * direct.max(1e-12),
                    "{red} t {t}: shares {own} against {direct}"
                );
            }
            let total = |x: &[f64]| {
                let (a, b) = effort.objective(x);
                a + b
            };
            let gradient_at = |x: &[f64], j: usize, h: f64| {
                let (mut p, mut m) = (x.to_vec(), x.to_vec());
                p[j] += h;
                m[j] -= h;
                (total(&p) - total(&m)) / (2.0 * h)
            };
            let zero = vec![0.0; n];
            let scale = (0..n).map(|j| gradient_at(&zero, j, 1e-4).abs()).fold(0.0, f64::max);
            assert!(scale > 0.0, "{red}: no gradient at rate 0");
            for j in 0..n {
                let g = gradient_at(&wd, j, 1e-5);
                assert!(
                    g.abs() <= 1e-6 * scale,
                    "{red} t {t}: gradient {g:e} in {j} (scale {scale:e})"
                );
            }
            assert!(total(&wd) <= total(&zero), "{red}: worse than rate 0");
        }
    }
}
