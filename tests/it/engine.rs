//! The engines checked by independent routes: Jacobians against finite differences of forward
//! kinematics, J-dot qd against differences of J qd, Kane against M qdd + h, power balance,
//! forward dynamics against inverse dynamics, and a closed-form two-link arm.

use crate::common;

use common::{random_model, random_q, repo_robots, shared_robots, Rng, Shape};
use evasolve::algorithm::forward_dynamics::forward_dynamics;
use evasolve::algorithm::kane::{inverse_dynamics, kinetic_energy, potential_energy, Loads, Wrench};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::algorithm::mass_matrix::{bias_forces, mass_matrix};
use evasolve::multibody::model::Model;
use evasolve::spatial::rotation_log;
use nalgebra::{DVector, Matrix3xX, Matrix6xX, Vector3};

fn shapes() -> Vec<(u64, Shape)> {
    let mut v = Vec::new();
    for seed in 0..12u64 {
        let links = [3, 7, 15, 40][seed as usize % 4];
        v.push((
            seed,
            Shape {
                links,
                tree: seed % 2 == 1,
                prismatic: true,
                fixed: true,
                mimic: seed % 3 == 0,
            },
        ));
    }
    v
}

/// Every model the checks run on: random chains and trees, the repository's robots, the public
/// robots when present.
fn models() -> Vec<(String, Model)> {
    let mut v: Vec<(String, Model)> = shapes()
        .into_iter()
        .map(|(seed, shape)| {
            (
                format!("random {seed} ({} links)", shape.links),
                random_model(seed, shape),
            )
        })
        .collect();
    for p in repo_robots().into_iter().chain(shared_robots()) {
        let m = evasolve::parsers::urdf::load(&p).unwrap_or_else(|e| panic!("{e}"));
        v.push((p.display().to_string(), m));
    }
    v
}

fn pos(model: &Model, data: &mut Data, q: &[f64], f: usize) -> evasolve::spatial::Pose {
    kinematics::positions(model, data, q);
    kinematics::frame_pose(model, data, f)
}

fn offset(q: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(dir).map(|(a, b)| a + h * b).collect()
}

#[test]
fn jacobian_matches_central_differences_of_forward_kinematics() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = Rng::new(7);
        let n = model.nv();
        let q = random_q(&model, &mut r);
        let mut jac = Matrix6xX::zeros(n);
        let h = 1e-6;
        for f in 0..model.frames.len() {
            kinematics::positions(&model, &mut data, &q);
            kinematics::frame_jacobian(&model, &data, f, &mut jac);
            for k in 0..n {
                let mut e = vec![0.0; n];
                e[k] = 1.0;
                let plus = pos(&model, &mut data, &offset(&q, &e, h), f);
                let minus = pos(&model, &mut data, &offset(&q, &e, -h), f);
                let dp = (plus.pos - minus.pos) / (2.0 * h);
                let dw = rotation_log(&(plus.rot * minus.rot.transpose())) / (2.0 * h);
                let col = jac.column(k);
                let err = (Vector3::new(col[0], col[1], col[2]) - dp).norm()
                    + (Vector3::new(col[3], col[4], col[5]) - dw).norm();
                assert!(
                    err < 1e-7,
                    "{name}: frame {} column {k}: error {err:e}",
                    model.frames[f].name
                );
            }
        }
    }
}

#[test]
fn jacobian_derivative_matches_differences_along_a_motion() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = Rng::new(11);
        let n = model.nv();
        let q = random_q(&model, &mut r);
        let qd = r.vec(n, -1.0, 1.0);
        let zero = vec![0.0; n];
        let (mut jp, mut jm, mut jdot) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n), Matrix6xX::zeros(n));
        let h = 1e-6;
        let qdv = DVector::from_column_slice(&qd);
        for f in 0..model.frames.len() {
            kinematics::positions(&model, &mut data, &offset(&q, &qd, h));
            kinematics::frame_jacobian(&model, &data, f, &mut jp);
            kinematics::positions(&model, &mut data, &offset(&q, &qd, -h));
            kinematics::frame_jacobian(&model, &data, f, &mut jm);
            let fd = (&jp - &jm) / (2.0 * h);
            kinematics::velocities(&model, &mut data, &q, &qd);
            kinematics::frame_jacobian_dot(&model, &data, f, &mut jdot);
            let scale = 1.0 + fd.norm();
            assert!(
                (&jdot - &fd).norm() < 1e-6 * scale,
                "{name}: J-dot of frame {}: {:e}",
                model.frames[f].name,
                (&jdot - &fd).norm()
            );
            // The bias acceleration (qdd = 0) is J-dot qd.
            kinematics::accelerations(&model, &mut data, &q, &qd, &zero);
            let (a, al) = kinematics::frame_acceleration(&model, &data, f);
            let jdqd = &jdot * &qdv;
            let err = (a - Vector3::new(jdqd[0], jdqd[1], jdqd[2])).norm()
                + (al - Vector3::new(jdqd[3], jdqd[4], jdqd[5])).norm();
            assert!(
                err < 1e-9 * scale,
                "{name}: J-dot qd of frame {}: {err:e}",
                model.frames[f].name
            );
        }
    }
}

