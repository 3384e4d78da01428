//! `redundancy: { limits: keep }` with several end-effectors under `tasks: stacked`: both hands
//! stay on their paths with every joint within its limits, the accelerations are the derivative
//! of the velocities, the stacked resolver on one end-effector agrees with the one-end-effector
//! resolver, `limits: report` is unchanged, and a reach the limits forbid stops naming the joint.

use crate::common;

use evasolve::algorithm::kinematics::{self, Data};
use evasolve::error::Error;
use evasolve::ik::joint_limits::{LimitMode, Zone, TOLERANCE};
use evasolve::ik::redundancy::Evaluation;
use evasolve::solve::{solve, Solution};
use evasolve::task::{self, Acceleration, Task};

use common::{bundled, derivative_gap, evasolve, root};

/// The largest excursion of each limited joint past its range over the whole solution (rad,
/// negative when inside), with the joint's name.
fn excesses(task: &Task, sol: &Solution) -> Vec<(String, f64)> {
    task.model
        .dofs
        .iter()
        .enumerate()
        .filter(|(_, d)| d.lower.is_finite() && d.upper.is_finite())
        .map(|(j, d)| {
            let worst = (0..sol.len())
                .map(|k| (d.lower - sol.q_at(k)[j]).max(sol.q_at(k)[j] - d.upper))
                .fold(f64::NEG_INFINITY, f64::max);
            (d.name.clone(), worst)
        })
        .collect()
}

/// The largest position (m) and orientation (rad) error of every end-effector over the
/// solution, recomputed from the solved q by forward kinematics against each path's target.
fn recomputed_errors(task: &Task, sol: &Solution) -> (f64, f64) {
    let model = &task.model;
    let mut data = Data::new(model);
    let (mut pe, mut oe) = (0.0f64, 0.0f64);
    for k in 0..sol.len() {
        kinematics::positions(model, &mut data, sol.q_at(k));
        for e in &task.effectors {
            let target = e.target(sol.time[k]);
            let pose = kinematics::frame_pose(model, &data, e.frame);
            pe = pe.max((target.pos - pose.pos).norm());
            if e.rows.iter().any(|&r| r >= 3) {
                let rel = target.rot * pose.rot.transpose();
                oe = oe.max(evasolve::spatial::rotation_log(&rel).norm());
            }
        }
    }
    (pe, oe)
}

/// The bundled reach across the chest: min-norm rolls the left wrist more than 3 deg past its
/// 0.6 rad limit; `limits: keep` holds every joint inside to the tolerance, with the left wrist
/// in its zone (the shaping at work), and both hands on their paths to 1e-9 (m and rad),
/// recomputed from q.
#[test]
fn both_hands_reach_within_the_limits() {
    let report = bundled("two_arm_reach_keep", |t| t.replace("limits: keep", "limits: report"));
    assert_eq!(report.limits, LimitMode::Report);
    let roll = report.model.dof("left_wrist_roll").unwrap();
    assert_eq!(report.model.dofs[roll].upper, 0.6);
    let sol = solve(&report).unwrap();
    let worst = excesses(&report, &sol);
    let wrist = worst.iter().find(|w| w.0 == "left_wrist_roll").unwrap().1;
    assert!(
        wrist > 3f64.to_radians(),
        "min-norm was expected past the limit: {worst:?}"
    );

    let keep = bundled("two_arm_reach_keep", |t| t);
    assert_eq!(keep.limits, LimitMode::Keep);
    assert_eq!(keep.effectors.len(), 2);
    let sol = solve(&keep).unwrap();
    assert_eq!(sol.len(), 1001);
    for (name, excess) in excesses(&keep, &sol) {
        assert!(excess <= TOLERANCE, "{name} leaves its range by {excess:e} rad");
    }
    let d = &keep.model.dofs[roll];
    let zone = Zone::new(d.kind, d.lower, d.upper).unwrap();
    let top = (0..sol.len())
        .map(|k| sol.q_at(k)[roll])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(top > d.upper - zone.width, "the wrist never entered its zone: {top}");
    let (pe, oe) = recomputed_errors(&keep, &sol);
    assert!(pe <= 1e-9 && oe <= 1e-9, "path errors {pe:e} m, {oe:e} rad");
    for track in &sol.effectors {
        assert!(track.position_error.iter().all(|&e| e <= 1e-9), "{}", track.link);
    }
}

