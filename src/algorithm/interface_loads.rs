//! Interface loads: the wrench the world exerts on the root link (for an astronaut, the foot
//! restraint) and the wrench the parent side exerts on the child side across any joint, moving
//! or fixed, from the forces Kane's pass leaves in [`Data`].
//!
//! Kane's backward pass ([`crate::algorithm::kane`]) accumulates, for every moving body i, the subtree's
//! inertia force `F_i = sum m (a_c - g) - f_ext` and its moment `N_i` about the joint origin
//! `o_i`: by Newton-Euler on the subtree, that is exactly the wrench its parent exerts on it
//! through joint i, and `tau_i = s_i . N_i`. A fixed joint lies inside a lumped body, so its
//! child side is a set of links of that body plus the moving bodies hanging from them: their
//! own inertia wrenches (`m (a_c - g)`, `I alpha + w x I w`) and those bodies' subtree wrenches,
//! summed about the joint origin. The base reaction is the same sum for the root link: every
//! link fixed to the world (at rest) and every body hanging from them.
//!
//! Everything is in world axes; a wrench's moment is about the point named with it.

use nalgebra::{Matrix3, Vector3};

use crate::algorithm::kane::Loads;
use crate::multibody::data::Data;
use crate::multibody::model::{Inertia, JointRole, Model};

/// A force (N) and a moment (N m) in world axes, the moment about a stated point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// The child side of one interface, resolved once from the model.
#[derive(Debug, Clone)]
struct Side {
    /// The frame whose origin the moment is taken about (the joint's child link; the root link
    /// for the base).
    origin: usize,
    /// For a moving joint, its body: the wrench is Kane's subtree wrench.
    moving: Option<usize>,
    /// Otherwise the frames (links) of the child side that share the parent's body (or the
    /// base), and the moving bodies hanging from them.
    links: Vec<usize>,
    bodies: Vec<usize>,
}

/// Interfaces whose wrench is wanted: the base and any named joints, resolved once, then
/// computed per sample without allocating ([`Interfaces::compute`]).
#[derive(Debug, Clone)]
pub struct Interfaces {
    base: Side,
    joints: Vec<Side>,
    /// The names of the joints, in the order given.
    pub names: Vec<String>,
}

impl Interfaces {
    /// The base and the joints named `joints` (URDF joint names, moving or fixed; a mimic
    /// joint is moving). The error names the unknown joint, with a close name if there is one.
    pub fn new(model: &Model, joints: &[String]) -> Result<Interfaces, String> {
        let children = link_children(model);
        let root = model.frame(&model.root).expect("the root link is a frame");
        let base = side_of_links(model, &children, root, None);
        let mut sides = Vec::with_capacity(joints.len());
        for name in joints {
            let Some(j) = model.joints.iter().find(|j| &j.name == name) else {
                let hint = crate::util::suggest::did_you_mean(crate::util::suggest::closest(
                    name,
                    model.joints.iter().map(|j| j.name.as_str()),
                ));
                return Err(format!("robot '{}' has no joint '{name}'{hint}", model.name));
            };
            let child = model.frame(&j.child).expect("a joint's child is a frame");
            let side = match j.role {
                JointRole::Fixed => side_of_links(model, &children, child, model.frames[child].body),
                _ => Side {
                    origin: child,
                    moving: model.frames[child].body,
                    links: Vec::new(),
                    bodies: Vec::new(),
                },
            };
            sides.push(side);
        }
        Ok(Interfaces {
            base,
            joints: sides,
            names: joints.to_vec(),
        })
    }

    /// Number of named joints.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// True when no joint is named.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// After Kane's pass on `data` ([`crate::algorithm::kane::inverse_dynamics`] or
    /// [`crate::algorithm::kane::inverse_dynamics_at_poses`] with the same `loads`): the wrench the world
    /// exerts on the root link, moment about the root link's origin, and into `joints` (one per
    /// named joint) the wrench the parent side exerts on the child side, moment about the
    /// joint's origin.
    pub fn compute(&self, model: &Model, data: &Data, loads: &Loads, joints: &mut [Wrench]) -> Wrench {
        assert_eq!(joints.len(), self.joints.len(), "one wrench per named joint");
        for (side, out) in self.joints.iter().zip(joints.iter_mut()) {
            *out = side.wrench(model, data, loads);
        }
        self.base.wrench(model, data, loads)
    }
}