#[test]
fn com_jacobian_matches_central_differences() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = Rng::new(5);
        let n = model.nv();
        let q = random_q(&model, &mut r);
        let mut jc = Matrix3xX::zeros(n);
        kinematics::positions(&model, &mut data, &q);
        kinematics::com_jacobian(&model, &mut data, &mut jc);
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            kinematics::positions(&model, &mut data, &offset(&q, &e, 1e-6));
            let cp = kinematics::center_of_mass(&model, &data);
            kinematics::positions(&model, &mut data, &offset(&q, &e, -1e-6));
            let cm = kinematics::center_of_mass(&model, &data);
            let fd = (cp - cm) / 2e-6;
            let col = jc.column(k);
            assert!(
                (Vector3::new(col[0], col[1], col[2]) - fd).norm() < 1e-7,
                "{name}: COM column {k}"
            );
        }
    }
}

#[test]
fn kane_matches_mass_matrix_and_bias_forces() {
    let g = Vector3::new(0.3, -9.81, 1.2);
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = Rng::new(3);
        let n = model.nv();
        let q = random_q(&model, &mut r);
        let qd = r.vec(n, -2.0, 2.0);
        let qdd = r.vec(n, -3.0, 3.0);
        let mut loads = Loads::gravity(g);
        let f = model.frames.len() - 1;
        loads.external.push(Wrench {
            frame: f,
            force: Vector3::new(3.0, -1.0, 2.0),
            moment: Vector3::new(0.5, 0.2, -0.4),
        });
        let mut tau = vec![0.0; n];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
        let mut h = vec![0.0; n];
        bias_forces(&model, &mut data, &q, &qd, &loads, &mut h);
        mass_matrix(&model, &mut data, &q);
        let m = data.mass.clone();
        assert!(
            (&m - m.transpose()).norm() <= 1e-12 * m.norm(),
            "{name}: M not symmetric"
        );
        // Column k of M is the torque for qdd = e_k at rest without loads.
        let mut tk = vec![0.0; n];
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            inverse_dynamics(&model, &mut data, &q, &vec![0.0; n], &e, &Loads::default(), &mut tk);
            let err = (DVector::from_column_slice(&tk) - m.column(k)).norm();
            assert!(err <= 1e-10 * (1.0 + m.norm()), "{name}: M column {k}: {err:e}");
        }
        let mq = &m * DVector::from_column_slice(&qdd) + DVector::from_column_slice(&h);
        let err = (mq - DVector::from_column_slice(&tau)).norm();
        assert!(
            err <= 1e-10 * (1.0 + DVector::from_column_slice(&tau).norm()),
            "{name}: Kane vs M qdd + h: {err:e}"
        );
    }
}

