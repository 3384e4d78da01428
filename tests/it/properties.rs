//! Properties of the engines on random robots: proptest draws the seed and the shape, and
//! `common::random_urdf` turns them into a URDF chain or tree (prismatic, continuous, fixed and
//! mimic joints as drawn). Each property is checked by a route independent of the code under
//! test: poses rebuilt from the model's `Body` fields, Jacobians against central differences,
//! forward dynamics against inverse dynamics, min-norm velocities against an SVD pseudo-inverse,
//! and a solve repeated bit for bit.

use crate::common;

use common::{random_q, random_urdf, Rng, Shape};
use evasolve::algorithm::forward_dynamics::forward_dynamics;
use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::ik::path::{Path, Target};
use evasolve::ik::redundancy::Evaluation;
use evasolve::multibody::model::{JointKind, Model};
use evasolve::spatial::{axis_angle, rotation_log, Pose};
use evasolve::task::{Acceleration, Method, Task};
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3};
use proptest::prelude::*;

const CASES: u32 = 64;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        // A failure prints the shrunk seed and shape; no regression file is written. The seed is
        // fixed so that every run (and CI) draws the same robots; change it to explore others.
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0e7a_501e),
        ..ProptestConfig::default()
    }
}

/// What a random robot may contain, as proptest draws (and prints) it: number of links after the
/// root, tree (else chain), prismatic, fixed and mimic joints allowed.
type Drawn = (usize, bool, bool, bool, bool);

fn shape() -> impl Strategy<Value = Drawn> {
    (1usize..=12, any::<bool>(), any::<bool>(), any::<bool>(), any::<bool>())
}

fn to_shape((links, tree, prismatic, fixed, mimic): Drawn) -> Shape {
    Shape {
        links,
        tree,
        prismatic,
        fixed,
        mimic,
    }
}

fn model(seed: u64, drawn: Drawn) -> Model {
    let shape = to_shape(drawn);
    evasolve::parsers::urdf::parse(&random_urdf(seed, shape), &format!("random-{seed}.urdf"))
        .unwrap_or_else(|e| panic!("random URDF {seed} does not parse: {e}"))
}

fn pose_error(a: &Pose, b: &Pose) -> f64 {
    (a.rot - b.rot).norm() + (a.pos - b.pos).norm() / (1.0 + b.pos.norm())
}

/// The Moore-Penrose pseudo-inverse of `j` by SVD, and its condition number.
fn pinv(j: &DMatrix<f64>) -> (DMatrix<f64>, f64) {
    let svd = j.clone().svd(true, true);
    let s = &svd.singular_values;
    let (max, min) = (s.max(), s.min());
    let tol = max * 1e-12;
    let p = svd.pseudo_inverse(tol).expect("SVD with U and V");
    (p, if min > 0.0 { max / min } else { f64::INFINITY })
}

/// A task on `model` built in code: the controlled frame, the rows, min-norm, no feedback and no
/// null-space goal, so that `qd = J+ v` exactly.
fn min_norm_task(model: &Model, frame: usize, rows: Vec<usize>, q0: Vec<f64>) -> Task {
    let n = model.nv();
    Task {
        name: "min_norm".into(),
        file: "in code".into(),
        robot_file: "random.urdf".into(),
        model: model.clone(),
        frame,
        loads: Loads::default(),
        duration: 1.0,
        rate: 10.0,
        q0,
        path: Path::Line {
            start: Vector3::zeros(),
            end: Vector3::zeros(),
            duration: 1.0,
            turn: Vector3::zeros(),
        },
        effectors: vec![evasolve::task::Effector {
            link: model.frames[frame].name.clone(),
            frame,
            path: Path::Line {
                start: Vector3::zeros(),
                end: Vector3::zeros(),
                duration: 1.0,
                turn: Vector3::zeros(),
            },
            rot0: nalgebra::Matrix3::identity(),
            rows: rows.clone(),
            weight: 1.0,
        }],
        tasks: evasolve::task::Tasks::Stacked,
        rows,
        method: Method::MinNorm,
        weights: vec![1.0; n],
        posture_gain: 0.0,
        limit_gain: 0.0,
        limits: Default::default(),
        feedback: 0.0,
        acceleration: Acceleration::Consistent,
        substeps: 1,
        step_tolerance: None,
        max_path_error: 1e-3,
        replay_window: None,
        capacity: evasolve::human::capacity::Capacity::from_efforts(model),
        suit: evasolve::human::suit::Suit::none(model),
        interfaces: evasolve::algorithm::interface_loads::Interfaces::new(model, &[]).unwrap(),
        grasp: None,
        clearance: Default::default(),
        view_up: None,
        optimize: None,
        contacts: Vec::new(),
        contact_split: Default::default(),
        warnings: Vec::new(),
    }
}

