//! An end-effector: a controlled link with its own path and task-space rows.

use nalgebra::Matrix3;

use crate::ik::path::{Path, Target};

/// One controlled link with its own path and rows. A task holds one or more; the solver asks
/// each for its target through [`Effector::target`], whatever kind its path is.
#[derive(Debug, Clone)]
pub struct Effector {
    /// The link's name, as in the URDF (and in the output columns).
    pub link: String,
    /// Its frame index in the model.
    pub frame: usize,
    /// Its path, resolved against its own initial pose.
    pub path: Path,
    /// Its orientation at t = 0, which rotational rows hold where the path gives none.
    pub rot0: Matrix3<f64>,
    /// Its task-space rows, indices into `[x, y, z, rx, ry, rz]`, sorted.
    pub rows: Vec<usize>,
    /// Its rows' weight in the stacked least squares (1 unless given).
    pub weight: f64,
}

impl Effector {
    /// The target at time `t`: the one place where a path becomes a target.
    pub fn target(&self, t: f64) -> Target {
        self.path.at(t, &self.rot0)
    }
}
