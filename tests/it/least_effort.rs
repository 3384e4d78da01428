//! `redundancy: {method: least-effort}` ([`evasolve::ik::least_effort`]): the chosen
//! acceleration is the minimiser of its objective, checked against an independent evaluation
//! of the effort shares (the resolver's acceleration at a perturbed rate, Kane's torques, the
//! suit and the capacity) by central differences; the anti-whiplash damping keeps a long run
//! bounded where the undamped one diverges; bad input is refused.

use crate::common;

use evasolve::algorithm::kinematics::{self, Data};
use evasolve::ik::least_effort::{LeastEffort, Strength};
use evasolve::ik::redundancy::Evaluation;
use evasolve::ik::settings::Acceleration;
use evasolve::task::{Method, Task};

fn circle(redundancy: &str, duration: f64) -> Task {
    common::bundled("spartan_circle", |t| {
        t.replace("redundancy: { method: min-norm }", &format!("redundancy: {redundancy}"))
            .replace("duration: 20 ", &format!("duration: {duration} "))
    })
}

/// The share objective evaluated independently: the resolver's consistent acceleration at
/// extra rate `wd`, Kane's torques, the suit's, and the capacity of the side in use.
fn shares_directly(
    task: &Task,
    r: &mut evasolve::ik::redundancy::Resolver,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    target: &evasolve::ik::path::Target,
    wd: &[f64],
) -> f64 {
    let n = q.len();
    let (mut qdd, mut tau) = (vec![0.0; n], vec![0.0; n]);
    r.set_extra_rate(wd);
    r.acceleration(&task.model, data, q, qd, target, Acceleration::Consistent, &mut qdd);
    evasolve::algorithm::kane::inverse_dynamics(&task.model, data, q, qd, &qdd, &task.loads, &mut tau);
    (0..n)
        .map(|i| {
            let e = tau[i] + task.suit.torque(i, q[i], qd[i]);
            let (lo, hi) = task.capacity.at_rate(i, q[i], qd[i]).unwrap();
            (e / if e >= 0.0 { hi } else { lo }).powi(2)
        })
        .sum()
}

/// At states along the paper's circle (a posture off the start, an extra goal, under
/// `limits: report` and `keep` with the wrist in its limit zone, damped and not): the share
/// term on the method's matrices equals the independent one at random rates, and the central
/// differences of the whole objective vanish at the chosen rate (relative to those at rate 0).
#[test]
fn the_chosen_acceleration_minimises_the_objective() {
    for (red, wrist) in [
        ("{ method: least-effort, null_damping: 0 }", -20.0f64),
        ("{ method: least-effort }", -20.0),
        ("{ method: least-effort, null_damping: 3 }", 5.0),
        ("{ method: least-effort, limits: keep }", -24.0),
        ("{ method: least-effort, limits: keep, null_damping: 0 }", -26.0),
    ] {
        let task = circle(red, 20.0);
        let Method::LeastEffort { null_damping } = task.method else {
            panic!()
        };
        let model = &task.model;
        let n = model.nv();
        let mut data = Data::new(model);
        kinematics::positions(model, &mut data, &task.q0);
        let rot0 = kinematics::frame_pose(model, &data, task.frame).rot;
        let mut r = task.resolver();
        let mut effort = LeastEffort::new(model, null_damping, &task.capacity);
        let mut q = task.q0.clone();
        q[5] = wrist.to_radians();
        q[4] = 120f64.to_radians();
        let w: Vec<f64> = (0..n).map(|k| 0.02 * (k as f64 - 2.5)).collect();
        for t in [0.0, 3.7, 11.2] {
            let target = task.path.at(t, &rot0);
            let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
            r.set_extra_goal(&w);
            r.velocity(model, &mut data, &q, &target, Evaluation::Sample, &mut qd)
                .unwrap();
            let strength = Strength {
                capacity: &task.capacity,
                suit: &task.suit,
                loads: &task.loads,
            };
            effort.accelerate(model, &mut data, &mut r, &q, &qd, &target, strength, &mut qdd);
            let wd = effort.rate.clone();
            // The method's share term is the effort shares at that rate.
            for probe in [
                wd.clone(),
                (0..n).map(|k| wd[k] + 0.3 * (k as f64).sin()).collect::<Vec<_>>(),
            ] {
                let direct = shares_directly(&task, &mut r, &mut data, &q, &qd, &target, &probe);
                let (own, _) = effort.objective(&probe);
                assert!(
                    (direct - own).abs() <= 1e-9 * direct.max(1e-12),
                    "{red} t {t}: shares {own} against {direct}"
                );
            }
            let total = |x: &[f64]| {
                let (a, b) = effort.objective(x);
                a + b
            };
            let gradient_at = |x: &[f64], j: usize, h: f64| {
                let (mut p, mut m) = (x.to_vec(), x.to_vec());
                p[j] += h;
                m[j] -= h;
                (total(&p) - total(&m)) / (2.0 * h)
            };
            let zero = vec![0.0; n];
            let scale = (0..n).map(|j| gradient_at(&zero, j, 1e-4).abs()).fold(0.0, f64::max);
            assert!(scale > 0.0, "{red}: no gradient at rate 0");
            for j in 0..n {
                let g = gradient_at(&wd, j, 1e-5);
                assert!(
                    g.abs() <= 1e-6 * scale,
                    "{red} t {t}: gradient {g:e} in {j} (scale {scale:e})"
                );
            }
            assert!(total(&wd) <= total(&zero), "{red}: worse than rate 0");
        }
    }
}

