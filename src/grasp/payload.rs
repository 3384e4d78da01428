//! The payload as a free rigid body: mass, inertia about its centre of mass, and the motion of
//! that centre and of its axes; what the hands must apply to move it so.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::ik::path::{Path, Target};

/// A rigid payload moved along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    /// Mass (kg), positive.
    pub mass: f64,
    /// Rotational inertia about the centre of mass in the payload's axes (kg m^2).
    pub inertia: Matrix3<f64>,
    /// The centre of mass at the start (world).
    pub com0: Vector3<f64>,
    /// The payload's axes at the start (world).
    pub rot0: Matrix3<f64>,
    /// The centre of mass and the axes over time, from `com0` and `rot0`.
    pub path: Path,
}

impl Payload {
    /// The inertia of a uniform box with sides `sides` (payload axes) and mass `mass`:
    /// `m (b^2 + c^2) / 12` and its turns.
    pub fn box_inertia(mass: f64, sides: &Vector3<f64>) -> Matrix3<f64> {
        let s = sides.component_mul(sides);
        Matrix3::from_diagonal(&Vector3::new(s.y + s.z, s.x + s.z, s.x + s.y)) * (mass / 12.0)
    }

    /// The wrench the hands together must apply to the payload in motion `m`, about its centre
    /// of mass in world axes: `[m (a_c - g); I alpha + w x I w]` (Newton-Euler), with the
    /// inertia turned to the world, `I = R I_body R^T`.
    pub fn required_wrench(&self, m: &Target, gravity: &Vector3<f64>) -> Vector6<f64> {
        let f = (m.acc - gravity) * self.mass;
        // In the payload's axes, then turned back once.
        let (w, al) = (m.rot.tr_mul(&m.omega), m.rot.tr_mul(&m.alpha));
        let n = m.rot * (self.inertia * al + w.cross(&(self.inertia * w)));
        Vector6::new(f.x, f.y, f.z, n.x, n.y, n.z)
    }
}
