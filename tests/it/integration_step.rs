//! The integration steps. With `substeps` left out the solve starts at steps of at most 10 ms
//! and chooses the sub-steps of each interval by their error estimate (`step_tolerance`):
//! against runs of the same tasks at 16 times finer fixed steps, joint angles are within 1e-9
//! rad (or m) and torques within 1e-6 of their peak, on the bundled tasks and on fast variants
//! that need more sub-steps. Fixed steps show the error falling as the fourth power of the
//! step, which is what the two-derivative Runge-Kutta method of order four promises.

use std::path::{Path, PathBuf};

use evasolve::solve::{solve, Solution};
use evasolve::task::{self, Task};
use serde_yaml::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bundled task `name` with the top-level `keys` set, built.
fn task_with(name: &str, keys: &[(&str, Value)]) -> evasolve::Result<Task> {
    let path = root().join("tasks").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut doc: Value = serde_yaml::from_str(&text).unwrap();
    for (k, v) in keys {
        evasolve::task::builder::set_key(&mut doc, k, v.clone()).unwrap();
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    task::from_value(&doc, &path.display().to_string(), dir, None)
}

/// The bundled task `name` with the `keys` set, and its solution.
fn solved_with(name: &str, keys: &[(&str, Value)]) -> (Task, Solution) {
    let t = task_with(name, keys).unwrap();
    let sol = solve(&t).unwrap_or_else(|e| panic!("{name}: {e}"));
    (t, sol)
}

/// The bundled task `name`, with a fixed `substeps` when given, and its solution.
fn solved(name: &str, substeps: Option<usize>) -> (Task, Solution) {
    match substeps {
        Some(s) => solved_with(name, &[("substeps", Value::from(s as u64))]),
        None => solved_with(name, &[]),
    }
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
        eprintln!(
            "{name}: {} steps for {} samples (at most {} between two), joints {dq:.2e} and torques {dtau:.2e} of their peak from 16 times finer steps",
            coarse.steps,
            coarse.len(),
            coarse.most_substeps
        );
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

#[test]
fn a_fast_motion_takes_more_sub_steps_and_stays_accurate() {
    // The paper's circle in 2 s instead of 20 s: ten times the frequency, ten thousand times the
    // fourth derivative, beyond one 10 ms step's tolerance.
    let fast = [("path.period", Value::from(2.0)), ("duration", Value::from(2.0))];
    let (t, sol) = solved_with("spartan_circle.yaml", &fast);
    assert_eq!(t.step_tolerance, Some(evasolve::task::DEFAULT_STEP_TOLERANCE));
    assert!(sol.most_substeps > 1, "{} sub-steps at most", sol.most_substeps);
    assert!(
        sol.steps > sol.len() - 1,
        "{} steps for {} samples",
        sol.steps,
        sol.len()
    );
    let mut finer = fast.to_vec();
    finer.push(("substeps", Value::from((16 * sol.most_substeps) as u64)));
    let (_, reference) = solved_with("spartan_circle.yaml", &finer);
    let (dq, dtau) = gaps(&sol, &reference);
    assert!(dq < 1e-9, "joints {dq:.2e} from the fine run");
    assert!(dtau < 1e-6, "torques {dtau:.2e} of their peak from the fine run");
    // One fixed 10 ms step per sample is less accurate than the chosen steps.
    let mut coarse = fast.to_vec();
    coarse.push(("substeps", Value::from(1u64)));
    let (_, one) = solved_with("spartan_circle.yaml", &coarse);
    let (dq1, _) = gaps(&one, &reference);
    assert!(dq1 > 4.0 * dq, "one step per sample {dq1:.2e}, chosen steps {dq:.2e}");
}

#[test]
fn a_tighter_step_tolerance_takes_more_steps_and_errs_less() {
    let (_, reference) = solved("paper_push_keep.yaml", Some(32));
    let (_, loose) = solved("paper_push_keep.yaml", None);
    let (_, tight) = solved_with("paper_push_keep.yaml", &[("step_tolerance", Value::from(1e-13))]);
    assert!(
        tight.steps > loose.steps,
        "{} steps against {}",
        tight.steps,
        loose.steps
    );
    let (e_loose, _) = gaps(&loose, &reference);
    let (e_tight, _) = gaps(&tight, &reference);
    assert!(e_tight < e_loose / 4.0, "tight {e_tight:.2e}, default {e_loose:.2e}");
}

#[test]
fn step_settings_that_cannot_work_are_refused() {
    for (keys, want) in [
        (
            vec![("substeps", Value::from(2u64)), ("step_tolerance", Value::from(1e-9))],
            "give either substeps",
        ),
        (vec![("step_tolerance", Value::from(-1.0))], "must be a positive number"),
        (vec![("step_tolerance", Value::from(0.0))], "must be a positive number"),
    ] {
        let err = task_with("spartan_circle.yaml", &keys).unwrap_err().to_string();
        assert!(err.contains("step_tolerance") && err.contains(want), "{err}");
        assert!(err.contains("spartan_circle.yaml"), "{err}");
    }
}

#[test]
fn a_kink_in_the_path_refines_its_own_interval_only() {
    // A clamped spline through waypoints, held after the last one at t = 1.5 s: the held end
    // starts between two samples (25 per second), where the acceleration jumps. That interval
    // takes many sub-steps; the intervals after it are back to one at once.
    let text = std::fs::read_to_string(root().join("tests/fuzz_corpus/task_parse/seed_short_waypoints.yaml")).unwrap();
    let robots = root().join("robots").display().to_string();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("waypoints.yaml");
    // The old clamped cubic keeps the kink (the default spline comes to rest with no step).
    let text = text.replace("kind: waypoints", "kind: waypoints\n  end: clamped-cubic");
    std::fs::write(&path, text.replace("robots/", &format!("{robots}/"))).unwrap();
    let t = task::load(&path).unwrap();
    let sol = solve(&t).unwrap();
    let intervals = sol.len() - 1;
    assert_eq!((t.rate, t.substeps), (25.0, 4));
    assert!(
        sol.most_substeps >= 64,
        "the kink took {} sub-steps at most",
        sol.most_substeps
    );
    // Each interval takes at least one step; beyond that, the kink's interval, its retries
    // and the first intervals (4 sub-steps at the start) make up the rest.
    assert!(
        sol.steps <= intervals + 3 * sol.most_substeps + 16,
        "{} steps for {intervals} intervals, {} at most in one",
        sol.steps,
        sol.most_substeps
    );
}

#[test]
fn the_builder_sets_either_the_steps_or_the_tolerance() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/astronaut_emu.urdf")).unwrap();
    let mut b = evasolve::task::TaskBuilder::new(&model, "hand_com");
    b.duration(1.0)
        .rate(50.0)
        .circle(0.05, None, "xy")
        .task_space(&["x", "y"]);
    for (joint, deg) in [
        ("ankle", 21.0),
        ("knee", 47.0),
        ("hip", -52.0),
        ("shoulder", 44.0),
        ("elbow", 120.0),
        ("wrist", -20.0),
    ] {
        b.initial(joint, f64::to_radians(deg));
    }
    let chosen = b.build().unwrap();
    assert_eq!(
        (chosen.substeps, chosen.step_tolerance),
        (2, Some(evasolve::task::DEFAULT_STEP_TOLERANCE))
    );
    let tight = b.clone().step_tolerance(1e-12).build().unwrap();
    assert_eq!(tight.step_tolerance, Some(1e-12));
    let fixed = b.clone().substeps(3).build().unwrap();
    assert_eq!((fixed.substeps, fixed.step_tolerance), (3, None));
    let both = b
        .clone()
        .substeps(3)
        .step_tolerance(1e-12)
        .build()
        .unwrap_err()
        .to_string();
    assert!(both.contains("give either substeps"), "{both}");
    // The tighter tolerance takes more steps on the same motion.
    let (a, c) = (solve(&chosen).unwrap(), solve(&tight).unwrap());
    assert!(c.steps > a.steps, "{} against {}", c.steps, a.steps);
}
