//! Several end-effectors: the stacked solution against the pseudo-inverse of the stacked
//! Jacobian (finite differences and an SVD, computed here), the ordered solution against the
//! best the first task's null space allows (the same, over a null-space basis from the SVD),
//! the consistent acceleration against a central difference of the joint velocities, the new
//! resolver against the one-end-effector resolver on one end-effector, the single form's
//! results unchanged, bad input refused with its place, and Talos's two arms.

use crate::common;

use evasolve::algorithm::kinematics::{self, Data};
use evasolve::ik::priority::MultiResolver;
use evasolve::ik::redundancy::Evaluation;
use evasolve::task::{Acceleration, Task};
use nalgebra::{DMatrix, DVector};

fn parse(text: &str) -> Task {
    evasolve::task::parse(text, "multi.yaml", &common::root().join("tasks"), "multi").unwrap()
}

fn load(name: &str) -> Task {
    evasolve::task::load(&common::root().join(format!("tasks/{name}.yaml"))).unwrap()
}

/// A posture away from the start, so that the errors, the feedback and the posture goal all
/// act.
fn moved(task: &Task) -> Vec<f64> {
    task.q0
        .iter()
        .enumerate()
        .map(|(k, q)| q + 0.02 * ((k * 7 % 5) as f64 - 2.0))
        .collect()
}

/// The position of each end-effector at `q` (the library's forward kinematics; its Jacobian is
/// taken here by central differences).
fn positions(task: &Task, q: &[f64]) -> Vec<nalgebra::Vector3<f64>> {
    let mut data = Data::new(&task.model);
    kinematics::positions(&task.model, &mut data, q);
    task.effectors
        .iter()
        .map(|e| kinematics::frame_position(&task.model, &data, e.frame))
        .collect()
}

/// Effector `i`'s position rows: the finite-difference Jacobian and the commanded velocity
/// `v = p_d' + K (p_d - p)` at `(q, t)`.
fn position_rows(task: &Task, i: usize, q: &[f64], t: f64) -> (DMatrix<f64>, DVector<f64>) {
    let e = &task.effectors[i];
    let n = q.len();
    let h = 1e-6;
    let mut jac = DMatrix::zeros(e.rows.len(), n);
    for k in 0..n {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += h;
        qm[k] -= h;
        let d = (positions(task, &qp)[i] - positions(task, &qm)[i]) / (2.0 * h);
        for (a, &r) in e.rows.iter().enumerate() {
            assert!(r < 3, "position rows only");
            jac[(a, k)] = d[r];
        }
    }
    let target = e.target(t);
    let p = positions(task, q)[i];
    let v = DVector::from_iterator(
        e.rows.len(),
        e.rows
            .iter()
            .map(|&r| target.vel[r] + task.feedback * (target.pos[r] - p[r])),
    );
    (jac, v)
}

fn stack(blocks: &[(DMatrix<f64>, DVector<f64>)]) -> (DMatrix<f64>, DVector<f64>) {
    let m: usize = blocks.iter().map(|b| b.0.nrows()).sum();
    let n = blocks[0].0.ncols();
    let (mut j, mut v) = (DMatrix::zeros(m, n), DVector::zeros(m));
    let mut at = 0;
    for (bj, bv) in blocks {
        j.view_mut((at, 0), (bj.nrows(), n)).copy_from(bj);
        v.rows_mut(at, bv.len()).copy_from(bv);
        at += bj.nrows();
    }
    (j, v)
}

fn multi_velocity(task: &Task, q: &[f64], t: f64) -> (Vec<f64>, MultiResolver) {
    let mut resolver = task.multi_resolver();
    let mut data = Data::new(&task.model);
    let mut qd = vec![0.0; q.len()];
    resolver
        .velocity(&task.model, &mut data, q, t, Evaluation::Sample, &mut qd)
        .unwrap();
    (qd, resolver)
}

