//! evasolve: redundant inverse kinematics and Kane inverse dynamics for kinematic chains and
//! trees read from URDF.
//!
//! The pipeline, one module a step: [`urdf`] reads and checks a robot into a [`Model`] (its
//! constants); [`Data`] is the scratch one computation writes into; [`kinematics`] gives poses,
//! Jacobians and their derivatives; [`kane`] the inverse dynamics; [`mass_matrix`] and
//! [`forward_dynamics`] the equations of motion; [`task`], [`redundancy`] and [`solve`] the
//! redundant inverse kinematics over time into a [`Solution`], with [`grasp`] for a payload
//! held by several hands; [`verify`] the replays into a
//! [`Verification`]; [`report`] the trajectory columns and the summary. Every failure is an
//! [`Error`], its numerical kinds typed.
//!
//! Load a robot, solve a task and verify it:
//!
//! ```
//! use std::path::Path;
//!
//! let model = evasolve::urdf::load(Path::new("robots/astronaut_emu.urdf"))?;
//! assert_eq!(model.nv(), 6);
//! // The paper's circle at 20 samples per second (the file gives 100).
//! let text = std::fs::read_to_string("tasks/spartan_circle.yaml").unwrap().replace("rate: 100", "rate: 20");
//! let task = evasolve::task::parse(&text, "spartan_circle.yaml", Path::new("tasks"), "spartan_circle")?;
//! let solution = evasolve::solve::solve(&task)?;
//! assert_eq!(solution.len(), 401);
//! // The hand stays on the circle...
//! assert!(solution.position_error.iter().all(|e| *e < 1e-9));
//! // ...and the replays agree with the solution.
//! let verification: evasolve::Verification = evasolve::verify::verify(&task, &solution)?;
//! assert!(verification.passed());
//! # Ok::<(), evasolve::Error>(())
//! ```
//!
//! The engines one call at a time:
//!
//! ```
//! use evasolve::kane::{inverse_dynamics, Loads};
//! use evasolve::Data;
//! use nalgebra::Vector3;
//!
//! // A point mass of 2 kg on a 0.5 m massless arm, turning about z, under gravity along -y.
//! let urdf = r#"<robot name="arm">
//!   <link name="base"/>
//!   <link name="tip"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
//!   <joint name="j" type="continuous"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/></joint>
//! </robot>"#;
//! let model = evasolve::urdf::parse(urdf, "arm.urdf").unwrap();
//! let mut data = Data::new(&model);
//! let mut tau = [0.0];
//! // At rest, arm horizontal, accelerating at 1 rad/s^2: tau = m l^2 qdd + m g l.
//! inverse_dynamics(&model, &mut data, &[0.0], &[0.0], &[1.0], &Loads::gravity(Vector3::new(0.0, -9.81, 0.0)), &mut tau);
//! assert!((tau[0] - (2.0 * 0.25 * 1.0 + 2.0 * 9.81 * 0.5)).abs() < 1e-12);
//! ```

// Index loops mirror the equations (sums over joints and task rows) and run on preallocated
// slices; argument lists follow the algorithms' inputs.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

pub mod animation;
pub mod body;
pub mod capacity;
pub mod data;
pub mod dense_cholesky;
pub mod effector_rows;
pub mod error;
pub mod feasibility;
pub mod forward_dynamics;
pub mod grasp;
pub mod interface_loads;
pub mod joint_limits;
pub mod kane;
pub mod kinematics;
pub mod mass_matrix;
pub mod model;
pub mod output;
pub mod path;
pub mod payload;
pub mod pose;
pub mod priority;
pub mod reach;
pub mod redundancy;
pub mod report;
pub mod sampling;
pub mod solve;
pub mod spatial;
pub mod suit;
pub mod sweep;
pub mod task;
mod task_cholesky;
mod tree_cholesky;
pub mod units;
pub mod urdf;
pub mod verify;

#[doc(hidden)]
pub mod cli;

pub use data::Data;
pub use error::{Error, Result};
pub use model::Model;
pub use solve::Solution;
pub use task::Task;
pub use verify::Replay as Verification;

/// The README's and the book's Rust examples (docs/src/), compiled and run as doctests so that
/// they stay true: one item per chapter with Rust blocks (`.ci/check_book.py` checks the list).
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
/// docs/src/task/payload.md
#[doc = include_str!("../docs/src/task/payload.md")]
#[cfg(doctest)]
pub struct BookTaskPayload;
/// docs/src/task/program.md
#[doc = include_str!("../docs/src/task/program.md")]
#[cfg(doctest)]
pub struct BookTaskProgram;
