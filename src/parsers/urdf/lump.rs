//! Bodies and frames: each link belongs to the body of the nearest moving joint above it, links
//! on fixed joints are lumped into that body (parallel-axis theorem), and every link stays a
//! named frame with its offset in its body.

use nalgebra::Vector3;

use super::inertia::link_inertia;
use super::mimic;
use super::Reader;
use crate::error::Result;
use crate::multibody::model::{Body, Dof, Frame, Inertia, JointInfo, JointKind, JointRole, ModelWarning, WarningKind};
use crate::spatial::Pose;

/// What the lumping builds.
pub(super) struct Lumped {
    pub(super) bodies: Vec<Body>,
    pub(super) joints: Vec<JointInfo>,
    pub(super) frames: Vec<Frame>,
    pub(super) base_inertia: Inertia,
}

/// Where each link sits while the joints are walked.
struct Walk {
    link_body: Vec<Option<usize>>,
    link_offset: Vec<Pose>,
    /// Each link's own inertia, in its own frame, kept on its frame.
    own_inertia: Vec<Inertia>,
    bodies: Vec<Body>,
    base_inertia: Inertia,
}

/// Walks the joints in depth-first `order`, building the bodies, the joint list and the frames;
/// sets each degree of freedom's body.
pub(super) fn lump(
    r: &Reader,
    root: usize,
    order: &[usize],
    (kinds, mimics, dof_of_joint): (&[Option<JointKind>], &mimic::Mimics, &[Option<usize>]),
    dofs: &mut [Dof],
    warnings: &mut Vec<ModelWarning>,
) -> Result<Lumped> {
    let n = r.robot.links.len();
    let mut root_warnings = Vec::new();
    let base_inertia = link_inertia(&r.robot.links[root], r.src, r.file, &mut root_warnings)?;
    // The root is welded to the world, so its inertia never enters the dynamics: a massless
    // root with a placeholder tensor (iiwa's `lbr_iiwa_link_0`) is no mistake worth a warning.
    let placeholder = |w: &ModelWarning| base_inertia.mass == 0.0 && w.kind == WarningKind::ImplausibleInertia;
    warnings.extend(root_warnings.into_iter().filter(|w| !placeholder(w)));
    let mut walk = Walk {
        link_body: vec![None; n],
        link_offset: vec![Pose::IDENTITY; n],
        own_inertia: vec![Inertia::ZERO; n],
        bodies: Vec::new(),
        base_inertia,
    };
    walk.own_inertia[root] = base_inertia;
    let mut joints = Vec::with_capacity(order.len());
    for &ji in order {
        let j = &r.robot.joints[ji];
        let parent = r.link_index[j.parent.link.as_str()];
        let child = r.link_index[j.child.link.as_str()];
        let origin = walk.link_offset[parent].compose(&Pose::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0));
        let axis = Vector3::from(j.axis.xyz.0);
        let axis = if axis.norm() > 0.0 { axis.normalize() } else { axis };
        let inertia = link_inertia(&r.robot.links[child], r.src, r.file, warnings)?;
        walk.own_inertia[child] = inertia;
        let role = match kinds[ji] {
            None => {
                walk.fix(parent, child, origin, &inertia);
                JointRole::Fixed
            }
            Some(kind) => {
                let (dof, scale, offset) = mimic::resolve(r, mimics, dof_of_joint, ji)?;
                let index = walk.bodies.len();
                if mimics[ji].is_none() {
                    dofs[dof].body = index;
                }
                walk.bodies.push(Body {
                    link: j.child.link.clone(),
                    joint: j.name.clone(),
                    parent: walk.link_body[parent],
                    subtree_end: index + 1,
                    origin_turns: origin.rot != nalgebra::Matrix3::identity(),
                    origin,
                    axis,
                    kind,
                    dof,
                    scale,
                    offset,
                    inertia,
                });
                walk.link_body[child] = Some(index);
                walk.link_offset[child] = Pose::IDENTITY;
                role_of(j, mimics[ji].is_some(), dof)
            }
        };
        joints.push(JointInfo {
            name: j.name.clone(),
            urdf_type: kinds[ji].map_or("fixed", JointKind::urdf_name),
            parent: j.parent.link.clone(),
            child: j.child.link.clone(),
            axis,
            role,
            lower: j.limit.lower,
            upper: j.limit.upper,
        });
    }
    Ok(walk.finish(r, joints))
}

fn role_of(j: &urdf_rs::Joint, mimics: bool, dof: usize) -> JointRole {
    match &j.mimic {
        Some(m) if mimics => JointRole::Mimic {
            joint: m.joint.clone(),
            multiplier: m.multiplier.unwrap_or(1.0),
            offset: m.offset.unwrap_or(0.0),
        },
        _ => JointRole::Dof(dof),
    }
}

impl Walk {
    /// The child of a fixed joint joins its parent's body (or the base) at `origin`.
    fn fix(&mut self, parent: usize, child: usize, origin: Pose, inertia: &Inertia) {
        self.link_body[child] = self.link_body[parent];
        self.link_offset[child] = origin;
        let lumped = inertia.transformed(&origin);
        match self.link_body[parent] {
            Some(b) => self.bodies[b].inertia = self.bodies[b].inertia.combined(&lumped),
            None => self.base_inertia = self.base_inertia.combined(&lumped),
        }
    }

    /// Subtree ranges (depth-first order makes each subtree contiguous) and the frames.
    fn finish(mut self, r: &Reader, joints: Vec<JointInfo>) -> Lumped {
        for i in (0..self.bodies.len()).rev() {
            if let Some(p) = self.bodies[i].parent {
                self.bodies[p].subtree_end = self.bodies[p].subtree_end.max(self.bodies[i].subtree_end);
            }
        }
        let frames = r
            .robot
            .links
            .iter()
            .enumerate()
            .map(|(l, link)| Frame {
                name: link.name.clone(),
                body: self.link_body[l],
                offset: self.link_offset[l],
                inertia: self.own_inertia[l],
            })
            .collect();
        Lumped {
            bodies: self.bodies,
            joints,
            frames,
            base_inertia: self.base_inertia,
        }
    }
}
