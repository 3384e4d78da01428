//! `redundancy: { limits: keep }`: the motion stays within the joint limits, the path is still
//! followed, the accelerations are the derivative of the velocities, the replay agrees, and a
//! task that cannot be done within the limits stops naming the joint and the time.

use crate::common;

use std::path::Path;

use evasolve::error::Error;
use evasolve::ik::joint_limits::{LimitMode, PUSH_GAIN, REVOLUTE_ZONE};
use evasolve::solve::{solve, Solution};
use evasolve::task::{self, Task};

use common::{bundled, derivative_gap, evasolve, root};

/// The paper's Table 2, in degrees: (joint, lower, upper), written here from the paper, not read
/// from the URDF.
const TABLE_2: [(&str, f64, f64); 6] = [
    ("wrist", -28.3, 22.8),
    ("elbow", 0.0, 130.0),
    ("shoulder", 0.0, 180.0),
    ("hip", -70.0, 0.0),
    ("knee", 0.0, 120.0),
    ("ankle", -40.0, 40.0),
];

/// The largest excursion of each Table 2 joint past its range over the whole solution (deg,
/// negative when inside), and the smallest and largest angle.
fn table_2_excess(task: &Task, sol: &Solution) -> Vec<(&'static str, f64, f64, f64)> {
    TABLE_2
        .iter()
        .map(|&(name, lo, hi)| {
            let j = task.model.dof(name).unwrap();
            let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..sol.len() {
                let a = sol.q_at(k)[j].to_degrees();
                min = min.min(a);
                max = max.max(a);
            }
            (name, (lo - min).max(max - hi), min, max)
        })
        .collect()
}

fn largest_path_error(sol: &Solution) -> f64 {
    sol.position_error.iter().fold(0.0, |a, &b| a.max(b))
}

/// The paper's task: min-norm leaves Table 2 (elbow 0.64 deg past), `limits: keep` stays inside
/// for the whole 20 s, the elbow starting on its 130 deg limit and moving inward only, with the
/// path error below 1e-9 m.
#[test]
fn the_paper_task_stays_within_table_2() {
    let report = bundled("spartan_circle", |t| t);
    assert_eq!(report.limits, LimitMode::Report);
    let sol = solve(&report).unwrap();
    let worst = table_2_excess(&report, &sol);
    let elbow = worst.iter().find(|w| w.0 == "elbow").unwrap();
    assert!(
        elbow.1 > 0.5,
        "min-norm was expected to take the elbow past 130 deg: {worst:?}"
    );

    let keep = bundled("spartan_circle_keep", |t| t);
    assert_eq!(keep.limits, LimitMode::Keep);
    let sol = solve(&keep).unwrap();
    assert_eq!(sol.len(), 2001);
    for (name, excess, min, max) in table_2_excess(&keep, &sol) {
        // Inside to rounding: the elbow starts exactly on 130 deg.
        assert!(
            excess <= 1e-10,
            "{name} leaves Table 2 by {excess:e} deg ({min} .. {max})"
        );
    }
    let e = keep.model.dof("elbow").unwrap();
    let elbow: Vec<f64> = (0..sol.len()).map(|k| sol.q_at(k)[e]).collect();
    assert_eq!(elbow[0], 130f64.to_radians());
    // On its limit the elbow moves inward at the push's full size (no posture goal here), and
    // never outward while near the limit.
    assert!(
        (sol.qd[e] + PUSH_GAIN * REVOLUTE_ZONE).abs() < 1e-12,
        "qd elbow at t = 0: {}",
        sol.qd[e]
    );
    assert!(elbow.iter().all(|&a| a <= 130f64.to_radians()));
    assert!(elbow.iter().cloned().fold(f64::INFINITY, f64::min) < 125f64.to_radians());
    let path = largest_path_error(&sol);
    assert!(path <= 1e-9, "path error {path:e} m");
}