/// Both hands' positions, a posture goal, weighted joints: `qd = z + W^-1/2 (J W^-1/2)^+ (v - J z)`.
#[test]
fn stacked_velocity_is_the_pseudo_inverse_of_the_stacked_jacobian() {
    let text = std::fs::read_to_string(common::root().join("tasks/two_arm_reach.yaml")).unwrap();
    for redundancy in [
        "redundancy: { method: min-norm, posture: 0.5, tasks: stacked }",
        "redundancy: { method: weighted, weights: { waist: 20, left_elbow: 3, right_wrist_pitch: 0.2 }, posture: 0.8 }",
    ] {
        let text = text
            .replace("task_space: [x, y, z, rx, ry, rz]", "task_space: [x, y, z]")
            .replace(
                "redundancy: { method: min-norm, posture: 0.5, tasks: stacked }",
                redundancy,
            );
        let task = parse(&text);
        assert_eq!(task.effectors.len(), 2);
        let q = moved(&task);
        let t = 1.3;
        let (qd, _) = multi_velocity(&task, &q, t);
        let (j, v) = stack(&[position_rows(&task, 0, &q, t), position_rows(&task, 1, &q, t)]);
        let n = q.len();
        let z = DVector::from_iterator(n, (0..n).map(|k| -task.posture_gain * (q[k] - task.q0[k])));
        let s = DMatrix::from_diagonal(&DVector::from_iterator(n, task.weights.iter().map(|w| 1.0 / w.sqrt())));
        let pinv = (&j * &s).svd(true, true).pseudo_inverse(1e-12).unwrap();
        let expected = &z + &s * pinv * (&v - &j * &z);
        let err = (DVector::from_vec(qd.clone()) - &expected).amax();
        assert!(
            err < 1e-7 * expected.amax(),
            "{redundancy}: {err:e}\n{qd:?}\n{expected}"
        );
        // And the stacked rows are met.
        assert!((&j * DVector::from_vec(qd)).relative_eq(&v, 1e-7, 1e-7));
    }
}

/// The right hand first (6 rows on the waist and the right arm, 7 joints), then the right
/// elbow's position: the second cannot be met in full in the one joint direction the first
/// leaves, and must be met as well as that direction allows.
const CONFLICT: &str = r#"
robot: ../robots/two_arm_torso.urdf
duration: 2
rate: 100
initial: { right_shoulder_pitch: -40 deg, right_shoulder_roll: 10 deg, right_elbow: -70 deg }
end_effectors:
  - link: right_hand
    path: { kind: line, by: [0.05, -0.03, 0.04], rotate: [0, 0, 10 deg] }
    task_space: [x, y, z, rx, ry, rz]
  - link: right_forearm
    path: { kind: line, by: [0.0, -0.06, 0.05] }
    task_space: [x, y, z]
redundancy: { tasks: ordered }
"#;

