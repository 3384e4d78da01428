//! evasolve: redundant inverse kinematics and Kane inverse dynamics for kinematic chains and
//! trees read from URDF.
//!
//! The pipeline, one module a step: [`urdf`] reads and checks a robot into a [`tree::Model`];
//! [`kinematics`] gives poses, Jacobians and their derivatives; [`kane`] the inverse dynamics;
//! [`dynamics`] the mass matrix and forward dynamics; [`task`], [`redundancy`] and [`solve`] the
//! redundant inverse kinematics over time; [`verify`] the replays.
//!
//! ```
//! use evasolve::kane::{inverse_dynamics, Loads};
//! use evasolve::kinematics::Data;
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

pub mod bench;
pub mod body;
pub mod cholesky;
pub mod dynamics;
pub mod error;
pub mod inspect;
pub mod kane;
pub mod kinematics;
pub mod motion;
pub mod output;
pub mod path;
pub mod plot;
pub mod pose;
pub mod reach;
pub mod redundancy;
pub mod report;
pub mod run;
pub mod solve;
pub mod spatial;
pub mod task;
pub mod tree;
pub mod urdf;
pub mod verify;

pub use error::{Error, Result};
