//! A payload held by several hands (`evasolve::grasp`): the required wrench against the
//! payload's Newton-Euler balance recomputed from its momentum, the split against an SVD
//! pseudo-inverse and a Lagrange-multiplier solve, and the torques against the frame Jacobian
//! and against a URDF that carries the payload as a link.

#![allow(clippy::needless_range_loop)]

use crate::common;

use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::grasp::{split, torques, Payload};
use evasolve::ik::path::{Path, Target};
use evasolve::spatial::{rpy_matrix, skew};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3, Vector6};

use common::alloc::allocations;
use common::Rng;

fn rvec(r: &mut Rng, lo: f64, hi: f64) -> Vector3<f64> {
    Vector3::new(r.uniform(lo, hi), r.uniform(lo, hi), r.uniform(lo, hi))
}

/// A payload turning and moving along a line: 40 kg, a 0.6 x 0.4 x 0.3 m box with its axes
/// tilted, its centre of mass 0.3 m forward.
fn moving_payload() -> Payload {
    let rot0 = rpy_matrix([0.2, -0.3, 0.4]);
    let com0 = Vector3::new(0.3, 0.0, 0.1);
    Payload {
        mass: 40.0,
        inertia: Payload::box_inertia(40.0, &Vector3::new(0.6, 0.4, 0.3)),
        com0,
        rot0,
        path: Path::Line {
            start: com0,
            end: com0 + Vector3::new(0.2, -0.1, 0.15),
            duration: 2.0,
            turn: Vector3::new(0.3, -0.5, 0.8),
        },
    }
}

#[test]
fn the_required_wrench_is_the_payloads_rate_of_momentum() {
    let p = moving_payload();
    let g = Vector3::new(0.0, 0.0, -9.81);
    // Linear and angular momentum about the centre of mass from the motion alone.
    let momentum = |t: f64| {
        let m = p.path.at(t, &p.rot0);
        let inertia = m.rot * p.inertia * m.rot.transpose();
        (m.vel * p.mass, inertia * m.omega)
    };
    let h = 1e-5;
    for t in [0.3, 0.9, 1.6] {
        let m = p.path.at(t, &p.rot0);
        let w = p.required_wrench(&m, &g);
        let ((l0, h0), (l1, h1)) = (momentum(t - h), momentum(t + h));
        let force = (l1 - l0) / (2.0 * h) - g * p.mass;
        let moment = (h1 - h0) / (2.0 * h);
        let scale = w.norm();
        assert!(
            (w.fixed_rows::<3>(0) - force).norm() < 1e-7 * scale,
            "force at {t}: {w} vs {force}"
        );
        assert!(
            (w.fixed_rows::<3>(3) - moment).norm() < 1e-7 * scale,
            "moment at {t}: {w} vs {moment}"
        );
        assert!(moment.norm() > 1e-2, "the test turns the payload");
    }
}

/// The grasp matrix `[G_1 .. G_k]` as a dense 6 x 6k matrix, written from its definition.
fn grasp_matrix(points: &[Vector3<f64>], c: &Vector3<f64>) -> DMatrix<f64> {
    let mut g = DMatrix::zeros(6, 6 * points.len());
    for (i, p) in points.iter().enumerate() {
        for k in 0..6 {
            g[(k, 6 * i + k)] = 1.0;
        }
        let s = skew(&(p - c));
        g.view_mut((3, 6 * i), (3, 3)).copy_from(&s);
    }
    g
}

#[test]
fn the_split_balances_the_payload_and_is_the_pseudo_inverse() {
    let mut r = Rng::new(15);
    for hands in 2..=4 {
        let c = rvec(&mut r, -0.5, 0.5);
        let points: Vec<Vector3<f64>> = (0..hands).map(|_| c + rvec(&mut r, -0.6, 0.6)).collect();
        let wrench = Vector6::from_iterator((0..6).map(|_| r.uniform(-300.0, 300.0)));
        let mut w = vec![Vector6::zeros(); hands];
        split::split(&points, &c, &wrench, &vec![1.0; hands], &mut w);
        // The hands' forces sum to the force, their moments about c to the moment.
        let mut f = Vector3::zeros();
        let mut n = Vector3::zeros();
        for (p, w) in points.iter().zip(&w) {
            let fi = w.fixed_rows::<3>(0).into_owned();
            f += fi;
            n += w.fixed_rows::<3>(3) + (p - c).cross(&fi);
        }
        assert!((f - wrench.fixed_rows::<3>(0)).norm() < 1e-10);
        assert!((n - wrench.fixed_rows::<3>(3)).norm() < 1e-10);
        // Against the SVD pseudo-inverse of the dense grasp matrix.
        let g = grasp_matrix(&points, &c);
        let pinv = g.clone().pseudo_inverse(1e-12).unwrap();
        let expected = &pinv * DVector::from_column_slice(wrench.as_slice());
        for i in 0..hands {
            for k in 0..6 {
                assert!(
                    (w[i][k] - expected[6 * i + k]).abs() < 1e-9 * wrench.norm(),
                    "hand {i} row {k}"
                );
            }
        }
    }
}