#[test]
fn ordered_first_task_is_exact_and_the_second_does_what_the_null_space_allows() {
    let task = parse(CONFLICT);
    let t = 0.9;
    // On the path of the first task (its solution from the start), so that its rotation rows
    // are those of the world angular velocity.
    let sol = evasolve::solve::solve(&task).unwrap();
    let k = (t * task.rate).round() as usize;
    let q = sol.q_at(k).to_vec();
    let (qd, resolver) = multi_velocity(&task, &q, t);
    let qd = DVector::from_vec(qd);
    // The first task's six rows by finite differences: position, and the world angular
    // velocity from the rotation of the hand frame.
    let n = q.len();
    let frame = task.effectors[0].frame;
    let pose = |q: &[f64]| {
        let mut data = Data::new(&task.model);
        kinematics::positions(&task.model, &mut data, q);
        kinematics::frame_pose(&task.model, &data, frame)
    };
    let h = 1e-6;
    let mut j1 = DMatrix::zeros(6, n);
    for c in 0..n {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[c] += h;
        qm[c] -= h;
        let (a, b) = (pose(&qp), pose(&qm));
        let w = evasolve::spatial::rotation_log(&(a.rot * b.rot.transpose())) / (2.0 * h);
        let v = (a.pos - b.pos) / (2.0 * h);
        for r in 0..3 {
            j1[(r, c)] = v[r];
            j1[(r + 3, c)] = w[r];
        }
    }
    // The first task's commanded velocity, from the resolver's own error (tiny on the path).
    let r0 = &resolver.rows[0];
    let target = task.effectors[0].target(t);
    let v1 = DVector::from_iterator(
        6,
        (0..6).map(|r| {
            let xi = if r < 3 { target.vel[r] } else { target.omega[r - 3] };
            xi + task.feedback * r0.e[r]
        }),
    );
    assert!(r0.e.norm() < 1e-9, "on the path: {}", r0.e.norm());
    let met = (&j1 * &qd - &v1).norm();
    assert!(met < 1e-6 * v1.norm(), "first task not met: {met:e} of {:e}", v1.norm());
    // The optimum of the second task over qd1 + N d, N a basis of null(J1).
    let (j2, v2) = position_rows(&task, 1, &q, t);
    // Padded with zero rows to n x n, so that the SVD's V holds a full basis.
    let mut padded = DMatrix::zeros(n, n);
    padded.rows_mut(0, 6).copy_from(&j1);
    let svd = padded.svd(true, true);
    let vt = svd.v_t.unwrap();
    let rank = svd.singular_values.iter().filter(|&&s| s > 1e-9).count();
    assert_eq!(rank, 6);
    let null = vt.rows(rank, n - rank).transpose();
    let qd1 = j1.clone().pseudo_inverse(1e-12).unwrap() * &v1;
    let b = &j2 * &null;
    let r = &v2 - &j2 * &qd1;
    let best = (&r - &b * b.clone().pseudo_inverse(1e-12).unwrap() * &r).norm();
    let got = (&j2 * &qd - &v2).norm();
    assert!(
        best > 1e-3 * v2.norm(),
        "the tasks do not conflict here: {best:e} of {:e}",
        v2.norm()
    );
    // The lower level's damping (1e-3) leaves a relative excess of order 1e-6 / sigma^2.
    assert!(got <= best * (1.0 + 1e-3) + 1e-9, "second task {got:e}, best {best:e}");
    assert!(got >= best * (1.0 - 1e-9), "below the optimum? {got:e} < {best:e}");
    // The solve reports the remaining error of the lower task, and stopped on neither.
    let track = &sol.effectors[1];
    assert!(track.position_error.iter().fold(0.0f64, |a, &b| a.max(b)) > 1e-4);
    assert!(sol.effectors[0].position_error.iter().all(|&e| e < 1e-8));
    // Stacked, the same rows cannot all be met, and the task is refused.
    let stacked = CONFLICT.replace("tasks: ordered", "tasks: stacked");
    let e = evasolve::task::parse(&stacked, "multi.yaml", &common::root().join("tasks"), "multi").unwrap_err();
    assert!(
        e.to_string().contains("9 task rows in all") && e.to_string().contains("7 joints"),
        "{e}"
    );
}

