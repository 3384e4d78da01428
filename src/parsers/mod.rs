//! L1: readers that build a [`crate::multibody::model::Model`] from a file: URDF.

pub mod urdf;
