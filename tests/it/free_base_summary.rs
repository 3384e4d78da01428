//! summary.json's `free_base` entry says what the report's line says: without contacts the
//! momentum is conserved and its drift is a number at rounding level; with contacts (feet on the
//! ground, a hand on a handrail) the contacts exchange momentum with the world, so the momentum
//! drifts are null with `momentum_conserved: false` and a reason, not a number that looks like a
//! failed conservation check. The momentum is recomputed here from the solved motion, so that the
//! test shows the contacts' momentum really changes.

use std::path::Path;

use evasolve::algorithm::{kinematics, momentum};
use evasolve::cli::run::{self, Outcome, RunOptions as Options};
use evasolve::multibody::data::Data;

fn solve(name: &str) -> (tempfile::TempDir, Outcome, serde_json::Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let options = Options {
        output: Some(dir.path().join("out")),
        no_animation: true,
        ..Options::default()
    };
    let task = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tasks")
        .join(format!("{name}.yaml"));
    let outcome = run::solve(&task, &options).expect("the task solves");
    let summary = serde_json::from_str(&std::fs::read_to_string(outcome.dir.join("summary.json")).unwrap()).unwrap();
    let report = outcome.text.clone();
    (dir, outcome, summary, report)
}

/// The largest change of the spatial momentum about the world origin over the run, and the
/// largest momentum one body carries (|p| + |L|: a free body's total stays zero), from the
/// solved q and qd.
fn momentum_change(o: &Outcome) -> (f64, f64) {
    let (model, sol) = (&o.task.model, &o.solution);
    let n = sol.nv;
    let mut data = Data::new(model);
    let (mut h0, mut change, mut size) = (nalgebra::Vector6::zeros(), 0.0f64, 0.0f64);
    for k in 0..sol.len() {
        kinematics::velocities(
            model,
            &mut data,
            &sol.q[k * n..(k + 1) * n],
            &sol.qd[k * n..(k + 1) * n],
        );
        let h = momentum::momentum(model, &data);
        if k == 0 {
            h0 = h;
        }
        let norm = |v: nalgebra::Vector6<f64>| v.fixed_rows::<3>(0).norm() + v.fixed_rows::<3>(3).norm();
        change = change.max(norm(h - h0));
        for i in 0..model.bodies.len() {
            let hb = momentum::body_inertia(model, &data, i) * momentum::body_velocity(&data, i);
            size = size.max(norm(hb));
        }
    }
    (change, size)
}

#[test]
fn with_contacts_the_summary_gives_no_momentum_drift_and_says_why() {
    for name in ["two_feet_stance", "handrail_tool_move"] {
        let (_dir, o, summary, report) = solve(name);
        let fb = &summary["free_base"];
        assert!(fb.is_object(), "{name}: a free base has the entry: {fb}");
        assert_eq!(fb["momentum_conserved"], serde_json::json!(false), "{name}");
        assert!(
            fb["momentum_reason"]
                .as_str()
                .unwrap()
                .contains("contacts exchange momentum"),
            "{name}: {fb}"
        );
        for key in [
            "linear_momentum_drift",
            "angular_momentum_drift",
            "momentum_relative_drift",
        ] {
            assert!(fb[key].is_null(), "{name}: {key} is {}", fb[key]);
        }
        // The attitude and centre of mass drifts describe the motion either way.
        assert!(fb["attitude_drift_deg"].as_f64().unwrap().is_finite(), "{name}");
        assert!(fb["com_drift"].as_f64().unwrap() >= 0.0, "{name}");
        // The momentum does change: the null stands for a real exchange with the world.
        let (change, size) = momentum_change(&o);
        assert!(
            size > 0.0 && change > 1e-3 * size,
            "{name}: momentum change {change} of {size}"
        );
        assert!(
            report.contains("momentum not conserved"),
            "{name}: the report says so too"
        );
    }
}

#[test]
fn without_contacts_the_summary_gives_the_momentum_drift() {
    let (_dir, o, summary, _) = solve("satellite_arm7_free");
    let fb = &summary["free_base"];
    assert_eq!(fb["momentum_conserved"], serde_json::json!(true));
    assert!(fb["momentum_reason"].is_null(), "{fb}");
    let rel = fb["momentum_relative_drift"].as_f64().unwrap();
    assert!(rel <= 1e-9, "{rel}");
    // The written drift is the recomputed one's order: both at rounding level of a body's momentum.
    let (change, size) = momentum_change(&o);
    assert!(size > 1.0, "the body moves: {size}");
    assert!(change <= 1e-9 * size, "{change} of {size}");
    assert!(fb["linear_momentum_drift"].as_f64().unwrap() <= 1e-9 * size);
    let fixed = solve("spartan_circle").2;
    assert!(fixed["free_base"].is_null());
}
