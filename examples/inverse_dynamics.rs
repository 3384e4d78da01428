//! Tutorial: load a robot and run inverse dynamics.
//!
//! Reads `robots/arm7.urdf` (a 7-joint spatial arm with a prismatic joint), draws a random state
//! within the joint limits, and computes the joint torques by Kane's method under gravity. Then it
//! checks them by a second route, the equations of motion `tau = M(q) qdd + h(q, qd)`, with the
//! mass matrix from composite rigid bodies and the bias forces `h` (Coriolis, centrifugal and
//! gravity terms), and finally forward dynamics gives back the accelerations from the torques.
//!
//! ```sh
//! cargo run --release --example inverse_dynamics [ROBOT.urdf]
//! ```

use std::path::Path;

use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::{Data, Model};
use nalgebra::{DVector, Vector3};

fn main() -> Result<(), evasolve::Error> {
    let file = std::env::args().nth(1).unwrap_or_else(|| "robots/arm7.urdf".into());
    // A Model holds the robot's constants; a Data is the scratch one computation writes into.
    let model: Model = evasolve::parsers::urdf::load(Path::new(&file))?;
    let mut data = Data::new(&model);
    let nv = model.nv();
    println!("{}: {} degrees of freedom, {} bodies", file, nv, model.bodies.len());

    // A reproducible random state: joint values within the limits, rates in [-1, 1].
    let mut rng = evasolve::multibody::sampling::Rng::new(7);
    let q = rng.joint_values(&model);
    let qd = rng.vec(nv, -1.0, 1.0);
    let qdd = rng.vec(nv, -1.0, 1.0);
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));

    // Kane's method (the paper's Eqs. 17-21): one backward pass over the tree.
    let mut tau = vec![0.0; nv];
    inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);

    // The second route: M(q) qdd + h(q, qd).
    evasolve::algorithm::mass_matrix::mass_matrix(&model, &mut data, &q);
    let mass = data.mass.clone();
    let mut h = vec![0.0; nv];
    evasolve::algorithm::mass_matrix::bias_forces(&model, &mut data, &q, &qd, &loads, &mut h);
    let other = &mass * DVector::from_column_slice(&qdd) + DVector::from_vec(h);

    println!("{:>16} {:>14} {:>14}", "joint", "Kane (N m, N)", "M qdd + h");
    for (k, dof) in model.dofs.iter().enumerate() {
        println!("{:>16} {:>14.6} {:>14.6}", dof.name, tau[k], other[k]);
    }
    let scale = tau.iter().fold(1.0_f64, |m, t| m.max(t.abs()));
    let gap = (0..nv).map(|k| (tau[k] - other[k]).abs()).fold(0.0, f64::max);
    println!("largest difference: {gap:.3e} (relative {:.3e})", gap / scale);
    assert!(gap <= 1e-10 * scale, "Kane and M qdd + h disagree by {gap}");

    // Forward dynamics inverts it: the torques give back the accelerations.
    let mut back = vec![0.0; nv];
    evasolve::algorithm::forward_dynamics::forward_dynamics(&model, &mut data, &q, &qd, &tau, &loads, &mut back)?;
    let drift = (0..nv).map(|k| (back[k] - qdd[k]).abs()).fold(0.0, f64::max);
    println!("forward dynamics gives back qdd to {drift:.3e} rad/s^2");
    assert!(drift < 1e-9, "forward dynamics of the torques: qdd off by {drift}");
    Ok(())
}