#[test]
fn power_balance_along_a_motion() {
    // tau . qd = d/dt (kinetic + potential energy), checked by central differences in time.
    let g = Vector3::new(0.0, 0.0, -9.81);
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = Rng::new(9);
        let n = model.nv();
        let q0 = random_q(&model, &mut r);
        let qd0 = r.vec(n, -1.0, 1.0);
        let qdd = r.vec(n, -2.0, 2.0);
        let state = |t: f64| -> (Vec<f64>, Vec<f64>) {
            let q = (0..n).map(|k| q0[k] + qd0[k] * t + 0.5 * qdd[k] * t * t).collect();
            let qd = (0..n).map(|k| qd0[k] + qdd[k] * t).collect();
            (q, qd)
        };
        let mut energy = |t: f64| {
            let (q, qd) = state(t);
            kinematics::velocities(&model, &mut data, &q, &qd);
            kinetic_energy(&model, &data) + potential_energy(&model, &data, &g)
        };
        let h = 1e-5;
        let de = (energy(h) - energy(-h)) / (2.0 * h);
        let mut tau = vec![0.0; n];
        inverse_dynamics(&model, &mut data, &q0, &qd0, &qdd, &Loads::gravity(g), &mut tau);
        let power: f64 = tau.iter().zip(&qd0).map(|(a, b)| a * b).sum();
        let scale = 1.0 + power.abs() + tau.iter().map(|t| t.abs()).sum::<f64>();
        assert!((power - de).abs() < 1e-6 * scale, "{name}: power {power} vs dE/dt {de}");
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let g = Vector3::new(0.0, -9.81, 0.0);
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut r = Rng::new(13);
        let n = model.nv();
        if model.bodies.iter().any(|b| b.inertia.mass <= 0.0) {
            // A massless moving leaf makes M singular; such robots are checked for the error.
            let mut out = vec![0.0; n];
            let q = random_q(&model, &mut r);
            if forward_dynamics(
                &model,
                &mut data,
                &q,
                &vec![0.0; n],
                &vec![0.0; n],
                &Loads::default(),
                &mut out,
            )
            .is_err()
            {
                continue;
            }
        }
        let q = random_q(&model, &mut r);
        let qd = r.vec(n, -1.0, 1.0);
        let qdd = r.vec(n, -2.0, 2.0);
        let loads = Loads::gravity(g);
        let mut tau = vec![0.0; n];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
        let mut back = vec![0.0; n];
        forward_dynamics(&model, &mut data, &q, &qd, &tau, &loads, &mut back).unwrap_or_else(|e| panic!("{name}: {e}"));
        let err = (DVector::from_column_slice(&back) - DVector::from_column_slice(&qdd)).norm();
        let rel = err / DVector::from_column_slice(&qdd).norm();
        assert!(rel < 1e-10, "{name}: FD(ID(qdd)) relative error {rel:e}");
    }
}

#[test]
fn planar_two_link_arm_matches_the_textbook_torques() {
    // Two links of length l, mass m at the middle, inertia I about the centre, joints about z,
    // gravity along -y. Closed form (e.g. Spong, Robot Modeling and Control, Sec. 7.3).
    let (m1, m2, l1, l2, i1, i2) = (2.0, 1.5, 0.8, 0.6, 0.11, 0.05);
    let urdf = format!(
        r#"<robot name="two_link">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="{c1} 0 0"/><mass value="{m1}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="{i1}" iyz="0" izz="{i1}"/></inertial></link>
  <link name="b"><inertial><origin xyz="{c2} 0 0"/><mass value="{m2}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{i2}"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="{l1} 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
</robot>"#,
        c1 = l1 / 2.0,
        c2 = l2 / 2.0
    );
    let model = evasolve::parsers::urdf::parse(&urdf, "two_link.urdf").unwrap();
    let mut data = Data::new(&model);
    let (lc1, lc2, g) = (l1 / 2.0, l2 / 2.0, 9.81);
    let (q, qd, qdd): ([f64; 2], [f64; 2], [f64; 2]) = ([0.4, -0.9], [0.7, 1.3], [-0.5, 2.0]);
    let c2 = q[1].cos();
    let s2 = q[1].sin();
    let d11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
    let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    let d22 = m2 * lc2 * lc2 + i2;
    let hh = -m2 * l1 * lc2 * s2;
    let g1 = (m1 * lc1 + m2 * l1) * g * q[0].cos() + m2 * lc2 * g * (q[0] + q[1]).cos();
    let g2 = m2 * lc2 * g * (q[0] + q[1]).cos();
    let t1 = d11 * qdd[0] + d12 * qdd[1] + 2.0 * hh * qd[0] * qd[1] + hh * qd[1] * qd[1] + g1;
    let t2 = d12 * qdd[0] + d22 * qdd[1] - hh * qd[0] * qd[0] + g2;
    let mut tau = [0.0; 2];
    inverse_dynamics(
        &model,
        &mut data,
        &q,
        &qd,
        &qdd,
        &Loads::gravity(Vector3::new(0.0, -g, 0.0)),
        &mut tau,
    );
    assert!(
        (tau[0] - t1).abs() < 1e-12 && (tau[1] - t2).abs() < 1e-12,
        "{tau:?} vs [{t1}, {t2}]"
    );
}

