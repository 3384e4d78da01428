//! Interface loads checked without Kane's backward pass: the base reaction is the rate of change
//! of the whole robot's momentum minus gravity and the external loads; the wrench across a fixed
//! joint is the same balance over the links and bodies on its child side; across a moving joint
//! its projection on the axis is the joint's torque.

use crate::common;

use common::{random_model, random_q, repo_robots, shared_robots, Rng, Shape};
use evasolve::algorithm::interface_loads::{Interfaces, Wrench};
use evasolve::algorithm::kane::{inverse_dynamics, Loads, Wrench as Load};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::multibody::model::{Inertia, JointRole, Model};
use nalgebra::Vector3;

/// Mass times the centre-of-mass acceleration and the rate of change of angular momentum about
/// the world origin of `inertia` (in frame coordinates) fixed at `offset` in body `body` (at rest
/// for the base), from the forward pass's accelerations alone.
fn momentum_rate(
    data: &Data,
    body: Option<usize>,
    offset: &evasolve::spatial::Pose,
    inertia: &Inertia,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let pose = match body {
        Some(b) => data.pose[b].compose(offset),
        None => *offset,
    };
    let c = pose.point(&inertia.com);
    let (w, al, a) = match body {
        Some(b) => {
            let r = c - data.pose[b].pos;
            let (w, al) = (data.omega[b], data.alpha[b]);
            (w, al, data.acc[b] + al.cross(&r) + w.cross(&w.cross(&r)))
        }
        None => (Vector3::zeros(), Vector3::zeros(), Vector3::zeros()),
    };
    let i = pose.rot * inertia.tensor * pose.rot.transpose();
    let p_dot = a * inertia.mass;
    let l_dot = c.cross(&p_dot) + i * al + w.cross(&(i * w));
    (p_dot, l_dot, c)
}

/// The balance `sum (p', L') - gravity - loads` over the frames `frames` (each by its own
/// inertia), moment about `o`.
fn balance(model: &Model, data: &Data, loads: &Loads, frames: &[usize], o: &Vector3<f64>) -> Wrench {
    let mut w = Wrench::default();
    for &f in frames {
        let fr = &model.frames[f];
        let (p_dot, l_dot, c) = momentum_rate(data, fr.body, &fr.offset, &fr.inertia);
        let weight = loads.gravity * fr.inertia.mass;
        w.force += p_dot - weight;
        // About o: L'_o = L'_0 - o x p', and the weight acts at c.
        w.moment += l_dot - o.cross(&p_dot) - (c - o).cross(&weight);
    }
    for e in &loads.external {
        if frames.contains(&e.frame) {
            let p = kinematics::frame_position(model, data, e.frame);
            w.force -= e.force;
            w.moment -= e.moment + (p - o).cross(&e.force);
        }
    }
    w
}

/// Every frame below `top` in the link tree, `top` included.
fn below(model: &Model, top: usize) -> Vec<usize> {
    let mut out = vec![top];
    let mut k = 0;
    while k < out.len() {
        let name = model.frames[out[k]].name.clone();
        for j in model.joints.iter().filter(|j| j.parent == name) {
            out.push(model.frame(&j.child).unwrap());
        }
        k += 1;
    }
    out
}

fn close(a: &Wrench, b: &Wrench, scale: f64) -> bool {
    (a.force - b.force).norm() <= 1e-9 * scale && (a.moment - b.moment).norm() <= 1e-9 * scale
}

fn models() -> Vec<(String, Model)> {
    let mut v: Vec<(String, Model)> = repo_robots()
        .into_iter()
        .chain(shared_robots())
        .map(|p| (p.display().to_string(), evasolve::parsers::urdf::load(&p).unwrap()))
        .collect();
    for seed in 0..8u64 {
        let shape = Shape {
            links: [4, 9, 16, 30][seed as usize % 4],
            tree: seed % 2 == 0,
            prismatic: true,
            fixed: true,
            mimic: seed % 3 == 0,
        };
        v.push((format!("random {seed}"), random_model(seed, shape)));
    }
    v
}