/// `qdd` is the time derivative of `qd(q, t)` along the motion: a central difference over
/// `(q +- h qd, t +- h)`.
#[test]
fn consistent_acceleration_is_the_derivative_of_the_velocity() {
    let damped = std::fs::read_to_string(common::root().join("tasks/two_arm_reach.yaml"))
        .unwrap()
        .replace("method: min-norm", "method: damped, damping: 0.1, threshold: 0.5");
    let tasks = [
        load("two_arm_reach"),
        load("two_arm_ordered"),
        parse(CONFLICT),
        parse(&damped),
    ];
    for (name, task) in ["stacked", "ordered", "conflicting", "damped"].iter().zip(&tasks) {
        let q = moved(task);
        let n = q.len();
        let t = 1.1;
        let mut resolver = task.multi_resolver();
        let mut data = Data::new(&task.model);
        let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
        let info = resolver
            .velocity(&task.model, &mut data, &q, t, Evaluation::Sample, &mut qd)
            .unwrap();
        if *name == "damped" {
            // The damping acts here (the smallest singular value is below the threshold).
            assert!(info.damping > 0.0, "the damping does not act: sigma {}", info.sigma_min);
        }
        resolver.acceleration(&task.model, &mut data, &qd, Acceleration::Consistent, &mut qdd);
        let h = 1e-5;
        let at = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            multi_velocity(task, &qs, t + s).0
        };
        let (p, m) = (at(h), at(-h));
        let fd: Vec<f64> = p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect();
        let scale = fd.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let err = fd.iter().zip(&qdd).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(scale > 1e-3, "{name}: nothing moves");
        assert!(err < 1e-6 * scale, "{name}: {err:e} of {scale:e}\n{fd:?}\n{qdd:?}");
    }
}

/// On one end-effector the several-end-effector resolver gives what the one-end-effector
/// resolver gives: two implementations of Eq. 15 and its derivative agree.
#[test]
fn the_new_resolver_agrees_with_the_one_end_effector_resolver() {
    for name in [
        "arm7_orientation_held",
        "arm7_turn_waypoints",
        "twin_arm_reach",
        "payload_transfer",
    ] {
        let task = load(name);
        let model = &task.model;
        let n = model.nv();
        let q = moved(&task);
        let t = 0.37 * task.duration;
        let mut data = Data::new(model);
        kinematics::positions(model, &mut data, &task.q0);
        let target = task.path.at(t, &kinematics::frame_pose(model, &data, task.frame).rot);
        let mut one = task.resolver();
        let (mut qd1, mut qdd1) = (vec![0.0; n], vec![0.0; n]);
        one.velocity(model, &mut data, &q, &target, Evaluation::Sample, &mut qd1)
            .unwrap();
        one.acceleration(model, &mut data, &q, &qd1, &target, Acceleration::Consistent, &mut qdd1);
        let mut many = task.multi_resolver();
        let (mut qd2, mut qdd2) = (vec![0.0; n], vec![0.0; n]);
        many.velocity(model, &mut data, &q, t, Evaluation::Sample, &mut qd2)
            .unwrap();
        many.acceleration(model, &mut data, &qd2, Acceleration::Consistent, &mut qdd2);
        let close = |a: &[f64], b: &[f64]| {
            let s = a.iter().fold(1e-9f64, |m, x| m.max(x.abs()));
            a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9 * s)
        };
        assert!(close(&qd1, &qd2), "{name} qd\n{qd1:?}\n{qd2:?}");
        assert!(close(&qdd1, &qdd2), "{name} qdd\n{qdd1:?}\n{qdd2:?}");
        // And the paper's Eq. 16.
        one.acceleration(model, &mut data, &q, &qd1, &target, Acceleration::Paper, &mut qdd1);
        many.acceleration(model, &mut data, &qd2, Acceleration::Paper, &mut qdd2);
        assert!(close(&qdd1, &qdd2), "{name} paper qdd\n{qdd1:?}\n{qdd2:?}");
    }
}

/// A one-entry `end_effectors` list is the single form: the same trajectory, bit for bit, and
/// the same trajectory.csv columns.
#[test]
fn one_entry_list_is_the_single_form() {
    let text = std::fs::read_to_string(common::root().join("tasks/twin_arm_reach.yaml")).unwrap();
    let list = text
        .replace("end_effector: right_hand\n", "")
        .replace("path:\n  kind: line\n  by: [0.12, -0.05, 0.10]\ntask_space: [x, y, z]\n", "")
        + "end_effectors:\n  - link: right_hand\n    path: { kind: line, by: [0.12, -0.05, 0.10] }\n    task_space: [x, y, z]\n";
    assert!(!list.contains("end_effector:"), "{list}");
    let (a, b) = (parse(&text), parse(&list));
    let (sa, sb) = (evasolve::solve::solve(&a).unwrap(), evasolve::solve::solve(&b).unwrap());
    assert_eq!(sa.q, sb.q);
    assert_eq!(sa.tau, sb.tau);
    assert!(sb.effectors.is_empty());
    assert_eq!(evasolve::report::csv_header(&a), evasolve::report::csv_header(&b));
}