/// The largest joint speed (rad/s) in each 20 s period of a solution.
fn peak_speed_per_period(sol: &evasolve::solve::Solution) -> Vec<f64> {
    let n = sol.nv;
    let mut peaks = vec![0.0f64; (sol.time.last().unwrap() / 20.0).ceil() as usize];
    for k in 0..sol.len() {
        let p = ((sol.time[k] / 20.0) as usize).min(peaks.len() - 1);
        for j in 0..n {
            peaks[p] = peaks[p].max(sol.qd[k * n + j].abs());
        }
    }
    peaks
}

/// Hollerbach and Suh's whiplash: on five periods of the paper's circle the undamped local
/// least effort builds up null-space velocity until the solve leaves the path or stops (min-norm's
/// joint speeds stay below 0.05 rad/s here); with the default damping it stays bounded, the
/// same in the last period as in the first, the hand on its path and qdd the derivative of qd.
#[test]
fn the_null_space_damping_keeps_a_long_run_bounded_where_the_undamped_one_diverges() {
    let undamped = evasolve::solve::solve(&circle("{ method: least-effort, null_damping: 0 }", 100.0));
    match &undamped {
        Err(e) => {
            let t = match e {
                evasolve::error::Error::Singular { time, .. }
                | evasolve::error::Error::Diverged { time, .. }
                | evasolve::error::Error::PathDeparture { time, .. } => *time,
                other => panic!("unexpected failure: {other}"),
            };
            assert!(t < 100.0, "{e}");
        }
        Ok(sol) => {
            let peaks = peak_speed_per_period(sol);
            assert!(
                peaks.iter().cloned().fold(0.0, f64::max) > 1.0,
                "the undamped run stayed bounded: {peaks:?}"
            );
        }
    }
    let task = circle("{ method: least-effort }", 100.0);
    let sol = evasolve::solve::solve(&task).expect("the damped run completes");
    let peaks = peak_speed_per_period(&sol);
    assert_eq!(peaks.len(), 5);
    assert!(peaks.iter().all(|&p| p < 0.1), "{peaks:?}");
    assert!(peaks[4] < 1.3 * peaks[0], "speed builds up: {peaks:?}");
    let path = sol.position_error.iter().cloned().fold(0.0, f64::max);
    assert!(path < 1e-9, "path error {path:e}");
    // qdd against the central difference of qd: close everywhere, closer still but at the few
    // samples where an effort changes side (the objective's curvature jumps there, so the jerk
    // does).
    let (gap, size) = common::derivative_gap(&sol, task.rate);
    assert!(
        gap < 0.15 * size,
        "qdd is not the derivative of qd: {gap:e} of {size:e}"
    );
    let (n, h) = (sol.nv, 1.0 / task.rate);
    let loose = (1..sol.len() - 1)
        .filter(|&k| {
            (0..n).any(|j| {
                let fd = (sol.qd[(k + 1) * n + j] - sol.qd[(k - 1) * n + j]) / (2.0 * h);
                (fd - sol.qdd[k * n + j]).abs() > 1e-2 * size
            })
        })
        .count();
    assert!(
        loose * 100 < sol.len(),
        "{loose} of {} samples off the derivative",
        sol.len()
    );
}

