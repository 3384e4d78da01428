//! A damped solve that leaves its path near a singular posture says so itself (issue 26, item
//! 2): `solve` warns with the time, the size of the departure and the smallest singular value,
//! and `verify`'s failed kinematic replay names the damping as the cause.
//!
//! The case: a planar two-link arm (two 0.5 m links) whose tip is driven outward along x, from
//! 0.940 m to 0.998 m of its 1 m reach, towards the outstretched singular posture. The figures
//! the warning gives are recomputed here in closed form from `trajectory.csv`'s joint angles:
//! the tip by the two-link forward kinematics, the target by the minimum-jerk line, the
//! smallest singular value of the 2 x 2 Jacobian from its trace and determinant.

use std::path::Path;
use std::process::{Command, Output};

const URDF: &str = r#"<robot name="arm2">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.25 0 0"/><mass value="2"/>
    <inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.25 0 0"/><mass value="1"/>
    <inertia ixx="0.005" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
  <joint name="tip_fixed" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>
"#;

/// The task: the tip moves `by` metres along x in 2 s (a minimum-jerk line), from the posture
/// shoulder -20 deg, elbow 40 deg (the tip at cos 20 deg = 0.9397 m on the x axis).
fn task(by: f64, method: &str) -> String {
    format!(
        "robot: arm2.urdf\nend_effector: tip\ngravity: [0, 0, 0]\nduration: 2\nrate: 100\n\
         initial: {{ shoulder: -20 deg, elbow: 40 deg }}\npath: {{ kind: line, by: [{by}, 0, 0] }}\n\
         task_space: [x, y]\nredundancy: {method}\n"
    )
}

const DAMPED: &str = "{ method: damped, damping: 0.05, threshold: 0.05 }";

fn run(dir: &Path, command: &str, text: &str) -> Output {
    std::fs::write(dir.join("arm2.urdf"), URDF).unwrap();
    std::fs::write(dir.join("t.yaml"), text).unwrap();
    Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .current_dir(dir)
        .args([command, "t.yaml", "-o", "out", "--no-animation"])
        .output()
        .unwrap()
}

/// The number after `before` in `text` (up to the next space, comma or parenthesis).
fn number_after(text: &str, before: &str) -> f64 {
    let rest = &text[text.find(before).unwrap_or_else(|| panic!("'{before}' in {text}")) + before.len()..];
    let end = rest.find([' ', ',', ')']).unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("a number after '{before}' in {text}"))
}

/// From trajectory.csv's angles: per sample, time, the tip's distance from the minimum-jerk
/// target, and the smallest singular value of the Jacobian.
fn recompute(csv: &Path, by: f64) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let (t, a, b) = (col("time"), col("q.shoulder"), col("q.elbow"));
    let start = 20f64.to_radians().cos();
    lines
        .map(|l| {
            let r: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            let (q1, q12) = (r[a], r[a] + r[b]);
            let tip = (0.5 * (q1.cos() + q12.cos()), 0.5 * (q1.sin() + q12.sin()));
            let u = r[t] / 2.0;
            let s = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
            let error = ((tip.0 - (start + by * s)).powi(2) + tip.1.powi(2)).sqrt();
            // J = [[-0.5 s1 - 0.5 s12, -0.5 s12], [0.5 c1 + 0.5 c12, 0.5 c12]].
            let j = [
                [-0.5 * q1.sin() - 0.5 * q12.sin(), -0.5 * q12.sin()],
                [0.5 * q1.cos() + 0.5 * q12.cos(), 0.5 * q12.cos()],
            ];
            let frob: f64 = j.iter().flatten().map(|x| x * x).sum();
            let det = (j[0][0] * j[1][1] - j[0][1] * j[1][0]).abs();
            let least = ((frob - (frob * frob - 4.0 * det * det).max(0.0).sqrt()) / 2.0).sqrt();
            (r[t], error, least)
        })
        .collect()
}

