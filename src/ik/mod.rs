//! L3: inverse kinematics: paths and targets, the task-space rows of the end-effectors, the two
//! redundancy resolvers (one system, or strict priority), joint-limit shaping, poses and the
//! reach search.

pub mod effector;
pub mod effector_rows;
pub mod free_base;
pub mod joint_limits;
pub mod least_effort;
pub mod path;
pub mod pose;
pub mod priority;
pub mod reach;
pub mod redundancy;
pub mod settings;
