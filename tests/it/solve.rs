//! The solve checked through the library and the command line: consistent accelerations against
//! central differences of the solved velocities, the min-norm properties, tracking of every
//! shipped task, torques against independent inverse dynamics and M qdd + h, units,
//! determinism, closed-loop feedback, and the files `evasolve solve` writes.

use crate::common;

use common::root;

use std::path::{Path as FsPath, PathBuf};

use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::algorithm::mass_matrix::{bias_forces, mass_matrix};
use evasolve::solve::{solve, Solution};
use evasolve::spatial::rotation_log;
use evasolve::task::{self, parse_quantity, Acceleration, Method, Task};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3};

fn shipped(name: &str) -> String {
    let p = root().join("tasks").join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `text` with each top-level `key:` (and its indented block, if any) replaced by `key: value`,
/// or `key: value` appended when absent.
fn with(text: &str, changes: &[(&str, &str)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for (key, value) in changes {
        let new = format!("{key}: {value}");
        let prefix = format!("{key}:");
        match lines.iter().position(|l| l.starts_with(&prefix)) {
            Some(i) => {
                lines[i] = new;
                // A block value goes with its key.
                while lines.get(i + 1).is_some_and(|l| l.starts_with(' ')) {
                    lines.remove(i + 1);
                }
            }
            None => lines.push(new),
        }
    }
    lines.join("\n") + "\n"
}

/// Parses task text whose robot path is relative to `tasks/`.
fn task_of(text: &str, stem: &str) -> Task {
    task::parse(text, &format!("{stem}.yaml"), &root().join("tasks"), stem).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn solved(text: &str, stem: &str) -> (Task, Solution) {
    let t = task_of(text, stem);
    let s = solve(&t).unwrap_or_else(|e| panic!("{e}"));
    (t, s)
}

fn row(a: &[f64], n: usize, k: usize) -> &[f64] {
    &a[k * n..(k + 1) * n]
}

fn max_of(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, &b| a.max(b))
}

/// The initial orientation of the controlled frame, which the rotational rows hold.
fn rot0(task: &Task) -> Matrix3<f64> {
    let mut data = Data::new(&task.model);
    kinematics::positions(&task.model, &mut data, &task.q0);
    kinematics::frame_pose(&task.model, &data, task.frame).rot
}

/// The task rows of the frame Jacobian at `q`, m x n.
fn task_jacobian(task: &Task, data: &mut Data, q: &[f64]) -> DMatrix<f64> {
    let n = task.model.nv();
    let mut jac = Matrix6xX::zeros(n);
    kinematics::positions(&task.model, data, q);
    kinematics::frame_jacobian(&task.model, data, task.frame, &mut jac);
    DMatrix::from_fn(task.rows.len(), n, |a, k| jac[(task.rows[a], k)])
}

/// The controlled rows and the task velocity commanded at sample `k`, computed here from the
/// path and forward kinematics: position rows are the frame Jacobian's linear rows with
/// `v = xi_d + K e_p`; a rotational row r is row r of `J_l^-1(e) E J_w`, with `E = R_d R^T`,
/// `e = log E`, and `v = (J_l^-1(e) w_d + K e)_r` (README: "Rotational rows").
fn commanded(
    task: &Task,
    data: &mut Data,
    sol: &Solution,
    k: usize,
    r0: &Matrix3<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let n = task.model.nv();
    let target = task.path.at(sol.time[k], r0);
    let mut jac = Matrix6xX::zeros(n);
    kinematics::positions(&task.model, data, sol.q_at(k));
    kinematics::frame_jacobian(&task.model, data, task.frame, &mut jac);
    let pose = kinematics::frame_pose(&task.model, data, task.frame);
    let ep = target.pos - pose.pos;
    let rel = target.rot * pose.rot.transpose();
    let er = rotation_log(&rel);
    let jinv = evasolve::spatial::inv_left_jacobian(&er);
    let rows_rot = jinv * rel * jac.fixed_rows::<3>(3);
    let w = jinv * target.omega;
    let xi = [target.vel.x, target.vel.y, target.vel.z, w.x, w.y, w.z];
    let e = [ep.x, ep.y, ep.z, er.x, er.y, er.z];
    let j = DMatrix::from_fn(task.rows.len(), n, |a, c| {
        let r = task.rows[a];
        if r < 3 {
            jac[(r, c)]
        } else {
            rows_rot[(r - 3, c)]
        }
    });
    let v = DVector::from_iterator(task.rows.len(), task.rows.iter().map(|&r| xi[r] + task.feedback * e[r]));
    (j, v)
}

/// How well the accelerations match the solved velocities: per joint, the largest difference
/// between qdd and the central difference of qd over the neighbouring samples, and the bound
/// `dt^2 / 6 * max |qd'''|` that the truncation error of a central difference obeys, with
/// qd''' estimated by second differences of qdd. Stencils that reach over a time in `breaks`
/// (where the path's jerk jumps, so qd''' is unbounded there) are left out.
struct Consistency {
    err: Vec<f64>,
    bound: Vec<f64>,
    /// Largest |qdd| per joint, for scale.
    peak: Vec<f64>,
    /// What rounding leaves in a central difference: the commanded velocity carries the
    /// rounding of positions (about 1e-15 m) times (1 + feedback), amplified by 1 / sigma_min in
    /// qd and by 1 / (2 dt) in the difference.
    floor: f64,
}

impl Consistency {
    fn of(task: &Task, sol: &Solution, breaks: &[f64]) -> Consistency {
        let n = sol.nv;
        let dt = sol.time[1] - sol.time[0];
        let (mut err, mut third, mut peak) = (vec![0.0f64; n], vec![0.0f64; n], vec![0.0f64; n]);
        for k in 1..sol.len() - 1 {
            let (a, b) = (sol.time[k - 1], sol.time[k + 1]);
            if breaks.iter().any(|&t| t > a - 1e-9 && t < b + 1e-9) {
                continue;
            }
            for j in 0..n {
                let cd = (row(&sol.qd, n, k + 1)[j] - row(&sol.qd, n, k - 1)[j]) / (2.0 * dt);
                let qdd = row(&sol.qdd, n, k)[j];
                err[j] = err[j].max((cd - qdd).abs());
                let d3 = (row(&sol.qdd, n, k + 1)[j] - 2.0 * qdd + row(&sol.qdd, n, k - 1)[j]) / (dt * dt);
                third[j] = third[j].max(d3.abs());
                peak[j] = peak[j].max(qdd.abs());
            }
        }
        let bound = third.iter().map(|&x| dt * dt / 6.0 * x).collect();
        let floor = (1.0 + task.feedback) * 1e-15 / (sol.sigma_min * 2.0 * dt);
        Consistency {
            err,
            bound,
            peak,
            floor,
        }
    }

    /// Asserts that every joint's error is within the truncation bound (with a factor 1.5 for
    /// the estimate of qd''') plus the rounding floor.
    fn check(&self, what: &str) {
        for j in 0..self.err.len() {
            assert!(
                self.err[j] <= 1.5 * self.bound[j] + self.floor,
                "{what}: joint {j}: |qdd - central difference of qd| = {:e} above the O(dt^2) bound {:e} + {:e} (peak qdd {:e})",
                self.err[j],
                self.bound[j],
                self.floor,
                self.peak[j]
            );
        }
    }

    fn max_err(&self) -> f64 {
        max_of(&self.err)
    }

    fn max_bound(&self) -> f64 {
        max_of(&self.bound)
    }
}

/// Solves `text` over `duration` at 500 and 1000 samples per second, checks the O(dt^2) bound at
/// both, and that halving dt divides the error by about four: an acceleration off by a fixed
/// amount would not shrink, one off by O(dt) would only halve.
fn check_consistent(text: &str, stem: &str, duration: &str, breaks: &[f64]) -> (Task, Solution) {
    let (tc, sc) = solved(&with(text, &[("duration", duration), ("rate", "500")]), stem);
    let (t, sf) = solved(&with(text, &[("duration", duration), ("rate", "1000")]), stem);
    assert_eq!(t.acceleration, Acceleration::Consistent);
    assert_eq!((tc.substeps, t.substeps), (1, 1));
    let (cc, cf) = (Consistency::of(&tc, &sc, breaks), Consistency::of(&t, &sf, breaks));
    cc.check(&format!("{stem} at 500/s"));
    cf.check(&format!("{stem} at 1000/s"));
    let ratio = cc.max_err() / cf.max_err();
    eprintln!(
        "{stem}: max |qdd - CD(qd)| {:.3e} at 500/s (bound {:.3e}), {:.3e} at 1000/s (bound {:.3e}), ratio {ratio:.3}; rounding floor {:.1e}; peak qdd {:.3e}",
        cc.max_err(),
        cc.max_bound(),
        cf.max_err(),
        cf.max_bound(),
        cf.floor,
        max_of(&cf.peak),
    );
    assert!(
        (3.6..4.4).contains(&ratio),
        "{stem}: halving dt divided the error by {ratio}, not about 4"
    );
    (t, sf)
}

#[test]
fn consistent_acceleration_is_the_derivative_of_qd_on_the_paper_circle() {
    check_consistent(&shipped("spartan_circle.yaml"), "spartan_circle", "2", &[]);
}

#[test]
fn consistent_acceleration_with_posture_and_joint_limit_goals() {
    let text = with(
        &shipped("spartan_circle.yaml"),
        &[("redundancy", "{ method: min-norm, posture: 0.5, joint_limits: 0.3 }")],
    );
    let (t, sol) = check_consistent(&text, "spartan_null_space", "2", &[]);
    assert_eq!((t.posture_gain, t.limit_gain), (0.5, 0.3));
    // The goals act: the elbow starts on its upper limit (130 deg, middle 65 deg) and the
    // joint-limit goal pulls it toward the middle at about 0.3 * 65 deg/s in the null space.
    let elbow = t.model.dof("elbow").unwrap();
    let qd0 = row(&sol.qd, sol.nv, 0)[elbow];
    assert!(qd0 < -0.1, "elbow velocity {qd0}");
    assert!(row(&sol.q, sol.nv, sol.len() - 1)[elbow] < t.q0[elbow] - 0.1);
}

#[test]
fn consistent_acceleration_with_active_damping() {
    let text = with(
        &shipped("spartan_circle.yaml"),
        &[("redundancy", "{ method: damped, damping: 0.1, threshold: 1.0 }")],
    );
    let (t, sol) = check_consistent(&text, "spartan_damped", "2", &[]);
    assert_eq!(
        t.method,
        Method::Damped {
            max: 0.1,
            threshold: 1.0
        }
    );
    // The smallest singular value, found here by SVD, stays below the threshold: the damping
    // acts at every sample. Its least value over the run is the one the solve reports.
    let mut data = Data::new(&t.model);
    let (mut smallest, mut largest) = (f64::INFINITY, 0.0f64);
    for k in 0..sol.len() {
        let s = task_jacobian(&t, &mut data, sol.q_at(k)).singular_values();
        assert!(
            s.min() < 0.9,
            "t = {}: smallest singular value {}",
            sol.time[k],
            s.min()
        );
        smallest = smallest.min(s.min());
        largest = largest.max(s.min());
    }
    eprintln!("damped: smallest singular value between {smallest:.4} and {largest:.4}");
    assert!(
        (smallest - sol.sigma_min).abs() < 1e-12,
        "{smallest} against {}",
        sol.sigma_min
    );
    // lambda^2 = max^2 (1 - (sigma / threshold)^2), largest where sigma is smallest.
    let expected = 0.01 * (1.0 - smallest * smallest);
    assert!(
        (sol.max_damping - expected).abs() < 1e-12,
        "max damping {} against {expected}",
        sol.max_damping
    );
    assert!(expected > 0.005, "{expected}");
}

#[test]
fn consistent_acceleration_with_weights() {
    let text = with(
        &shipped("spartan_circle.yaml"),
        &[(
            "redundancy",
            "{ method: weighted, weights: { ankle: 8, knee: 4, hip: 2, wrist: 0.5 } }",
        )],
    );
    let (t, sol) = check_consistent(&text, "spartan_weighted", "2", &[]);
    assert_eq!(t.weights, vec![8.0, 4.0, 2.0, 1.0, 1.0, 0.5]);
    // W qd lies in the row space of J (qd = W^-1 J^T y): the weighted minimum.
    let n = t.model.nv();
    let mut data = Data::new(&t.model);
    let w = DMatrix::from_diagonal(&DVector::from_column_slice(&t.weights));
    let mut off = 0.0f64;
    for k in (0..sol.len()).step_by(50) {
        let j = task_jacobian(&t, &mut data, sol.q_at(k));
        let jp = j.clone().pseudo_inverse(1e-12).unwrap();
        let null = DMatrix::identity(n, n) - &jp * &j;
        off = off.max((&null * (&w * DVector::from_column_slice(row(&sol.qd, n, k)))).amax());
    }
    assert!(off < 1e-12, "W qd leaves the row space by {off:e}");
}

const ARM7_TURN: &str = "robot: ../robots/arm7.urdf
end_effector: tool
duration: 1
rate: 200
initial: { shoulder_yaw: 20 deg, shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.12, wrist_roll: 30 deg, wrist_pitch: -50 deg, tool_roll: 10 deg }
path: { kind: line, by: [0.08, -0.05, 0.06], orientation: [0.3, -0.2, 0.4] }
task_space: [x, y, z, rx, ry, rz]
";

#[test]
fn consistent_acceleration_with_rotation_rows_on_the_spatial_arm() {
    let (t, sol) = check_consistent(ARM7_TURN, "arm7_turn", "1", &[]);
    assert_eq!(t.rows, vec![0, 1, 2, 3, 4, 5]);
    let worst = max_of(&sol.orientation_error);
    assert!(worst < 1e-8, "orientation error {worst}");
    // The tool did turn by the commanded rotation.
    let mut data = Data::new(&t.model);
    kinematics::positions(&t.model, &mut data, sol.q_at(sol.len() - 1));
    let r1 = kinematics::frame_pose(&t.model, &data, t.frame).rot;
    let target = evasolve::spatial::rpy_matrix([0.3, -0.2, 0.4]);
    let off = rotation_log(&(target * r1.transpose())).norm();
    let turned = rotation_log(&(r1 * rot0(&t).transpose())).norm();
    assert!(
        off < 1e-8 && turned > 0.3,
        "turned {turned} rad, {off:e} rad from the target"
    );
}

#[test]
fn consistent_acceleration_on_the_weighted_arm_task() {
    // Waypoints: the spline's jerk jumps at the knot at 2 s.
    let (t, _) = check_consistent(
        &shipped("arm7_orientation_held.yaml"),
        "arm7_orientation_held",
        "3",
        &[2.0],
    );
    assert_eq!(t.method, Method::Weighted);
    assert!(t.limit_gain > 0.0);
}

#[test]
fn consistent_acceleration_on_a_tree() {
    let text = with(&shipped("twin_arm_reach.yaml"), &[("task_space", "[x, y, z, rz]")]);
    let (t, sol) = check_consistent(&text, "twin_arm_rz", "2", &[]);
    // The shared waist helps the right hand.
    let waist = t.model.dof("waist").unwrap();
    assert!(row(&sol.q, sol.nv, sol.len() - 1)[waist].abs() > 1e-2);
}

#[test]
fn spline_tasks_start_and_end_with_the_spline_acceleration() {
    // The sample at t = 0 and at the last knot must carry the spline's one-sided acceleration,
    // not the zero of the hold outside the knots: qdd there equals the one-sided second-order
    // difference of qd, whose truncation error is dt^2 / 3 * |qd'''|.
    let text = "robot: ../robots/arm7.urdf
end_effector: tool
duration: 1
rate: 1000
initial: { shoulder_yaw: 20 deg, shoulder_pitch: 30 deg, elbow: -60 deg, forearm_slide: 0.12, wrist_roll: 30 deg, wrist_pitch: -50 deg, tool_roll: 10 deg }
path:
  kind: waypoints
  points:
    - { time: 0.5, by: [0.04, 0.02, 0.0] }
    - { time: 1, by: [0.06, -0.02, 0.02] }
task_space: [x, y, z]
";
    let (t, s) = solved(text, "arm7_spline");
    let n = s.nv;
    let dt = 1e-3;
    let c = Consistency::of(&t, &s, &[0.5]);
    c.check("arm7_spline");
    let last = s.len() - 1;
    let qd = |k: usize, j: usize| row(&s.qd, n, k)[j];
    for j in 0..n {
        let forward = (-3.0 * qd(0, j) + 4.0 * qd(1, j) - qd(2, j)) / (2.0 * dt);
        let backward = (3.0 * qd(last, j) - 4.0 * qd(last - 1, j) + qd(last - 2, j)) / (2.0 * dt);
        let bound = 2.0 * 1.5 * c.bound[j] + 3.0 * c.floor;
        let (a0, a1) = (row(&s.qdd, n, 0)[j], row(&s.qdd, n, last)[j]);
        assert!(
            (a0 - forward).abs() <= bound,
            "joint {j} at t = 0: qdd {a0:e}, one-sided difference of qd {forward:e}"
        );
        assert!(
            (a1 - backward).abs() <= bound,
            "joint {j} at t = 1: qdd {a1:e}, one-sided difference of qd {backward:e}"
        );
    }
    assert!(max_of(&c.peak) > 0.1, "peak qdd {}", max_of(&c.peak));
}

#[test]
fn paper_acceleration_drops_a_null_space_term() {
    let base = with(&shipped("spartan_circle.yaml"), &[("duration", "2"), ("rate", "1000")]);
    let (tc, consistent) = solved(&base, "spartan_circle");
    let (tp, paper) = solved(&with(&base, &[("acceleration", "paper")]), "spartan_circle_paper");
    assert_eq!(tp.acceleration, Acceleration::Paper);
    // The acceleration mode does not change the motion.
    assert_eq!(consistent.q, paper.q);
    assert_eq!(consistent.qd, paper.qd);
    let n = tc.model.nv();
    let r0 = rot0(&tc);
    let mut data = Data::new(&tc.model);
    let mut jdot = Matrix6xX::zeros(n);
    let (mut diff, mut peak, mut row_space, mut task_acc, mut formula) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..paper.len() {
        let q = paper.q_at(k);
        let qd = DVector::from_column_slice(row(&paper.qd, n, k));
        let qc = DVector::from_column_slice(row(&consistent.qdd, n, k));
        let qp = DVector::from_column_slice(row(&paper.qdd, n, k));
        let j = task_jacobian(&tc, &mut data, q);
        let jp = j.clone().pseudo_inverse(1e-12).unwrap();
        let null = DMatrix::identity(n, n) - &jp * &j;
        diff = diff.max((&qc - &qp).amax());
        peak = peak.max(qc.amax());
        // The paper's qdd has no null-space part ...
        row_space = row_space.max((&null * &qp).amax());
        // ... and gives the same task acceleration as the consistent one: they differ only in
        // the null space.
        task_acc = task_acc.max((&j * (&qc - &qp)).amax());
        // It is J+ (xi' + K e' - J' qd), computed here from the path and the kinematics.
        let target = tc.path.at(paper.time[k], &r0);
        kinematics::velocities(&tc.model, &mut data, q, qd.as_slice());
        kinematics::frame_jacobian_dot(&tc.model, &data, tc.frame, &mut jdot);
        let (v, _) = kinematics::frame_velocity(&tc.model, &data, tc.frame);
        let jdqd = &jdot * &qd;
        let rhs = DVector::from_iterator(
            tc.rows.len(),
            tc.rows
                .iter()
                .map(|&r| target.acc[r] + tc.feedback * (target.vel[r] - v[r]) - jdqd[r]),
        );
        formula = formula.max((&jp * rhs - &qp).amax());
    }
    eprintln!(
        "paper vs consistent: max |qdd_c - qdd_p| {diff:.3e} (peak qdd {peak:.3e}); |(I - J+J) qdd_p| {row_space:.1e}; |J (qdd_c - qdd_p)| {task_acc:.1e}; |J+(...) - qdd_p| {formula:.1e}"
    );
    assert!(
        diff > 0.05 * peak,
        "paper and consistent qdd differ by only {diff:e} (peak {peak:e})"
    );
    assert!(
        row_space < 1e-12 * peak,
        "paper qdd has a null-space part {row_space:e}"
    );
    assert!(task_acc < 1e-12 * peak, "task accelerations differ by {task_acc:e}");
    assert!(formula < 1e-12 * peak, "paper qdd is not J+(...): {formula:e}");
    // The consistent qdd matches the differences of qd; the paper's misses them by far more
    // than the O(dt^2) bound.
    let (cc, cp) = (
        Consistency::of(&tc, &consistent, &[]),
        Consistency::of(&tp, &paper, &[]),
    );
    cc.check("consistent");
    let bound = cc.max_bound() + cc.floor;
    eprintln!(
        "paper: max |qdd - CD(qd)| {:.3e} against the bound {bound:.3e}",
        cp.max_err()
    );
    assert!(
        cp.max_err() > 1e4 * bound,
        "paper error {:e}, bound {bound:e}",
        cp.max_err()
    );
}

/// The min-norm properties at every sample: `qd` in the row space of J and `J qd = xi + K e`.
fn check_min_norm(task: &Task, sol: &Solution, what: &str) {
    let n = task.model.nv();
    let r0 = rot0(task);
    let mut data = Data::new(&task.model);
    let (mut off_row, mut residual, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..sol.len() {
        let qd = DVector::from_column_slice(row(&sol.qd, n, k));
        let (j, v) = commanded(task, &mut data, sol, k, &r0);
        let jp = j.clone().pseudo_inverse(1e-12).unwrap();
        let null = DMatrix::identity(n, n) - &jp * &j;
        off_row = off_row.max((&null * &qd).amax());
        residual = residual.max((&j * &qd - v).amax());
        peak = peak.max(qd.amax());
    }
    eprintln!("{what}: |(I - J+J) qd| {off_row:.1e}, |J qd - (xi + K e)| {residual:.1e}, peak qd {peak:.3e}");
    assert!(peak > 1e-2, "{what}: nothing moved");
    assert!(
        off_row < 1e-12 * (1.0 + peak),
        "{what}: qd leaves the row space of J by {off_row:e}"
    );
    assert!(
        residual < 1e-9,
        "{what}: J qd misses the commanded velocity by {residual:e}"
    );
}

#[test]
fn min_norm_velocity_lies_in_the_row_space_and_realises_the_task() {
    let (t, s) = solved(&shipped("spartan_circle.yaml"), "spartan_circle");
    assert_eq!(
        (t.method.clone(), t.posture_gain, t.limit_gain),
        (Method::MinNorm, 0.0, 0.0)
    );
    check_min_norm(&t, &s, "spartan_circle");
    let text = with(
        &shipped("twin_arm_reach.yaml"),
        &[("redundancy", "{ method: min-norm }"), ("task_space", "[x, y, z, rz]")],
    );
    let (t, s) = solved(&text, "twin_arm");
    check_min_norm(&t, &s, "twin_arm");
    // Joints that cannot move the right hand (left arm, neck) stay exactly still.
    for name in [
        "left_shoulder_pitch",
        "left_shoulder_roll",
        "left_elbow",
        "left_wrist",
        "neck",
    ] {
        let j = t.model.dof(name).unwrap();
        let most = (0..s.len())
            .map(|k| row(&s.qd, s.nv, k)[j].abs())
            .fold(0.0f64, f64::max);
        assert!(most == 0.0, "{name} moved at {most} rad/s");
    }
    let (t, s) = solved(&with(ARM7_TURN, &[("duration", "2")]), "arm7_turn");
    check_min_norm(&t, &s, "arm7_turn");
}

#[test]
fn every_shipped_task_tracks_its_path() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "only {} task files", files.len());
    for f in &files {
        let t = task::load(f).unwrap_or_else(|e| panic!("{e}"));
        let s = solve(&t).unwrap_or_else(|e| panic!("{e}"));
        let r0 = rot0(&t);
        let mut data = Data::new(&t.model);
        let (mut pos, mut rot) = (0.0f64, 0.0f64);
        assert_eq!(s.len(), (t.duration * t.rate).round() as usize + 1);
        for k in 0..s.len() {
            let target = t.path.at(s.time[k], &r0);
            kinematics::positions(&t.model, &mut data, s.q_at(k));
            let pose = kinematics::frame_pose(&t.model, &data, t.frame);
            assert!((pose.pos - s.ee[k]).norm() < 1e-12, "{}: reported ee", f.display());
            assert!(
                (target.pos - s.target[k]).norm() < 1e-12,
                "{}: reported target",
                f.display()
            );
            let ep = target.pos - pose.pos;
            let er = rotation_log(&(target.rot * pose.rot.transpose()));
            for &r in &t.rows {
                if r < 3 {
                    pos = pos.max(ep[r].abs());
                } else {
                    rot = rot.max(er[r - 3].abs());
                }
            }
        }
        eprintln!(
            "{}: path error {pos:.2e} m, orientation error {rot:.2e} rad",
            f.display()
        );
        assert!(pos < 1e-8, "{}: path error {pos:e} m", f.display());
        assert!(rot < 1e-8, "{}: orientation error {rot:e} rad", f.display());
    }
}

#[test]
fn the_circle_returns_to_its_start_after_one_period() {
    let (t, s) = solved(&shipped("spartan_circle.yaml"), "spartan_circle");
    assert_eq!(s.len(), 2001);
    let mut data = Data::new(&t.model);
    let mut ee = |k: usize| {
        kinematics::positions(&t.model, &mut data, s.q_at(k));
        kinematics::frame_pose(&t.model, &data, t.frame).pos
    };
    let start = ee(0);
    // Table 1 posture: hand_com at (0.629, 1.232) m.
    assert!((start - Vector3::new(0.629, 1.232, 0.0)).norm() < 1e-3, "start {start}");
    // Counter-clockwise with the centre 0.075 m ahead: a quarter period in the hand is below
    // the centre, half a period in it is 0.15 m ahead of the start, after one it is back.
    let quarter = ee(500) - start;
    let half = ee(1000) - start;
    let back = ee(2000) - start;
    eprintln!("circle: quarter {quarter:?}, half {half:?}, back {:.2e}", back.norm());
    assert!(
        (quarter - Vector3::new(0.075, -0.075, 0.0)).norm() < 1e-8,
        "quarter period {quarter}"
    );
    assert!(
        (half - Vector3::new(0.15, 0.0, 0.0)).norm() < 1e-8,
        "half period {half}"
    );
    assert!(
        back.norm() < 1e-8,
        "after one period the hand is {:e} m from its start",
        back.norm()
    );
}

#[test]
fn torques_are_the_inverse_dynamics_of_the_sample() {
    for name in [
        "spartan_circle.yaml",
        "twin_arm_reach.yaml",
        "arm7_orientation_held.yaml",
        "payload_transfer.yaml",
    ] {
        let t = task::load(&root().join("tasks").join(name)).unwrap_or_else(|e| panic!("{e}"));
        let s = solve(&t).unwrap_or_else(|e| panic!("{e}"));
        let n = t.model.nv();
        let mut data = Data::new(&t.model);
        let (mut tau, mut h) = (vec![0.0; n], vec![0.0; n]);
        let (mut id_err, mut mh_err, mut peak) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..s.len() {
            let (q, qd, qdd) = (s.q_at(k), row(&s.qd, n, k), row(&s.qdd, n, k));
            let got = row(&s.tau, n, k);
            inverse_dynamics(&t.model, &mut data, q, qd, qdd, &t.loads, &mut tau);
            // Independently: M(q) qdd + h(q, qd).
            bias_forces(&t.model, &mut data, q, qd, &t.loads, &mut h);
            mass_matrix(&t.model, &mut data, q);
            let mqdd = &data.mass * DVector::from_column_slice(qdd);
            for j in 0..n {
                id_err = id_err.max((got[j] - tau[j]).abs());
                mh_err = mh_err.max((got[j] - mqdd[j] - h[j]).abs());
                peak = peak.max(got[j].abs());
            }
        }
        eprintln!("{name}: |tau - ID| {id_err:.1e}, |tau - (M qdd + h)| {mh_err:.1e}, peak tau {peak:.3e}");
        assert!(peak > 0.1, "{name}: peak torque {peak}");
        assert!(
            id_err <= 1e-12 * peak,
            "{name}: tau differs from inverse dynamics by {id_err:e}"
        );
        assert!(
            mh_err <= 1e-10 * peak,
            "{name}: tau differs from M qdd + h by {mh_err:e}"
        );
    }
}

#[test]
fn gravity_adds_the_static_gravity_torques() {
    let micro = task::load(&root().join("tasks/spartan_circle.yaml")).unwrap();
    let ground = task::load(&root().join("tasks/spartan_circle_ground.yaml")).unwrap();
    assert_eq!(ground.loads.gravity, Vector3::new(0.0, -9.81, 0.0));
    assert_eq!(micro.loads.gravity, Vector3::zeros());
    let (sm, sg) = (solve(&micro).unwrap(), solve(&ground).unwrap());
    // Gravity does not enter the kinematics.
    assert_eq!(sm.q, sg.q);
    assert_eq!(sm.qd, sg.qd);
    assert_eq!(sm.qdd, sg.qdd);
    let n = micro.model.nv();
    let mut data = Data::new(&micro.model);
    let zero = vec![0.0; n];
    let mut g = vec![0.0; n];
    let loads = Loads::gravity(Vector3::new(0.0, -9.81, 0.0));
    let (mut err, mut peak_g, mut peak_m) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..sm.len() {
        inverse_dynamics(&micro.model, &mut data, sm.q_at(k), &zero, &zero, &loads, &mut g);
        for ((tg, tm), gj) in row(&sg.tau, n, k).iter().zip(row(&sm.tau, n, k)).zip(&g) {
            err = err.max((tg - tm - gj).abs());
            peak_g = peak_g.max(gj.abs());
            peak_m = peak_m.max(tm.abs());
        }
    }
    eprintln!(
        "gravity: |tau_g - tau_0 - G(q)| {err:.1e}; peak G {peak_g:.1} N m, peak microgravity tau {peak_m:.2} N m"
    );
    // About 1300 kg about a metre from the ankle: thousands of N m, against tens in
    // microgravity.
    assert!(
        peak_g > 5000.0 && peak_m > 1.0 && peak_m < 50.0,
        "G {peak_g}, microgravity {peak_m}"
    );
    assert!(
        err < 1e-12 * peak_g,
        "ground - microgravity torques differ from G(q) by {err:e}"
    );
}

#[test]
fn units_in_task_files() {
    let base = shipped("spartan_circle.yaml");
    let deg = task_of(&with(&base, &[("initial", "{ elbow: 130 deg }")]), "a");
    let rad = task_of(&with(&base, &[("initial", "{ elbow: 2.2689280275926285 }")]), "b");
    let elbow = deg.model.dof("elbow").unwrap();
    assert_eq!(deg.q0[elbow], 2.2689280275926285);
    assert_eq!(deg.q0, rad.q0);
    assert_eq!(deg.q0.iter().filter(|&&x| x != 0.0).count(), 1);
    let pi = std::f64::consts::PI;
    for (text, value) in [
        ("30deg", pi / 6.0),
        ("30 deg", pi / 6.0),
        (" -45 deg ", -pi / 4.0),
        ("0.5 rad", 0.5),
        ("0.5", 0.5),
        ("12 mm", 0.012),
        ("7.5 cm", 0.075),
        ("1.2 m", 1.2),
        ("1e-3 m", 1e-3),
        ("2.5E2mm", 0.25),
    ] {
        let got = parse_quantity(text).unwrap_or_else(|e| panic!("{text}: {e}")).0;
        assert!((got - value).abs() <= 1e-15 * value.abs(), "{text}: {got} not {value}");
    }
    for text in [
        "abc deg",
        "5 parsecs",
        "",
        "deg",
        "30 degrees",
        "1e400",
        "nan rad",
        "inf",
        "3 4 mm",
    ] {
        assert!(
            parse_quantity(text).is_err(),
            "'{text}' parsed as {:?}",
            parse_quantity(text)
        );
    }
    let e = parse_quantity("5 parsecs").unwrap_err();
    assert!(e.contains("unknown unit 'parsecs'"), "{e}");
    let e = parse_quantity("abc deg").unwrap_err();
    assert!(e.contains("'abc deg' is not a number"), "{e}");
    // Units in the file: a radius in millimetres gives the same path as one in metres.
    let mm = task_of(
        &with(&base, &[("path", "{ kind: circle, radius: 75 mm, period: 20 }")]),
        "c",
    );
    let m = task_of(
        &with(&base, &[("path", "{ kind: circle, radius: 0.075, period: 20 }")]),
        "d",
    );
    assert_eq!(mm.path, m.path);
    // Errors in the file name the file, the line, the key and the value.
    for bad in ["abc deg", "5 parsecs"] {
        let text = with(&base, &[("initial", &format!("{{ elbow: {bad} }}"))]);
        let e = task::parse(&text, "units.yaml", &root().join("tasks"), "units")
            .unwrap_err()
            .to_string();
        let line = text.lines().position(|l| l.starts_with("initial:")).unwrap() + 1;
        assert!(
            e.starts_with(&format!("units.yaml: line {line}")) && e.contains("initial.elbow") && e.contains(bad),
            "{e}"
        );
    }
}

#[test]
fn units_of_the_wrong_kind_are_refused() {
    let base = shipped("spartan_circle.yaml");
    for (key, value, what) in [
        (
            "path",
            "{ kind: circle, radius: 30 deg, period: 20 }",
            "'radius' is given with an angle",
        ),
        ("initial", "{ elbow: 12 mm }", "'elbow' is given with a length"),
        // A time takes s, ms or min; a length is refused.
        (
            "duration",
            "20 mm",
            "'duration' is given with a length; it takes a time (s, ms, min)",
        ),
        // A gain takes no unit at all.
        (
            "feedback",
            "10 Hz",
            "'feedback' is given with a unit; it takes a plain number",
        ),
    ] {
        let text = with(&base, &[(key, value)]);
        let e = task::parse(&text, "units.yaml", &root().join("tasks"), "units")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("units.yaml: line ") && e.contains(what), "{e}");
    }
}

