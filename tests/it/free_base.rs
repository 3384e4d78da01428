//! A free-floating base (`base: free`): the closed form of a planar base turning against one rod,
//! read from the files as a user reads them and from the library; the whole body's spatial
//! momentum summed here body by body (not from the solver's momentum matrix) over runs on the
//! 7-joint KUKA iiwa from ../shared/robots and on the astronaut; the base rows of the equations
//! of motion recomputed by Kane's method at the written root and joint columns; and bad input.

use std::path::{Path, PathBuf};
use std::process::Command;

use evasolve::algorithm::kane::{self, Loads};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::multibody::model::Model;
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};

const PLANAR_URDF: &str = r#"<robot name="planar_free">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="100"/><inertia ixx="10" iyy="10" izz="10" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="rod">
    <inertial><origin xyz="0.5 0 0"/><mass value="10"/><inertia ixx="0.01" iyy="0.8333333333333334" izz="0.8333333333333334" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="pin" type="continuous"><parent link="base"/><child link="rod"/><axis xyz="0 0 1"/></joint>
  <joint name="tip_fix" type="fixed"><parent link="rod"/><child link="tip"/><origin xyz="1 0 0"/></joint>
</robot>
"#;

/// The closed form: k = (I1 + mu l^2) / (I0 + I1 + mu l^2), mu = m0 m1 / (m0 + m1).
fn k_closed_form() -> f64 {
    let (m0, i0, m1, i1, l) = (100.0, 10.0, 10.0, 10.0 / 12.0, 0.5);
    let mu = m0 * m1 / (m0 + m1);
    (i1 + mu * l * l) / (i0 + i1 + mu * l * l)
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("evasolve-free-base-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The planar task: the rod's tip turned 90 deg (1 - k) in world, so the pin sweeps 90 deg.
fn planar_task(dir: &Path) -> PathBuf {
    std::fs::write(dir.join("planar.urdf"), PLANAR_URDF).unwrap();
    let tip_turn = 90.0 * (1.0 - k_closed_form());
    let task = format!(
        "robot: planar.urdf\nbase: free\nend_effector: tip\nduration: 2\nrate: 50\nsubsteps: 32\npath:\n  kind: waypoints\n  points:\n    - {{ time: 2, by: [0, 0, 0], rotate: [0, 0, {tip_turn} deg] }}\ntask_space: [rz]\n"
    );
    let path = dir.join("planar.yaml");
    std::fs::write(&path, task).unwrap();
    path
}

fn evasolve(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(args)
        .output()
        .unwrap()
}

/// A CSV file as its header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn the_planar_base_turns_by_the_closed_form_in_the_written_files() {
    let dir = scratch_dir("planar-cli");
    let task = planar_task(&dir);
    let out = dir.join("out");
    let run = evasolve(&[
        "solve",
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--no-animation",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = read_csv(&out.join("trajectory.csv"));
    assert!(
        !header.iter().any(|h| h.starts_with("q.root")),
        "the base is not written as joints"
    );
    let (pin, qz, qw) = (col(&header, "q.pin"), col(&header, "root.qz"), col(&header, "root.qw"));
    let k = k_closed_form();
    assert!((k - 0.236994).abs() < 5e-7);
    for r in &rows[1..] {
        let yaw = 2.0 * r[qz].atan2(r[qw]);
        assert!(
            (yaw / r[pin] + k).abs() < 1e-9,
            "base turn {yaw} for a pin at {}",
            r[pin]
        );
    }
    let last = rows.last().unwrap();
    assert!(
        (last[pin] - std::f64::consts::FRAC_PI_2).abs() < 1e-8,
        "the pin sweeps 90 deg"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fb = &summary["free_base"];
    assert!((fb["attitude_drift_deg"].as_f64().unwrap() - 90.0 * k).abs() < 1e-6);
    assert!((90.0 * k - 21.33).abs() < 0.005);
    assert!(fb["com_drift"].as_f64().unwrap() < 1e-12, "{fb}");
    // The root's position columns: the base's centre moves so that the whole body's does not.
    let (x, y) = (col(&header, "root.x"), col(&header, "root.y"));
    for r in &rows {
        let (yaw, theta) = (2.0 * r[qz].atan2(r[qw]), r[pin]);
        let rod = Vector3::new((yaw + theta).cos(), (yaw + theta).sin(), 0.0) * 0.5;
        let com = (Vector3::new(r[x], r[y], 0.0) * 100.0 + (Vector3::new(r[x], r[y], 0.0) + rod) * 10.0) / 110.0;
        assert!(
            (com - Vector3::new(0.5, 0.0, 0.0) * 10.0 / 110.0).norm() < 1e-12,
            "com {com}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_planar_base_turns_by_the_closed_form_in_the_library() {
    let dir = scratch_dir("planar-lib");
    let task = evasolve::task::load(&planar_task(&dir)).unwrap();
    assert!(task.model.is_free());
    assert_eq!(task.model.base_dofs, 6);
    let sol = evasolve::solve::solve(&task).unwrap();
    let n = sol.nv;
    let k = k_closed_form();
    for s in 1..sol.len() {
        let q = sol.q_at(s);
        assert!((q[3] / q[6] + k).abs() < 1e-9);
    }
    check_zero_base_wrench(&task.model, &sol, 1e-9);
    let drift = momentum_drift(&task.model, &sol);
    assert!(drift < 1e-12, "momentum drift {drift}");
    assert!(sol.tau[..n].iter().all(|t| t.is_finite()));
    std::fs::remove_dir_all(&dir).ok();
}

/// The torques on the base coordinates are zero against the joint torques (relative `tol`).
fn check_zero_base_wrench(model: &Model, sol: &evasolve::solve::Solution, tol: f64) {
    let n = sol.nv;
    let scale = (0..sol.len())
        .flat_map(|s| sol.tau[s * n + model.base_dofs..(s + 1) * n].iter().map(|t| t.abs()))
        .fold(0.0f64, f64::max);
    assert!(scale > 0.0);
    for s in 0..sol.len() {
        for b in 0..model.base_dofs {
            assert!(
                sol.tau[s * n + b].abs() <= tol * scale,
                "base coordinate {b} at sample {s}: {}",
                sol.tau[s * n + b]
            );
        }
    }
}

/// The whole body's spatial momentum about the world origin, summed here body by body from the
/// masses, centres of mass, inertia tensors and the velocities of the forward kinematics.
fn momentum(model: &Model, data: &Data) -> (Vector6<f64>, f64) {
    let (mut p, mut l, mut gross) = (Vector3::zeros(), Vector3::zeros(), 0.0);
    for (i, b) in model.bodies.iter().enumerate() {
        let rot: Matrix3<f64> = data.pose[i].rot;
        let c = data.pose[i].pos + rot * b.inertia.com;
        let w = data.omega[i];
        let vc = data.vel[i] + w.cross(&(c - data.pose[i].pos));
        let pb = vc * b.inertia.mass;
        let lb = rot * b.inertia.tensor * rot.transpose() * w + c.cross(&pb);
        p += pb;
        l += lb;
        gross += pb.norm() + lb.norm();
    }
    (Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z), gross)
}

/// The largest change of the momentum over the run, relative to the largest gross momentum.
fn momentum_drift(model: &Model, sol: &evasolve::solve::Solution) -> f64 {
    let n = sol.nv;
    let mut data = Data::new(model);
    let (mut h0, mut worst, mut scale) = (Vector6::zeros(), 0.0f64, 0.0f64);
    for s in 0..sol.len() {
        kinematics::velocities(model, &mut data, sol.q_at(s), &sol.qd[s * n..(s + 1) * n]);
        let (h, gross) = momentum(model, &data);
        if s == 0 {
            h0 = h;
        }
        worst = worst.max((h - h0).norm());
        scale = scale.max(gross);
    }
    worst / scale
}

fn shared_robot(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots").join(rel);
    let p = if p.exists() {
        p
    } else {
        Path::new("/work/shared/robots").join(rel)
    };
    p.exists().then_some(p)
}

#[test]
fn a_free_floating_iiwa_conserves_momentum_with_zero_base_wrench() {
    let Some(urdf) = shared_robot("iiwa/lbr_iiwa14.urdf") else {
        eprintln!("skipped: ../shared/robots/iiwa/lbr_iiwa14.urdf is not there");
        return;
    };
    let dir = scratch_dir("iiwa");
    let task = format!(
        "robot: {}\nbase: free\nend_effector: lbr_iiwa_link_7\nduration: 2\nrate: 50\nsubsteps: 8\ninitial: {{ lbr_iiwa_joint_2: 40 deg, lbr_iiwa_joint_4: -70 deg, lbr_iiwa_joint_6: 40 deg }}\npath: {{ kind: line, by: [0.06, -0.03, 0.04] }}\ntask_space: [x, y, z, rz]\nredundancy: {{ method: weighted, weights: {{ lbr_iiwa_joint_1: 2 }}, posture: 0.5 }}\n",
        urdf.display()
    );
    let path = dir.join("iiwa_free.yaml");
    std::fs::write(&path, task).unwrap();
    let task = evasolve::task::load(&path).unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let drift = momentum_drift(&task.model, &sol);
    assert!(drift < 1e-9, "momentum drift {drift}");
    check_zero_base_wrench(&task.model, &sol, 1e-9);
    std::fs::remove_dir_all(&dir).ok();
}

/// The astronaut (the repository's EMU model with the Spartan payload at the hand) free-floating.
#[test]
fn the_free_floating_astronaut_conserves_momentum() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/spartan_circle_free.yaml");
    let task = evasolve::task::load(&path).unwrap();
    assert!(task.model.is_free());
    let sol = evasolve::solve::solve(&task).unwrap();
    let drift = momentum_drift(&task.model, &sol);
    assert!(drift < 1e-9, "momentum drift {drift}");
    check_zero_base_wrench(&task.model, &sol, 1e-9);
}

/// Base coordinates `(x, y, z, rz, ry, rx)` and their rates and accelerations from the written
/// root columns (pose, twist and acceleration in world axes).
fn base_state(r: &[f64], h: &[String]) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let g = |n: &str| r[col(h, n)];
    let quat = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        g("root.qw"),
        g("root.qx"),
        g("root.qy"),
        g("root.qz"),
    ));
    let rot = quat.to_rotation_matrix();
    let m = rot.matrix();
    // R = Rz(a) Ry(b) Rx(c).
    let b = (-m[(2, 0)]).asin();
    let a = m[(1, 0)].atan2(m[(0, 0)]);
    let c = m[(2, 1)].atan2(m[(2, 2)]);
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a).to_rotation_matrix();
    let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), b).to_rotation_matrix();
    let axes = Matrix3::from_columns(&[Vector3::z(), rz * Vector3::y(), rz * ry * Vector3::x()]);
    let w = Vector3::new(g("root.wx"), g("root.wy"), g("root.wz"));
    let rates = axes.lu().solve(&w).unwrap();
    let a4_dot = (Vector3::z() * rates[0]).cross(&axes.column(1));
    let a5_dot = (Vector3::z() * rates[0] + axes.column(1) * rates[1]).cross(&axes.column(2));
    let dw = Vector3::new(g("root.dwx"), g("root.dwy"), g("root.dwz"));
    let acc = axes.lu().solve(&(dw - a4_dot * rates[1] - a5_dot * rates[2])).unwrap();
    (
        [g("root.x"), g("root.y"), g("root.z"), a, b, c],
        [g("root.vx"), g("root.vy"), g("root.vz"), rates[0], rates[1], rates[2]],
        [g("root.ax"), g("root.ay"), g("root.az"), acc[0], acc[1], acc[2]],
    )
}

