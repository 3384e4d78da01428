//! evasolve: redundant inverse kinematics and Kane inverse dynamics for kinematic chains and
//! trees read from URDF.
//!
//! The folders are layers, bottom up: [`util`], [`spatial`], [`linalg`] and [`units`] the
//! vocabulary; [`multibody`] the [`Model`] (a robot's constants) and its [`Data`] (the scratch
//! one computation writes into), built by [`parsers::urdf`], with [`human`] for what is specific
//! to astronauts; [`algorithm`] the rigid-body algorithms ([`algorithm::kinematics`],
//! [`algorithm::kane`], [`algorithm::mass_matrix`], [`algorithm::forward_dynamics`]); [`ik`] and
//! [`grasp`] the redundancy resolution; [`task`] the problem; [`solve`] the time loop into a
//! [`Solution`]; [`assess`] and [`verify`] its judgement and replays (a [`Verification`]);
//! [`report`], [`animation`] and [`sweep`] the outputs. Every failure is an [`Error`], its
//! numerical kinds typed.
//!
//! Load a robot, solve a task and verify it:
//!
//! ```
//! use std::path::Path;
//!
//! let model = evasolve::parsers::urdf::load(Path::new("robots/astronaut_emu.urdf"))?;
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
//! use evasolve::algorithm::kane::{inverse_dynamics, Loads};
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
//! let model = evasolve::parsers::urdf::parse(urdf, "arm.urdf").unwrap();
//! let mut data = Data::new(&model);
//! let mut tau = [0.0];
//! // At rest, arm horizontal, accelerating at 1 rad/s^2: tau = m l^2 qdd + m g l.
//! inverse_dynamics(&model, &mut data, &[0.0], &[0.0], &[1.0], &Loads::gravity(Vector3::new(0.0, -9.81, 0.0)), &mut tau);
//! assert!((tau[0] - (2.0 * 0.25 * 1.0 + 2.0 * 9.81 * 0.5)).abs() < 1e-12);
//! ```

// Index loops mirror the equations (sums over joints and task rows) and run on preallocated
// slices; argument lists follow the algorithms' inputs.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

// The layers, bottom up (docs/src/dev/architecture.md; tests/it/architecture.rs enforces them).
pub mod error;
pub mod linalg;
pub mod spatial;
pub mod units;
pub mod util;

pub mod human;
pub mod multibody;
pub mod parsers;

pub mod algorithm;

pub mod grasp;
pub mod ik;

pub mod task;

pub mod solve;

pub mod assess;
pub mod verify;

pub mod optimize;

pub mod animation;
pub mod plot;
pub mod report;
pub mod sweep;

#[doc(hidden)]
#[cfg(feature = "cli")]
pub mod cli;

pub use error::{Error, Result};
pub use multibody::data::Data;
pub use multibody::model::Model;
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