#[test]
fn every_interface_balances_the_momentum_of_its_child_side() {
    let mut rng = Rng::new(7);
    let mut fixed_checked = 0;
    for (name, model) in models() {
        let n = model.nv();
        let joints: Vec<String> = model.joints.iter().map(|j| j.name.clone()).collect();
        let interfaces = Interfaces::new(&model, &joints).unwrap();
        let mut data = Data::new(&model);
        let mut wrenches = vec![Wrench::default(); joints.len()];
        let mut tau = vec![0.0; n];
        for _ in 0..4 {
            let q = random_q(&model, &mut rng);
            let qd = rng.vec(n, -1.0, 1.0);
            let qdd = rng.vec(n, -1.0, 1.0);
            let mut loads = Loads::gravity(Vector3::new(0.3, -9.81, 1.2));
            for f in [0, model.frames.len() / 2, model.frames.len() - 1] {
                loads.external.push(Load {
                    frame: f,
                    force: Vector3::from_vec(rng.vec(3, -20.0, 20.0)),
                    moment: Vector3::from_vec(rng.vec(3, -5.0, 5.0)),
                });
            }
            inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
            let base = interfaces.compute(&model, &data, &loads, &mut wrenches);
            let scale = 1.0 + model.total_mass() * 30.0 + tau.iter().fold(0.0f64, |a, t| a.max(t.abs()));
            // The world holds the whole robot.
            let all: Vec<usize> = (0..model.frames.len()).collect();
            let expected = balance(&model, &data, &loads, &all, &Vector3::zeros());
            assert!(close(&base, &expected, scale), "{name}: base {base:?} vs {expected:?}");
            for (j, w) in model.joints.iter().zip(&wrenches) {
                let child = model.frame(&j.child).unwrap();
                let o = kinematics::frame_position(&model, &data, child);
                let expected = balance(&model, &data, &loads, &below(&model, child), &o);
                assert!(
                    close(w, &expected, scale),
                    "{name}: joint {} {w:?} vs {expected:?}",
                    j.name
                );
                if let JointRole::Dof(d) = j.role {
                    // Projected on the axis: the joint's torque (no mimic follows it, or their
                    // share is added on top).
                    let follows = model.bodies.iter().filter(|b| b.dof == d).count();
                    if follows == 1 {
                        let b = model.dofs[d].body;
                        let s = data.axis[b];
                        let along = if model.dofs[d].kind.is_rotational() {
                            s.dot(&w.moment)
                        } else {
                            s.dot(&w.force)
                        };
                        assert!(
                            (along - tau[d]).abs() <= 1e-9 * scale,
                            "{name}: {} {along} vs {}",
                            j.name,
                            tau[d]
                        );
                    }
                } else if j.role == JointRole::Fixed {
                    fixed_checked += 1;
                }
            }
        }
    }
    assert!(fixed_checked > 20, "only {fixed_checked} fixed joints checked");
}

#[test]
fn an_unknown_joint_is_named() {
    let model = evasolve::parsers::urdf::load(&common::root().join("robots/astronaut_emu.urdf")).unwrap();
    let e = Interfaces::new(&model, &["wirst".to_string()]).unwrap_err();
    assert!(
        e.contains("no joint 'wirst'") && e.contains("did you mean 'wrist'"),
        "{e}"
    );
}

#[test]
fn the_astronaut_at_rest_under_gravity_is_held_by_its_weight() {
    let model = evasolve::parsers::urdf::load(&common::root().join("robots/astronaut_emu.urdf")).unwrap();
    let interfaces = Interfaces::new(&model, &["payload_grasp".to_string()]).unwrap_or_else(|_| {
        let fixed: Vec<String> = model
            .joints
            .iter()
            .filter(|j| j.role == JointRole::Fixed)
            .map(|j| j.name.clone())
            .collect();
        panic!("fixed joints: {fixed:?}")
    });
    let mut data = Data::new(&model);
    let n = model.nv();
    let g = Vector3::new(0.0, -9.81, 0.0);
    let loads = Loads::gravity(g);
    let q = vec![0.3, 0.8, -0.9, 0.7, 2.2, -0.4];
    let mut tau = vec![0.0; n];
    inverse_dynamics(&model, &mut data, &q, &vec![0.0; n], &vec![0.0; n], &loads, &mut tau);
    let mut w = [Wrench::default()];
    let base = interfaces.compute(&model, &data, &loads, &mut w);
    // Statics: the foot restraint carries the weight of the whole body and payload...
    assert!((base.force - (-g * model.total_mass())).norm() < 1e-9 * model.total_mass() * 9.81);
    // ...and the grasp the payload's alone (1201.4 kg), straight up.
    let payload = &model.frames[model.frame("payload").unwrap()].inertia;
    assert!((payload.mass - 1201.4).abs() < 1e-9);
    assert!(
        (w[0].force - (-g * payload.mass)).norm() < 1e-9 * 1201.4 * 9.81,
        "{:?}",
        w[0]
    );
}