/// The least-effort motion is verified like any other: the kinematic and dynamic replays of
/// `evasolve verify` pass.
#[test]
fn a_least_effort_motion_passes_the_replays() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::root().join("tasks/spartan_circle.yaml"))
        .unwrap()
        .replace("../robots", &common::root().join("robots").display().to_string())
        .replace(
            "redundancy: { method: min-norm }",
            "redundancy: { method: least-effort }",
        );
    let file = dir.path().join("le.yaml");
    std::fs::write(&file, text).unwrap();
    let out = common::evasolve()
        .arg("verify")
        .arg(&file)
        .arg("--output")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("least-effort"), "{stdout}");
    assert!(
        stdout.contains("all checks passed"),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A planar arm with continuous joints (no effort limit, so no capacity) for the refusals.
const BARE_ARM: &str = r#"<robot name="bare">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.15 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0.15 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/><origin xyz="0.15 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>
</robot>
"#;

/// Runs `evasolve solve` on `task` next to the bare arm; returns the exit code and stderr.
fn solve_text(task: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bare.urdf"), BARE_ARM).unwrap();
    let file = dir.path().join("t.yaml");
    std::fs::write(&file, task).unwrap();
    let out = common::evasolve()
        .arg("solve")
        .arg(&file)
        .arg("--output")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const BARE_TASK: &str = "robot: bare.urdf
end_effector: l3
duration: 2
rate: 50
initial: { j1: 20 deg, j2: 40 deg, j3: 30 deg }
path: { kind: line, to: [0.05, 0, 0] }
task_space: [x, y]
";

#[test]
fn least_effort_without_a_capacity_is_refused_naming_the_joints() {
    let (code, err) = solve_text(&format!("{BARE_TASK}redundancy: {{ method: least-effort }}\n"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("t.yaml") && err.contains("line 8"), "{err}");
    assert!(err.contains("'j1', 'j2', 'j3'") && err.contains("no capacity"), "{err}");
    // Two with a capacity, one waived: accepted.
    let ok = format!(
        "{BARE_TASK}capacity: {{ j1: [-20, 20], j2: [-10, 12], j3: none }}\nredundancy: {{ method: least-effort }}\n"
    );
    let (code, err) = solve_text(&ok);
    assert_eq!(code, 0, "{err}");
    // One missing: named alone.
    let one =
        format!("{BARE_TASK}capacity: {{ j1: [-20, 20], j3: [-5, 5] }}\nredundancy: {{ method: least-effort }}\n");
    let (code, err) = solve_text(&one);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("joint(s) 'j2' have"), "{err}");
}

#[test]
fn bad_null_damping_is_refused_with_its_key() {
    let cap = "capacity: { j1: [-20, 20], j2: [-10, 12], j3: [-5, 5] }\n";
    for (red, what) in [
        (
            "{ method: least-effort, null_damping: -1 }",
            "null_damping must be a rate >= 0",
        ),
        (
            "{ method: min-norm, null_damping: 1 }",
            "'null_damping' needs method: least-effort",
        ),
        (
            "{ method: least-effort, damping: 0.1 }",
            "least-effort's own damping is 'null_damping'",
        ),
    ] {
        let (code, err) = solve_text(&format!("{BARE_TASK}{cap}redundancy: {red}\n"));
        assert_eq!(code, 2, "{red}: {err}");
        assert!(err.contains("t.yaml") && err.contains(what), "{red}: {err}");
    }
    let (code, err) = solve_text(&format!(
        "{BARE_TASK}{cap}acceleration: paper\nredundancy: {{ method: least-effort }}\n"
    ));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("use acceleration: consistent"), "{err}");
}
