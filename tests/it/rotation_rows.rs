//! Every non-empty subset of the rotational rows rx, ry, rz, with and without the position
//! rows, on the 7-joint spatial arm and on the tree: the solve holds exactly the selected
//! components of the rotation vector e = log(R_d R^T) at zero (README: "Rotational rows"), and
//! every check of `verify` passes. The orientation error is measured here independently of the
//! resolver, from forward kinematics of the solved q and the path's target.

use std::path::PathBuf;

use evasolve::algorithm::kinematics::{self, Data};
use evasolve::spatial::rotation_log;
use evasolve::task::{self, Task};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const ARM7: &str = "
robot: ../robots/arm7.urdf
end_effector: tool
gravity: [0, 0, -9.81]
duration: 2
rate: 100
initial: { shoulder_yaw: 20 deg, shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.12, wrist_roll: 30 deg, wrist_pitch: -50 deg, tool_roll: 10 deg }
path:
  kind: waypoints
  points:
    - { time: 1, by: BY1, rotate: ROT1 }
    - { time: 2, by: BY2, rotate: ROT2 }
redundancy: { method: damped, damping: 0.05, threshold: 0.05 }
";

const TREE: &str = "
robot: ../robots/twin_arm_torso.urdf
end_effector: right_hand
gravity: [0, 0, -9.81]
duration: 2
rate: 100
initial: { right_shoulder_pitch: -50 deg, right_shoulder_roll: 40 deg, right_elbow: 80 deg, right_wrist: -40 deg, waist: -20 deg }
path: { kind: line, by: BY1, rotate: ROT1 }
redundancy: { method: min-norm, posture: 0.5 }
";

/// The task `text` for `rows`: the path moves and turns only along the controlled axes (a path
/// along an axis the task does not control is refused when the task is read), so the rotation
/// targets turn about the selected world axes only and the position stays put without position
/// rows; the components not selected are free to drift.
fn task_of(text: &str, rows: &str) -> Task {
    try_task(text, rows).unwrap_or_else(|e| panic!("{rows}: {e}"))
}

fn try_task(text: &str, rows: &str) -> evasolve::Result<Task> {
    let has = |r: &str| rows.split(", ").any(|x| x == r);
    // The tree's hand has five joints: its five-row subsets are square, so it moves less.
    let scale = if text.contains("twin_arm_torso") { 0.3 } else { 1.0 };
    let vector = |v: [f64; 3], names: [&str; 3], unit: &str| {
        let parts: Vec<String> = (0..3)
            .map(|i| {
                if has(names[i]) {
                    format!("{}{unit}", scale * v[i])
                } else {
                    "0".to_string()
                }
            })
            .collect();
        format!("[{}]", parts.join(", "))
    };
    let (p, r) = (["x", "y", "z"], ["rx", "ry", "rz"]);
    let text = text
        .replace("BY1", &vector([0.06, -0.03, 0.05], p, ""))
        .replace("BY2", &vector([0.02, 0.10, -0.02], p, ""))
        .replace("ROT1", &vector([10.0, -15.0, 30.0], r, " deg"))
        .replace("ROT2", &vector([20.0, 10.0, 15.0], r, " deg"));
    let text = format!("{text}task_space: [{rows}]\n");
    task::parse(&text, "rows.yaml", &root().join("tasks"), "rows")
}

/// The subsets: every non-empty subset of rx, ry, rz, alone and after x, y, z.
fn subsets() -> Vec<String> {
    let names = ["rx", "ry", "rz"];
    let mut out = Vec::new();
    for mask in 1..8usize {
        let rot: Vec<&str> = (0..3).filter(|b| mask & (1 << b) != 0).map(|b| names[b]).collect();
        out.push(rot.join(", "));
        out.push(format!("x, y, z, {}", rot.join(", ")));
    }
    out
}

/// Largest norm of the selected and of the other components of log(R_d R^T) over the samples.
fn rotation_errors(task: &Task, sol: &evasolve::solve::Solution) -> (f64, f64) {
    let model = &task.model;
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
    let (mut held, mut free) = (0.0f64, 0.0f64);
    for k in 0..sol.len() {
        kinematics::positions(model, &mut data, sol.q_at(k));
        let pose = kinematics::frame_pose(model, &data, task.frame);
        let e = rotation_log(&(task.path.at(sol.time[k], &rot0).rot * pose.rot.transpose()));
        let (mut h, mut f) = (0.0, 0.0);
        for c in 0..3 {
            if task.rows.contains(&(c + 3)) {
                h += e[c] * e[c];
            } else {
                f += e[c] * e[c];
            }
        }
        held = held.max(h.sqrt());
        free = free.max(f.sqrt());
    }
    (held, free)
}