#[test]
fn the_trajectory_carries_suit_efforts_base_and_interface_loads() {
    // The paper's task with the example suit and two interfaces: a moving joint (the wrist) and
    // the fixed grasp of the payload.
    let root = common::root();
    let text = std::fs::read_to_string(root.join("tasks/spartan_circle.yaml"))
        .unwrap()
        .replace("rate: 100", "rate: 10")
        + "suit: ../robots/emu_suit.example.yaml\ninterface_loads: [wrist, payload_grasp]\n";
    let task = evasolve::task::parse(&text, "spartan.yaml", &root.join("tasks"), "spartan").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let csv = evasolve::report::trajectory_csv(&task, &sol);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name}"))
    };
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let model = &task.model;
    let mut data = Data::new(model);
    let n = model.nv();
    let mut tau = vec![0.0; n];
    let wrist = model.dof("wrist").unwrap();
    for (k, r) in rows.iter().enumerate() {
        let q = &sol.q[k * n..(k + 1) * n];
        for (d, dof) in model.dofs.iter().enumerate() {
            let suit = task.suit.torque(d, q[d], sol.qd[k * n + d]);
            assert_eq!(r[col(&format!("suit.{}", dof.name))], suit);
            assert_eq!(r[col(&format!("effort.{}", dof.name))], sol.tau[k * n + d] + suit);
        }
        // The wrist's interface wrench, projected on its axis, is its torque.
        inverse_dynamics(
            model,
            &mut data,
            q,
            &sol.qd[k * n..(k + 1) * n],
            &sol.qdd[k * n..(k + 1) * n],
            &task.loads,
            &mut tau,
        );
        let m = Vector3::new(
            r[col("load.wrist.mx")],
            r[col("load.wrist.my")],
            r[col("load.wrist.mz")],
        );
        let s = data.axis[model.dofs[wrist].body];
        assert!(
            (s.dot(&m) - tau[wrist]).abs() < 1e-9 * (1.0 + tau[wrist].abs()),
            "t = {}",
            r[0]
        );
        // The grasp carries the payload's inertia force: microgravity, so m a_c of the payload.
        let f = Vector3::new(
            r[col("load.payload_grasp.fx")],
            r[col("load.payload_grasp.fy")],
            r[col("load.payload_grasp.fz")],
        );
        let all: Vec<usize> = vec![model.frame("payload").unwrap()];
        let o = kinematics::frame_position(model, &data, all[0]);
        let expected = balance(model, &data, &task.loads, &all, &o);
        assert!(
            (f - expected.force).norm() < 1e-9 * (1.0 + expected.force.norm()),
            "t = {}: {f:?} vs {:?}",
            r[0],
            expected.force
        );
        // The base reaction: the whole robot's momentum rate.
        let b = Vector3::new(r[col("base.fx")], r[col("base.fy")], r[col("base.fz")]);
        let whole: Vec<usize> = (0..model.frames.len()).collect();
        let expected = balance(model, &data, &task.loads, &whole, &Vector3::zeros());
        assert!((b - expected.force).norm() < 1e-9 * (1.0 + expected.force.norm()));
    }
    // The suit is felt: the efforts differ from the rigid-body torques.
    assert!(rows
        .iter()
        .any(|r| (r[col("effort.elbow")] - r[col("tau.elbow")]).abs() > 1.0));
}
