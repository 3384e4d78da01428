//! Degrees of freedom and mimic joints: every moving joint that mimics no other is a degree of
//! freedom; a mimic resolves to the degree of freedom it follows, mimics of mimics composed.
//!
//! A `<mimic>` of a joint that does not exist or is fixed is ignored with a warning, and its
//! joint moves on its own, as urdfdom (and so Pinocchio by default) reads such a file.

use super::Reader;
use crate::error::{Error, Result};
use crate::multibody::model::{Dof, JointKind, ModelWarning, WarningKind};

/// The `<mimic>` each moving joint follows: `(target joint, multiplier, offset)`, `None` for a
/// joint without one (or with one that is ignored, with a warning).
pub(super) type Mimics = Vec<Option<(usize, f64, f64)>>;

/// Checks every `<mimic>` of a moving joint.
pub(super) fn mimics(r: &Reader, kinds: &[Option<JointKind>], warnings: &mut Vec<ModelWarning>) -> Result<Mimics> {
    let mut out = vec![None; r.robot.joints.len()];
    for (ji, j) in r.robot.joints.iter().enumerate() {
        let (Some(_), Some(m)) = (kinds[ji], &j.mimic) else {
            continue;
        };
        let mult = m.multiplier.unwrap_or(1.0);
        let off = m.offset.unwrap_or(0.0);
        if !mult.is_finite() || !off.is_finite() {
            return Err(Error::input(
                r.file,
                r.src.joint_place(&j.name),
                format!("<mimic> multiplier {mult} or offset {off} is not a finite number"),
            ));
        }
        let problem = match r.joint_index.get(m.joint.as_str()) {
            None => {
                let hint = crate::util::suggest::did_you_mean(crate::util::suggest::closest(
                    &m.joint,
                    r.robot.joints.iter().map(|j| j.name.as_str()),
                ));
                format!("<mimic> names joint '{}', which does not exist{hint}", m.joint)
            }
            Some(&t) if kinds[t].is_none() => format!("<mimic> names joint '{}', which is fixed", m.joint),
            Some(&t) => {
                out[ji] = Some((t, mult, off));
                continue;
            }
        };
        warnings.push(ModelWarning {
            kind: WarningKind::MimicIgnored,
            element: "joint",
            name: j.name.clone(),
            line: r.src.line("joint", &j.name),
            message: format!("{problem}: the <mimic> is ignored and the joint moves on its own"),
        });
    }
    Ok(out)
}

/// The degrees of freedom in depth-first order, and the degree of freedom of each joint that is
/// one.
pub(super) fn dofs(
    r: &Reader,
    order: &[usize],
    kinds: &[Option<JointKind>],
    mimics: &Mimics,
) -> (Vec<Dof>, Vec<Option<usize>>) {
    let mut dofs: Vec<Dof> = Vec::new();
    let mut dof_of_joint: Vec<Option<usize>> = vec![None; r.robot.joints.len()];
    for &ji in order {
        let j = &r.robot.joints[ji];
        let (Some(kind), None) = (kinds[ji], mimics[ji]) else {
            continue;
        };
        dof_of_joint[ji] = Some(dofs.len());
        let limited = kind != JointKind::Continuous;
        let positive = |v: f64| (v > 0.0 && v.is_finite()).then_some(v);
        dofs.push(Dof {
            name: j.name.clone(),
            kind,
            body: usize::MAX,
            lower: if limited { j.limit.lower } else { f64::NEG_INFINITY },
            upper: if limited { j.limit.upper } else { f64::INFINITY },
            effort: positive(j.limit.effort),
            velocity: positive(j.limit.velocity),
            damping: j.dynamics.as_ref().map_or(0.0, |d| d.damping),
            friction: j.dynamics.as_ref().map_or(0.0, |d| d.friction),
        });
    }
    (dofs, dof_of_joint)
}

/// The degree of freedom joint `start` follows, with `scale` and `offset` such that its value is
/// `scale * q[dof] + offset`.
pub(super) fn resolve(
    r: &Reader,
    mimics: &Mimics,
    dof_of_joint: &[Option<usize>],
    start: usize,
) -> Result<(usize, f64, f64)> {
    let (mut scale, mut offset) = (1.0, 0.0);
    let mut chain = vec![start];
    let mut ji = start;
    loop {
        let Some((target, mult, off)) = mimics[ji] else {
            let dof = dof_of_joint[ji].expect("non-mimic moving joint has a dof");
            return Ok((dof, scale, offset));
        };
        if let Some(k) = chain.iter().position(|&c| c == target) {
            let names: Vec<&str> = chain[k..]
                .iter()
                .chain(std::iter::once(&target))
                .map(|&c| r.robot.joints[c].name.as_str())
                .collect();
            return Err(Error::input(
                r.file,
                r.src.joint_place(&r.robot.joints[target].name),
                format!(
                    "<mimic> joints form a cycle ({}): none of them has a value to follow",
                    names.join(" mimics ")
                ),
            ));
        }
        // q_j = mult * q_target + off, and q_target = scale' * q + offset'.
        offset += scale * off;
        scale *= mult;
        chain.push(target);
        ji = target;
    }
}
