//! L2: the rigid-body algorithms, one per file, each `f(&Model, &mut Data, q, ...)`: forward
//! kinematics and Jacobians, Kane's inverse dynamics, the mass matrix, forward dynamics, and the
//! loads at interfaces.

pub mod contact_split;
pub mod forward_dynamics;
pub mod interface_loads;
pub mod kane;
pub mod kinematics;
pub mod mass_matrix;
pub mod momentum;
pub mod regressor;