#[test]
fn the_weighted_split_is_the_lagrange_solution_and_a_squeeze_changes_no_balance() {
    let mut r = Rng::new(7);
    let c = Vector3::new(0.1, 0.2, 0.3);
    let points = [
        c + Vector3::new(0.0, 0.4, 0.0),
        c + Vector3::new(0.1, -0.3, 0.05),
        c + Vector3::new(0.3, 0.0, 0.2),
    ];
    let rho = [1.0, 4.0, 0.5];
    let wrench = Vector6::from_iterator((0..6).map(|_| r.uniform(-100.0, 100.0)));
    let mut w = [Vector6::zeros(); 3];
    split::split(&points, &c, &wrench, &rho, &mut w);
    // min 1/2 w^T D w subject to G w = W: [D G^T; G 0] [w; -mu] = [0; W].
    let g = grasp_matrix(&points, &c);
    let mut kkt = DMatrix::zeros(24, 24);
    for i in 0..18 {
        kkt[(i, i)] = rho[i / 6];
    }
    kkt.view_mut((0, 18), (18, 6)).copy_from(&g.transpose());
    kkt.view_mut((18, 0), (6, 18)).copy_from(&g);
    let mut rhs = DVector::zeros(24);
    rhs.rows_mut(18, 6)
        .copy_from(&DVector::from_column_slice(wrench.as_slice()));
    let sol = kkt.lu().solve(&rhs).unwrap();
    for i in 0..3 {
        for k in 0..6 {
            assert!((w[i][k] - sol[6 * i + k]).abs() < 1e-10 * wrench.norm());
        }
    }
    // A heavier weight takes a smaller share.
    assert!(w[1].norm() < w[0].norm() && w[0].norm() < w[2].norm());
    // The squeeze: no net force, no moment about c, and the hands press towards each other.
    let before = split::resultant(&points, &c, &w);
    split::add_squeeze(&points[0], &points[1], 25.0, &mut w);
    let after = split::resultant(&points, &c, &w);
    assert!((after - before).norm() < 1e-12);
    let mut plain = [Vector6::zeros(); 3];
    split::split(&points, &c, &wrench, &rho, &mut plain);
    let push = (w[0] - plain[0]).fixed_rows::<3>(0).into_owned();
    let towards = (points[1] - points[0]).normalize();
    assert!((push - towards * 25.0).norm() < 1e-12);
}

/// The hand's Jacobian transpose without forming J, against the frame Jacobian.
#[test]
fn hand_torques_are_the_frame_jacobian_transpose() {
    let mut r = Rng::new(3);
    for seed in 0..6 {
        let shape = common::Shape {
            links: 9,
            tree: true,
            prismatic: true,
            fixed: true,
            mimic: true,
        };
        let model = common::random_model(seed, shape);
        let q = common::random_q(&model, &mut r);
        let mut data = Data::new(&model);
        kinematics::positions(&model, &mut data, &q);
        let f = model.frames.len() - 1;
        let w = Vector6::from_iterator((0..6).map(|_| r.uniform(-10.0, 10.0)));
        let mut tau = vec![0.5; model.nv()];
        torques::add_jacobian_transpose(&model, &data, f, &w, &mut tau);
        let mut jac = Matrix6xX::zeros(model.nv());
        kinematics::frame_jacobian(&model, &data, f, &mut jac);
        let expected = jac.transpose() * w;
        for j in 0..model.nv() {
            assert!((tau[j] - 0.5 - expected[j]).abs() < 1e-12, "seed {seed} joint {j}");
        }
    }
}

/// `arm7.urdf` with a 12 kg box fixed to its tool, its centre of mass at `offset` (tool axes),
/// its axes turned by `rpy`.
fn arm_with_payload(offset: [f64; 3], rpy: [f64; 3]) -> String {
    let text = std::fs::read_to_string(common::root().join("robots/arm7.urdf")).unwrap();
    let box_link = format!(
        r#"  <link name="held">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="12"/>
      <inertia ixx="0.25" ixy="0" ixz="0" iyy="0.16" iyz="0" izz="0.13"/></inertial>
  </link>
  <joint name="held_joint" type="fixed">
    <parent link="tool"/><child link="held"/>
    <origin xyz="{} {} {}" rpy="{} {} {}"/>
  </joint>
</robot>"#,
        offset[0], offset[1], offset[2], rpy[0], rpy[1], rpy[2]
    );
    text.replace("</robot>", &box_link)
}