/// The bundled two-hand task: each hand on its path, its columns in trajectory.csv and its
/// errors in summary.json, and `verify` passing a check per hand.
#[test]
fn two_hand_task_reports_each_hand() {
    let tmp = tempfile::tempdir().unwrap();
    let out = common::evasolve()
        .args(["solve", "tasks/two_arm_reach.yaml", "--no-animation", "--verify", "-o"])
        .arg(tmp.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("'right_hand'") && stdout.contains("kinematic replay: 'left_hand' orientation"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(tmp.path().join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for c in [
        "ee.left_hand.x",
        "path_error.left_hand",
        "orientation_error.right_hand",
        "ee.right_hand.z",
    ] {
        assert!(header.contains(&c), "{c} missing");
    }
    assert!(!header.contains(&"path_error"));
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // The right hand draws a circle of 5 cm radius: its trace spans 10 cm in y and z.
    let span = |c: usize| {
        let v: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!((span(col("ee.right_hand.y")) - 0.1).abs() < 1e-6 && (span(col("ee.right_hand.z")) - 0.1).abs() < 1e-6);
    assert!(rows
        .iter()
        .all(|r| r[col("path_error.right_hand")] < 1e-9 && r[col("path_error.left_hand")] < 1e-9));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("summary.json")).unwrap()).unwrap();
    let list = summary["end_effectors"]["list"].as_array().unwrap();
    assert_eq!(list.len(), 2);
    assert_eq!(list[1]["link"], "right_hand");
    assert!(list[1]["max_path_error"].as_f64().unwrap() < 1e-9);
}

fn refused(text: &str) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("bad.yaml");
    let robot = common::root().join("robots/two_arm_torso.urdf");
    std::fs::write(&file, text.replace("ROBOT", &robot.display().to_string())).unwrap();
    let out = common::evasolve()
        .args(["solve", "--no-animation"])
        .arg(&file)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains("bad.yaml"), "{stderr}");
    stderr
}

const BASE: &str = "robot: ROBOT\nduration: 1\nrate: 50\n";

fn with(rest: &str) -> String {
    format!("{BASE}{rest}")
}