#[test]
fn the_written_columns_give_zero_base_wrench_under_kane() {
    let dir = scratch_dir("columns");
    let task_path = planar_task(&dir);
    let task = evasolve::task::load(&task_path).unwrap();
    let out = dir.join("out");
    let run = evasolve(&[
        "solve",
        task_path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--no-animation",
    ]);
    assert!(run.status.success());
    let (h, rows) = read_csv(&out.join("trajectory.csv"));
    let model = &task.model;
    let mut data = Data::new(model);
    let mut tau = vec![0.0; model.nv()];
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    for r in &rows {
        let (qb, qdb, qddb) = base_state(r, &h);
        let joint = |p: &str| r[col(&h, &format!("{p}.pin"))];
        let q = [&qb[..], &[joint("q")]].concat();
        let qd = [&qdb[..], &[joint("qd")]].concat();
        let qdd = [&qddb[..], &[joint("qdd")]].concat();
        kane::inverse_dynamics(
            model,
            &mut data,
            &q,
            &qd,
            &qdd,
            &Loads::gravity(Vector3::zeros()),
            &mut tau,
        );
        scale = scale.max(joint("tau").abs());
        worst = worst.max(tau[..6].iter().fold(0.0f64, |a, t| a.max(t.abs())));
        assert!(
            (tau[6] - joint("tau")).abs() <= 1e-9 * scale.max(1.0),
            "pin torque {} against {}",
            tau[6],
            joint("tau")
        );
    }
    assert!(
        worst <= 1e-9 * scale,
        "base wrench {worst} against joint torques {scale}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `evasolve solve` on a task text next to the planar robot; returns the exit code and
/// the error text.
fn bad(name: &str, task: &str) -> (i32, String) {
    let dir = scratch_dir(name);
    std::fs::write(dir.join("planar.urdf"), PLANAR_URDF).unwrap();
    let path = dir.join("bad.yaml");
    std::fs::write(&path, task).unwrap();
    let run = evasolve(&["solve", path.to_str().unwrap(), "-o", dir.join("out").to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).ok();
    (
        run.status.code().unwrap(),
        String::from_utf8_lossy(&run.stderr).into_owned(),
    )
}

const BODY: &str =
    "end_effector: tip\nduration: 1\nrate: 10\npath: { kind: line, by: [0.01, 0, 0] }\ntask_space: [x]\n";

#[test]
fn bad_bases_exit_2_with_file_line_and_key() {
    let (code, err) = bad(
        "attached",
        &format!("robot: planar.urdf\nbase: {{attached: hand}}\n{BODY}"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("bad.yaml")
            && err.contains("line 2")
            && err.contains("attached")
            && err.contains("no link 'hand'"),
        "{err}"
    );
    let (code, err) = bad("misspelt", &format!("robot: planar.urdf\nbase: frees\n{BODY}"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 2, key 'base'") && err.contains("did you mean 'free'"),
        "{err}"
    );
    let (code, err) = bad(
        "gravity",
        &format!("robot: planar.urdf\nbase: free\ngravity: [0, 0, -9.81]\n{BODY}"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 3, key 'gravity'") && err.contains("base: free"),
        "{err}"
    );
    let (code, err) = bad(
        "loads",
        &format!("robot: planar.urdf\nbase: free\nloads: [{{link: tip, force: [1, 0, 0]}}]\n{BODY}"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("key 'loads'"), "{err}");
}

#[test]
fn a_floating_root_joint_reads_as_a_free_base() {
    let urdf = PLANAR_URDF.replace(
        "<link name=\"base\">",
        "<link name=\"world\"/>\n  <joint name=\"float\" type=\"floating\"><parent link=\"world\"/><child link=\"base\"/></joint>\n  <link name=\"base\">",
    );
    let model = evasolve::parsers::urdf::parse(&urdf, "floating.urdf").unwrap();
    assert!(model.floating_root);
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    let dir = scratch_dir("floating");
    std::fs::write(dir.join("planar.urdf"), &urdf).unwrap();
    std::fs::write(dir.join("t.yaml"), format!("robot: planar.urdf\n{BODY}")).unwrap();
    let task = evasolve::task::load(&dir.join("t.yaml")).unwrap();
    assert!(task.model.is_free());
    std::fs::write(dir.join("t.yaml"), format!("robot: planar.urdf\nbase: fixed\n{BODY}")).unwrap();
    let task = evasolve::task::load(&dir.join("t.yaml")).unwrap();
    assert!(!task.model.is_free());
    std::fs::remove_dir_all(&dir).ok();
}
