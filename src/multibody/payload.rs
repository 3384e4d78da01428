//! Payloads set on top of a robot file: the mass properties of a link the URDF has, replaced,
//! or a new link fixed to one of its links. [`apply`] returns a new [`Model`] equal to the one
//! a URDF with that payload written in would give: every body's lumped inertia is summed again
//! from its frames' own inertias in the order the URDF reader lumps them
//! ([`relumped`]), and the derived constants (massless bodies, the mass-matrix pattern) are
//! computed again by [`Model::new`].
//!
//! A task's `payload` key ([`crate::task`]) builds these; a program may call [`apply`] itself.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use crate::multibody::model::{Frame, Inertia, JointInfo, JointRole, Model, ModelWarning, WarningKind};
use crate::spatial::Pose;

/// One payload to apply.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    /// The link whose inertial is replaced, or the name of the new link.
    pub link: String,
    /// Where the payload goes.
    pub mount: Mount,
    /// Mass (kg), positive.
    pub mass: f64,
    /// What gives its rotational inertia.
    pub shape: Shape,
}

/// Where a [`Payload`] goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Mount {
    /// It replaces the `<inertial>` of the link [`Payload::link`], which the robot has.
    Replace,
    /// It is a new link fixed to the link `parent` at `origin` (the new link's frame in the
    /// parent's frame, as a fixed joint's `<origin xyz rpy>`).
    Attach { parent: String, origin: Pose },
}

/// What gives a payload's rotational inertia.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A uniform box of sides `size` (m) along the axes `frame.rot`, centred at `frame.pos`,
    /// in the link frame (as an `<inertial><origin xyz rpy>`).
    Box { size: [f64; 3], frame: Pose },
    /// An inertia tensor about the centre of mass in the axes `frame.rot` (kg m^2), the centre
    /// of mass at `frame.pos`, in the link frame.
    Tensor { tensor: Matrix3<f64>, frame: Pose },
    /// The link's own inertia of the robot file scaled by the new mass (the same radii of
    /// gyration), with its centre of mass at `com` (the file's when `None`). Only with
    /// [`Mount::Replace`] on a link with mass.
    Scaled { com: Option<Vector3<f64>> },
}

pub use crate::multibody::model::AppliedPayload;

/// Why a payload cannot be applied: the payload's index, the key at fault and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadError {
    pub index: usize,
    /// `link`, `attach`, `name`, `mass`, `box` or `inertia`.
    pub key: &'static str,
    pub message: String,
}

/// The rotational inertia of a uniform box of mass `mass` and sides `size`, about its centre in
/// its own axes: `m/12 (b^2 + c^2)`, `m/12 (a^2 + c^2)`, `m/12 (a^2 + b^2)`.
pub fn box_inertia(mass: f64, size: [f64; 3]) -> Matrix3<f64> {
    let [a, b, c] = size.map(|s| s * s);
    Matrix3::from_diagonal(&Vector3::new(
        mass * (b + c) / 12.0,
        mass * (a + c) / 12.0,
        mass * (a + b) / 12.0,
    ))
}

impl Payload {
    /// The payload's own inertia in the link frame; `previous` is the link's inertia in the
    /// robot file (for [`Shape::Scaled`]).
    pub fn inertia(&self, previous: &Inertia) -> Inertia {
        let about = |tensor: Matrix3<f64>, frame: &Pose| {
            Inertia {
                mass: self.mass,
                com: Vector3::zeros(),
                tensor,
            }
            .transformed(frame)
        };
        match &self.shape {
            Shape::Box { size, frame } => about(box_inertia(self.mass, *size), frame),
            Shape::Tensor { tensor, frame } => about(*tensor, frame),
            Shape::Scaled { com } => Inertia {
                mass: self.mass,
                com: com.unwrap_or(previous.com),
                tensor: previous.tensor * (self.mass / previous.mass),
            },
        }
    }
}

/// `model` with `payloads` applied in order (a payload may attach to a link an earlier one
/// added), as loading the robot file with them written in would give.
pub fn apply(model: &Model, payloads: &[Payload]) -> Result<Model, PayloadError> {
    let mut edit = Edit {
        model,
        frames: model.frames.clone(),
        joints: model.joints.clone(),
        applied: model.payloads.clone(),
        warnings: model.warnings.clone(),
    };
    for (index, p) in payloads.iter().enumerate() {
        let bad = |(key, message)| PayloadError { index, key, message };
        check_values(p).map_err(bad)?;
        let (frame, replaced, dropped) = match &p.mount {
            Mount::Replace => edit.replace(p).map_err(bad)?,
            Mount::Attach { parent, origin } => (edit.attach(p, parent, origin).map_err(bad)?, None, Vec::new()),
        };
        let (size, box_frame) = match &p.shape {
            Shape::Box { size, frame } => (Some(*size), *frame),
            _ => (None, Pose::IDENTITY),
        };
        edit.applied.push(AppliedPayload {
            link: p.link.clone(),
            attached_to: match &p.mount {
                Mount::Attach { parent, .. } => Some(parent.clone()),
                Mount::Replace => None,
            },
            frame,
            inertia: edit.frames[frame].inertia,
            size,
            box_frame,
            replaced,
            dropped_warnings: dropped,
        });
    }
    let mut out = relumped(model, edit.frames, edit.joints);
    out.warnings = edit.warnings;
    out.payloads = edit.applied;
    Ok(out)
}