/// Checks every subset; returns the subsets whose solve stopped on a numerical failure (near a
/// singular posture).
fn check_all(text: &str, what: &str, joints: usize) -> Vec<String> {
    let mut near_singular = Vec::new();
    for rows in subsets() {
        let count = rows.split(", ").count();
        if count > joints {
            // Refused when the task is read.
            let err = try_task(text, &rows).expect_err("more rows than joints").to_string();
            assert!(
                err.contains(&format!("has {joints} joints for {count} task rows")),
                "{what} [{rows}]: {err}"
            );
            continue;
        }
        let task = task_of(text, &rows);
        let sol = match evasolve::solve::solve(&task) {
            Ok(sol) => sol,
            Err(e) => {
                assert!(e.is_numerical(), "{what} [{rows}]: {e}");
                eprintln!("{what} [{rows}]: refused near a singular start: {e}");
                near_singular.push(rows);
                continue;
            }
        };
        let (held, free) = rotation_errors(&task, &sol);
        let reported = sol.orientation_error.iter().fold(0.0f64, |a, &b| a.max(b));
        let replay = evasolve::verify::verify(&task, &sol).unwrap();
        eprintln!(
            "{what} [{rows}]: controlled {held:.2e} rad (solve says {reported:.2e}), uncontrolled drift {free:.2e} rad; {}",
            replay
                .checks
                .iter()
                .map(|c| format!("{} {:.1e}", c.name, c.value))
                .collect::<Vec<_>>()
                .join("; ")
        );
        assert!(held < 1e-9, "{what} [{rows}]: controlled rotation error {held:e} rad");
        assert!(
            (held - reported).abs() < 1e-12,
            "{what} [{rows}]: solve reports {reported:e}, FK {held:e}"
        );
        for c in &replay.checks {
            assert!(
                c.passed(),
                "{what} [{rows}]: {} = {:e} (not run: {:?})",
                c.name,
                c.value,
                c.not_run
            );
        }
        let strict = task.rows.iter().filter(|&&r| r >= 3).count() < 3;
        match replay.kinematic.uncontrolled_rotation {
            Some(d) => {
                assert!(strict, "{what} [{rows}]: drift reported with every rotation controlled");
                // verify also looks at the midpoints between samples.
                assert!(
                    d >= free - 1e-12 && d <= 1.01 * free,
                    "{what} [{rows}]: drift {d:e}, FK at samples {free:e}"
                );
            }
            None => assert!(!strict, "{what} [{rows}]: the uncontrolled drift is not reported"),
        }
        // The rotation that is not controlled does move away from the target: the test would
        // otherwise not tell a subset from the whole.
        if strict {
            assert!(free > 1e-3, "{what} [{rows}]: uncontrolled drift only {free:e} rad");
        }
    }
    near_singular
}

#[test]
fn every_rotation_subset_verifies_on_the_spatial_arm() {
    assert_eq!(check_all(ARM7, "arm7", 7), Vec::<String>::new());
}

#[test]
fn every_rotation_subset_verifies_on_the_tree() {
    // Five rows on the five joints to the right hand: with x, y, z, rx, ry the start posture is
    // within 0.02 of a singular one (smallest singular value 1.8e-2: the wrist cannot turn the
    // hand about both axes there), and min-norm leaves the path; every other subset verifies.
    assert_eq!(check_all(TREE, "twin_arm", 5), vec!["x, y, z, rx, ry".to_string()]);
}

/// The case: `[x, y, z, rz]` on the arm with waypoints that turn about z. The solve used
/// to leave 2.5e-3 rad on the controlled component and verify printed it as a position error.
#[test]
fn position_and_rz_on_the_arm() {
    let task = task_of(ARM7, "x, y, z, rz");
    let sol = evasolve::solve::solve(&task).unwrap();
    let replay = evasolve::verify::verify(&task, &sol).unwrap();
    let text = evasolve::verify::text(&task, &sol, &replay);
    eprintln!("{text}");
    assert!(replay.passed(), "{text}");
    let position = &replay.checks[0];
    assert!(position.name.contains("position") && position.value < 1e-9, "{text}");
    assert!(
        text.contains("the rotation components rx, ry are not controlled"),
        "{text}"
    );
}