#[test]
fn degree_sign_is_a_unit() {
    for text in ["30°", "30 °"] {
        let got = parse_quantity(text).unwrap_or_else(|e| panic!("{text}: {e}")).0;
        assert!((got - std::f64::consts::PI / 6.0).abs() < 1e-15, "{text}: {got}");
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn solving_twice_gives_identical_results() {
    let damped = with(
        &shipped("spartan_circle.yaml"),
        &[(
            "redundancy",
            "{ method: damped, damping: 0.1, threshold: 1.0, posture: 0.2 }",
        )],
    );
    for (text, stem) in [
        (damped, "damped"),
        (shipped("arm7_orientation_held.yaml"), "arm7"),
        (shipped("twin_arm_reach.yaml"), "twin"),
    ] {
        let t = task_of(&text, stem);
        let (a, b) = (solve(&t).unwrap(), solve(&t).unwrap());
        // A second parse of the same text too.
        let c = solve(&task_of(&text, stem)).unwrap();
        for other in [&b, &c] {
            assert_eq!(bits(&a.time), bits(&other.time));
            assert_eq!(bits(&a.q), bits(&other.q), "{stem}: q");
            assert_eq!(bits(&a.qd), bits(&other.qd), "{stem}: qd");
            assert_eq!(bits(&a.qdd), bits(&other.qdd), "{stem}: qdd");
            assert_eq!(bits(&a.tau), bits(&other.tau), "{stem}: tau");
            let ee = |s: &Solution| {
                s.ee.iter()
                    .flat_map(|p| [p.x, p.y, p.z])
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            };
            assert_eq!(ee(&a), ee(other), "{stem}: ee");
            assert_eq!(bits(&a.position_error), bits(&other.position_error));
            assert_eq!(bits(&a.orientation_error), bits(&other.orientation_error));
            assert_eq!(a.sigma_min.to_bits(), other.sigma_min.to_bits());
            assert_eq!(a.max_damping.to_bits(), other.max_damping.to_bits());
        }
        // And the files written from them.
        let joints = evasolve::report::summarise(&t, &a);
        let json =
            |s: &Solution| evasolve::report::summary_json(&t, s, &evasolve::report::summarise(&t, s)).to_string();
        assert_eq!(json(&a), json(&c), "{stem}: summary");
        assert_eq!(
            evasolve::report::trajectory_csv(&t, &a),
            evasolve::report::trajectory_csv(&t, &c),
            "{stem}: trajectory"
        );
        assert_eq!(joints.len(), t.model.nv());
    }
}

#[test]
fn feedback_corrects_the_drift_of_damped_least_squares() {
    // Damped least squares does not realise the task velocity exactly (J qd = J J^T (J J^T +
    // lambda^2)^-1 v), so open loop the hand drifts off the circle; the default feedback gain
    // pulls it back.
    let base = with(
        &shipped("spartan_circle.yaml"),
        &[
            ("redundancy", "{ method: damped, damping: 0.1, threshold: 1.0 }"),
            ("max_path_error", "0.05"),
        ],
    );
    let (tc, closed) = solved(&base, "closed");
    let (to, open) = solved(&with(&base, &[("feedback", "0")]), "open");
    assert_eq!((tc.feedback, to.feedback), (10.0, 0.0));
    let (ec, eo) = (max_of(&closed.position_error), max_of(&open.position_error));
    eprintln!(
        "damped: max path error closed loop {ec:.3e} m, open loop {eo:.3e} m, ratio {:.1}",
        eo / ec
    );
    // Closed loop the error settles near lambda^2 / sigma^2 * |v| / K: about 0.03 * 0.024 / 10.
    assert!(ec > 1e-6 && ec < 3e-4, "closed loop {ec:e} m");
    assert!(eo > 20.0 * ec, "open loop {eo:e} m against closed loop {ec:e} m");
    // Both are reported, each with its gain.
    for (t, s, e) in [(&tc, &closed, ec), (&to, &open, eo)] {
        let joints = evasolve::report::summarise(t, s);
        let json = evasolve::report::summary_json(t, s, &joints);
        assert_eq!(json["max_path_error"].as_f64(), Some(e));
        assert_eq!(json["feedback"].as_f64(), Some(t.feedback));
        let table = evasolve::report::table(t, s, &joints);
        assert!(table.contains(&format!("largest path error {e:.3e} m")), "{table}");
    }
}

#[test]
fn feedback_on_an_exact_min_norm_circle() {
    // With min-norm the velocity realises the task exactly and the integrator on 10 ms steps drifts by
    // almost nothing open loop; closed loop the error stays far below the 1e-8 m tracking bound.
    let base = shipped("spartan_circle.yaml");
    let (tc, closed) = solved(&base, "closed");
    let (_, open) = solved(&with(&base, &[("feedback", "0")]), "open");
    assert_eq!((tc.substeps, closed.most_substeps), (1, 1));
    let (ec, eo) = (max_of(&closed.position_error), max_of(&open.position_error));
    eprintln!("min-norm: max path error closed loop {ec:.3e} m, open loop {eo:.3e} m");
    assert!(ec < 1e-10 && eo < 1e-12, "closed {ec:e} m, open {eo:e} m");
}

/// The integrator is of order four: open loop (no feedback to hide its error), the joint angles
/// at the samples converge to a fine reference 16 times faster per halving of the step, on the
/// paper's circle (min-norm) and on the damped, weighted-goal payload transfer.
#[test]
fn joint_angles_converge_at_fourth_order_in_the_step() {
    for (name, rate) in [("spartan_circle.yaml", "1"), ("payload_transfer.yaml", "2")] {
        let base = with(&shipped(name), &[("feedback", "0"), ("rate", rate)]);
        let at = |substeps: usize| {
            let text = with(&base, &[("substeps", &substeps.to_string())]);
            solved(&text, "order").1
        };
        let reference = at(512);
        let errors: Vec<f64> = [2, 4, 8, 16]
            .iter()
            .map(|&s| {
                let sol = at(s);
                sol.q
                    .iter()
                    .zip(&reference.q)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let ratios: Vec<f64> = errors.windows(2).map(|w| w[0] / w[1]).collect();
        eprintln!("{name}: errors {errors:?}, ratios {ratios:?}");
        for r in &ratios[1..] {
            assert!((12.0..20.0).contains(r), "{name}: errors {errors:?}, ratios {ratios:?}");
        }
    }
}

fn run(args: &[&str]) -> std::process::Output {
    common::evasolve().args(args).output().expect("runs evasolve")
}

fn read_csv(path: &FsPath) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().unwrap_or_else(|_| panic!("cell '{c}'")))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Equal to the last bit or so (JSON numbers may not round-trip the final bit).
fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() <= 2.0 * f64::EPSILON * b.abs())
}

/// Index of the first smallest and first largest value.
fn extremes(v: &[f64]) -> (usize, usize) {
    let (mut lo, mut hi) = (0, 0);
    for k in 1..v.len() {
        if v[k] < v[lo] {
            lo = k;
        }
        if v[k] > v[hi] {
            hi = k;
        }
    }
    (lo, hi)
}

#[test]
fn cli_writes_the_trajectory_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = run(&["solve", "tasks/spartan_circle.yaml", "-o", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(0), "{stdout}{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // The two result files, and no temporary file left behind (other outputs may sit beside).
    for want in ["summary.json", "trajectory.csv"] {
        assert!(names.iter().any(|n| n == want), "{want} missing from {names:?}");
    }
    assert!(!names.iter().any(|n| n.starts_with('.')), "{names:?}");

    let t = task::load(&root().join("tasks/spartan_circle.yaml")).unwrap();
    let s = solve(&t).unwrap();
    let joints = ["ankle", "knee", "hip", "shoulder", "elbow", "wrist"];
    let (header, rows) = read_csv(&out.join("trajectory.csv"));
    let mut expected = vec!["time".to_string()];
    for p in ["q", "qd", "qdd", "tau"] {
        expected.extend(joints.iter().map(|j| format!("{p}.{j}")));
    }
    expected.extend(["ee.x", "ee.y", "ee.z", "path_error", "orientation_error"].map(String::from));
    for p in ["suit", "effort"] {
        expected.extend(joints.iter().map(|j| format!("{p}.{j}")));
    }
    expected.extend(["fx", "fy", "fz", "mx", "my", "mz"].map(|c| format!("base.{c}")));
    assert_eq!(header, expected);
    assert_eq!(rows.len(), 2001);
    // The file holds the library's numbers exactly (shortest round-trip formatting).
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), expected.len(), "row {k}");
        assert_eq!(r[0], s.time[k]);
        assert!((r[0] - k as f64 * 0.01).abs() < 1e-12);
        for j in 0..6 {
            assert_eq!(r[1 + j], row(&s.q, 6, k)[j]);
            assert_eq!(r[7 + j], row(&s.qd, 6, k)[j]);
            assert_eq!(r[13 + j], row(&s.qdd, 6, k)[j]);
            assert_eq!(r[19 + j], row(&s.tau, 6, k)[j]);
        }
        assert_eq!([r[25], r[26], r[27]], [s.ee[k].x, s.ee[k].y, s.ee[k].z]);
        assert_eq!(r[28], s.position_error[k]);
        assert!(r[28] < 1e-8 && r[29] == 0.0, "row {k}");
    }
    assert_eq!(rows[2000][0], 20.0);

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["samples"], 2001);
    assert_eq!(summary["method"], "min-norm");
    assert_eq!(summary["acceleration"], "consistent");
    assert_eq!(summary["end_effector"], "hand_com");
    assert_eq!(summary["task_space"], serde_json::json!(["x", "y"]));
    let list = summary["joints"].as_array().unwrap();
    assert_eq!(list.len(), 6);
    for (j, (js, name)) in list.iter().zip(joints).enumerate() {
        assert_eq!(js["name"], name);
        // Extremes and their times, found here from the CSV.
        let col: Vec<f64> = rows.iter().map(|r| r[1 + j]).collect();
        let (kmin, kmax) = extremes(&col);
        assert!(close(js["q"]["min"].as_f64(), col[kmin]), "{name}: {}", js["q"]);
        assert!(close(js["q"]["max"].as_f64(), col[kmax]), "{name}: {}", js["q"]);
        assert!(
            close(js["q"]["min_time"].as_f64(), rows[kmin][0]),
            "{name}: {}",
            js["q"]
        );
        assert!(
            close(js["q"]["max_time"].as_f64(), rows[kmax][0]),
            "{name}: {}",
            js["q"]
        );
        let tau: Vec<f64> = rows.iter().map(|r| r[19 + j]).collect();
        let (tmin, tmax) = extremes(&tau);
        assert!(close(js["tau"]["min"].as_f64(), tau[tmin]), "{name}: {}", js["tau"]);
        assert!(
            close(js["tau"]["max_time"].as_f64(), rows[tmax][0]),
            "{name}: {}",
            js["tau"]
        );
        let d = &t.model.dofs[j];
        let upper = js["margins"]["upper"].as_f64().unwrap();
        let lower = js["margins"]["lower"].as_f64().unwrap();
        assert!((upper - (d.upper - col[kmax])).abs() < 1e-15, "{name}");
        assert!((lower - (col[kmin] - d.lower)).abs() < 1e-15, "{name}");
        // The effort margin: the smallest distance to the crew file's capacity on either side
        // (no suit: the efforts are the torques).
        let cap = &js["capacity"];
        let (lo, hi) = (cap["lower"].as_f64().unwrap(), cap["upper"].as_f64().unwrap());
        let deepest = tau.iter().fold(f64::INFINITY, |a, &x| a.min((hi - x).min(x - lo)));
        assert!(
            (js["margins"]["effort"].as_f64().unwrap() - deepest).abs() < 1e-12,
            "{name}"
        );
        let violations = js["violations"].as_array().unwrap();
        match name {
            // It starts on its 130 deg upper limit and goes past it.
            "elbow" => {
                assert!((t.q0[j] - d.upper).abs() < 1e-9, "elbow starts at {}", t.q0[j]);
                assert!(upper < -1e-3, "elbow margin {upper}");
                assert_eq!(violations.len(), 1, "{violations:?}");
                let v = &violations[0];
                let message = v["message"].as_str().unwrap();
                assert!(message.starts_with("above its upper limit 130.00 deg by"), "{message}");
                assert!(
                    message.contains(&format!("{:.3} deg at worst", -upper.to_degrees())),
                    "{message}"
                );
                assert!(
                    message.contains(&format!("at t = {:.3} s)", rows[kmax][0])),
                    "{message}"
                );
                assert_eq!(v["worst"].as_f64(), Some(col[kmax]));
                assert_eq!(v["worst_time"].as_f64(), Some(rows[kmax][0]));
                // Time beyond the limit and first crossing, from the samples by linear
                // interpolation, recomputed here.
                let (mut first, mut outside) = (None, 0.0);
                for k in 1..col.len() {
                    let (b0, b1) = (col[k - 1] - d.upper, col[k] - d.upper);
                    let (t0, t1) = (rows[k - 1][0], rows[k][0]);
                    if b0 > 0.0 || b1 > 0.0 {
                        let enter = if b0 > 0.0 { t0 } else { t0 + (t1 - t0) * -b0 / (b1 - b0) };
                        let leave = if b1 > 0.0 { t1 } else { t0 + (t1 - t0) * b0 / (b0 - b1) };
                        first.get_or_insert(enter);
                        outside += leave - enter;
                    }
                }
                assert!((v["first_time"].as_f64().unwrap() - first.unwrap()).abs() < 1e-9, "{v}");
                assert!((v["time_outside"].as_f64().unwrap() - outside).abs() < 1e-9, "{v}");
                assert!(outside > 0.0 && outside < t.duration);
            }
            "wrist" => assert!(lower < 0.0 && violations.len() == 1, "{violations:?}"),
            _ => assert!(
                upper > 0.0 && lower > 0.0 && violations.is_empty(),
                "{name}: {violations:?}"
            ),
        }
    }
    assert_eq!(summary["violations"], 2);

    // The table shows degrees.
    let line = |name: &str| {
        stdout
            .lines()
            .find(|l| l.starts_with(&format!("{name} (deg)")))
            .unwrap_or_else(|| panic!("no {name} row in\n{stdout}"))
            .to_string()
    };
    for (j, name) in joints.iter().enumerate() {
        let l = line(name);
        let col: Vec<f64> = rows.iter().map(|r| r[1 + j]).collect();
        let (lo, hi) = extremes(&col);
        let d = &t.model.dofs[j];
        let cells: Vec<&str> = l.split_whitespace().collect();
        let want = [col[lo], col[hi], d.lower, d.upper].map(|x| format!("{:.2}", x.to_degrees()));
        assert_eq!(&cells[2..6], want, "{l}");
    }
    let elbow = line("elbow");
    assert!(elbow.contains(" 130.00 "), "{elbow}");
    // The margins block: the elbow flagged, the knee not, and never `ok`.
    let margin_line = |name: &str| {
        stdout
            .lines()
            .skip_while(|l| !l.starts_with("margins at the worst instant"))
            .find(|l| l.starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("no {name} margins in\n{stdout}"))
            .to_string()
    };
    assert!(margin_line("elbow").ends_with("LIMIT"), "{stdout}");
    assert!(!margin_line("knee").contains("LIMIT"), "{stdout}");
    assert!(!stdout.contains(" ok"), "{stdout}");
    assert!(stdout.starts_with("NOT FEASIBLE: elbow angle 130.64 deg"), "{stdout}");
    assert!(stdout.contains("! elbow above its upper limit 130.00 deg"), "{stdout}");
    // The hip and ankle are judged against the crew file's Anderson et al. 2007 strengths
    // (the URDF gives them no effort): every joint judged, so the verdict is a real one.
    for (name, cell) in [("hip", "-140.9 / 200.7"), ("ankle", "-118.4 / 41.1")] {
        let l = line(name);
        assert!(l.ends_with(cell), "{l}");
        assert!(margin_line(name).contains(" %"), "{stdout}");
        let js = summary["joints"]
            .as_array()
            .unwrap()
            .iter()
            .find(|j| j["name"] == name)
            .unwrap();
        assert_eq!(js["capacity"]["source"], "capacity", "{js}");
        assert_eq!(js["units"]["tau"], "N m");
    }
    assert!(!stdout.contains("not checked"), "{stdout}");
    assert_eq!(summary["verdict"], "not_feasible");
    assert_eq!(summary["unjudged"], serde_json::json!([]));

    // --strict: the same run, exit 1: not feasible.
    let strict_out = dir.path().join("strict");
    let o = run(&[
        "solve",
        "tasks/spartan_circle.yaml",
        "-o",
        strict_out.to_str().unwrap(),
        "--strict",
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].starts_with("error: NOT FEASIBLE: elbow angle") && lines[0].ends_with("(--strict)"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
}

#[test]
fn cli_strict_passes_a_task_within_its_limits() {
    let dir = tempfile::tempdir().unwrap();
    // The Spartan box centred on the hand passes through the body (tests/it/clearance.rs):
    // this test is about the limits, so clearance is off in a copy of the task.
    let text = std::fs::read_to_string(root().join("tasks/payload_transfer.yaml"))
        .unwrap()
        .replace("../robots", &root().join("robots").display().to_string());
    let task = dir.path().join("transfer.yaml");
    std::fs::write(
        &task,
        format!("{}clearance: off\n", text.replace("\nclearance: off", "\n#")),
    )
    .unwrap();
    let o = run(&[
        "solve",
        task.to_str().unwrap(),
        "-o",
        dir.path().to_str().unwrap(),
        "--strict",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["violations"], 0);
    assert_eq!(summary["samples"], 3001);
}
