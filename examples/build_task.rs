//! Tutorial: build a task from code and solve it.
//!
//! The paper's task (the suited astronaut moves the 1201.4 kg Spartan payload around a 7.5 cm
//! circle in 20 s, microgravity) built with `TaskBuilder` instead of read from
//! `tasks/spartan_circle.yaml`: the same keys, set one by one, checked as a task file is. It
//! solves the task, prints the peak torques, and checks the solution three ways: the hand stays
//! on the circle, the torques are those of a fresh inverse dynamics at the solved states, and the
//! task file gives the same motion. Then a variant: a larger circle from the same builder, the
//! URDF not read again.
//!
//! ```sh
//! cargo run --release --example build_task
//! ```

use std::path::Path;

use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::task::TaskBuilder;
use evasolve::Data;
use nalgebra::Vector3;

fn main() -> Result<(), evasolve::Error> {
    let model = evasolve::parsers::urdf::load(Path::new("robots/astronaut_emu.urdf"))?;
    let mut builder = TaskBuilder::new(&model, "hand_com");
    builder
        .name("circle_from_code")
        .gravity([0.0, 0.0, 0.0])
        .duration(20.0)
        .rate(100.0)
        .task_space(&["x", "y"])
        .circle(0.075, Some(20.0), "xy");
    // The paper's Table 1 posture, in radians (a task file would say `21 deg`).
    for (joint, deg) in [
        ("ankle", 21.0),
        ("knee", 47.0),
        ("hip", -52.0),
        ("shoulder", 44.0),
        ("elbow", 130.0),
        ("wrist", -28.0),
    ] {
        builder.initial(joint, f64::to_radians(deg));
    }
    let task = builder.build()?;
    let solution = evasolve::solve::solve(&task)?;
    let nv = solution.nv;
    println!(
        "{}: {} samples over {} s, {} joints",
        task.name,
        solution.len(),
        task.duration,
        nv
    );

    // 1. On the circle: the path error, and the hand's farthest excursion is the diameter.
    let path_error = solution.position_error.iter().fold(0.0, |m: f64, e| m.max(*e));
    let start = solution.ee[0];
    let across = solution.ee.iter().map(|p| (p - start).norm()).fold(0.0, f64::max);
    println!("largest path error {path_error:.2e} m; the hand goes {across:.6} m across (2 r = 0.15 m)");
    assert!(path_error < 1e-9, "the hand left the circle by {path_error} m");
    assert!(
        (across - 0.15).abs() < 1e-6,
        "the circle's diameter came out {across} m"
    );

    // 2. The torques against inverse dynamics recomputed at every solved state.
    let mut data = Data::new(&model);
    let loads = Loads::gravity(Vector3::zeros());
    let mut tau = vec![0.0; nv];
    let mut peak = vec![0.0_f64; nv];
    let mut gap = 0.0_f64;
    for k in 0..solution.len() {
        let row = k * nv..(k + 1) * nv;
        inverse_dynamics(
            &model,
            &mut data,
            &solution.q[row.clone()],
            &solution.qd[row.clone()],
            &solution.qdd[row.clone()],
            &loads,
            &mut tau,
        );
        for j in 0..nv {
            gap = gap.max((tau[j] - solution.tau[k * nv + j]).abs());
            peak[j] = peak[j].max(tau[j].abs());
        }
    }
    for (dof, p) in model.dofs.iter().zip(&peak) {
        println!("  {:<9} peak |tau| {:7.3} N m", dof.name, p);
    }
    let scale = peak.iter().fold(0.0, |m: f64, p| m.max(*p));
    println!("solved torques against a fresh inverse dynamics: {gap:.2e} N m");
    assert!(
        gap <= 1e-12 * scale,
        "solved and recomputed torques differ by {gap} N m"
    );
    // The paper's task needs 16.4 N m at the ankle (see the book's "Reproducing the paper").
    assert!((peak[0] - 16.415).abs() < 0.01, "ankle peak {} N m", peak[0]);

    // 3. The task file with the same keys gives the same motion.
    let from_file = evasolve::solve::solve(&evasolve::task::load(Path::new("tasks/spartan_circle.yaml"))?)?;
    let dq = solution
        .q
        .iter()
        .zip(&from_file.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("against tasks/spartan_circle.yaml: joint angles within {dq:.2e} rad");
    assert!(dq < 1e-12, "the builder's task and the file's differ by {dq} rad");

    // A variant: a 10 cm circle, the URDF not read again.
    builder.set("path.radius", 0.10)?;
    let larger = evasolve::solve::solve(&builder.build()?)?;
    let ankle = (0..larger.len()).map(|k| larger.tau[k * nv].abs()).fold(0.0, f64::max);
    println!("a 10 cm circle: ankle peak {ankle:.3} N m");
    // In microgravity the torques are inertial and grow with the radius.
    assert!(ankle > peak[0], "a larger circle should need more ankle torque");
    Ok(())
}