/// What a payload refuses: the key at fault and the message.
type Refusal = (&'static str, String);

/// The model's parts while payloads are applied.
struct Edit<'a> {
    model: &'a Model,
    frames: Vec<Frame>,
    joints: Vec<JointInfo>,
    applied: Vec<AppliedPayload>,
    warnings: Vec<ModelWarning>,
}

impl Edit<'_> {
    fn find(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// `robot 'r' has no link 'x' (did you mean 'y'?)`.
    fn unknown_link(&self, name: &str) -> String {
        let near = crate::util::suggest::closest(name, self.frames.iter().map(|f| f.name.as_str()));
        let hint = crate::util::suggest::did_you_mean(near);
        format!("robot '{}' has no link '{name}'{hint}", self.model.name)
    }

    /// Replaces the inertia of link `p.link`: its frame, the inertia it had, and the file's
    /// warnings about that inertia, which no longer hold.
    fn replace(&mut self, p: &Payload) -> Result<(usize, Option<Inertia>, Vec<ModelWarning>), Refusal> {
        let Some(f) = self.find(&p.link) else {
            return Err(("link", self.unknown_link(&p.link)));
        };
        if self.applied.iter().any(|a| a.frame == f) {
            return Err(("link", format!("link '{}' is given two payloads", p.link)));
        }
        let previous = self.frames[f].inertia;
        if matches!(p.shape, Shape::Scaled { .. }) && previous.mass <= 0.0 {
            let why = format!(
                "link '{}' has no mass in the robot file to scale: give 'box' or 'inertia' as well",
                p.link
            );
            return Err(("mass", why));
        }
        self.frames[f].inertia = p.inertia(&previous);
        // A scaled tensor keeps what the file's warning said; a new one does not.
        let scaled = matches!(p.shape, Shape::Scaled { .. });
        let about = |w: &ModelWarning| {
            let inertia = matches!(
                w.kind,
                WarningKind::NonPhysicalInertia | WarningKind::ImplausibleInertia
            );
            !scaled && inertia && w.element == "link" && w.name == p.link
        };
        let dropped = self.warnings.iter().filter(|w| about(w)).cloned().collect();
        self.warnings.retain(|w| !about(w));
        Ok((f, Some(previous), dropped))
    }

    /// Adds link `p.link` fixed to `parent` at `origin`, with its joint where a joint appended
    /// to the robot file would fall in the depth-first order; returns its frame.
    fn attach(&mut self, p: &Payload, parent: &str, origin: &Pose) -> Result<usize, Refusal> {
        if matches!(p.shape, Shape::Scaled { .. }) {
            let why = "a new link needs 'box' or 'inertia' with its mass (an inertia of zeros for a point mass)";
            return Err(("mass", why.into()));
        }
        let Some(at) = self.find(parent) else {
            return Err(("attach", self.unknown_link(parent)));
        };
        let robot = &self.model.name;
        if self.find(&p.link).is_some() {
            return Err(("name", format!("robot '{robot}' already has a link '{}'", p.link)));
        }
        let joint = format!("{}_mount", p.link);
        if self.joints.iter().any(|j| j.name == joint) {
            return Err(("name", format!("robot '{robot}' already has a joint '{joint}'")));
        }
        self.frames.push(Frame {
            name: p.link.clone(),
            body: self.frames[at].body,
            offset: self.frames[at].offset.compose(origin),
            inertia: p.inertia(&Inertia::ZERO),
        });
        let k = after_subtree(&self.joints, parent);
        self.joints.insert(k, mount_joint(joint, parent, &p.link));
        Ok(self.frames.len() - 1)
    }
}

