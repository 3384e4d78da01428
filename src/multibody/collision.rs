//! The shapes of a robot's links, for clearance: each one a [`Convex`] fixed in its link's
//! frame. They are kept by link name on the [`crate::multibody::model::Model`], so a shape stays
//! with its link when fixed links are lumped into the body they hang from (the frame keeps its
//! offset in that body) or a payload relumps the model.

use nalgebra::{Matrix3, SymmetricEigen};

use crate::spatial::shapes::Convex;
use crate::spatial::Pose;

/// A shape fixed in a link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkShape {
    /// The URDF link it belongs to.
    pub link: String,
    pub shape: Convex,
    /// The shape's centre and axes in the link's frame.
    pub local: Pose,
    /// `collision` or `visual` (the URDF element it comes from), `inertia` (the uniform box of
    /// the link's own mass and inertia, when the file gives no geometry), or `task`.
    pub source: &'static str,
}

/// The links' shapes as the robot file gives them, and what could not be used.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shapes {
    /// Every primitive of the first of `<collision>` / `<visual>` that a link has, in file order.
    pub items: Vec<LinkShape>,
    /// Geometry that is not a primitive (`link 'arm': mesh arm.stl`): left out.
    pub skipped: Vec<String>,
}

/// A task's `clearance:` settings: judged unless switched off, with links left out by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ClearanceSettings {
    /// `clearance: off`: not judged (the verdict says so).
    pub off: bool,
    /// Links not checked against the payload, besides those holding it.
    pub exclude: Vec<String>,
}

/// The uniform box with mass `mass` and inertia tensor `tensor` (about its centre): edges
/// `a_i = sqrt(6 (I_j + I_k - I_i) / m)` along the principal axes (the columns of the returned
/// rotation). `None` for a massless link or a tensor of no volume.
pub fn inertia_box(mass: f64, tensor: &Matrix3<f64>) -> Option<([f64; 3], Matrix3<f64>)> {
    if mass.is_nan() || mass <= 0.0 || !tensor.iter().all(|v| v.is_finite()) {
        return None;
    }
    let eig = SymmetricEigen::new(*tensor);
    let i = eig.eigenvalues;
    let sum = i.sum();
    let size: [f64; 3] = std::array::from_fn(|k| (6.0 * (sum - 2.0 * i[k]) / mass).max(0.0).sqrt());
    if size.iter().all(|&s| s <= 0.0) {
        return None;
    }
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    Some((size, axes))
}
