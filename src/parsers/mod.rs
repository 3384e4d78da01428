//! L1: readers of files: URDF into a [`crate::multibody::model::Model`], and motion tables
//! ([`motion`]).

pub mod motion;
pub mod urdf;
