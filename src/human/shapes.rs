//! Hanavan's segment shapes (Hanavan 1964, "A mathematical model of the human body",
//! AMRL-TR-64-102, Wright-Patterson Air Force Base): the inertia of a uniform solid from its
//! dimensions and mass.
//!
//! Every shape lies along its segment: its long axis is the segment's y axis, from y = 0 (the
//! end the segment's frame sits at) to y = length, except the box, sphere and ellipsoid, which
//! are centred on the segment's mid-length. x is antero-posterior, z medio-lateral.

use nalgebra::{Matrix3, Vector3};

/// A uniform solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Frustum of a right circular cone: radius `r0` at y = 0, `r1` at y = length.
    Frustum { r0: f64, r1: f64 },
    /// Elliptical cylinder along y with semi-axes `a` (x) and `b` (z).
    EllipticalCylinder { a: f64, b: f64 },
    /// Box with full sides along x, y, z (a thin box has one small side).
    Box { sides: [f64; 3] },
    /// Ellipsoid with semi-axes along x, y, z (a sphere has three equal ones).
    Ellipsoid { semi: [f64; 3] },
}

/// Centre of mass (segment frame) and inertia tensor about it, for `mass` spread uniformly over
/// the shape on a segment of `length`.
pub fn inertia(shape: Shape, mass: f64, length: f64) -> (Vector3<f64>, Matrix3<f64>) {
    match shape {
        Shape::Frustum { r0, r1 } => frustum(r0, r1, length, mass),
        Shape::EllipticalCylinder { a, b } => {
            let h2 = length * length / 12.0;
            let d = Vector3::new(
                mass * (b * b / 4.0 + h2),
                mass * (a * a + b * b) / 4.0,
                mass * (a * a / 4.0 + h2),
            );
            (Vector3::new(0.0, length / 2.0, 0.0), Matrix3::from_diagonal(&d))
        }
        Shape::Box { sides: [x, y, z] } => {
            let d = Vector3::new(y * y + z * z, x * x + z * z, x * x + y * y) * (mass / 12.0);
            (Vector3::new(0.0, length / 2.0, 0.0), Matrix3::from_diagonal(&d))
        }
        Shape::Ellipsoid { semi: [a, b, c] } => {
            let d = Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (mass / 5.0);
            (Vector3::new(0.0, length / 2.0, 0.0), Matrix3::from_diagonal(&d))
        }
    }
}

/// The frustum of height `h` with radius r(y) = r0 + (r1 - r0) y / h. With density rho, the
/// slice at y is a disc of mass rho pi r^2 dy, whose moment about a diameter is rho pi r^4 dy / 4:
/// so about the axis through y = 0 perpendicular to y, `I0 = rho pi (int r^4 / 4 + int r^2 y^2)`,
/// and about the long axis `Iy = rho pi int r^4 / 2`; both integrals of polynomials in y, taken
/// in closed form, then moved to the centre of mass.
fn frustum(r0: f64, r1: f64, h: f64, mass: f64) -> (Vector3<f64>, Matrix3<f64>) {
    let d = r1 - r0;
    // int_0^h r^2 dy, int r^2 y dy, int r^2 y^2 dy, int r^4 dy (substituting r = r0 + d t, y = h t)
    let s0 = h * (r0 * r0 + r0 * d + d * d / 3.0);
    let s1 = h * h * (r0 * r0 / 2.0 + 2.0 * r0 * d / 3.0 + d * d / 4.0);
    let s2 = h * h * h * (r0 * r0 / 3.0 + r0 * d / 2.0 + d * d / 5.0);
    let s4 = h * (r0.powi(4) + 2.0 * r0.powi(3) * d + 2.0 * r0 * r0 * d * d + r0 * d.powi(3) + d.powi(4) / 5.0);
    let rho_pi = mass / s0; // rho * pi
    let yc = s1 / s0;
    let transverse = rho_pi * (s4 / 4.0 + s2) - mass * yc * yc;
    let axial = rho_pi * s4 / 2.0;
    (
        Vector3::new(0.0, yc, 0.0),
        Matrix3::from_diagonal(&Vector3::new(transverse, axial, transverse)),
    )
}

/// The shape's volume (m^3), for the density the URDF comments state.
pub fn volume(shape: Shape, length: f64) -> f64 {
    use std::f64::consts::PI;
    match shape {
        Shape::Frustum { r0, r1 } => PI * length / 3.0 * (r0 * r0 + r0 * r1 + r1 * r1),
        Shape::EllipticalCylinder { a, b } => PI * a * b * length,
        Shape::Box { sides: [x, y, z] } => x * y * z,
        Shape::Ellipsoid { semi: [a, b, c] } => 4.0 / 3.0 * PI * a * b * c,
    }
}

/// How the shape is described in a URDF comment.
pub fn describe(shape: Shape) -> String {
    let n = super::urdf_out::num;
    match shape {
        Shape::Frustum { r0, r1 } => format!("frustum of a cone, radii {} and {} m", n(r0), n(r1)),
        Shape::EllipticalCylinder { a, b } => {
            format!("elliptical cylinder, semi-axes {} m (x) and {} m (z)", n(a), n(b))
        }
        Shape::Box { sides: [x, y, z] } => format!("box {} x {} x {} m (x, y, z)", n(x), n(y), n(z)),
        Shape::Ellipsoid { semi: [a, b, c] } => {
            format!("ellipsoid, semi-axes {} x {} x {} m (x, y, z)", n(a), n(b), n(c))
        }
    }
}