/// The largest difference between the solved qdd at 4 kHz and the Richardson extrapolation
/// `(4 D(h) - D(2h)) / 3` of the central differences of qd at 4 and 2 kHz, at the times both
/// runs sample: the differences' h^2 error cancels, leaving h^4.
fn richardson_gap(coarse: &Solution, fine: &Solution) -> f64 {
    let n = fine.nv;
    let mut worst = 0.0f64;
    for k in 1..coarse.len() - 1 {
        assert!((fine.time[2 * k] - coarse.time[k]).abs() < 1e-12);
        for j in 0..n {
            let d2 = (coarse.qd[(k + 1) * n + j] - coarse.qd[(k - 1) * n + j]) * 1000.0;
            let d1 = (fine.qd[(2 * k + 1) * n + j] - fine.qd[(2 * k - 1) * n + j]) * 2000.0;
            worst = worst.max(((4.0 * d1 - d2) / 3.0 - fine.qdd[2 * k * n + j]).abs());
        }
    }
    worst
}

/// The solved qdd is the time derivative of the solved qd: the gap to the central differences
/// of qd is their own truncation error, falling fourfold from 2 to 4 kHz (h^2), and with it
/// cancelled by Richardson extrapolation qdd agrees to 1e-7 of its size. The paper's
/// acceleration on the same motion differs by far more.
#[test]
fn the_acceleration_is_the_derivative_of_the_velocity() {
    let at = |rate: u32| move |t: String| t.replace("rate: 250", &format!("rate: {rate}"));
    let coarse = solve(&bundled("two_arm_reach_keep", at(2000))).unwrap();
    let (gap2, _) = derivative_gap(&coarse, 2000.0);
    let sol = solve(&bundled("two_arm_reach_keep", at(4000))).unwrap();
    let (gap4, size) = derivative_gap(&sol, 4000.0);
    let extrapolated = richardson_gap(&coarse, &sol);
    eprintln!("|qdd - central difference|: {gap2:.3e} at 2 kHz, {gap4:.3e} at 4 kHz, {extrapolated:.3e} extrapolated; qdd up to {size:.3e}");
    assert!(
        gap4 <= 1e-5 * size,
        "qdd is not the derivative of qd: {gap4:e} of {size:e}"
    );
    let ratio = gap2 / gap4;
    assert!(
        ratio > 3.5 && ratio < 4.5,
        "the gap does not fall as h^2: {gap2:e} then {gap4:e}"
    );
    assert!(
        extrapolated <= 1e-7 * size,
        "extrapolated gap {extrapolated:e} of {size:e}"
    );

    let paper = solve(&bundled("two_arm_reach_keep", |t| {
        at(4000)(t).replace("gravity:", "acceleration: paper\ngravity:")
    }))
    .unwrap();
    assert_eq!(paper.qd, sol.qd);
    let diff = (0..sol.qdd.len()).fold(0.0f64, |a, i| a.max((paper.qdd[i] - sol.qdd[i]).abs()));
    assert!(diff > 1e3 * gap4, "the paper's acceleration differs by {diff:e} only");
}

/// A posture of the two-arm torso with the left wrist roll and both shoulder rolls inside
/// their limit zones (and the right wrist roll on its limit), off the paths.
fn in_the_zones(task: &Task) -> Vec<f64> {
    let model = &task.model;
    let mut q = task.q0.clone();
    for (name, value) in [
        ("left_wrist_roll", 0.55),
        ("left_shoulder_roll", -0.42),
        ("right_shoulder_roll", -0.38),
        ("right_wrist_roll", -0.6),
        ("waist", 0.93),
    ] {
        q[model.dof(name).unwrap()] = value;
    }
    q
}

