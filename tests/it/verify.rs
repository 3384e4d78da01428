//! `verify` on systems that are unstable open loop, on models whose forward dynamics is
//! impossible, and the hints that fit the method in use (README: "Verification").

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use evasolve::algorithm::kinematics::Data;
use evasolve::solve::{solve, Solution};
use evasolve::task::{self, Task};
use evasolve::verify::{self, growth, WindowSource};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(root().join("tasks").join(name)).unwrap()
}

/// `text` without its top-level `key:` lines, plus `extra`.
fn without(text: &str, keys: &[&str], extra: &str) -> String {
    let kept: String = text
        .lines()
        .filter(|l| !keys.iter().any(|k| l.starts_with(&format!("{k}:"))))
        .map(|l| format!("{l}\n"))
        .collect();
    kept + extra
}

fn task_in(dir: &Path, text: &str, stem: &str) -> Task {
    task::parse(text, &format!("{stem}.yaml"), dir, stem).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn solved(text: &str, stem: &str) -> (Task, Solution) {
    let t = task_in(&root().join("tasks"), text, stem);
    let s = solve(&t).unwrap_or_else(|e| panic!("{e}"));
    (t, s)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("evasolve-verify-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn evasolve(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(args)
        .output()
        .unwrap()
}

/// The standing body under gravity: with the automatic window the replay verifies, restarting
/// often; in one window of the whole run the same torques drift far off and the hint names the
/// window that works.
#[test]
fn a_standing_body_verifies_with_the_automatic_window_and_fails_in_one() {
    let text = without(
        &shipped("spartan_circle_ground.yaml"),
        &["replay_window", "duration"],
        "duration: 5\n",
    );
    let (t, sol) = solved(&text, "ground");
    assert_eq!(t.replay_window, None);
    let r = verify::verify(&t, &sol).unwrap();
    let w = r.window.unwrap();
    eprintln!("{}", verify::text(&t, &sol, &r));
    assert!(r.passed(), "{}", verify::text(&t, &sol, &r));
    assert_eq!(w.source, WindowSource::Automatic);
    assert!(!w.single && w.growth > 10.0, "{w:?}");
    // The window lets an error grow e^3 at the measured rate.
    let exponent = w.growth * w.seconds;
    assert!(
        exponent <= growth::GROWTH_EXPONENT + 1e-9 && exponent > 0.5 * growth::GROWTH_EXPONENT,
        "{w:?}"
    );
    assert!(
        verify::text(&t, &sol, &r).contains(&format!("replay restarted every {:.4} s: open-loop growth", w.seconds))
    );

    let long = task_in(
        &root().join("tasks"),
        &(text.clone() + "replay_window: 5\n"),
        "ground_long",
    );
    let r = verify::verify(&long, &sol).unwrap();
    let dynamic = r.checks.iter().find(|c| c.name.starts_with("dynamic replay")).unwrap();
    assert!(dynamic.failed() && dynamic.value > 1e-3, "{dynamic:?}");
    let w = r.window.unwrap();
    assert!(w.single && w.source == WindowSource::Task);
    let hint = r.hints.join("\n");
    assert!(
        hint.contains("remove replay_window") && hint.contains(&format!("replay_window: {:.3}", w.automatic(5.0))),
        "{hint}"
    );
}

/// A stable system keeps one window: the paper's circle in microgravity has no open-loop
/// growth, and there the replay still catches torques that do not reproduce the motion (the
/// paper's accelerations).
#[test]
fn microgravity_keeps_one_window_and_still_catches_the_paper_accelerations() {
    let (t, sol) = solved(&shipped("spartan_circle.yaml"), "spartan_circle");
    let r = verify::verify(&t, &sol).unwrap();
    let w = r.window.unwrap();
    assert!(w.single && w.growth == 0.0, "{w:?}");
    assert!(r.passed());
    let text = shipped("spartan_circle.yaml") + "acceleration: paper\n";
    let (t, sol) = solved(&text, "spartan_paper");
    let r = verify::verify(&t, &sol).unwrap();
    assert!(!r.passed(), "{}", verify::text(&t, &sol, &r));
}

const PENDULUM: &str = r#"<robot name="pendulum">
  <link name="base"/>
  <link name="bob">
    <inertial><origin xyz="0 0 0.8"/><mass value="2"/><inertia ixx="0.02" iyy="0.03" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="pivot" type="continuous"><parent link="base"/><child link="bob"/><axis xyz="0 1 0"/></joint>
  <joint name="tip_frame" type="fixed"><parent link="bob"/><child link="tip"/><origin xyz="0 0 0.8"/></joint>
</robot>
"#;

/// The growth rate against the closed form of an upright pendulum: sqrt(m g l / (I_c + m l^2)).
#[test]
fn the_growth_rate_of_an_upright_pendulum_is_the_closed_form() {
    let dir = scratch("pendulum");
    std::fs::write(dir.join("pendulum.urdf"), PENDULUM).unwrap();
    let text = "robot: pendulum.urdf\nend_effector: tip\ngravity: [0, 0, -9.81]\nduration: 0.2\nrate: 100\npath: { kind: line, by: [0.001, 0, 0] }\ntask_space: [x]\n";
    let t = task_in(&dir, text, "pendulum");
    let sol = solve(&t).unwrap();
    let mut data = Data::new(&t.model);
    let rate = growth::growth_at(&t, &sol, 0, &mut data).unwrap();
    let expected = (2.0 * 9.81 * 0.8 / (0.03 + 2.0 * 0.64f64)).sqrt();
    assert!((rate - expected).abs() < 1e-6 * expected, "{rate} against {expected}");
    // Hanging, it only swings: no growth.
    let hanging = text.replace("gravity: [0, 0, -9.81]", "gravity: [0, 0, 9.81]");
    let t = task_in(&dir, &hanging, "hanging");
    let sol = solve(&t).unwrap();
    let rate = growth::growth_at(&t, &sol, 0, &mut data).unwrap();
    assert!(rate.abs() < 1e-6, "{rate}");
}

const ARM_WITH_FINGER: &str = r#"<robot name="arm_finger">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <link name="finger"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="tip_frame" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
  <joint name="finger_joint" type="revolute"><parent link="fore"/><child link="finger"/><origin xyz="0.45 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"#;

fn arm_task(dir: &Path, name: &str, body: &str) -> PathBuf {
    std::fs::write(dir.join("arm.urdf"), ARM_WITH_FINGER).unwrap();
    let p = dir.join(format!("{name}.yaml"));
    std::fs::write(&p, format!("robot: arm.urdf\nend_effector: tip\nrate: 100\n{body}")).unwrap();
    p
}

/// A finger that moves no mass makes forward dynamics impossible: the kinematic replay and the
/// torque check still run and pass, the dynamic replay is reported as not run with the joint,
/// and the exit code is 0 (1 with --strict).
#[test]
fn massless_moving_bodies_verify_their_other_checks() {
    let dir = scratch("massless");
    let task = arm_task(
        &dir,
        "reach",
        "duration: 1\ninitial: { shoulder: 20 deg, elbow: 60 deg }\npath: { kind: line, by: [0.05, 0.03, 0] }\ntask_space: [x, y]\n",
    );
    let out = dir.join("out");
    let o = evasolve(&["verify", task.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("pass kinematic replay: end-effector position"),
        "{stdout}"
    );
    assert!(
        stdout.contains("pass torques: Kane against M(q) qdd + h(q, qd)"),
        "{stdout}"
    );
    let line = stdout
        .lines()
        .find(|l| l.contains("not run: dynamic replay"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains("finger_joint") && line.contains("move no mass"), "{line}");
    assert!(stdout.contains("every check that ran passed (1 not run)"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verify.json")).unwrap()).unwrap();
    assert_eq!(json["passed"], true);
    let dynamic = json["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"].as_str().unwrap().starts_with("dynamic"))
        .unwrap();
    assert_eq!(dynamic["ran"], false);
    assert!(dynamic["value"].is_null());

    let o = evasolve(&[
        "verify",
        "--strict",
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("not run: dynamic replay"), "{stderr}");
}

/// Near a singular start under damped: a warning before solving with the smallest singular
/// value, and a refusal whose hint points at what damped can change, never at damped itself.
/// Under min-norm the same task is pointed to damped.
#[test]
fn singular_start_hints_fit_the_method() {
    let dir = scratch("singular");
    let body = "duration: 0.5\ninitial: { shoulder: 0, elbow: 0.02 }\npath: { kind: line, by: [-0.2, 0, 0] }\ntask_space: [x, y]\nmax_path_error: 1e-5\n";
    let damped = arm_task(
        &dir,
        "damped",
        &format!("{body}redundancy: {{ method: damped, damping: 0.05, threshold: 0.05 }}\n"),
    );
    let o = evasolve(&[
        "solve",
        damped.to_str().unwrap(),
        "-o",
        dir.join("o1").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    let warning = stderr
        .lines()
        .find(|l| l.starts_with("warning:"))
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(
        warning.contains("near a singular posture (smallest singular value")
            && warning.contains("the damping threshold 0.05"),
        "{warning}"
    );
    let error = stderr.lines().find(|l| l.starts_with("error:")).unwrap();
    for part in [
        "max_path_error",
        "damping",
        "threshold",
        "posture goal",
        "smallest singular value at the start",
    ] {
        assert!(error.contains(part), "missing '{part}': {error}");
    }
    assert!(!stderr.contains("method: damped"), "{stderr}");

    // Under min-norm the straight arm (exactly singular) is refused at once.
    let min_norm = arm_task(&dir, "min_norm", &body.replace("elbow: 0.02", "elbow: 0"));
    let o = evasolve(&[
        "solve",
        min_norm.to_str().unwrap(),
        "-o",
        dir.join("o2").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    let error = stderr.lines().find(|l| l.starts_with("error:")).unwrap();
    assert!(error.contains("try redundancy: {method: damped}"), "{error}");
}

/// More task rows than joints on the chain: the task reader refuses such a file; a task built
/// or changed in a program gets the solver's message, with both counts and no method advice.
#[test]
fn too_many_rows_name_the_joints_and_the_rows() {
    let dir = scratch("rows");
    for method in ["min-norm", "damped"] {
        let task = arm_task(
            &dir,
            &format!("rows_{}", method.len()),
            &format!("duration: 0.5\ninitial: {{ shoulder: 20 deg, elbow: 60 deg }}\npath: {{ kind: line, by: [0.01, 0.01, 0] }}\ntask_space: [x, y]\nredundancy: {{ method: {method} }}\n"),
        );
        let mut t = task::load(&task).unwrap();
        t.rows = vec![0, 1, 2];
        let err = solve(&t).unwrap_err().to_string();
        assert!(
            err.contains("the chain from the root to 'tip' has 2 joint(s) for 3 task rows"),
            "{err}"
        );
        assert!(!err.contains("method: damped"), "{err}");
    }
}

/// When a limit is broken the solve says which joints the task used most: each joint's share
/// of the integral of qd^2, here checked against the trajectory the run wrote.
#[test]
fn a_broken_limit_shows_the_joints_used_most() {
    let dir = scratch("share");
    let o = evasolve(&[
        "solve",
        root().join("tasks/spartan_circle.yaml").to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0));
    let line = stdout
        .lines()
        .find(|l| l.starts_with("joints the task used most"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<(usize, &str)> = header
        .iter()
        .enumerate()
        .filter_map(|(i, h)| h.strip_prefix("qd.").map(|n| (i, n)))
        .collect();
    let mut sums = vec![0.0f64; cols.len()];
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        for (s, (i, _)) in sums.iter_mut().zip(&cols) {
            *s += v[*i] * v[*i];
        }
    }
    let total: f64 = sums.iter().sum();
    let best = (0..cols.len()).max_by(|&a, &b| sums[a].total_cmp(&sums[b])).unwrap();
    let expected = format!("{} {:.0} %", cols[best].1, 100.0 * sums[best] / total);
    assert!(
        line.contains(&format!(": {expected}")),
        "{line} (expected {expected} first)"
    );
}
