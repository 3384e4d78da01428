//! The engines allocate nothing once their workspace exists: every call of positions,
//! velocities, accelerations, frame_jacobian, frame_jacobian_dot, inverse_dynamics, mass_matrix
//! and forward_dynamics is counted by a global allocator that wraps the system one.

use crate::common;

use evasolve::algorithm::forward_dynamics::forward_dynamics;
use evasolve::algorithm::kane::{inverse_dynamics, Loads, Wrench};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::algorithm::mass_matrix::mass_matrix;
use evasolve::multibody::model::Model;
use nalgebra::{Matrix6xX, Vector3};
use std::path::PathBuf;

use common::alloc::allocations_in as allocations;

fn robot(file: &str) -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots").join(file);
    evasolve::parsers::urdf::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `n` revolute links in a chain, or with `fork`, in two branches from link `fork`.
fn generated(n: usize, fork: Option<usize>) -> Model {
    let mut s = String::from("<robot name=\"generated\"><link name=\"l0\"/>");
    for i in 1..=n {
        let parent = match fork {
            Some(k) if i == n / 2 + 1 => k,
            _ => i - 1,
        };
        let axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3];
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{parent}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 0.1\"/><axis xyz=\"{axis}\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>"
        ));
    }
    s.push_str("</robot>");
    evasolve::parsers::urdf::parse(&s, "generated.urdf").unwrap()
}

/// Runs every engine on `model` at a few states, the first pass as warm-up; returns the
/// allocations of the later passes, by engine.
fn engine_allocations(model: &Model, frame: &str) -> Vec<(&'static str, u64)> {
    let n = model.nv();
    let f = model.frame(frame).unwrap_or_else(|| panic!("no frame {frame}"));
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(n);
    let mut jdot = Matrix6xX::zeros(n);
    let mut tau = vec![0.0; n];
    let mut qdd_out = vec![0.0; n];
    let mut loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    loads.external.push(Wrench {
        frame: f,
        force: Vector3::new(1.0, -2.0, 0.5),
        moment: Vector3::new(0.1, 0.0, -0.3),
    });
    let states: Vec<[Vec<f64>; 3]> = (0..4)
        .map(|k| {
            let wave = |a: f64| (0..n).map(|j| (a * (j + k + 1) as f64).sin()).collect::<Vec<f64>>();
            [wave(0.7), wave(1.3), wave(2.9)]
        })
        .collect();
    let mut counts = vec![
        ("positions", 0),
        ("velocities", 0),
        ("accelerations", 0),
        ("frame_jacobian", 0),
        ("frame_jacobian_dot", 0),
        ("inverse_dynamics", 0),
        ("mass_matrix", 0),
        ("forward_dynamics", 0),
    ];
    for (pass, [q, qd, qdd]) in states.iter().enumerate() {
        let made = [
            allocations(|| kinematics::positions(model, &mut data, q)),
            allocations(|| kinematics::velocities(model, &mut data, q, qd)),
            allocations(|| kinematics::accelerations(model, &mut data, q, qd, qdd)),
            allocations(|| {
                kinematics::positions(model, &mut data, q);
                kinematics::frame_jacobian(model, &data, f, &mut jac)
            }),
            allocations(|| {
                kinematics::velocities(model, &mut data, q, qd);
                kinematics::frame_jacobian_dot(model, &data, f, &mut jdot)
            }),
            allocations(|| inverse_dynamics(model, &mut data, q, qd, qdd, &loads, &mut tau)),
            allocations(|| mass_matrix(model, &mut data, q)),
            allocations(|| forward_dynamics(model, &mut data, q, qd, &tau, &loads, &mut qdd_out).unwrap()),
        ];
        if pass > 0 {
            for (c, m) in counts.iter_mut().zip(made) {
                c.1 += m;
            }
        }
    }
    counts
}

fn assert_none(name: &str, model: &Model, frame: &str) {
    let counts = engine_allocations(model, frame);
    let bad: Vec<String> = counts
        .iter()
        .filter(|(_, c)| *c > 0)
        .map(|(e, c)| format!("{e}: {c}"))
        .collect();
    assert!(bad.is_empty(), "{name}: allocations after warm-up: {}", bad.join(", "));
}

#[test]
fn the_counter_sees_allocations() {
    let made = allocations(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        drop(v);
    });
    assert_eq!(made, 1);
}

#[test]
fn the_engines_allocate_nothing_on_arm7() {
    assert_none("arm7", &robot("arm7.urdf"), "tool");
}

#[test]
fn the_engines_allocate_nothing_on_twin_arm_torso() {
    // A branching tree with a mimic joint.
    assert_none("twin_arm_torso", &robot("twin_arm_torso.urdf"), "left_hand");
}

#[test]
fn the_engines_allocate_nothing_on_generated_trees() {
    // Each factorisation of the mass matrix: sparse for a branching tree without mimic joints,
    // blocked for a long chain.
    assert_none("tree of 12", &generated(12, Some(2)), "l12");
    assert_none("chain of 60", &generated(60, None), "l60");
}
