//! Waypoint paths that start at rest, pass their points and end in a hold with a continuous
//! acceleration (README: "Paths"): the solved `qdd` and torques have no step at t = 0, at any
//! waypoint or at the start of the hold, and "move, then hold" tasks verify with default
//! settings on the bundled astronaut, the whole-body model, the UR5 and the Panda.

use std::path::{Path, PathBuf};

use evasolve::ik::path::Path as TaskPath;
use evasolve::solve::{solve, Solution};
use evasolve::task::{self, Task};
use evasolve::verify;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The public robots: `EVASOLVE_SHARED_ROBOTS` or `../shared/robots`, when present.
fn shared(name: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("EVASOLVE_SHARED_ROBOTS")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("../shared/robots"));
    let p = dir.join(name);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped {name}: {} does not exist", p.display());
        None
    }
}

fn parse(text: &str, dir: &Path, stem: &str) -> Task {
    task::parse(text, &format!("{stem}.yaml"), dir, stem).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn bundled(name: &str, edit: impl Fn(String) -> String) -> Task {
    let text = edit(std::fs::read_to_string(root().join("tasks").join(name)).unwrap());
    parse(&text, &root().join("tasks"), name.trim_end_matches(".yaml"))
}

/// The largest change of a column block (`qdd` or `tau`) between the samples either side of
/// `t` (the one at or before `t` and the next), over the degrees of freedom.
fn step_at(sol: &Solution, x: &[f64], t: f64) -> f64 {
    let n = sol.nv;
    let k = sol
        .time
        .iter()
        .rposition(|&s| s <= t + 1e-9)
        .unwrap()
        .min(sol.len() - 2);
    let before = if k > 0 { k - 1 } else { 0 };
    (0..n)
        .map(|d| {
            (x[(k + 1) * n + d] - x[k * n + d])
                .abs()
                .max((x[k * n + d] - x[before * n + d]).abs())
        })
        .fold(0.0, f64::max)
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The times where a waypoint path joins: its knots (t = 0 and every point) and so the start
/// of the hold after the last one.
fn joins(task: &Task) -> Vec<f64> {
    match &task.path {
        TaskPath::Spline { pos, .. } => pos.times().to_vec(),
        other => panic!("not a waypoints path: {other:?}"),
    }
}

/// The issue's planner case: 600 kg moved through points at 5 s and 10 s, held to 20 s. From
/// rest at t = 0 `qdd` and the torques are zero (no gravity), and the change between
/// neighbouring samples at every join shrinks in proportion to the sample spacing (a step
/// would not shrink): at 50 and 200 samples/s.
#[test]
fn qdd_and_torques_have_no_step_at_rest_waypoints_or_the_hold() {
    let mut steps = Vec::new();
    for rate in [50.0, 200.0] {
        let task = bundled("payload_move_hold.yaml", |t| {
            t.replace("rate: 100", &format!("rate: {rate}"))
        });
        let sol = solve(&task).unwrap();
        let (qdd_peak, tau_peak) = (peak(&sol.qdd), peak(&sol.tau));
        assert!(
            qdd_peak > 1e-4 && tau_peak > 0.5,
            "the box moves: {qdd_peak} {tau_peak}"
        );
        // At rest before t = 0 and with zero acceleration at t = 0.
        let n = sol.nv;
        assert!(peak(&sol.qdd[..n]) < 1e-9 * qdd_peak, "qdd(0) {:?}", &sol.qdd[..n]);
        assert!(peak(&sol.tau[..n]) < 1e-9 * tau_peak, "tau(0) {:?}", &sol.tau[..n]);
        let at: Vec<(f64, f64, f64)> = joins(&task)
            .into_iter()
            .map(|t| {
                (
                    t,
                    step_at(&sol, &sol.qdd, t) / qdd_peak,
                    step_at(&sol, &sol.tau, t) / tau_peak,
                )
            })
            .collect();
        eprintln!("rate {rate}: (time, qdd step / peak, tau step / peak) {at:?}");
        steps.push(at);
    }
    for (slow, fast) in steps[0].iter().zip(&steps[1]) {
        // A continuous qdd changes by about qddd / rate per sample: 4 times less at 4 times the
        // rate (a step of the clamped cubic stays the same, about 1 of the peak at 10 s).
        assert!(slow.1 < 0.05 && slow.2 < 0.05, "at {} s at 50 /s: {slow:?}", slow.0);
        assert!(
            fast.1 < slow.1 / 2.5 && fast.2 < slow.2 / 2.5,
            "at {} s: {slow:?} then {fast:?}",
            slow.0
        );
    }
}

/// `end: clamped-cubic` keeps the older spline: its acceleration is not zero at t = 0 and
/// steps into the hold, the replay integrates across the step and fails, and the hint names the
/// step, not the window.
#[test]
fn the_clamped_cubic_steps_into_the_hold_and_the_hint_names_the_step() {
    let task = bundled("payload_move_hold.yaml", |t| {
        t.replace("  points:", "  end: clamped-cubic\n  points:")
    });
    let sol = solve(&task).unwrap();
    let n = sol.nv;
    assert!(
        peak(&sol.qdd[..n]) > 0.1 * peak(&sol.qdd),
        "the cubic starts accelerating"
    );
    assert!(
        step_at(&sol, &sol.tau, 10.0) > 0.5 * peak(&sol.tau),
        "the torque steps at 10 s"
    );
    let replay = verify::verify(&task, &sol).unwrap();
    let text = verify::text(&task, &sol, &replay);
    assert!(!replay.passed(), "{text}");
    assert!(text.contains("qdd jumps at t = 10.000 s by"), "{text}");
    assert!(!text.contains("set replay_window"), "{text}");
    // The same task with the default spline verifies.
    let smooth = bundled("payload_move_hold.yaml", |t| t);
    let sol = solve(&smooth).unwrap();
    let replay = verify::verify(&smooth, &sol).unwrap();
    assert!(replay.passed(), "{}", verify::text(&smooth, &sol, &replay));
}

/// A waypoint task that moves, then holds, written for `robot` (relative to `dir`).
fn move_then_hold(robot: &Path, head: &str, points: &str, extra: &str) -> String {
    format!(
        "robot: {}\n{head}\nduration: 4\nrate: 50\npath:\n  kind: waypoints\n  points:\n{points}\n{extra}\n",
        robot.display()
    )
}

fn assert_verifies(text: &str, stem: &str) {
    let task = parse(text, &root().join("tasks"), stem);
    assert!(
        matches!(&task.path, TaskPath::Spline { pos, .. } if *pos.times().last().unwrap() < task.duration),
        "{stem} holds after its last point"
    );
    let sol = solve(&task).unwrap_or_else(|e| panic!("{stem}: {e}"));
    let replay = verify::verify(&task, &sol).unwrap();
    assert!(replay.passed(), "{stem}:\n{}", verify::text(&task, &sol, &replay));
    let at = joins(&task);
    let (qdd_peak, tau_peak) = (peak(&sol.qdd), peak(&sol.tau));
    for t in at {
        let (a, b) = (
            step_at(&sol, &sol.qdd, t) / qdd_peak,
            step_at(&sol, &sol.tau, t) / tau_peak.max(1e-12),
        );
        eprintln!("{stem} at {t} s: qdd step {a:.3e}, tau step {b:.3e} of the peak");
        assert!(
            a < 0.15 && b < 0.15,
            "{stem} at {t} s: qdd step {a}, tau step {b} of the peak"
        );
    }
}

#[test]
fn move_then_hold_waypoints_verify_on_the_bundled_astronauts() {
    assert_verifies(
        &std::fs::read_to_string(root().join("tasks/payload_move_hold.yaml")).unwrap(),
        "emu",
    );
    // The whole-body model, both feet and the hand on all six rows as in `two_hand_spartan_one_hand`.
    // Its light hand and forearm links make the replay's motion-dependent growth (which the
    // static linearisation of the automatic window leaves out) fast: windows of 1 s.
    let robot = root().join("robots/astronaut_whole_body.urdf");
    let text = r#"robot: ROBOT
gravity: [0, 0, 0]
duration: 6
rate: 50
replay_window: 1
initial: { right_ankle_flexion: 10 deg, left_ankle_flexion: -10 deg, right_knee: 20 deg, left_knee: 20 deg,
  right_hip_flexion: 10 deg, left_hip_flexion: 10 deg, left_shoulder_flexion: 70 deg, right_shoulder_flexion: 70 deg,
  left_elbow: 60 deg, right_elbow: 60 deg }
end_effectors:
  - link: right_hand_com
    path:
      kind: waypoints
      points:
        - { time: 2, by: [0.06, 0.03, 0.02] }
        - { time: 4, by: [0.1, 0.05, 0] }
    task_space: [x, y, z, rx, ry, rz]
  - link: left_foot
    path: { kind: line, by: [0, 0, 0] }
    task_space: [x, y, z, rx, ry, rz]
redundancy: { method: min-norm, posture: 0.2 }
"#
    .replace("ROBOT", &robot.display().to_string());
    assert_verifies(&text, "whole_body");
}

/// The UR5 with an attached tool and the Panda under gravity: unstable open loop, so the
/// automatic windows restart the replay, and the default settings verify across the hold.
#[test]
fn move_then_hold_waypoints_verify_on_the_ur5_and_the_panda() {
    if let Some(ur5) = shared("ur5/ur5_robot.urdf") {
        let head = "end_effector: tool0\ngravity: [0, 0, -9.81]\ninitial: { shoulder_lift_joint: -60 deg, elbow_joint: 80 deg, \
                    wrist_1_joint: -110 deg, wrist_2_joint: -90 deg }";
        let points = "    - { time: 1, by: [0.05, 0.02, 0.03] }\n    - { time: 2, by: [0.08, 0.05, 0] }";
        let extra = "task_space: [x, y, z]\npayload: { attach: tool0, name: tool, mass: 2, box: [0.1, 0.1, 0.2], offset: [0, 0, 0.1] }";
        assert_verifies(&move_then_hold(&ur5, head, points, extra), "ur5");
    }
    if let Some(panda) = shared("panda/panda_arm.urdf") {
        let head = "end_effector: panda_hand_tcp\ngravity: [0, 0, -9.81]\ninitial: { panda_joint2: 20 deg, panda_joint4: -120 deg, \
                    panda_joint6: 130 deg, panda_joint7: 45 deg }";
        let points = "    - { time: 1, by: [0.05, -0.03, 0.02], rotate: [0, 0, 10 deg] }\n    - { time: 2.5, by: [0.1, 0, -0.02], rotate: [0, 0, 20 deg] }";
        let extra = "task_space: [x, y, z, rx, ry, rz]\nredundancy: { method: damped, damping: 0.02, threshold: 0.02, posture: 0.2 }";
        assert_verifies(&move_then_hold(&panda, head, points, extra), "panda");
    }
}

/// Every bundled task whose path ends before the run (a line with a shorter period, waypoints
/// whose last point is before `duration`) verifies with its own settings.
#[test]
fn every_bundled_task_with_a_hold_verifies() {
    let mut held = Vec::new();
    for entry in std::fs::read_dir(root().join("tasks")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let task = task::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let end = match &task.path {
            TaskPath::Line { duration, .. } => *duration,
            TaskPath::Spline { pos, .. } => *pos.times().last().unwrap(),
            _ => continue,
        };
        if end < task.duration - 1e-9 && task.effectors.len() <= 1 {
            let sol = solve(&task).unwrap();
            let replay = verify::verify(&task, &sol).unwrap();
            assert!(
                replay.passed(),
                "{}:\n{}",
                path.display(),
                verify::text(&task, &sol, &replay)
            );
            held.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    eprintln!("bundled tasks with a hold: {held:?}");
    assert!(held.iter().any(|n| n == "payload_move_hold.yaml"), "{held:?}");
}