/// `model` as its robot file gives it: the payloads [`apply`] set, taken off again (new links
/// and their joints removed, replaced inertias and their warnings restored).
pub fn removed(model: &Model) -> Model {
    let mut frames = model.frames.clone();
    let mut joints = model.joints.clone();
    let mut warnings = model.warnings.clone();
    for p in model.payloads.iter().rev() {
        match p.replaced {
            Some(inertia) => {
                if let Some(f) = frames.iter_mut().find(|f| f.name == p.link) {
                    f.inertia = inertia;
                }
                warnings.extend(p.dropped_warnings.iter().cloned());
            }
            None => {
                frames.retain(|f| f.name != p.link);
                joints.retain(|j| j.child != p.link);
            }
        }
    }
    warnings.sort_by_key(|w| w.line);
    let mut out = relumped(model, frames, joints);
    out.warnings = warnings;
    out.payloads = Vec::new();
    out
}

/// The values a payload must have: a positive finite mass, box sides positive, a tensor some
/// rigid body can have.
fn check_values(p: &Payload) -> Result<(), Refusal> {
    if !(p.mass.is_finite() && p.mass > 0.0) {
        return Err((
            "mass",
            format!("payload mass must be a positive number of kg, not {}", p.mass),
        ));
    }
    match &p.shape {
        Shape::Box { size, .. } => {
            if let Some(s) = size.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
                return Err(("box", format!("every side of the box must be positive, not {s} m")));
            }
        }
        Shape::Tensor { tensor, .. } => {
            if tensor.iter().any(|v| !v.is_finite()) {
                return Err(("inertia", "inertia moments must be finite numbers".into()));
            }
            crate::parsers::urdf::check_inertia_tensor(tensor).map_err(|m| ("inertia", m))?;
        }
        Shape::Scaled { .. } => {}
    }
    Ok(())
}

/// The fixed joint of an attached payload.
fn mount_joint(name: String, parent: &str, child: &str) -> JointInfo {
    JointInfo {
        name,
        urdf_type: "fixed",
        parent: parent.to_string(),
        child: child.to_string(),
        axis: Vector3::x(),
        role: JointRole::Fixed,
        lower: 0.0,
        upper: 0.0,
    }
}

/// Where a joint appended to the robot file under `parent` falls in the depth-first joint
/// order: after every joint below `parent`.
fn after_subtree(joints: &[JointInfo], parent: &str) -> usize {
    let start = joints.iter().position(|j| j.child == parent).map_or(0, |k| k + 1);
    let mut below = vec![parent];
    let mut k = start;
    while k < joints.len() && below.contains(&joints[k].parent.as_str()) {
        below.push(joints[k].child.as_str());
        k += 1;
    }
    k
}

/// `model` with `frames` and `joints` in place of its own, every body's inertia lumped again
/// from the frames' own inertias (the body's link, then the links on fixed joints in depth-first
/// order, as the URDF reader lumps them) and the derived constants computed again.
pub fn relumped(model: &Model, frames: Vec<Frame>, joints: Vec<JointInfo>) -> Model {
    let index: HashMap<&str, usize> = frames.iter().enumerate().map(|(i, f)| (f.name.as_str(), i)).collect();
    let own = |name: &str| index.get(name).map_or(Inertia::ZERO, |&f| frames[f].inertia);
    let mut bodies = model.bodies.clone();
    for b in &mut bodies {
        b.inertia = own(&b.link);
    }
    let mut base = own(&model.root);
    for j in joints.iter().filter(|j| j.role == JointRole::Fixed) {
        let Some(&c) = index.get(j.child.as_str()) else {
            continue;
        };
        let lumped = frames[c].inertia.transformed(&frames[c].offset);
        match frames[c].body {
            Some(b) => bodies[b].inertia = bodies[b].inertia.combined(&lumped),
            None => base = base.combined(&lumped),
        }
    }
    let mut out = Model::new(
        model.name.clone(),
        model.root.clone(),
        bodies,
        model.dofs.clone(),
        frames,
        joints,
        base,
    );
    out.warnings = model.warnings.clone();
    out.payloads = model.payloads.clone();
    // A payload changes what the model carries, not the body it was made for.
    out.body = model.body;
    out.floating_root = model.floating_root;
    // A free base's six virtual coordinates stay the base's: relumping keeps the body tree.
    out.base_dofs = model.base_dofs;
    out.shapes = model.shapes.clone();
    out.up = model.up;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relumping_an_unchanged_model_gives_it_back() {
        let model = crate::parsers::urdf::load(std::path::Path::new("robots/astronaut_emu.urdf")).unwrap();
        let again = relumped(&model, model.frames.clone(), model.joints.clone());
        for (a, b) in model.bodies.iter().zip(&again.bodies) {
            assert_eq!(a.inertia, b.inertia, "body {}", a.link);
        }
        assert_eq!(model.base_inertia, again.base_inertia);
        assert_eq!(model.massless, again.massless);
        assert_eq!(model.structure, again.structure);
    }
}