#[test]
fn a_damped_solve_that_leaves_the_path_near_the_outstretched_singularity_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let by = 0.058;
    let o = run(dir.path(), "solve", &task(by, DAMPED));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{stderr}");
    let warning = stderr
        .lines()
        .find(|l| l.contains("the damped solve leaves the path by"))
        .unwrap_or_else(|| panic!("no departure warning in: {stderr}"));
    assert!(warning.starts_with("warning: t.yaml: "), "{warning}");
    assert!(warning.contains("lower redundancy damping (now 0.05)"), "{warning}");

    // The figures, recomputed from the solved angles in closed form.
    let rows = recompute(&dir.path().join("out/trajectory.csv"), by);
    let (t_worst, worst, _) = rows
        .iter()
        .copied()
        .fold((0.0, 0.0, 0.0), |a, r| if r.1 > a.1 { r } else { a });
    let (t_least, _, least) = rows
        .iter()
        .copied()
        .fold((0.0, 0.0, f64::INFINITY), |a, r| if r.2 < a.2 { r } else { a });
    let t_first = rows.iter().find(|r| r.1 > 1e-6).unwrap().0;
    eprintln!(
        "departure {worst:.4e} m at {t_worst} s (from {t_first} s), smallest singular value {least:.4e} at {t_least} s"
    );
    assert!(
        worst > 1e-6 && worst < 1e-3,
        "the case must sit between verify's tolerance and max_path_error: {worst}"
    );
    let size = number_after(warning, "leaves the path by ");
    assert!((size - worst).abs() < 1e-3 * worst, "warning {size} against {worst}");
    assert!((number_after(warning, "m at t = ") - t_worst).abs() < 1e-9, "{warning}");
    assert!(
        (number_after(warning, "m from t = ") - t_first).abs() < 1e-9,
        "{warning}"
    );
    let sigma = number_after(warning, "smallest singular value ");
    assert!((sigma - least).abs() < 5e-3 * least, "sigma {sigma} against {least}");
    assert!(least < 0.05, "below the threshold: {least}");

    // verify fails its kinematic replay and names the damping as the cause.
    let o = run(dir.path(), "verify", &task(by, DAMPED));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    let failed = stderr
        .lines()
        .find(|l| l.starts_with("error: verification failed"))
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!(
        failed.contains("kinematic replay: end-effector position at samples and midpoints (cause: the damping near a singular posture"),
        "{failed}"
    );
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        stdout.contains("cause: the damping near a singular posture"),
        "{stdout}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out/verify.json")).unwrap()).unwrap();
    let kinematic = &json["checks"][0];
    assert_eq!(kinematic["passed"], false);
    assert!(kinematic["cause"].as_str().unwrap().contains("damping"), "{kinematic}");
}

#[test]
fn no_departure_warning_when_the_damping_costs_nothing_or_the_method_is_not_damped() {
    // The same path under min-norm: exact, no warning, the kinematic replay passes.
    let dir = tempfile::tempdir().unwrap();
    let o = run(dir.path(), "verify", &task(0.058, "{ method: min-norm }"));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!stderr.contains("damped solve leaves the path"), "{stderr}");
    assert!(!stderr.contains("kinematic replay"), "{stderr}");
    // Damped, but the path stays clear of the threshold (the damping never acts): no warning.
    let o = run(dir.path(), "solve", &task(0.03, DAMPED));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("damped solve leaves the path"), "{stderr}");
    let rows = recompute(&dir.path().join("out/trajectory.csv"), 0.03);
    assert!(
        rows.iter().all(|r| r.1 < 1e-6 && r.2 > 0.05),
        "clear of the threshold and on the path"
    );
}

/// `evasolve sweep` in `dir` on `t.yaml` with `--vary vary`; its standard error.
fn sweep(dir: &Path, text: &str, vary: &str) -> String {
    std::fs::write(dir.join("arm2.urdf"), URDF).unwrap();
    std::fs::write(dir.join("t.yaml"), text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .current_dir(dir)
        .args(["sweep", "t.yaml", "--vary", vary, "-o", "out"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{err}");
    err
}

#[test]
fn a_sweep_warns_of_the_variants_whose_damped_solve_leaves_the_path() {
    let dir = tempfile::tempdir().unwrap();
    // A motion key: the two shorter reaches stay on their path, the one nearest the singular
    // posture leaves it; the warning is grouped, with the count and the first departing variant.
    let err = sweep(dir.path(), &task(0.05, DAMPED), "path.by.0=0.01..0.058:3");
    let line = err
        .lines()
        .find(|l| l.contains("the damped solve leaves the path"))
        .unwrap_or_else(|| panic!("no departure warning in {err}"));
    assert!(line.starts_with("warning: 1 variant(s), first variant 2:"), "{line}");
    // A dynamics key keeps the motion: every variant of the departing motion says so.
    let err = sweep(dir.path(), &task(0.058, DAMPED), "gravity.1=-1..1:4");
    let line = err
        .lines()
        .find(|l| l.contains("the damped solve leaves the path"))
        .unwrap_or_else(|| panic!("no departure warning in {err}"));
    assert!(line.starts_with("warning: 4 variant(s), first variant 0:"), "{line}");
    // Min-norm follows the path: no warning.
    let err = sweep(dir.path(), &task(0.058, "{ method: min-norm }"), "gravity.1=-1..1:2");
    assert!(!err.contains("leaves the path"), "{err}");
}