#[test]
fn fixed_joint_lumping_keeps_mass_and_centre_of_mass() {
    // Independent route: every URDF link's own inertial placed through its frame, unlumped.
    let mut files: Vec<(String, String)> = shapes()
        .into_iter()
        .map(|(seed, shape)| (format!("random {seed}"), common::random_urdf(seed, shape)))
        .collect();
    for p in repo_robots().into_iter().chain(shared_robots()) {
        files.push((p.display().to_string(), std::fs::read_to_string(&p).unwrap()));
    }
    for (name, text) in files {
        let model = evasolve::parsers::urdf::parse(&text, &name).unwrap();
        let raw = urdf_rs::read_from_string(&text).unwrap();
        let mut data = Data::new(&model);
        let mut r = Rng::new(1);
        let q = random_q(&model, &mut r);
        kinematics::positions(&model, &mut data, &q);
        let (mut mass, mut first) = (0.0, Vector3::zeros());
        for link in &raw.links {
            let f = model.frame(&link.name).unwrap();
            let pose = kinematics::frame_pose(&model, &data, f);
            let c = pose.point(&Vector3::from(link.inertial.origin.xyz.0));
            mass += link.inertial.mass.value;
            first += c * link.inertial.mass.value;
        }
        assert!((model.total_mass() - mass).abs() < 1e-9 * (1.0 + mass), "{name}: mass");
        if mass > 0.0 {
            let c = kinematics::center_of_mass(&model, &data);
            assert!(
                (c - first / mass).norm() < 1e-9,
                "{name}: centre of mass {c:?} vs {:?}",
                first / mass
            );
        }
    }
}

/// The solver's shortcuts give what the full passes give: velocities and accelerations on the
/// poses of one `positions` pass, torques on them, and the poses of the controlled chain alone
/// (every frame, so every chain of the model is tried).
#[test]
fn passes_on_shared_poses_match_the_full_passes() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    for ((name, model), state) in models().into_iter().flat_map(|m| (0..3).map(move |s| (m.clone(), s))) {
        let n = model.nv();
        let mut r = Rng::new(17 + state);
        let q = random_q(&model, &mut r);
        let qd = r.vec(n, -2.0, 2.0);
        let qdd = r.vec(n, -3.0, 3.0);
        let loads = Loads::gravity(g);
        let (mut full, mut shared) = (Data::new(&model), Data::new(&model));
        let close = |a: &Vector3<f64>, b: &Vector3<f64>, what: &str, i: usize| {
            let err = (a - b).norm();
            assert!(err <= 1e-12 * (1.0 + b.norm()), "{name}: {what} of body {i}: {err:e}");
        };

        kinematics::accelerations(&model, &mut full, &q, &qd, &qdd);
        kinematics::positions(&model, &mut shared, &q);
        kinematics::velocities_at_poses(&model, &mut shared, &qd);
        for i in 0..model.bodies.len() {
            close(&shared.omega[i], &full.omega[i], "angular velocity", i);
            close(&shared.vel[i], &full.vel[i], "velocity", i);
        }
        kinematics::accelerations_at_poses(&model, &mut shared, &qd, &qdd);
        for i in 0..model.bodies.len() {
            close(&shared.alpha[i], &full.alpha[i], "angular acceleration", i);
            close(&shared.acc[i], &full.acc[i], "acceleration", i);
        }

        let (mut tau, mut tau_shared) = (vec![0.0; n], vec![0.0; n]);
        inverse_dynamics(&model, &mut full, &q, &qd, &qdd, &loads, &mut tau);
        kinematics::positions(&model, &mut shared, &q);
        evasolve::algorithm::kane::inverse_dynamics_at_poses(&model, &mut shared, &qd, &qdd, &loads, &mut tau_shared);
        let scale = 1.0 + tau.iter().map(|t| t.abs()).fold(0.0, f64::max);
        for j in 0..n {
            assert!(
                (tau[j] - tau_shared[j]).abs() <= 1e-12 * scale,
                "{name}: torque {j}: {} vs {}",
                tau_shared[j],
                tau[j]
            );
        }

        for f in 0..model.frames.len() {
            let chain = kinematics::chain_to(&model, f);
            // Root first, each body after its parent, ending at the frame's body.
            assert_eq!(
                chain.last().copied(),
                model.frames[f].body,
                "{name}: chain of frame {f}"
            );
            for w in chain.windows(2) {
                assert_eq!(model.bodies[w[1]].parent, Some(w[0]), "{name}: chain of frame {f}");
            }
            let mut part = Data::new(&model);
            kinematics::positions_of_chain(&model, &mut part, &q, &chain);
            let (a, b) = (
                kinematics::frame_pose(&model, &part, f),
                kinematics::frame_pose(&model, &full, f),
            );
            assert!(
                (a.pos - b.pos).norm() <= 1e-12 * (1.0 + b.pos.norm()) && (a.rot - b.rot).norm() <= 1e-12,
                "{name}: frame {f}"
            );
            let (mut ja, mut jb) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n));
            kinematics::frame_jacobian(&model, &part, f, &mut ja);
            kinematics::frame_jacobian(&model, &full, f, &mut jb);
            let scale = 1.0 + jb.norm();
            assert!((ja - jb).norm() <= 1e-12 * scale, "{name}: Jacobian of frame {f}");
        }
    }
}