/// One hand holding the payload alone: `ID + J^T w` with the payload's required wrench moved
/// to the hand equals the inverse dynamics of the URDF that carries the payload as a link.
#[test]
fn one_hand_torques_equal_the_payload_as_a_link() {
    let (offset, rpy) = ([0.05, -0.1, 0.2], [0.4, 0.1, -0.6]);
    let robot = evasolve::parsers::urdf::load(&common::root().join("robots/arm7.urdf")).unwrap();
    let with = evasolve::parsers::urdf::parse(&arm_with_payload(offset, rpy), "arm7_held.urdf").unwrap();
    let tool = robot.frame("tool").unwrap();
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    let payload_inertia = Matrix3::from_diagonal(&Vector3::new(0.25, 0.16, 0.13));
    let mut r = Rng::new(11);
    for _ in 0..5 {
        let n = robot.nv();
        let q = common::random_q(&robot, &mut r);
        let qd: Vec<f64> = (0..n).map(|_| r.uniform(-1.0, 1.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| r.uniform(-2.0, 2.0)).collect();
        let mut data = Data::new(&robot);
        let mut tau = vec![0.0; n];
        inverse_dynamics(&robot, &mut data, &q, &qd, &qdd, &loads, &mut tau);
        // The payload's motion from the hand's (classical accelerations).
        let hand = kinematics::frame_pose(&robot, &data, tool);
        let (v, w) = kinematics::frame_velocity(&robot, &data, tool);
        let (a, alpha) = kinematics::frame_acceleration(&robot, &data, tool);
        let rr = hand.rot * Vector3::from(offset);
        let m = Target {
            pos: hand.pos + rr,
            vel: v + w.cross(&rr),
            acc: a + alpha.cross(&rr) + w.cross(&w.cross(&rr)),
            rot: hand.rot * rpy_matrix(rpy),
            omega: w,
            alpha,
        };
        let payload = Payload {
            mass: 12.0,
            inertia: payload_inertia,
            com0: m.pos,
            rot0: m.rot,
            path: Path::Line {
                start: m.pos,
                end: m.pos,
                duration: 1.0,
                turn: Vector3::zeros(),
            },
        };
        let wrench = payload.required_wrench(&m, &loads.gravity);
        let mut grip = [Vector6::zeros()];
        split::split(&[hand.pos], &m.pos, &wrench, &[1.0], &mut grip);
        torques::add_jacobian_transpose(&robot, &data, tool, &grip[0], &mut tau);
        let mut data2 = Data::new(&with);
        let mut expected = vec![0.0; n];
        inverse_dynamics(&with, &mut data2, &q, &qd, &qdd, &loads, &mut expected);
        let scale = expected.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for j in 0..n {
            assert!(
                (tau[j] - expected[j]).abs() < 1e-10 * scale,
                "joint {j}: {} vs {}",
                tau[j],
                expected[j]
            );
        }
    }
}

/// Two 6-joint arms on a fixed base, shoulders 0.25 m either side of it, reaching forward
/// along x (a square 12-row system when both hands hold 6 rows each).
fn two_arms_urdf() -> String {
    let mut s = String::from("<robot name=\"two_arms\">\n  <link name=\"base\"/>\n");
    for (side, y) in [("left", 0.25), ("right", -0.25)] {
        let joints: [(&str, &str, [f64; 3]); 6] = [
            ("yaw", "0 0 1", [0.0, y, 0.0]),
            ("pitch", "0 1 0", [0.0, 0.0, 0.05]),
            ("elbow", "0 1 0", [0.3, 0.0, 0.0]),
            ("roll", "1 0 0", [0.28, 0.0, 0.0]),
            ("wrist", "0 1 0", [0.04, 0.0, 0.0]),
            ("twist", "1 0 0", [0.04, 0.0, 0.0]),
        ];
        let mut parent = "base".to_string();
        for (k, (name, axis, xyz)) in joints.iter().enumerate() {
            let link = format!("{side}_{name}_link");
            let m = [3.0, 2.5, 2.0, 1.0, 0.6, 0.4][k];
            s += &format!(
                "  <link name=\"{link}\"><inertial><origin xyz=\"0.1 0.01 -0.01\" rpy=\"0.1 0.2 0.3\"/><mass value=\"{m}\"/>\n    <inertia ixx=\"{a}\" ixy=\"0.001\" ixz=\"0\" iyy=\"{b}\" iyz=\"0\" izz=\"{b}\"/></inertial></link>\n  <joint name=\"{side}_{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{link}\"/>\n    <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/><limit lower=\"-3\" upper=\"3\" effort=\"300\" velocity=\"5\"/></joint>\n",
                xyz[0], xyz[1], xyz[2],
                a = 0.01 * m,
                b = 0.03 * m,
            );
            parent = link;
        }
        s += &format!(
            "  <link name=\"{side}_hand\"/>\n  <joint name=\"{side}_palm\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{side}_hand\"/><origin xyz=\"0.08 0 0\" rpy=\"0 0 0\"/></joint>\n"
        );
    }
    s + "</robot>\n"
}

/// The start posture: elbows bent, wrists off their singular straight posture.
fn two_arms_q0(model: &evasolve::Model) -> Vec<f64> {
    let mut q = vec![0.0; model.nv()];
    for (name, v) in [
        ("left_yaw", -0.35),
        ("right_yaw", 0.35),
        ("left_pitch", -0.4),
        ("right_pitch", -0.4),
        ("left_elbow", 0.9),
        ("right_elbow", 0.9),
        ("left_wrist", -0.6),
        ("right_wrist", -0.6),
        ("left_roll", 0.2),
        ("right_roll", -0.2),
    ] {
        q[model.dof(name).unwrap()] = v;
    }
    q
}

/// A 20 kg box between the hands, carried 0.05 m up and 0.1 m back while turning 15 deg
/// about z, over 1.5 s.
fn box_grasp(model: &evasolve::Model, q0: &[f64], duration: f64) -> evasolve::grasp::Grasp {
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let hands = [model.frame("left_hand").unwrap(), model.frame("right_hand").unwrap()];
    let (a, b) = (
        kinematics::frame_position(model, &data, hands[0]),
        kinematics::frame_position(model, &data, hands[1]),
    );
    let com0 = (a + b) / 2.0 + Vector3::new(0.05, 0.0, 0.02);
    let rot0 = Matrix3::identity();
    let payload = Payload {
        mass: 20.0,
        inertia: Payload::box_inertia(20.0, &Vector3::new(0.3, (a - b).norm(), 0.3)),
        com0,
        rot0,
        path: Path::Line {
            start: com0,
            end: com0 + Vector3::new(-0.1, 0.0, 0.05),
            duration,
            turn: Vector3::new(0.0, 0.0, 15f64.to_radians()),
        },
    };
    evasolve::grasp::Grasp::new(model, q0, payload, &hands)
}

/// The motion of the two arms holding the box, by a square stacked solve (12 rows, 12 joints):
/// `qd = J^-1 v` integrated by RK4 on fine steps, `qdd = J^-1 (a - Jd qd)` at the samples,
/// `tau = ID + sum J_i^T w_i`. Returns (time, q, qd, qdd, tau, grip).
struct Motion {
    time: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    grip: Vec<Vector6<f64>>,
}

fn stacked_motion(
    model: &evasolve::Model,
    grasp: &evasolve::grasp::Grasp,
    q0: &[f64],
    loads: &Loads,
    duration: f64,
    rate: f64,
) -> Motion {
    let n = model.nv();
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let rot0: Vec<Matrix3<f64>> = grasp
        .hands
        .iter()
        .map(|h| kinematics::frame_pose(model, &data, h.frame).rot)
        .collect();
    let paths: Vec<Path> = (0..grasp.hands.len()).map(|i| grasp.hand_path(i)).collect();
    let stacked = |data: &Data| {
        let mut j = DMatrix::zeros(6 * grasp.hands.len(), n);
        let mut ji = Matrix6xX::zeros(n);
        for (i, h) in grasp.hands.iter().enumerate() {
            kinematics::frame_jacobian(model, data, h.frame, &mut ji);
            j.view_mut((6 * i, 0), (6, n)).copy_from(&ji);
        }
        j
    };
    let target = |t: f64, acc: bool| {
        let mut v = DVector::zeros(6 * paths.len());
        for (i, p) in paths.iter().enumerate() {
            let g = p.at(t, &rot0[i]);
            let (l, a) = if acc { (g.acc, g.alpha) } else { (g.vel, g.omega) };
            v.rows_mut(6 * i, 3).copy_from(&l);
            v.rows_mut(6 * i + 3, 3).copy_from(&a);
        }
        v
    };
    let velocity = |q: &[f64], t: f64, data: &mut Data| -> DVector<f64> {
        kinematics::positions(model, data, q);
        stacked(data).lu().solve(&target(t, false)).unwrap()
    };
    let samples = (duration * rate).round() as usize + 1;
    let (dt, sub) = (1.0 / rate, 10);
    let h = dt / sub as f64;
    let mut q = DVector::from_column_slice(q0);
    let mut m = Motion {
        time: vec![],
        q: vec![],
        qd: vec![],
        qdd: vec![],
        tau: vec![],
        grip: vec![],
    };
    for k in 0..samples {
        let t = k as f64 * dt;
        let qd = velocity(q.as_slice(), t, &mut data);
        // J qdd = a - Jd qd, the bias from the accelerations at qdd = 0.
        kinematics::accelerations(model, &mut data, q.as_slice(), qd.as_slice(), &vec![0.0; n]);
        let mut rhs = target(t, true);
        for (i, hd) in grasp.hands.iter().enumerate() {
            let (a, al) = kinematics::frame_acceleration(model, &data, hd.frame);
            for c in 0..3 {
                rhs[6 * i + c] -= a[c];
                rhs[6 * i + 3 + c] -= al[c];
            }
        }
        let qdd = stacked(&data).lu().solve(&rhs).unwrap();
        let mut tau = vec![0.0; n];
        inverse_dynamics(
            model,
            &mut data,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_slice(),
            loads,
            &mut tau,
        );
        let mut grip = vec![Vector6::zeros(); grasp.hands.len()];
        grasp.grip(t, &loads.gravity, &mut grip);
        grasp.add_torques(model, &data, &grip, &mut tau);
        m.time.push(t);
        m.q.extend_from_slice(q.as_slice());
        m.qd.extend_from_slice(qd.as_slice());
        m.qdd.extend_from_slice(qdd.as_slice());
        m.tau.extend_from_slice(&tau);
        m.grip.extend_from_slice(&grip);
        for s in 0..sub {
            let t0 = t + s as f64 * h;
            let k1 = velocity(q.as_slice(), t0, &mut data);
            let k2 = velocity((&q + &k1 * (h / 2.0)).as_slice(), t0 + h / 2.0, &mut data);
            let k3 = velocity((&q + &k2 * (h / 2.0)).as_slice(), t0 + h / 2.0, &mut data);
            let k4 = velocity((&q + &k3 * h).as_slice(), t0 + h, &mut data);
            q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
    }
    m
}

/// The constrained replay under the torques of `tau = ID + sum J_i^T w_i`: the payload follows
/// its path, the grasp stays closed, and the multipliers are the solve's hand wrenches.
#[test]
fn the_closed_chain_replay_reproduces_the_carry() {
    let model = evasolve::parsers::urdf::parse(&two_arms_urdf(), "two_arms.urdf").unwrap();
    let q0 = two_arms_q0(&model);
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    let (duration, rate) = (1.5, 100.0);
    let grasp = box_grasp(&model, &q0, duration);
    let m = stacked_motion(&model, &grasp, &q0, &loads, duration + 0.2, rate);
    let chain = evasolve::verify::closed_chain::ClosedChain {
        model: &model,
        loads: &loads,
        grasp: &grasp,
    };
    let solved = evasolve::verify::closed_chain::Solved {
        time: &m.time,
        q: &m.q,
        qd: &m.qd,
        tau: &m.tau,
        grip: &m.grip,
    };
    let mut data = Data::new(&model);
    // Restarted at every sample, the multipliers at the solved states are the solve's split.
    let each = chain.replay(&solved, 1, &mut data).unwrap();
    assert!(each.grip_error < 1e-9, "{}", each.grip_error);
    // In windows of 0.5 s (the open-loop motion drifts: about 5e-3 m over the whole 1.7 s).
    let r = chain.replay(&solved, 50, &mut data).unwrap();
    eprintln!(
        "closed-chain replay in 0.5 s windows: payload {:.2e} m {:.2e} rad, loop {:.2e} m {:.2e} rad, grip {:.2e} relative, {} steps",
        r.payload_position_error, r.payload_orientation_error, r.loop_position_error, r.loop_orientation_error, r.grip_error, r.steps
    );
    assert!(r.payload_position_error < 1e-6 && r.payload_orientation_error < 1e-6);
    assert!(r.loop_position_error < 1e-9 && r.loop_orientation_error < 1e-9);
    assert!(r.grip_error < 1e-6);
    // The hands share the weight: each holds about half of m g upwards.
    let up: Vec<f64> = m.grip[..2].iter().map(|w| w[2]).collect();
    assert!(
        up.iter().all(|f| (f - 20.0 * 9.81 / 2.0).abs() < 0.2 * 20.0 * 9.81),
        "{up:?}"
    );
}

/// The replay is not a mirror of the solve: torques that leave out the hands' share (the robot's
/// inverse dynamics alone) drop the payload.
#[test]
fn the_closed_chain_replay_sees_missing_grip_torques() {
    let model = evasolve::parsers::urdf::parse(&two_arms_urdf(), "two_arms.urdf").unwrap();
    let q0 = two_arms_q0(&model);
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    let grasp = box_grasp(&model, &q0, 1.0);
    let m = stacked_motion(&model, &grasp, &q0, &loads, 0.5, 100.0);
    let n = model.nv();
    let mut tau = m.tau.clone();
    let mut data = Data::new(&model);
    for k in 0..m.time.len() {
        inverse_dynamics(
            &model,
            &mut data,
            &m.q[k * n..(k + 1) * n],
            &m.qd[k * n..(k + 1) * n],
            &m.qdd[k * n..(k + 1) * n],
            &loads,
            &mut tau[k * n..(k + 1) * n],
        );
    }
    let chain = evasolve::verify::closed_chain::ClosedChain {
        model: &model,
        loads: &loads,
        grasp: &grasp,
    };
    let solved = evasolve::verify::closed_chain::Solved {
        time: &m.time,
        q: &m.q,
        qd: &m.qd,
        tau: &tau,
        grip: &m.grip,
    };
    let r = chain.replay(&solved, m.time.len(), &mut data).unwrap();
    assert!(r.payload_position_error > 1e-2, "{}", r.payload_position_error);
    assert!(
        r.loop_position_error < 1e-5,
        "the loop stays closed while the payload falls"
    );
}

/// A task on the two-arm torso whose `grasp` is `grasp` (YAML lines, indented two spaces),
/// written beside its robot's path; returns the one stderr line of `evasolve solve` with the
/// file name, after checking the exit code 2.
fn refused(grasp: &str) -> (String, String) {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("grasp_task.yaml");
    let robot = common::root().join("robots/twin_arm_torso.urdf");
    let text = format!(
        "robot: {}\nend_effector: head_camera\ngravity: [0, 0, -9.81]\nduration: 1\nrate: 50\npath: {{ kind: line, by: [0.01, 0, 0] }}\ntask_space: [x]\ngrasp:\n{grasp}\n",
        robot.display()
    );
    std::fs::write(&file, text).unwrap();
    let out_dir = tmp.path().join("out");
    let o = common::evasolve()
        .args(["solve", file.to_str().unwrap(), "-o", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(!out_dir.exists(), "nothing is written");
    (stderr.trim().to_string(), file.display().to_string())
}

const BOX: &str = "  payload: { mass: 10, box: [0.3, 0.4, 0.3], path: { kind: line, by: [0, 0, 0.05] } }";

#[test]
fn a_hand_not_in_the_robot_is_refused_with_a_suggestion() {
    let (line, file) = refused(&format!("{BOX}\n  hands: [left_hand, right_hnd]"));
    assert!(
        line.starts_with(&format!("error: {file}: line 10, key 'hands': ")),
        "{line}"
    );
    assert!(
        line.contains("no link 'right_hnd'") && line.contains("did you mean 'right_hand'"),
        "{line}"
    );
}

#[test]
fn a_grasp_needs_two_hands_on_two_links() {
    let (line, _) = refused(&format!("{BOX}\n  hands: [left_hand]"));
    assert!(
        line.contains("key 'hands'") && line.contains("at least two hands (got 1)"),
        "{line}"
    );
    let (line, _) = refused(&format!("{BOX}\n  hands: [left_hand, left_hand]"));
    assert!(line.contains("hands 1 and 2 are both link 'left_hand'"), "{line}");
}

#[test]
fn a_payload_needs_a_mass_and_a_shape() {
    let (line, _) = refused(
        "  payload: { box: [0.3, 0.4, 0.3], path: { kind: line, by: [0, 0, 0.05] } }\n  hands: [left_hand, right_hand]",
    );
    assert!(
        line.contains("key 'payload'") && line.contains("needs a 'mass'"),
        "{line}"
    );
    let (line, _) = refused("  payload: { mass: -3, box: [0.3, 0.4, 0.3], path: { kind: line, by: [0, 0, 0.05] } }\n  hands: [left_hand, right_hand]");
    assert!(line.contains("key 'mass'") && line.contains("positive"), "{line}");
    let (line, _) =
        refused("  payload: { mass: 3, path: { kind: line, by: [0, 0, 0.05] } }\n  hands: [left_hand, right_hand]");
    assert!(line.contains("'box'") && line.contains("'inertia'"), "{line}");
}

#[test]
fn degenerate_loops_are_refused_with_the_reason() {
    // The palm is fixed to the wrist link: one rigid body.
    let (line, _) = refused(&format!("{BOX}\n  hands: [right_wrist_link, right_hand]"));
    assert!(line.contains("one rigid body"), "{line}");
    // The forearm is on the chain to the left hand, one joint (the wrist) between them.
    let (line, _) = refused(&format!("{BOX}\n  hands: [left_forearm, left_hand]"));
    assert!(
        line.contains("hand 'left_forearm' is on the chain to hand 'left_hand' with only 1 joint(s)"),
        "{line}"
    );
    // Two upper arms close a loop of four joints (two per shoulder).
    let (line, _) = refused(&format!("{BOX}\n  hands: [left_upper_arm, right_upper_arm]"));
    assert!(
        line.contains("has only 4 joint(s)") && line.contains("locks those joints"),
        "{line}"
    );
}

#[test]
fn grasp_weights_name_hands() {
    let (line, _) = refused(&format!(
        "{BOX}\n  hands: [left_hand, right_hand]\n  weights: {{ left_hnd: 2 }}"
    ));
    assert!(
        line.contains("key 'weights'") && line.contains("did you mean 'left_hand'"),
        "{line}"
    );
}

fn bundled(name: &str) -> evasolve::Task {
    evasolve::task::load(&common::root().join(format!("tasks/{name}.yaml"))).unwrap()
}

/// The bundled two-hand tasks solve, and every check of `verify` passes, the closed chain's
/// among them.
#[test]
fn the_bundled_two_hand_tasks_verify() {
    for name in ["two_hand_box", "two_hand_spartan"] {
        let task = bundled(name);
        assert_eq!(
            task.effectors[0].link,
            task.model.frames[task.grasp.as_ref().unwrap().hands[0].frame].name
        );
        let sol = evasolve::solve::solve(&task).unwrap();
        let v = evasolve::verify::verify(&task, &sol).unwrap();
        let names: Vec<&str> = v.checks.iter().map(|c| c.name.as_str()).collect();
        assert!(v.passed(), "{name}: {:?}", v.checks);
        assert_eq!(
            names.iter().filter(|n| n.starts_with("closed-chain replay")).count(),
            5,
            "{names:?}"
        );
        assert!(v.checks.iter().all(|c| c.ran()), "{name}: {:?}", v.checks);
    }
}

/// The solve's torques against `ID(q, qd, qdd) + sum_i J_i^T w_i` with J formed explicitly, its
/// grips against the payload's momentum balance (finite differences of the payload's momentum
/// along its path, moments about the centre of mass from the hands where the solve put them),
/// and the grips against the SVD pseudo-inverse of the grasp matrix at those hand positions.
#[test]
fn the_two_hand_solve_has_the_formula_torques_and_the_least_norm_grip() {
    let task = bundled("two_hand_box");
    let sol = evasolve::solve::solve(&task).unwrap();
    let (model, n) = (&task.model, task.model.nv());
    let grasp = task.grasp.as_ref().unwrap();
    let k = grasp.hands.len();
    let pay = &grasp.payload;
    let g = task.loads.gravity;
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(n);
    let peak = sol.tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let h = 1e-5;
    for s in (0..sol.len()).step_by(37) {
        let t = sol.time[s];
        let (q, qd, qdd) = (sol.q_at(s), &sol.qd[s * n..(s + 1) * n], &sol.qdd[s * n..(s + 1) * n]);
        let mut tau = vec![0.0; n];
        inverse_dynamics(model, &mut data, q, qd, qdd, &task.loads, &mut tau);
        let grip = &sol.grip[s * k..(s + 1) * k];
        let mut points = Vec::new();
        for (hand, w) in grasp.hands.iter().zip(grip) {
            kinematics::frame_jacobian(model, &data, hand.frame, &mut jac);
            let jt = jac.transpose() * w;
            for j in 0..n {
                tau[j] += jt[j];
            }
            points.push(kinematics::frame_position(model, &data, hand.frame));
        }
        for j in 0..n {
            assert!((tau[j] - sol.tau[s * n + j]).abs() < 1e-12 * peak, "t = {t}, joint {j}");
        }
        // The payload's rate of momentum, by central differences along its path.
        let momentum = |t: f64| {
            let m = pay.path.at(t, &pay.rot0);
            (
                m.vel * pay.mass,
                m.rot * pay.inertia * m.rot.transpose() * m.omega,
                m.pos,
            )
        };
        let ((l0, a0, _), (l1, a1, _), (_, _, c)) = (momentum(t - h), momentum(t + h), momentum(t));
        let required_force = (l1 - l0) / (2.0 * h) - g * pay.mass;
        let required_moment = (a1 - a0) / (2.0 * h);
        let w = split::resultant(&points, &c, grip);
        let scale = required_force.norm() + required_moment.norm();
        assert!((w.fixed_rows::<3>(0) - required_force).norm() < 1e-7 * scale, "t = {t}");
        assert!(
            (w.fixed_rows::<3>(3) - required_moment).norm() < 1e-7 * scale,
            "t = {t}"
        );
        // Least norm: G^+ W at the hands where the solve has them.
        let pinv = grasp_matrix(&points, &c).pseudo_inverse(1e-12).unwrap();
        let expected = pinv * DVector::from_column_slice(w.as_slice());
        for i in 0..k {
            for r in 0..6 {
                assert!(
                    (grip[i][r] - expected[6 * i + r]).abs() < 1e-9 * scale,
                    "t = {t}, hand {i}, row {r}"
                );
            }
        }
    }
    // The trajectory's grip columns are the solution's.
    let csv = evasolve::report::trajectory_csv(&task, &sol);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|c| *c == "grip.right_hand.fz").unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((last[col] - sol.grip[(sol.len() - 1) * k + 1][2]).abs() < 1e-12 * peak.max(1.0));
    // At the start (at rest, no acceleration) the base carries the robot and the payload.
    let first: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let fz = first[header.iter().position(|c| *c == "base.fz").unwrap()];
    let weight = (task.model.total_mass() + pay.mass) * 9.81;
    assert!(
        (fz - weight).abs() < 1e-9 * weight,
        "base.fz {fz} against the weight {weight}"
    );
    // The verdict's base reaction (the summary, sweeps, Python) is the trajectory's, payload
    // included, at every sample.
    let base = evasolve::assess::feasibility::base_reactions(&task, &sol);
    let fx = header.iter().position(|c| *c == "base.fx").unwrap();
    for (line, w) in csv.lines().skip(1).zip(&base) {
        let row: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let csv_w = [w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z];
        for (c, v) in csv_w.iter().enumerate() {
            assert!(
                (row[fx + c] - v).abs() < 1e-12 * weight,
                "base column {c} at t = {}",
                row[0]
            );
        }
    }
    assert!(header.ends_with(&[
        "grip.right_hand.fx",
        "grip.right_hand.fy",
        "grip.right_hand.fz",
        "grip.right_hand.mx",
        "grip.right_hand.my",
        "grip.right_hand.mz"
    ]));
}

/// Holding the Spartan payload with two hands halves the right arm's peak torques of holding it
/// in the right hand alone, and the left arm takes the other half (the mirror image).
#[test]
fn two_hands_share_what_one_hand_carries() {
    let peaks = |name: &str| {
        let task = bundled(name);
        let sol = evasolve::solve::solve(&task).unwrap();
        let n = task.model.nv();
        let peak = move |joint: &str| {
            let j = task.model.dof(joint).unwrap();
            (0..sol.len()).fold(0.0f64, |a, k| a.max(sol.tau[k * n + j].abs()))
        };
        [
            "right_elbow",
            "right_shoulder_flexion",
            "left_elbow",
            "left_shoulder_flexion",
        ]
        .map(peak)
    };
    let (two, one) = (peaks("two_hand_spartan"), peaks("two_hand_spartan_one_hand"));
    for i in 0..2 {
        let ratio = two[i] / one[i];
        assert!(
            (ratio - 0.5).abs() < 0.05,
            "joint {i}: two hands {} vs one {} (ratio {ratio})",
            two[i],
            one[i]
        );
        assert!(
            (two[i + 2] - two[i]).abs() < 0.02 * two[i],
            "left {} vs right {}",
            two[i + 2],
            two[i]
        );
        assert!(
            one[i + 2] < 0.05 * one[i],
            "the free left arm carries (almost) nothing: {} vs {}",
            one[i + 2],
            one[i]
        );
    }
}

/// A streamed two-hand solve allocates a fixed amount on the solving thread however long it
/// runs: the per-sample work (the stacked resolution, the grip split and `J^T w`, the rows with
/// their grip columns) allocates nothing.
#[test]
fn a_two_hand_solve_allocates_a_fixed_amount_whatever_its_length() {
    let root = common::root();
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root.join("tasks/two_hand_box.yaml")).unwrap();
    let text = text.replace("../robots", &root.join("robots").display().to_string());
    let mut counts = Vec::new();
    for rate in [200, 2000] {
        let path = tmp.path().join(format!("box_{rate}.yaml"));
        std::fs::write(&path, text.replace("rate: 200", &format!("rate: {rate}"))).unwrap();
        let task = evasolve::task::load(&path).unwrap();
        let out = tmp.path().join(format!("out_{rate}/trajectory.csv"));
        let mut writer = evasolve::report::TrajectoryWriter::start(&out, &task).unwrap();
        let before = allocations();
        let sol = evasolve::solve::solve_observed(&task, &mut |sol, rows| writer.push(sol, rows)).unwrap();
        counts.push(allocations() - before);
        assert_eq!(sol.len(), 3 * rate + 1);
        writer.finish().unwrap().commit().unwrap();
    }
    assert!(
        counts[1] <= counts[0] + 20,
        "allocations at 200 Hz and 2 kHz: {counts:?}"
    );
}

/// The grasp alone on the four-joint arms of the twin-arm torso: 12 rows for 9 joints.
#[test]
fn a_grasp_with_more_rows_than_joints_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("grasp_rows.yaml");
    let robot = common::root().join("robots/twin_arm_torso.urdf");
    let text = format!(
        "robot: {}\ngravity: [0, 0, -9.81]\nduration: 1\nrate: 50\ngrasp:\n{BOX}\n  hands: [left_hand, right_hand]\n",
        robot.display()
    );
    std::fs::write(&file, text).unwrap();
    let o = common::evasolve()
        .args([
            "solve",
            file.to_str().unwrap(),
            "-o",
            tmp.path().join("out").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("line 7, key 'hands'") && stderr.contains("12 rows") && stderr.contains("9 joints"),
        "{stderr}"
    );
}

/// A public humanoid (Talos, `../shared/robots/`) holds a 2 kg box with both grippers and lifts
/// it: the solve follows both carried frames and every check of `verify` passes.
#[test]
fn talos_lifts_a_box_with_both_grippers() {
    let robot = common::root().join("../shared/robots/talos/talos_reduced.urdf");
    if !robot.exists() {
        eprintln!("skipped the Talos grasp: {} does not exist", robot.display());
        return;
    }
    let text = format!(
        "robot: {}\ngravity: [0, 0, -9.81]\nduration: 2\nrate: 200\ninitial: {{ arm_left_1_joint: 20 deg, arm_left_2_joint: 25 deg, arm_left_4_joint: -100 deg, arm_right_1_joint: -20 deg, arm_right_2_joint: -25 deg, arm_right_4_joint: -100 deg }}\ngrasp:\n  payload: {{ mass: 2, box: [0.2, 0.3, 0.2], path: {{ kind: line, by: [0.03, 0, 0.05] }} }}\n  hands: [gripper_left_base_link, gripper_right_base_link]\nredundancy: {{ method: min-norm, posture: 0.5 }}\n",
        robot.display()
    );
    let task = evasolve::task::parse(&text, "talos_box.yaml", std::path::Path::new("."), "talos_box").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    assert!(sol.effectors.iter().all(|e| e.position_error.iter().all(|&x| x < 1e-9)));
    let v = evasolve::verify::verify(&task, &sol).unwrap();
    assert!(v.passed() && v.checks.iter().all(|c| c.ran()), "{:?}", v.checks);
    // Each gripper holds half the box's weight at the start (the grip is symmetric).
    let up = [sol.grip[0][2], sol.grip[1][2]];
    assert!(up.iter().all(|f| (f - 9.81).abs() < 1e-6), "{up:?}");
}

/// `weights` and `squeeze` through the task file: the payload's balance is unchanged, the
/// heavier-weighted hand takes less, the squeeze is the given force along the line between the
/// hands, and the constrained replay recovers that internal force from the torques alone.
#[test]
fn weights_and_squeeze_change_the_split_not_the_balance() {
    let text = std::fs::read_to_string(common::root().join("tasks/two_hand_box.yaml")).unwrap();
    let plain = evasolve::task::parse(&text, "two_hand_box.yaml", &common::root().join("tasks"), "box").unwrap();
    let text = text.replace(
        "  hands: [left_hand, right_hand]",
        "  hands: [left_hand, right_hand]\n  weights: { right_hand: 3 }\n  squeeze: 12",
    );
    let task = evasolve::task::parse(&text, "two_hand_box.yaml", &common::root().join("tasks"), "box").unwrap();
    let g = task.grasp.as_ref().unwrap();
    assert_eq!((g.weights.clone(), g.squeeze), (vec![1.0, 3.0], 12.0));
    let (a, b) = (
        evasolve::solve::solve(&plain).unwrap(),
        evasolve::solve::solve(&task).unwrap(),
    );
    let mut data = Data::new(&task.model);
    for s in (0..a.len()).step_by(50) {
        kinematics::positions(&task.model, &mut data, b.q_at(s));
        let points: Vec<Vector3<f64>> = g
            .hands
            .iter()
            .map(|h| kinematics::frame_position(&task.model, &data, h.frame))
            .collect();
        let c = g.payload.path.at(b.time[s], &g.payload.rot0).pos;
        let (wa, wb) = (&a.grip[2 * s..2 * s + 2], &b.grip[2 * s..2 * s + 2]);
        let (ra, rb) = (split::resultant(&points, &c, wa), split::resultant(&points, &c, wb));
        assert!((ra - rb).norm() < 1e-9 * ra.norm(), "the balance at sample {s}");
        // Without the squeeze, the weighted split: the right hand (weight 3) takes a third of the left's.
        let mut unsqueezed = [wb[0], wb[1]];
        split::add_squeeze(&points[0], &points[1], -12.0, &mut unsqueezed);
        assert!(
            (unsqueezed[1].norm() - unsqueezed[0].norm() / 3.0).abs() < 0.1 * unsqueezed[0].norm(),
            "sample {s}: {unsqueezed:?}"
        );
        let u = (points[1] - points[0]).normalize();
        let squeeze = (wb[0] - unsqueezed[0]).fixed_rows::<3>(0).into_owned();
        assert!((squeeze - u * 12.0).norm() < 1e-12);
    }
    let v = evasolve::verify::verify(&task, &b).unwrap();
    assert!(v.passed(), "{:?}", v.checks);
}

/// A CSV file as its header and its rows of numbers.
fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// `evasolve solve` of a bundled task into a fresh folder: the folder and the printed table.
fn solve_cli(name: &str) -> (tempfile::TempDir, String) {
    let tmp = tempfile::tempdir().unwrap();
    let o = common::evasolve()
        .arg("solve")
        .arg(format!("tasks/{name}.yaml"))
        .arg("-o")
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (tmp, String::from_utf8(o.stdout).unwrap())
}

/// summary.json's `grip` against the trajectory's `grip.<hand>.*` columns: each hand's peak
/// force and moment magnitudes with their first times and its mean force, recomputed from the
/// CSV; the two mean vertical forces together carry the box's weight (its mean acceleration
/// over a rest-to-rest carry is nil), and the table prints one line per hand.
#[test]
fn the_summary_grip_is_the_trajectorys_grip_columns() {
    let (dir, table) = solve_cli("two_hand_box");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    let (header, rows) = read_csv(&dir.path().join("trajectory.csv"));
    let grip = &summary["grip"];
    assert_eq!(grip["units"]["peak_force"], "N");
    assert_eq!(grip["units"]["peak_moment"], "N m");
    let hands = grip["hands"].as_array().unwrap();
    assert_eq!(hands.len(), 2);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    let mut vertical = 0.0;
    for (h, want) in hands.iter().zip(["left_hand", "right_hand"]) {
        assert_eq!(h["hand"], want);
        let col = |c: &str| header.iter().position(|x| *x == format!("grip.{want}.{c}")).unwrap();
        let cols: Vec<usize> = ["fx", "fy", "fz", "mx", "my", "mz"].iter().map(|c| col(c)).collect();
        let (mut fmax, mut ft, mut mmax, mut mt, mut mean) = (-1.0, 0.0, -1.0, 0.0, [0.0; 3]);
        for r in &rows {
            let v: Vec<f64> = cols.iter().map(|&c| r[c]).collect();
            let f = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let m = (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]).sqrt();
            if f > fmax {
                (fmax, ft) = (f, r[0]);
            }
            if m > mmax {
                (mmax, mt) = (m, r[0]);
            }
            for c in 0..3 {
                mean[c] += v[c] / rows.len() as f64;
            }
        }
        let got = |k: &str, f: &str| h[k][f].as_f64().unwrap();
        assert!(
            close(got("peak_force", "value"), fmax),
            "{want}: {} vs {fmax}",
            got("peak_force", "value")
        );
        assert!(
            close(got("peak_moment", "value"), mmax),
            "{want}: {} vs {mmax}",
            got("peak_moment", "value")
        );
        assert_eq!((got("peak_force", "time"), got("peak_moment", "time")), (ft, mt));
        for c in 0..3 {
            let m = h["mean_force"][c].as_f64().unwrap();
            assert!(
                (m - mean[c]).abs() <= 1e-12 * fmax,
                "{want} mean[{c}]: {m} vs {}",
                mean[c]
            );
        }
        vertical += mean[2];
        let line = format!("grip '{want}': peak force {fmax:.4} N at t = {ft:.3} s");
        assert!(table.contains(&line), "{line} not in\n{table}");
    }
    assert!(
        (vertical - 6.0 * 9.81).abs() < 1e-3,
        "the hands carry {vertical} N of 58.86 N"
    );
}

/// A task without a grasp has a null `grip` in its summary and no grip line in its table.
#[test]
fn a_task_without_a_grasp_has_no_grip_summary() {
    let (dir, table) = solve_cli("arm7_turn_waypoints");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert!(summary["grip"].is_null(), "{}", summary["grip"]);
    assert!(summary["max_path_error"].is_number());
    assert!(!table.contains("grip '"), "{table}");
}