/// For each frame, the frames of its child links.
fn link_children(model: &Model) -> Vec<Vec<usize>> {
    let mut children = vec![Vec::new(); model.frames.len()];
    for j in &model.joints {
        if let (Some(p), Some(c)) = (model.frame(&j.parent), model.frame(&j.child)) {
            children[p].push(c);
        }
    }
    children
}

/// The child side of the links from `top` down that belong to `body` (the base for `None`),
/// with the moving bodies hanging from them.
fn side_of_links(model: &Model, children: &[Vec<usize>], top: usize, body: Option<usize>) -> Side {
    let (mut links, mut bodies) = (Vec::new(), Vec::new());
    let mut stack = vec![top];
    while let Some(f) = stack.pop() {
        if model.frames[f].body == body {
            links.push(f);
            stack.extend(&children[f]);
        } else if let Some(b) = model.frames[f].body {
            // The child link of a moving joint: its body's subtree wrench covers all below.
            if model.bodies[b].parent == body && model.bodies[b].link == model.frames[f].name {
                bodies.push(b);
            }
        }
    }
    Side {
        origin: top,
        moving: None,
        links,
        bodies,
    }
}

impl Side {
    fn wrench(&self, model: &Model, data: &Data, loads: &Loads) -> Wrench {
        let o = crate::algorithm::kinematics::frame_position(model, data, self.origin);
        if let Some(b) = self.moving {
            // Kane's moment is about the body origin, which is the child link's origin.
            return Wrench {
                force: data.force[b],
                moment: data.moment[b] + (data.pose[b].pos - o).cross(&data.force[b]),
            };
        }
        let mut w = Wrench::default();
        for &f in &self.links {
            let (force, moment) = link_inertia_wrench(model, data, f, &loads.gravity);
            w.force += force;
            w.moment += moment + (crate::algorithm::kinematics::frame_position(model, data, f) - o).cross(&force);
        }
        for &b in &self.bodies {
            w.force += data.force[b];
            w.moment += data.moment[b] + (data.pose[b].pos - o).cross(&data.force[b]);
        }
        for e in &loads.external {
            if self.links.contains(&e.frame) {
                let p = crate::algorithm::kinematics::frame_position(model, data, e.frame);
                w.force -= e.force;
                w.moment -= e.moment + (p - o).cross(&e.force);
            }
        }
        w
    }
}

/// The inertia force `m (a_c - g)` of link `f`'s own inertia and its moment about the link's
/// origin, `I alpha + w x I w + (c - p) x m (a_c - g)`, from its body's motion in `data` (at
/// rest for a link of the base).
fn link_inertia_wrench(model: &Model, data: &Data, f: usize, gravity: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let frame = &model.frames[f];
    let inertia: &Inertia = &frame.inertia;
    if inertia.mass == 0.0 && inertia.tensor == Matrix3::zeros() {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let pose = crate::algorithm::kinematics::frame_pose(model, data, f);
    let c = pose.point(&inertia.com);
    let (w, alpha, a_c) = match frame.body {
        Some(b) => {
            let (w, al) = (data.omega[b], data.alpha[b]);
            let r = c - data.pose[b].pos;
            (w, al, data.acc[b] + al.cross(&r) + w.cross(&w.cross(&r)))
        }
        None => (Vector3::zeros(), Vector3::zeros(), Vector3::zeros()),
    };
    let force = (a_c - gravity) * inertia.mass;
    let i_world = pose.rot * inertia.tensor * pose.rot.transpose();
    let moment = i_world * alpha + w.cross(&(i_world * w)) + (c - pose.pos).cross(&force);
    (force, moment)
}
