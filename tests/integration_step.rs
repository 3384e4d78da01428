//! The default integration step (`substeps` left out: steps of at most 10 ms) against runs of
//! the same bundled tasks at 16 times finer steps: joint angles within 1e-9 rad (or m) and
//! torques within 1e-6 of their peak, and the error falling as the fourth power of the step,
//! which is what the two-derivative Runge-Kutta method of order four promises.

use std::path::{Path, PathBuf};

use evasolve::solve::{solve, Solution};
use evasolve::task::{self, Task};
use serde_yaml::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bundled task `name`, with `substeps` set when given, and its solution.
fn solved(name: &str, substeps: Option<usize>) -> (Task, Solution) {
    let path = root().join("tasks").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut doc: Value = serde_yaml::from_str(&text).unwrap();
    if let Some(s) = substeps {
        doc["substeps"] = Value::from(s as u64);
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let t = task::from_value(&doc, &path.display().to_string(), dir, None).unwrap();
    let sol = solve(&t).unwrap_or_else(|e| panic!("{name}: {e}"));
    (t, sol)
}

/// The largest joint difference and the largest torque difference over the torques' peak.
fn gaps(a: &Solution, b: &Solution) -> (f64, f64) {
    assert_eq!(a.q.len(), b.q.len());
    let dq = a.q.iter().zip(&b.q).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let dtau = a.tau.iter().zip(&b.tau).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let peak = b.tau.iter().map(|x| x.abs()).fold(0.0, f64::max).max(1e-300);
    (dq, dtau / peak)
}

#[test]
fn the_default_step_is_ten_ms_at_most() {
    let mut checked = 0;
    for entry in std::fs::read_dir(root().join("tasks")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        if path.extension().is_none_or(|e| e != "yaml") || text.contains("substeps") {
            continue;
        }
        let t = task::load(&path).unwrap();
        let step = |n: usize| 1.0 / (t.rate * n as f64);
        assert!(
            step(t.substeps) <= 0.01 + 1e-15,
            "{}: step {} s",
            path.display(),
            step(t.substeps)
        );
        assert!(
            t.substeps == 1 || step(t.substeps - 1) > 0.01,
            "{}: {} sub-steps where fewer would do",
            path.display(),
            t.substeps
        );
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} bundled tasks");
    let paper = task::load(&root().join("tasks/spartan_circle.yaml")).unwrap();
    assert_eq!((paper.rate, paper.substeps), (100.0, 1));
}

#[test]
fn the_default_step_is_accurate_on_the_bundled_tasks() {
    for name in [
        "spartan_circle.yaml",
        "spartan_circle_keep.yaml",
        "paper_push_keep.yaml",
        "two_hand_box.yaml",
        "two_hand_spartan.yaml",
        "two_arm_reach.yaml",
        "arm7_turn_waypoints.yaml",
        "payload_transfer.yaml",
    ] {
        let (t, coarse) = solved(name, None);
        let (_, fine) = solved(name, Some(16 * t.substeps));
        let (dq, dtau) = gaps(&coarse, &fine);
        assert!(dq < 1e-9, "{name}: joints {dq:.2e} from the fine run");
        assert!(
            dtau < 1e-6,
            "{name}: torques {dtau:.2e} of their peak from the fine run"
        );
    }
}

#[test]
fn the_error_falls_as_the_fourth_power_of_the_step() {
    // The paper's task at 100 Hz: one, two and 32 sub-steps per sample. Halving the step
    // divides a fourth-order method's error by 16; a third-order one would give 8.
    let (_, one) = solved("spartan_circle.yaml", Some(1));
    let (_, two) = solved("spartan_circle.yaml", Some(2));
    let (_, reference) = solved("spartan_circle.yaml", Some(32));
    let (e1, _) = gaps(&one, &reference);
    let (e2, _) = gaps(&two, &reference);
    let ratio = e1 / e2;
    assert!(e1 > 1e-13, "the 10 ms error {e1:.2e} is too small to measure the order");
    assert!(
        (11.0..24.0).contains(&ratio),
        "halving the step divided the error by {ratio:.1}"
    );
}