/// The stacked acceleration against central differences of the velocity field itself,
/// `(f(q + h qd, t + h) - f(q - h qd, t - h)) / 2h`, at a posture inside the limit zones, for
/// every method with posture and mid-range goals, feedback on and the damping active.
#[test]
fn the_acceleration_is_the_derivative_of_the_velocity_field_for_every_method() {
    for redundancy in [
        "{ method: min-norm, posture: 0.5, joint_limits: 0.2, tasks: stacked, limits: keep }",
        "{ method: weighted, weights: { waist: 3, left_wrist_roll: 0.5 }, posture: 0.3, tasks: stacked, limits: keep }",
        "{ method: damped, damping: 0.3, threshold: 2, joint_limits: 0.4, tasks: stacked, limits: keep }",
    ] {
        let task = bundled("two_arm_reach_keep", |t| {
            t.replace(
                "{ method: min-norm, posture: 0.5, tasks: stacked, limits: keep }",
                redundancy,
            )
        });
        assert_eq!(task.limits, LimitMode::Keep, "{redundancy}");
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        let mut resolver = task.multi_resolver();
        let q = in_the_zones(&task);
        for t in [0.5, 1.7, 3.1] {
            let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
            let info = resolver
                .velocity(model, &mut data, &q, t, Evaluation::Sample, &mut qd)
                .unwrap();
            if redundancy.contains("damped") {
                assert!(info.damping > 0.0, "the damping does not act: sigma {}", info.sigma_min);
            }
            resolver.acceleration(model, &mut data, &qd, Acceleration::Consistent, &mut qdd);
            let h = 1e-6;
            let mut side = |s: f64| {
                let qs: Vec<f64> = (0..n).map(|k| q[k] + s * h * qd[k]).collect();
                let mut out = vec![0.0; n];
                resolver
                    .velocity(model, &mut data, &qs, t + s * h, Evaluation::Sample, &mut out)
                    .unwrap();
                out
            };
            let (plus, minus) = (side(1.0), side(-1.0));
            common::assert_central_difference(&plus, &minus, h, &qdd, &format!("{redundancy} at t = {t}"));
        }
    }
}

