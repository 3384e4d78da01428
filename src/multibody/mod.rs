//! L1: the multibody model: [`model::Model`] (the constants of a robot: bodies, joints, frames,
//! limits), [`data::Data`] (the workspace one computation writes into, Pinocchio's split), and
//! the edits applied to a model (payloads on links, removed joints).

pub mod base;
pub mod body_record;
pub mod collision;
pub mod data;
pub mod model;
pub mod payload;
pub mod sampling;
