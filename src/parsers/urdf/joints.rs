//! What each URDF joint is to the engine: its kind (or fixed), with the checks of its origin,
//! axis and limits, and the warnings for joints evasolve accepts with a caveat.

use nalgebra::Vector3;

use super::text::{finite3, num, origin_problem, vec_text};
use super::Reader;
use crate::error::{Error, Result};
use crate::multibody::model::{JointKind, ModelWarning, WarningKind};

/// The kind of every joint, `None` for a fixed one (and for floating and planar joints, which
/// a fixed-base engine holds at their origin, with a warning).
pub(super) fn joint_kinds(r: &Reader, warnings: &mut Vec<ModelWarning>) -> Result<Vec<Option<JointKind>>> {
    r.robot.joints.iter().map(|j| joint_kind(r, j, warnings)).collect()
}

/// True when a joint from the root link is `floating`: the robot file's way of saying the
/// body floats free (a task's `base` defaults to `free` then). That joint's origin is kept as
/// the fixed offset of its child from the root link, which then floats with it.
pub(super) fn floating_root(r: &Reader) -> bool {
    r.robot
        .joints
        .iter()
        .any(|j| j.joint_type == urdf_rs::JointType::Floating && is_root_link(r, &j.parent.link))
}

fn joint_kind(r: &Reader, j: &urdf_rs::Joint, warnings: &mut Vec<ModelWarning>) -> Result<Option<JointKind>> {
    let place = r.src.joint_place(&j.name);
    if let Some(why) = origin_problem("<origin>", &j.origin) {
        return Err(Error::input(r.file, &place, why));
    }
    let warn = |kind, message: String| ModelWarning {
        kind,
        element: "joint",
        name: j.name.clone(),
        line: r.src.line("joint", &j.name),
        message,
    };
    if let Some(problem) = r.src.joints.get(&j.name).and_then(|i| i.dynamics_problem.as_ref()) {
        warnings.push(warn(
            WarningKind::DynamicsIgnored,
            format!("{problem}: the joint's <dynamics> is left out (no damping or friction in its suit torque)"),
        ));
    }
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => return Ok(None),
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Floating if is_root_link(r, &j.parent.link) => {
            // The root's floating joint: the model floats free ([`floating_root`]).
            return Ok(None);
        }
        urdf_rs::JointType::Floating | urdf_rs::JointType::Planar => {
            let ty = if j.joint_type == urdf_rs::JointType::Floating {
                "floating"
            } else {
                "planar"
            };
            let root = if is_root_link(r, &j.parent.link) {
                format!(
                    "; '{}' is the root link, so the robot stands fixed in the world",
                    j.parent.link
                )
            } else {
                String::new()
            };
            warnings.push(warn(
                WarningKind::JointHeldFixed,
                format!("{ty} joint held fixed at its <origin>: evasolve models a fixed base and 1-dof joints{root}"),
            ));
            return Ok(None);
        }
        urdf_rs::JointType::Spherical => {
            return Err(Error::input(
                r.file,
                &place,
                "joint type 'spherical' is not supported (revolute, continuous, prismatic and fixed are; floating and planar are held fixed)",
            ));
        }
    };
    check_axis(r, j, &place)?;
    if kind != JointKind::Continuous {
        check_position_limits(r, j, kind, &place)?;
    }
    check_rate_limits(r, j, &place)?;
    check_dynamics(r, j, &place)?;
    if kind == JointKind::Revolute {
        let (lo, hi) = (j.limit.lower, j.limit.upper);
        if looks_like_degrees(lo, hi) {
            warnings.push(warn(
                WarningKind::LimitLooksLikeDegrees,
                format!(
                    "revolute limits {} .. {} rad reach beyond one turn (2 pi = 6.28319 rad): they look like degrees, and URDF limits are radians ({} .. {} deg would be {} .. {} rad)",
                    num(lo),
                    num(hi),
                    num(lo),
                    num(hi),
                    num(lo.to_radians()),
                    num(hi.to_radians())
                ),
            ));
        }
    }
    Ok(Some(kind))
}