/// The consistent acceleration is the time derivative of the velocity that is solved: central
/// differences of the solved qd at 4 kHz agree with qdd to 1e-6 of its size, over a run where
/// the elbow and the wrist spend their time inside their limit zones (where the weights move),
/// and the gap is the differences' own truncation error: it falls about fourfold from 2 kHz to
/// 4 kHz (h^2). The paper's acceleration on the same motion (which drops terms) differs by far
/// more, so the comparison can tell.
#[test]
fn the_acceleration_is_the_derivative_of_the_velocity() {
    let at = |rate: u32| move |t: String| t.replace("rate: 100 ", &format!("rate: {rate} "));
    let coarse = solve(&bundled("spartan_circle_keep", at(2000))).unwrap();
    let (gap2, _) = derivative_gap(&coarse, 2000.0);
    let keep = bundled("spartan_circle_keep", at(4000));
    let sol = solve(&keep).unwrap();
    let (worst, size) = derivative_gap(&sol, 4000.0);
    eprintln!("largest |qdd - central difference of qd|: {gap2:.3e} at 2 kHz, {worst:.3e} rad/s^2 at 4 kHz; qdd up to {size:.3e}");
    assert!(
        worst <= 1e-6 * size,
        "qdd is not the derivative of qd: {worst:e} against {size:e}"
    );
    assert!(
        gap2 / worst > 3.0,
        "the gap does not fall as h^2: {gap2:e} then {worst:e}"
    );

    // The limit terms are active: the wrist sits in its zone for most of the run.
    let w = keep.model.dof("wrist").unwrap();
    let lower = keep.model.dofs[w].lower;
    let inside = (0..sol.len())
        .filter(|&k| sol.q_at(k)[w] < lower + REVOLUTE_ZONE)
        .count();
    assert!(
        inside > sol.len() / 2,
        "the wrist was in its zone for {inside} samples only"
    );

    let paper = bundled("spartan_circle_keep", |t| {
        at(4000)(t).replace("task_space: [x, y] ", "acceleration: paper\ntask_space: [x, y] ")
    });
    let other = solve(&paper).unwrap();
    assert_eq!(other.qd, sol.qd);
    let diff = (0..sol.qdd.len()).fold(0.0f64, |a, i| a.max((other.qdd[i] - sol.qdd[i]).abs()));
    assert!(diff > 1e3 * worst, "the paper's acceleration differs by {diff:e} only");
}

/// The forward push of the issue: 0.3 m in 10 s with the hand's orientation held. Min-norm takes
/// the wrist more than 3 deg past -28.3 deg; `limits: keep` stays within every limit.
#[test]
fn the_push_stays_within_the_limits() {
    let report = bundled("paper_push_keep", |t| t.replace("limits: keep", "limits: report"));
    let sol = solve(&report).unwrap();
    let wrist = table_2_excess(&report, &sol)
        .into_iter()
        .find(|w| w.0 == "wrist")
        .unwrap();
    assert!(wrist.1 > 3.0, "min-norm was expected to take the wrist past: {wrist:?}");

    let keep = bundled("paper_push_keep", |t| t);
    let sol = solve(&keep).unwrap();
    for (name, excess, min, max) in table_2_excess(&keep, &sol) {
        assert!(
            excess <= 1e-10,
            "{name} leaves Table 2 by {excess:e} deg ({min} .. {max})"
        );
    }
    assert!(largest_path_error(&sol) <= 1e-9);
    assert!(sol.orientation_error.iter().all(|&e| e <= 1e-9));
}

