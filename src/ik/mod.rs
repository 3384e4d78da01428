//! L3: inverse kinematics: paths and targets, the task-space rows of the end-effectors, the two
//! redundancy resolvers (one system, or strict priority), joint-limit shaping, poses and the
//! reach search.

pub mod path;
pub mod effector_rows;
pub mod redundancy;
pub mod priority;
pub mod joint_limits;
pub mod reach;
pub mod pose;
