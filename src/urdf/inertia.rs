//! Each link's `<inertial>`, checked, in the link frame; a tensor no rigid body can have is a
//! warning, not an error, because many published robots carry one (often on a massless dummy or
//! a sensor) and Pinocchio reads them.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::source::Source;
use super::text::{num, origin_problem};
use crate::error::{Error, Result};
use crate::model::{Inertia, ModelWarning, WarningKind};
use crate::spatial::Pose;

/// Checks one link's `<inertial>` and returns it in the link frame; a non-physical tensor adds
/// a warning to `warnings`.
pub(super) fn link_inertia(
    link: &urdf_rs::Link,
    src: &Source,
    file: &str,
    warnings: &mut Vec<ModelWarning>,
) -> Result<Inertia> {
    let place = || src.link_place(&link.name);
    let has_inertial = src.links.get(&link.name).is_some_and(|i| i.has_inertial);
    if !has_inertial {
        return Ok(Inertia::ZERO);
    }
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    if !m.is_finite() {
        return Err(Error::input(
            file,
            place(),
            format!("<mass> value {m} is not a finite number"),
        ));
    }
    let moments = [
        ("ixx", i.ixx),
        ("ixy", i.ixy),
        ("ixz", i.ixz),
        ("iyy", i.iyy),
        ("iyz", i.iyz),
        ("izz", i.izz),
    ];
    if let Some((what, v)) = moments.iter().find(|(_, v)| !v.is_finite()) {
        return Err(Error::input(
            file,
            place(),
            format!("<inertia> {what} {v} is not a finite number"),
        ));
    }
    if let Some(why) = origin_problem("<inertial> <origin>", &inertial.origin) {
        return Err(Error::input(file, place(), why));
    }
    if m < 0.0 {
        return Err(Error::input(file, place(), format!("negative mass {m} kg")));
    }
    let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    if let Err(message) = check_inertia_tensor(&tensor) {
        warnings.push(ModelWarning {
            kind: WarningKind::NonPhysicalInertia,
            element: "link",
            name: link.name.clone(),
            line: src.line("link", &link.name),
            message,
        });
    }
    let pose = Pose::from_xyz_rpy(inertial.origin.xyz.0, inertial.origin.rpy.0);
    Ok(Inertia {
        mass: m,
        com: Vector3::zeros(),
        tensor,
    }
    .transformed(&pose))
}

/// A physical inertia tensor is positive semi-definite and its principal moments obey the
/// triangle inequality (each at most the sum of the other two). The message says by how much
/// the check fails, in kg m^2 and as a share of the largest principal moment.
pub fn check_inertia_tensor(t: &Matrix3<f64>) -> std::result::Result<(), String> {
    let scale = t.abs().max().max(f64::MIN_POSITIVE);
    let tol = 1e-9 * scale;
    let mut eig: Vec<f64> = SymmetricEigen::new(*t).eigenvalues.iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    // Round-off below the tolerance is shown as the 0 it stands for.
    let moment = |x: f64| num(if x.abs() <= tol { 0.0 } else { x });
    let share = |by: f64| {
        if c > 0.0 {
            format!(" ({} % of the largest)", num(100.0 * by / c))
        } else {
            String::new()
        }
    };
    if a < -tol {
        return Err(format!(
            "inertia tensor is not positive semi-definite: its principal moments are {}, {} and {} kg m^2, and none may be negative; the smallest is below 0 by {} kg m^2{}",
            moment(a),
            moment(b),
            moment(c),
            num(-a),
            share(-a)
        ));
    }
    // The largest moment is the only one that can exceed the sum of the other two.
    if c > a + b + tol {
        let by = c - (a + b);
        return Err(format!(
            "inertia tensor breaks the triangle inequality: principal moment {} kg m^2 exceeds the sum of the other two ({} + {}) by {} kg m^2{}, which no rigid body can have",
            moment(c),
            moment(a),
            moment(b),
            num(by),
            share(by)
        ));
    }
    Ok(())
}