/// `evasolve verify` replays both tasks (q against qd, qd against qdd, torques through forward
/// dynamics) and passes.
#[test]
fn verify_passes_on_both_tasks() {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["spartan_circle_keep", "paper_push_keep"] {
        let out = evasolve()
            .args(["verify", &format!("tasks/{name}.yaml"), "--output"])
            .arg(tmp.path().join(name))
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{name}: {stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(stdout.contains("all checks passed"), "{stdout}");
    }
}

/// A planar chain of `links` links of length `l` about z, named j1.., with the given limits
/// (rad), and the frame `hand` at the tip.
fn planar_urdf(l: f64, limits: &[(f64, f64)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"planar\">\n  <link name=\"base\"/>\n");
    let inertial = format!(
        "<inertial><origin xyz=\"{} 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>",
        0.5 * l
    );
    let mut parent = "base".to_string();
    for (i, (lo, hi)) in limits.iter().enumerate() {
        let (link, x) = (format!("l{}", i + 1), if i == 0 { 0.0 } else { l });
        s += &format!(
            "  <link name=\"{link}\">{inertial}</link>\n  <joint name=\"j{}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{link}\"/><origin xyz=\"{x} 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"{lo}\" upper=\"{hi}\" effort=\"0\" velocity=\"0\"/></joint>\n",
            i + 1
        );
        parent = link;
    }
    s += &format!(
        "  <link name=\"hand\"/>\n  <joint name=\"tip\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"hand\"/><origin xyz=\"{l} 0 0\"/></joint>\n</robot>\n"
    );
    s
}

/// A task moving the hand of `urdf` from `initial` straight towards the base by `by` m in 1 s.
fn inward_task(dir: &Path, urdf: &str, initial: &str, hand: [f64; 2], by: f64, limits: &str) -> Task {
    std::fs::write(dir.join("planar.urdf"), urdf).unwrap();
    let d = (hand[0] * hand[0] + hand[1] * hand[1]).sqrt();
    let text = format!(
        "robot: planar.urdf\nend_effector: hand\ngravity: [0, 0, 0]\nduration: 1\nrate: 1000\ninitial: {{ {initial} }}\npath: {{ kind: line, by: [{}, {}, 0] }}\ntask_space: [x, y]\nredundancy: {{ limits: {limits} }}\n",
        -by * hand[0] / d,
        -by * hand[1] / d
    );
    task::parse(&text, "inward.yaml", dir, "inward").unwrap()
}

/// The time at which the minimum-jerk fraction `10 s^3 - 15 s^4 + 6 s^5` of a 1 s line reaches
/// `f`, by bisection.
fn min_jerk_time(f: f64) -> f64 {
    let (mut a, mut b) = (0.0, 1.0);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        let s = m * m * m * (10.0 + m * (-15.0 + 6.0 * m));
        if s < f {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

/// Two links, two rows: no redundancy, so `keep` moves as `report` does until the elbow reaches
/// its 90 deg limit, and then stops, naming the elbow, at the time the closed form gives (the
/// hand 0.5 sqrt 2 m from the base).
#[test]
fn a_task_past_a_limit_without_redundancy_stops_at_the_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = planar_urdf(0.5, &[(-3.0, 3.0), (0.0, std::f64::consts::FRAC_PI_2)]);
    // Elbow 60 deg: the hand at (0.75, 0.433), 0.866 m from the base.
    let hand = [0.75, 0.5 * 3f64.sqrt() / 2.0];
    let d0 = 3f64.sqrt() / 2.0;
    let t_limit = min_jerk_time((d0 - 0.5 * 2f64.sqrt()) / 0.3);
    let keep = inward_task(tmp.path(), &urdf, "j1: 0, j2: 60 deg", hand, 0.3, "keep");
    let err = solve(&keep).unwrap_err();
    let Error::JointLimit { time, joint, .. } = &err else {
        panic!("expected a joint-limit error, got {err}");
    };
    assert_eq!(joint, "j2");
    assert!(
        (time - t_limit).abs() <= 2e-3,
        "stopped at {time} s, the limit is reached at {t_limit} s"
    );
    let line = err.to_string();
    assert!(
        !line.contains('\n') && line.contains("'j2'") && line.contains("held by its upper limit 90.000 deg (it is at "),
        "{line}"
    );
    assert_eq!(err.exit_code(), 2);
    assert!(err.is_numerical() && err.time() == Some(*time));

    // Under `damped` the damping lets the hand leave the path instead; the solve stops when it
    // is max_path_error away, naming the same joint, shortly before the limit would be reached.
    let damped = inward_task(
        tmp.path(),
        &urdf,
        "j1: 0, j2: 60 deg",
        hand,
        0.3,
        "keep, method: damped",
    );
    let err = solve(&damped).unwrap_err();
    let Error::JointLimit {
        time: t_damped, joint, ..
    } = &err
    else {
        panic!("expected a joint-limit error, got {err}");
    };
    assert_eq!(joint, "j2");
    assert!(
        *t_damped > t_limit - 0.1 && *t_damped <= t_limit + 2e-3,
        "damped stopped at {t_damped} s, limit at {t_limit} s: {err}"
    );

    // `report` goes through the limit at that time.
    let report = inward_task(tmp.path(), &urdf, "j1: 0, j2: 60 deg", hand, 0.3, "report");
    let sol = solve(&report).unwrap();
    let k = (0..sol.len())
        .find(|&k| sol.q_at(k)[1] > std::f64::consts::FRAC_PI_2)
        .unwrap();
    assert!(
        (sol.time[k] - t_limit).abs() <= 1.5e-3,
        "{} against {t_limit}",
        sol.time[k]
    );
}

/// Three links, two rows, the last two joints within 0 .. 60 deg: within the limits the hand
/// cannot come closer to the base than 0.6 m (both bent 60 deg). The redundancy carries the task
/// until then; the solve stops naming one of them, no later than the closed-form time.
#[test]
fn a_task_past_the_limits_with_redundancy_stops_naming_the_joint() {
    let tmp = tempfile::tempdir().unwrap();
    let sixty = 60f64.to_radians();
    let urdf = planar_urdf(0.3, &[(-3.0, 3.0), (0.0, sixty), (0.0, sixty)]);
    // Both bent 30 deg: the hand at 0.3 (1 + cos 30 + cos 60, sin 30 + sin 60).
    let c = 30f64.to_radians();
    let hand = [
        0.3 * (1.0 + c.cos() + (2.0 * c).cos()),
        0.3 * (c.sin() + (2.0 * c).sin()),
    ];
    let d0 = (hand[0] * hand[0] + hand[1] * hand[1]).sqrt();
    let t_limit = min_jerk_time((d0 - 0.6) / 0.35);
    let keep = inward_task(tmp.path(), &urdf, "j1: 0, j2: 30 deg, j3: 30 deg", hand, 0.35, "keep");
    let err = solve(&keep).unwrap_err();
    let Error::JointLimit { time, joint, .. } = &err else {
        panic!("expected a joint-limit error, got {err}");
    };
    assert!(joint == "j2" || joint == "j3", "{err}");
    assert!(
        *time <= t_limit + 2e-3 && *time > 0.5 * t_limit,
        "stopped at {time} s, limit at {t_limit} s: {err}"
    );
    eprintln!("{err}");

    // Min-norm takes a joint past 60 deg before that time.
    let report = inward_task(tmp.path(), &urdf, "j1: 0, j2: 30 deg, j3: 30 deg", hand, 0.35, "report");
    let sol = solve(&report).unwrap();
    let past = (0..sol.len())
        .find(|&k| sol.q_at(k)[1] > sixty || sol.q_at(k)[2] > sixty)
        .unwrap();
    assert!(sol.time[past] < *time);
}

/// `report` is the default and changes nothing; another value is refused naming the key.
#[test]
fn report_is_the_default_and_other_values_are_refused() {
    let plain = solve(&bundled("spartan_circle", |t| t)).unwrap();
    let report = bundled("spartan_circle", |t| {
        t.replace("{ method: min-norm }", "{ method: min-norm, limits: report }")
    });
    assert_eq!(report.limits, LimitMode::Report);
    let same = solve(&report).unwrap();
    assert_eq!(
        (plain.q, plain.qd, plain.qdd, plain.tau),
        (same.q, same.qd, same.qdd, same.tau)
    );

    // The builder sets the same key.
    let mut builder = evasolve::task::TaskBuilder::new(&report.model, "hand_com");
    builder
        .duration(1.0)
        .rate(10.0)
        .task_space(&["x", "y"])
        .line_by([0.01, 0.0, 0.0], None);
    assert_eq!(builder.build().unwrap().limits, LimitMode::Report);
    assert_eq!(builder.limits(LimitMode::Keep).build().unwrap().limits, LimitMode::Keep);

    let dir = root().join("tasks");
    let text = std::fs::read_to_string(dir.join("spartan_circle_keep.yaml")).unwrap();
    let err = task::parse(&text.replace("limits: keep", "limits: clamp"), "bad.yaml", &dir, "bad").unwrap_err();
    let line = err.to_string();
    assert!(
        line.starts_with("bad.yaml: line ") && line.contains("unknown limits 'clamp' (use keep or report)"),
        "{line}"
    );
    assert_eq!(err.exit_code(), 2);

    // Several end-effectors under `tasks: ordered`: refused by name rather than ignored
    // (`stacked` keeps the limits, tests/it/limits_keep_multi.rs).
    let two = std::fs::read_to_string(dir.join("two_arm_ordered.yaml")).unwrap();
    let two = two.replace("tasks: ordered }", "tasks: ordered, limits: keep }");
    let err = task::parse(&two, "two.yaml", &dir, "two").unwrap_err().to_string();
    assert!(
        err.contains("limits: keep works with several end_effectors under redundancy: {tasks: stacked}"),
        "{err}"
    );
}

/// The acceleration against central differences of the velocity field itself,
/// `(f(q + h qd, t + h) - f(q - h qd, t - h)) / 2h`, at postures inside the limit zones, for every
/// method with posture and mid-range goals (whose shaping `F z0` has its own derivative terms),
/// feedback on and the damping active.
#[test]
fn the_acceleration_is_the_derivative_of_the_velocity_field_for_every_method() {
    use evasolve::algorithm::kinematics::{self, Data};
    use evasolve::ik::redundancy::Evaluation;
    use evasolve::task::Acceleration;
    for redundancy in [
        "{ method: min-norm, limits: keep, posture: 0.3, joint_limits: 0.2 }",
        "{ method: weighted, weights: { hip: 3, wrist: 0.5 }, limits: keep, posture: 0.3 }",
        "{ method: damped, damping: 0.3, threshold: 2, limits: keep, joint_limits: 0.4 }",
    ] {
        let task = bundled("spartan_circle", |t| {
            t.replace("{ method: min-norm }", redundancy)
                .replace("task_space: [x, y] ", "task_space: [x, y, rz] ")
        });
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        let mut resolver = task.resolver();
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        // The elbow 2 deg and the wrist 1.5 deg inside their limits, off the path a little.
        let mut q = task.q0.clone();
        q[model.dof("elbow").unwrap()] -= 2f64.to_radians();
        q[model.dof("wrist").unwrap()] += 1.2f64.to_radians();
        for t in [0.5, 3.0, 7.5] {
            let target = task.path.at(t, &rot0);
            let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
            resolver
                .velocity(model, &mut data, &q, &target, Evaluation::Sample, &mut qd)
                .unwrap();
            resolver.acceleration(model, &mut data, &q, &qd, &target, Acceleration::Consistent, &mut qdd);
            let h = 1e-6;
            let mut side = |s: f64| {
                let qs: Vec<f64> = (0..n).map(|k| q[k] + s * h * qd[k]).collect();
                let mut out = vec![0.0; n];
                let tg = task.path.at(t + s * h, &rot0);
                resolver
                    .velocity(model, &mut data, &qs, &tg, Evaluation::Sample, &mut out)
                    .unwrap();
                out
            };
            let (plus, minus) = (side(1.0), side(-1.0));
            common::assert_central_difference(&plus, &minus, h, &qdd, &format!("{redundancy} at t = {t}"));
        }
    }
}