proptest! {
    #![proptest_config(config())]

    /// Each body pose is its parent's pose, then the joint origin, then the joint's own motion
    /// (a rotation about the axis by the joint value, or a slide along it), the value being
    /// `scale * q + offset`; each frame pose is its body's pose then the frame offset.
    #[test]
    fn forward_kinematics_composes(seed in any::<u64>(), shape in shape()) {
        let model = model(seed, shape);
        let mut data = Data::new(&model);
        let q = random_q(&model, &mut Rng::new(seed ^ 1));
        kinematics::positions(&model, &mut data, &q);
        for (i, b) in model.bodies.iter().enumerate() {
            let parent = b.parent.map_or(Pose::IDENTITY, |p| data.pose[p]);
            let value = b.scale * q[b.dof] + b.offset;
            prop_assert!((b.axis.norm() - 1.0).abs() < 1e-12);
            let motion = match b.kind {
                JointKind::Revolute | JointKind::Continuous => Pose {
                    rot: axis_angle(&b.axis, value),
                    pos: Vector3::zeros(),
                },
                JointKind::Prismatic => Pose {
                    rot: nalgebra::Matrix3::identity(),
                    pos: b.axis * value,
                },
            };
            let expected = parent.compose(&b.origin).compose(&motion);
            let err = pose_error(&data.pose[i], &expected);
            prop_assert!(err < 1e-12, "body {i} ({}): error {err:e}", b.joint);
            // The world joint axis is the body axis turned into the world.
            prop_assert!((data.axis[i] - expected.rot * b.axis).norm() < 1e-12, "axis of body {i}");
        }
        for (f, frame) in model.frames.iter().enumerate() {
            let body = frame.body.map_or(Pose::IDENTITY, |b| data.pose[b]);
            let expected = body.compose(&frame.offset);
            let err = pose_error(&kinematics::frame_pose(&model, &data, f), &expected);
            prop_assert!(err < 1e-12, "frame {}: error {err:e}", frame.name);
        }
    }

    /// Every column of every frame Jacobian is the central difference of the frame's position
    /// and orientation (rotation vector of the relative rotation) along that coordinate.
    #[test]
    fn frame_jacobian_matches_central_differences(seed in any::<u64>(), shape in shape()) {
        let model = model(seed, shape);
        let n = model.nv();
        let mut data = Data::new(&model);
        let q = random_q(&model, &mut Rng::new(seed ^ 2));
        let mut jac = Matrix6xX::zeros(n);
        let h = 1e-6;
        let pose_at = |q: &[f64], f: usize, data: &mut Data| {
            kinematics::positions(&model, data, q);
            kinematics::frame_pose(&model, data, f)
        };
        for f in 0..model.frames.len() {
            kinematics::positions(&model, &mut data, &q);
            kinematics::frame_jacobian(&model, &data, f, &mut jac);
            for k in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[k] += h;
                qm[k] -= h;
                let (p, m) = (pose_at(&qp, f, &mut data), pose_at(&qm, f, &mut data));
                let dp = (p.pos - m.pos) / (2.0 * h);
                let dw = rotation_log(&(p.rot * m.rot.transpose())) / (2.0 * h);
                let c = jac.column(k);
                let err = (Vector3::new(c[0], c[1], c[2]) - dp).norm() + (Vector3::new(c[3], c[4], c[5]) - dw).norm();
                prop_assert!(err < 1e-7, "frame {} column {k}: error {err:e}", model.frames[f].name);
            }
        }
    }

    /// Forward dynamics under the torques of inverse dynamics gives back the accelerations.
    #[test]
    fn inverse_then_forward_dynamics_round_trips(
        seed in any::<u64>(),
        shape in shape(),
        g in prop::array::uniform3(-12.0f64..12.0),
    ) {
        let model = model(seed, shape);
        let n = model.nv();
        // A robot whose joints are all fixed has no accelerations to compare.
        prop_assume!(n > 0);
        let mut data = Data::new(&model);
        let mut r = Rng::new(seed ^ 3);
        let q = random_q(&model, &mut r);
        let qd = r.vec(n, -2.0, 2.0);
        let qdd = r.vec(n, -3.0, 3.0);
        let loads = Loads::gravity(Vector3::from(g));
        let mut tau = vec![0.0; n];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
        let mut back = vec![0.0; n];
        let ok = forward_dynamics(&model, &mut data, &q, &qd, &tau, &loads, &mut back);
        prop_assert!(ok.is_ok(), "forward dynamics: {:?}", ok);
        let err = (DVector::from_column_slice(&back) - DVector::from_column_slice(&qdd)).norm();
        let rel = err / DVector::from_column_slice(&qdd).norm();
        prop_assert!(rel < 1e-9, "relative error {rel:e}");
    }

    /// Min-norm joint velocities (no feedback, no null-space goal) reproduce the commanded task
    /// velocity and lie in the row space of the selected Jacobian rows: they are `J+ v`.
    #[test]
    fn min_norm_velocities_are_the_pseudo_inverse_solution(
        seed in any::<u64>(),
        shape in shape(),
        row_mask in 1u8..64,
        v in prop::array::uniform6(-1.0f64..1.0),
    ) {
        let model = model(seed, shape);
        let n = model.nv();
        let rows: Vec<usize> = (0..6).filter(|r| row_mask & (1 << r) != 0).collect();
        prop_assume!(rows.len() <= n);
        let frame = model.frames.len() - 1;
        let q = random_q(&model, &mut Rng::new(seed ^ 4));
        let task = min_norm_task(&model, frame, rows.clone(), q.clone());
        let mut data = Data::new(&model);
        kinematics::positions(&model, &mut data, &q);
        let pose = kinematics::frame_pose(&model, &data, frame);
        let mut jac = Matrix6xX::zeros(n);
        kinematics::frame_jacobian(&model, &data, frame, &mut jac);
        let j = DMatrix::from_fn(rows.len(), n, |a, k| jac[(rows[a], k)]);
        let (jp, cond) = pinv(&j);
        prop_assume!(cond < 1e3);
        // The resolver solves the normal equations J J^T y = v: errors grow with cond^2.
        let tol = 1e-13 * (1.0 + cond * cond);
        let target = Target {
            pos: pose.pos,
            vel: Vector3::new(v[0], v[1], v[2]),
            acc: Vector3::zeros(),
            rot: pose.rot,
            omega: Vector3::new(v[3], v[4], v[5]),
            alpha: Vector3::zeros(),
        };
        let mut resolver = task.resolver();
        let mut qd = vec![0.0; n];
        let step = resolver.velocity(&model, &mut data, &q, &target, Evaluation::Sample, &mut qd);
        prop_assert!(step.is_ok(), "resolver: {:?}", step);
        let qd = DVector::from_column_slice(&qd);
        let xi = DVector::from_fn(rows.len(), |a, _| v[rows[a]]);
        let scale = 1.0 + xi.norm();
        // It realises the task velocity...
        let achieved = &j * &qd;
        prop_assert!((&achieved - &xi).norm() < tol * scale, "J qd - v = {:e}", (&achieved - &xi).norm());
        // ...with no component in the null space of J...
        let null_part = &qd - &jp * (&j * &qd);
        prop_assert!(null_part.norm() < tol * (1.0 + qd.norm()), "null-space part {:e}", null_part.norm());
        // ...so it is the pseudo-inverse solution.
        let expected = &jp * &xi;
        prop_assert!((&qd - &expected).norm() < tol * (1.0 + expected.norm()), "qd vs J+ v: {:e}", (&qd - &expected).norm());
    }

    /// A short task, parsed from YAML next to a random robot in a temporary folder, solves to the
    /// same bits twice (or fails twice with the same message).
    #[test]
    fn solving_twice_is_bit_identical(
        seed in any::<u64>(),
        shape in shape(),
        by in prop::array::uniform3(-0.02f64..0.02),
        damped in any::<bool>(),
    ) {
        let model = model(seed, shape);
        // The controlled link: the last one that at least three degrees of freedom move (fewer
        // cannot follow the three rows, and the task is refused).
        let chain_dofs = |mut body: Option<usize>| {
            let mut dofs = Vec::new();
            while let Some(b) = body {
                if !dofs.contains(&model.bodies[b].dof) {
                    dofs.push(model.bodies[b].dof);
                }
                body = model.bodies[b].parent;
            }
            dofs.len()
        };
        let ee = model.frames.iter().rev().find(|f| chain_dofs(f.body) >= 3).map(|f| f.name.clone());
        prop_assume!(ee.is_some());
        let ee = ee.unwrap();
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::write(dir.path().join("robot.urdf"), random_urdf(seed, to_shape(shape))).expect("write the robot");
        let method = if damped { "damped, posture: 0.3" } else { "min-norm" };
        let yaml = format!(
            "robot: robot.urdf\nend_effector: {ee}\ngravity: [0, 0, -9.81]\nduration: 0.2\nrate: 50\n\
             path: {{ kind: line, by: [{}, {}, {}] }}\ntask_space: [x, y, z]\n\
             redundancy: {{ method: {method} }}\nloads: [{{link: {ee}, force: [1, 2, 3], moment: [0, 0.1, 0]}}]\n",
            by[0], by[1], by[2]
        );
        let file = dir.path().join("task.yaml");
        std::fs::write(&file, &yaml).expect("write the task");
        let task = evasolve::task::load(&file);
        prop_assert!(task.is_ok(), "{:?}\n{yaml}", task.err());
        let task = task.unwrap();
        let bits = |s: &evasolve::solve::Solution| -> Vec<u64> {
            s.time.iter().chain(&s.q).chain(&s.qd).chain(&s.qdd).chain(&s.tau)
                .chain(&s.position_error).chain(&s.orientation_error)
                .copied()
                .chain(s.ee.iter().chain(&s.target).flat_map(|p| [p.x, p.y, p.z]))
                .chain([s.sigma_min, s.sigma_min_time, s.max_damping])
                .map(f64::to_bits)
                .collect()
        };
        let first = evasolve::solve::solve(&task);
        let again = evasolve::task::load(&file).expect("loads again");
        let second = evasolve::solve::solve(&again);
        match (&first, &second) {
            (Ok(a), Ok(b)) => {
                prop_assert_eq!(a.len(), 11);
                prop_assert!(bits(a) == bits(b), "two solves differ");
            }
            (Err(a), Err(b)) => prop_assert_eq!(a.to_string(), b.to_string()),
            _ => prop_assert!(false, "one solve failed: {:?} / {:?}", first.as_ref().err(), second.as_ref().err()),
        }
    }
}

/// The paper's task, solved twice, is bit-identical: the determinism property on a run long
/// enough (2001 samples) to expose any order-dependent arithmetic.
#[test]
fn the_paper_task_solves_to_the_same_bits_twice() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/spartan_circle.yaml");
    let task = evasolve::task::load(&file).expect("the paper's task loads");
    let (a, b) = (
        evasolve::solve::solve(&task).expect("solves"),
        evasolve::solve::solve(&task).expect("solves"),
    );
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(a.len(), 2001);
    assert_eq!(bits(&a.q), bits(&b.q));
    assert_eq!(bits(&a.qd), bits(&b.qd));
    assert_eq!(bits(&a.qdd), bits(&b.qdd));
    assert_eq!(bits(&a.tau), bits(&b.tau));
}
