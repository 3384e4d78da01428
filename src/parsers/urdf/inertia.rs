//! Each link's `<inertial>`, checked, in the link frame; a tensor no rigid body can have, or one
//! implausible for the link's mass (a mass edited without its inertia), is a warning, not an
//! error, because many published robots carry one (often on a massless dummy or a sensor) and
//! Pinocchio reads them.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::source::Source;
use super::text::{num, origin_problem};
use crate::error::{Error, Result};
use crate::multibody::model::{Inertia, ModelWarning, WarningKind};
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
    // One warning per link: a tensor no body can have is not judged for its size as well.
    let problem = match check_inertia_tensor(&tensor) {
        Err(message) => Some((WarningKind::NonPhysicalInertia, message)),
        Ok(()) => check_gyration(m, &tensor)
            .err()
            .map(|w| (WarningKind::ImplausibleInertia, w)),
    };
    if let Some((kind, message)) = problem {
        warnings.push(ModelWarning {
            kind,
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

/// The densest element, osmium (kg/m^3): no link is denser.
pub const DENSEST: f64 = 22_590.0;

/// The largest radius of gyration a link of a robot or a body can have (m).
pub const LARGEST_GYRATION: f64 = 10.0;

/// Links of at most this mass (kg) are not judged by [`check_gyration`]: dummies and sensor
/// frames often carry placeholder inertias that change nothing.
pub const LIGHTEST_JUDGED: f64 = 1e-3;

/// The smallest largest-radius-of-gyration `sqrt(I_max / m)` a body of mass `m` (kg) can have:
/// that of a uniform ball of osmium, `sqrt(2/5) r` with `r = (3 m / (4 pi rho))^(1/3)`. The
/// ball minimises `trace I = 2 ∫ r^2 dm` among bodies no denser than `rho` (mass packed
/// nearest the centre), and `I_max >= trace I / 3`, which the ball reaches.
pub fn smallest_gyration(m: f64) -> f64 {
    (0.4f64).sqrt() * (3.0 * m / (4.0 * std::f64::consts::PI * DENSEST)).cbrt()
}

/// A physical tensor can still be implausible for its link's mass, as when a `<mass>` was
/// edited and its `<inertia>` was not: the radius of gyration of the largest principal moment,
/// `sqrt(I_max / m)`, must be at least [`smallest_gyration`] (nothing is denser than osmium)
/// and at most [`LARGEST_GYRATION`]. Links of [`LIGHTEST_JUDGED`] or less and a tensor of
/// zeros (a point mass, given so on purpose) are not judged.
pub fn check_gyration(m: f64, t: &Matrix3<f64>) -> std::result::Result<(), String> {
    if m == 0.0 && *t != Matrix3::zeros() {
        return Err(format!(
            "zero <mass> with a non-zero <inertia> (largest moment {} kg m^2): no body has inertia without mass; \
             was <mass> left at 0 by mistake? (evasolve keeps the inertia, as Pinocchio does)",
            num(t.abs().max())
        ));
    }
    if m <= LIGHTEST_JUDGED || *t == Matrix3::zeros() {
        return Ok(());
    }
    let largest = SymmetricEigen::new(*t).eigenvalues.max().max(0.0);
    let k = (largest / m).sqrt();
    let least = smallest_gyration(m);
    let head = format!(
        "inertia tensor is implausible for the link's mass {} kg: its largest principal moment {} kg m^2 gives a radius of gyration sqrt(I_max/m) = {} m,",
        num(m),
        num(largest),
        num(k)
    );
    if k < least {
        return Err(format!(
            "{head} below the {} m of a solid ball of osmium (the densest element, {DENSEST} kg/m^3) of that mass; was <mass> changed without <inertia>?",
            num(least)
        ));
    }
    if k > LARGEST_GYRATION {
        return Err(format!(
            "{head} above {LARGEST_GYRATION} m, more than any link spans; was <mass> changed without <inertia>?"
        ));
    }
    Ok(())
}