/// Revolute limits beyond one turn, as degrees written where radians belong would be. Two
/// kinds of value are let through: 2 pi written rounded up (`6.28318530718`, 4e-13 above it),
/// and values above 360, which no limit in degrees within a turn has (files write `1e16` for
/// "no limit"). Radians beyond a turn (multi-turn joints) still warn: the limit cannot tell.
fn looks_like_degrees(lo: f64, hi: f64) -> bool {
    let beyond = |v: f64| v.abs() > std::f64::consts::TAU + 1e-6 && v.abs() <= 360.0;
    beyond(lo) || beyond(hi)
}

/// True when no joint has `link` as its child.
fn is_root_link(r: &Reader, link: &str) -> bool {
    !r.robot.joints.iter().any(|j| j.child.link == link)
}

/// A moving joint needs a finite, non-zero axis (an omitted `<axis>` is 1 0 0).
fn check_axis(r: &Reader, j: &urdf_rs::Joint, place: &str) -> Result<()> {
    if !finite3(&j.axis.xyz) {
        return Err(Error::input(
            r.file,
            place,
            format!(
                "<axis> xyz=\"{}\" has a NaN or infinite number",
                vec_text(&j.axis.xyz.0)
            ),
        ));
    }
    if Vector3::from(j.axis.xyz.0).norm() < 1e-12 {
        return Err(Error::input(
            r.file,
            place,
            "zero <axis>: a moving joint needs a direction",
        ));
    }
    Ok(())
}

/// Revolute and prismatic joints need a `<limit>` with finite lower <= upper.
fn check_position_limits(r: &Reader, j: &urdf_rs::Joint, kind: JointKind, place: &str) -> Result<()> {
    let info = r.src.joints.get(&j.name);
    if !info.is_some_and(|i| i.has_limit) {
        return Err(Error::input(
            r.file,
            place,
            format!(
                "{} joint has no <limit>: URDF requires lower, upper, effort and velocity",
                kind.urdf_name()
            ),
        ));
    }
    let l = &j.limit;
    let given = info.map_or([false; 4], |i| i.limit_given);
    for (k, what, v) in [(0, "lower", l.lower), (1, "upper", l.upper)] {
        if v.is_finite() {
            continue;
        }
        let why = if given[k] {
            format!("<limit> {what} is {v}, not a finite number")
        } else {
            // URDF 1.2 reads an omitted limit as no limit.
            format!(
                "<limit> gives no {what} limit: a {} joint needs finite position limits (a joint without them is 'continuous')",
                kind.urdf_name()
            )
        };
        return Err(Error::input(r.file, place, why));
    }
    if l.lower > l.upper {
        return Err(Error::input(
            r.file,
            place,
            format!("lower limit {} is above upper limit {}", l.lower, l.upper),
        ));
    }
    Ok(())
}

/// Effort and velocity limits, when given, are finite and not negative.
fn check_rate_limits(r: &Reader, j: &urdf_rs::Joint, place: &str) -> Result<()> {
    let l = &j.limit;
    let given = r.src.joints.get(&j.name).map_or([false; 4], |i| i.limit_given);
    for (k, what, v) in [(2, "effort", l.effort), (3, "velocity", l.velocity)] {
        // An omitted effort or velocity is read as 0 (URDF 1.0) or infinity (URDF 1.2): both
        // mean "no limit given".
        if given[k] && !v.is_finite() {
            return Err(Error::input(
                r.file,
                place,
                format!("<limit> {what} is {v}, not a finite number"),
            ));
        }
        if v < 0.0 {
            return Err(Error::input(r.file, place, format!("<limit> {what} {v} is negative")));
        }
    }
    Ok(())
}

/// `<dynamics damping friction>`, when given, are finite and not negative.
fn check_dynamics(r: &Reader, j: &urdf_rs::Joint, place: &str) -> Result<()> {
    let Some(d) = &j.dynamics else { return Ok(()) };
    for (what, v) in [("damping", d.damping), ("friction", d.friction)] {
        if !v.is_finite() {
            return Err(Error::input(
                r.file,
                place,
                format!("<dynamics> {what} is {v}, not a finite number"),
            ));
        }
        if v < 0.0 {
            return Err(Error::input(
                r.file,
                place,
                format!("<dynamics> {what} {v} is negative: it opposes motion, give its size"),
            ));
        }
    }
    Ok(())
}