#[test]
fn bad_several_end_effector_input_is_refused_with_its_place() {
    let entry = |link: &str| {
        format!("  - link: {link}\n    path: {{ kind: line, by: [0.01, 0, 0] }}\n    task_space: [x, y, z]\n")
    };
    let e = refused(&with(&format!(
        "end_effectors:\n{}{}",
        entry("left_hand"),
        entry("left_hand")
    )));
    assert!(
        e.contains("line 8, key 'link'") && e.contains("entries 1 and 2 both control link 'left_hand'"),
        "{e}"
    );
    let e = refused(&with(&format!(
        "end_effectors:\n{}{}",
        entry("left_hand"),
        entry("rihgt_hand")
    )));
    assert!(
        e.contains("line 8, key 'link'") && e.contains("no link 'rihgt_hand'") && e.contains("right_hand"),
        "{e}"
    );
    let e = refused(&with("end_effectors: []\n"));
    assert!(e.contains("line 4, key 'end_effectors'") && e.contains("empty"), "{e}");
    let e = refused(&with(&format!(
        "end_effector: left_hand\npath: {{ kind: line, by: [0.01, 0, 0] }}\ntask_space: [x]\nend_effectors:\n{}",
        entry("right_hand")
    )));
    assert!(e.contains("key 'end_effectors'") && e.contains("not both"), "{e}");
    let e = refused(&with(
        "end_effector: [left_hand, right_hand]\npath: { kind: line, by: [0.01, 0, 0] }\ntask_space: [x]\n",
    ));
    assert!(
        e.contains("line 4, key 'end_effector'") && e.contains("use end_effectors:"),
        "{e}"
    );
    // 6 + 6 rows on one arm (7 joints with the waist), hand and palm: more stacked rows than joints.
    let six = "    path: { kind: line, by: [0.01, 0, 0] }\n    task_space: [x, y, z, rx, ry, rz]\n";
    let e = refused(&with(&format!(
        "end_effectors:\n  - link: left_hand\n{six}  - link: left_palm\n{six}"
    )));
    assert!(
        e.contains("key 'end_effectors'") && e.contains("12 task rows in all") && e.contains("tasks: ordered"),
        "{e}"
    );
    // A single entry with more rows than its chain's joints names that entry's task_space.
    let e = refused(&with(&format!(
        "end_effectors:\n{}  - link: left_shoulder_a\n    path: {{ kind: line, by: [0.01, 0, 0] }}\n    task_space: [x, y, z]\n",
        entry("right_hand")
    )));
    assert!(
        e.contains("line 10, key 'task_space'") && e.contains("left_shoulder_a"),
        "{e}"
    );
    let e = refused(&with(&format!(
        "end_effectors:\n{}redundancy: {{ tasks: nested }}\n",
        entry("left_hand")
    )));
    assert!(e.contains("key 'tasks'") && e.contains("stacked or ordered"), "{e}");
    let e = refused(&with(&format!(
        "end_effectors:\n  - link: left_hand\n    weight: -1\n    path: {{ kind: line, by: [0.01, 0, 0] }}\n    task_space: [x]\n{}",
        entry("right_hand")
    )));
    assert!(e.contains("line 6, key 'weight'"), "{e}");
}

/// Talos's two arms (7 joints each on a 2-joint torso) move both grippers at once, stacked and
/// verified by the kinematic replay.
#[test]
fn talos_moves_both_grippers() {
    let urdf = common::root().join("../shared/robots/talos/talos_reduced.urdf");
    if !urdf.exists() {
        eprintln!("skipped Talos's two arms: {} does not exist", urdf.display());
        return;
    }
    let text = format!(
        r#"robot: {}
gravity: [0, 0, -9.81]
duration: 2
rate: 100
initial: {{ arm_left_2_joint: 20 deg, arm_left_4_joint: -60 deg, arm_right_2_joint: -20 deg, arm_right_4_joint: -60 deg }}
end_effectors:
  - link: gripper_left_base_link
    path: {{ kind: line, by: [0.08, 0.02, 0.06] }}
    task_space: [x, y, z, rx, ry, rz]
  - link: gripper_right_base_link
    path: {{ kind: circle, radius: 0.03, plane: xz }}
    task_space: [x, y, z]
redundancy: {{ posture: 0.5 }}
"#,
        urdf.display()
    );
    let task = parse(&text);
    let sol = evasolve::solve::solve(&task).unwrap();
    for track in &sol.effectors {
        let worst = track.position_error.iter().fold(0.0f64, |a, &b| a.max(b));
        assert!(worst < 1e-8, "{}: {worst:e}", track.link);
    }
    let replay = evasolve::verify::verify(&task, &sol).unwrap();
    let names: Vec<&str> = replay.checks.iter().map(|c| c.name.as_str()).collect();
    assert!(
        names.iter().any(|n| n.contains("'gripper_right_base_link' position")),
        "{names:?}"
    );
    for c in replay.checks.iter().filter(|c| c.name.starts_with("kinematic")) {
        assert!(c.passed(), "{c:?}");
    }
}