/// On one end-effector, inside the limit zones, the stacked resolver gives what the
/// one-end-effector resolver gives under `limits: keep`: velocities, consistent and paper
/// accelerations to 1e-9 of their size, for the paper's tasks and every method.
#[test]
fn the_stacked_resolver_agrees_with_the_one_end_effector_resolver() {
    for (name, redundancy) in [
        (
            "spartan_circle_keep",
            "{ method: min-norm, limits: keep, posture: 0.3, joint_limits: 0.2 }",
        ),
        (
            "paper_push_keep",
            "{ method: weighted, weights: { hip: 3, wrist: 0.5 }, limits: keep }",
        ),
        (
            "spartan_circle_keep",
            "{ method: damped, damping: 0.3, threshold: 2, limits: keep }",
        ),
    ] {
        let task = bundled(name, |t| {
            let start = t.find("redundancy:").unwrap();
            let end = start + t[start..].find('\n').unwrap();
            format!("{}redundancy: {redundancy}{}", &t[..start], &t[end..])
        });
        assert_eq!((task.limits, task.effectors.len()), (LimitMode::Keep, 1));
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let mut q = task.q0.clone();
        q[model.dof("elbow").unwrap()] -= 2f64.to_radians();
        q[model.dof("wrist").unwrap()] += 1.2f64.to_radians();
        let mut one = task.resolver();
        let mut many = task.multi_resolver();
        for t in [0.0, 0.37 * task.duration, 0.8 * task.duration] {
            let target = task.path.at(t, &rot0);
            let (mut qd1, mut qdd1, mut qd2, mut qdd2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            one.velocity(model, &mut data, &q, &target, Evaluation::Sample, &mut qd1)
                .unwrap();
            one.acceleration(model, &mut data, &q, &qd1, &target, Acceleration::Consistent, &mut qdd1);
            many.velocity(model, &mut data, &q, t, Evaluation::Sample, &mut qd2)
                .unwrap();
            many.acceleration(model, &mut data, &qd2, Acceleration::Consistent, &mut qdd2);
            let close = |a: &[f64], b: &[f64]| {
                let s = a.iter().fold(1e-9f64, |m, x| m.max(x.abs()));
                a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 * s)
            };
            assert!(close(&qd1, &qd2), "{name} t = {t} qd\n{qd1:?}\n{qd2:?}");
            assert!(close(&qdd1, &qdd2), "{name} t = {t} qdd\n{qdd1:?}\n{qdd2:?}");
            assert_eq!(one.most_held(), many.most_held(), "{name} t = {t}");
            one.acceleration(model, &mut data, &q, &qd1, &target, Acceleration::Paper, &mut qdd1);
            many.acceleration(model, &mut data, &qd2, Acceleration::Paper, &mut qdd2);
            assert!(close(&qdd1, &qdd2), "{name} t = {t} paper qdd\n{qdd1:?}\n{qdd2:?}");
        }
        // The wrist is the most held joint (1.5 deg inside its zone, the elbow 2 deg).
        assert_eq!(many.most_held().unwrap().0, model.dof("wrist").unwrap());
    }
}

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `limits: report` (the default) is untouched: tasks/two_arm_reach.yaml writes the
/// trajectory.csv it wrote before `keep` came to several end-effectors, byte for byte (its
/// length and FNV-1a hash, recorded from that build).
#[test]
fn report_output_is_unchanged() {
    let tmp = tempfile::tempdir().unwrap();
    let out = evasolve()
        .args(["solve", "tasks/two_arm_reach.yaml", "--output"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let bytes = std::fs::read(tmp.path().join("trajectory.csv")).unwrap();
    assert_eq!((bytes.len(), fnv1a(&bytes)), (1_696_799, 0x47e2_6c5f_57a4_57e4));
}

/// A reach of 0.4 m across the chest cannot be done within the limits: the solve stops with
/// the joint-limit error naming the left shoulder roll, held on its lower limit, on one line
/// with exit code 2. Min-norm (`report`) goes through, past the wrist's limit; with that
/// shoulder's range widened, `keep` gets further before another limit stops it, so the limit
/// named was the cause.
#[test]
fn a_reach_past_the_limits_stops_naming_the_joint() {
    let far = |t: String| t.replace("by: [0.0, -0.25, 0.0]", "by: [0.0, -0.4, 0.0]");
    let err = solve(&bundled("two_arm_reach_keep", far)).unwrap_err();
    let Error::JointLimit { time, joint, .. } = &err else {
        panic!("expected a joint-limit error, got {err}");
    };
    assert_eq!(joint, "left_shoulder_roll");
    assert!(*time > 1.0 && *time < 4.0, "{err}");
    let line = err.to_string();
    assert!(
        !line.contains('\n') && line.contains("'left_shoulder_roll' is held by its lower limit -28.648 deg"),
        "{line}"
    );
    assert!(line.starts_with("two_arm_reach_keep.yaml: t = "), "{line}");
    assert_eq!(err.exit_code(), 2);
    assert_eq!(err.time(), Some(*time));

    let report = bundled("two_arm_reach_keep", |t| {
        far(t).replace("limits: keep", "limits: report")
    });
    let sol = solve(&report).unwrap();
    let roll = excesses(&report, &sol);
    assert!(roll.iter().any(|w| w.0 == "left_wrist_roll" && w.1 > 0.1), "{roll:?}");

    let tmp = tempfile::tempdir().unwrap();
    let urdf = std::fs::read_to_string(root().join("robots/two_arm_torso.urdf")).unwrap();
    let wide = urdf.replace(
        "<limit lower=\"-0.5\" upper=\"2.6\"",
        "<limit lower=\"-1.5\" upper=\"2.6\"",
    );
    assert_ne!(wide, urdf);
    std::fs::write(tmp.path().join("wide.urdf"), wide).unwrap();
    let text = far(std::fs::read_to_string(root().join("tasks/two_arm_reach_keep.yaml")).unwrap())
        .replace("../robots/two_arm_torso.urdf", "wide.urdf");
    let widened = task::parse(&text, "wide.yaml", tmp.path(), "wide").unwrap();
    match solve(&widened) {
        Ok(_) => {}
        Err(Error::JointLimit { time: later, joint, .. }) => {
            assert!(
                later > *time + 0.01 && joint != "left_shoulder_roll",
                "{joint} at {later}"
            )
        }
        Err(other) => panic!("{other}"),
    }
}

/// Under `tasks: ordered` `keep` is refused on one line naming the file and the key, pointing
/// to `tasks: stacked`.
#[test]
fn keep_under_ordered_tasks_is_refused() {
    let dir = root().join("tasks");
    let text = std::fs::read_to_string(dir.join("two_arm_ordered.yaml"))
        .unwrap()
        .replace("tasks: ordered }", "tasks: ordered, limits: keep }");
    let err = task::parse(&text, "ordered.yaml", &dir, "ordered").unwrap_err();
    let line = err.to_string();
    assert!(
        !line.contains('\n')
            && line.starts_with("ordered.yaml: line ")
            && line.contains("limits")
            && line.contains("under redundancy: {tasks: stacked}"),
        "{line}"
    );
    assert_eq!(err.exit_code(), 2);

    // The command line: exit code 2 and the same line.
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("ordered.yaml");
    std::fs::write(
        &file,
        text.replace("../robots", &root().join("robots").display().to_string()),
    )
    .unwrap();
    let out = evasolve()
        .arg("solve")
        .arg(&file)
        .arg("--output")
        .arg(tmp.path().join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.trim().lines().count() == 1 && stderr.contains("tasks: stacked"),
        "{stderr}"
    );
}

/// A two-link planar arm with its elbow on its 90 deg limit and two task rows: no joint can
/// carry the hand without the elbow, whose factor is 0. Both resolvers find `J W^-1 J^T`
/// singular because of the limit (regular without it) and name the elbow, at its value; the
/// same arm clear of its limit solves.
#[test]
fn a_singular_system_from_a_held_joint_names_it_in_both_resolvers() {
    use evasolve::ik::redundancy::Failure;
    let tmp = tempfile::tempdir().unwrap();
    let inertial = "<inertial><origin xyz=\"0.25 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>";
    let joint = |name: &str, parent: &str, child: &str, x: f64, hi: f64| {
        format!("<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"{x} 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-0.5\" upper=\"{hi}\" effort=\"0\" velocity=\"0\"/></joint>")
    };
    let urdf = format!(
        "<?xml version=\"1.0\"?><robot name=\"planar\"><link name=\"base\"/><link name=\"l1\">{inertial}</link><link name=\"l2\">{inertial}</link><link name=\"hand\"/>{}{}<joint name=\"tip\" type=\"fixed\"><parent link=\"l2\"/><child link=\"hand\"/><origin xyz=\"0.5 0 0\"/></joint></robot>",
        joint("j1", "base", "l1", 0.0, 3.0),
        joint("j2", "l1", "l2", 0.5, std::f64::consts::FRAC_PI_2),
    );
    std::fs::write(tmp.path().join("planar.urdf"), urdf).unwrap();
    let text = "robot: planar.urdf\ngravity: [0, 0, 0]\nduration: 1\nrate: 100\ninitial: { j1: 0, j2: 90 deg }\nend_effectors:\n  - link: hand\n    path: { kind: line, by: [-0.1, 0, 0] }\n    task_space: [x, y]\nredundancy: { tasks: stacked, limits: keep }\n";
    let task = task::parse(text, "planar.yaml", tmp.path(), "planar").unwrap();
    let model = &task.model;
    let n = model.nv();
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, &task.q0);
    let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
    let target = task.path.at(0.3, &rot0);
    let mut qd = vec![0.0; n];
    let held = |f: Failure| match f {
        Failure::JointLimit { joint, value, .. } => (joint, value),
        other => panic!("expected the limit, got {other:?}"),
    };
    let one = task
        .resolver()
        .velocity(model, &mut data, &task.q0, &target, Evaluation::Sample, &mut qd)
        .unwrap_err();
    let many = task
        .multi_resolver()
        .velocity(model, &mut data, &task.q0, 0.3, Evaluation::Sample, &mut qd)
        .unwrap_err();
    assert_eq!(held(one), (1, std::f64::consts::FRAC_PI_2));
    assert_eq!(held(many), (1, std::f64::consts::FRAC_PI_2));
    let clear = [0.0, 60f64.to_radians()];
    task.multi_resolver()
        .velocity(model, &mut data, &clear, 0.3, Evaluation::Sample, &mut qd)
        .unwrap();
}
