//! The joint torques that hold a hand's wrench on the payload: `J^T w`, with J the 6 x nv
//! Jacobian of the hand frame (rows: velocity of its origin, then angular velocity, world axes),
//! from the joints' world axes without forming J.

use nalgebra::Vector6;

use crate::algorithm::kinematics::{self, Data};
use crate::multibody::model::Model;

/// Adds `J_f^T w` to `tau` for frame `f` and wrench `w = [force; moment about f's origin]`
/// (world axes) on the poses in `data`: a revolute joint with axis `s` at `o` takes
/// `s . ((p - o) x force + moment)`, a prismatic one `s . force`, each times its mimic scale.
pub fn add_jacobian_transpose(model: &Model, data: &Data, f: usize, w: &Vector6<f64>, tau: &mut [f64]) {
    let p = kinematics::frame_position(model, data, f);
    let force = w.fixed_rows::<3>(0).into_owned();
    let moment = w.fixed_rows::<3>(3).into_owned();
    let mut next = model.frames[f].body;
    while let Some(i) = next {
        let b = &model.bodies[i];
        let s = data.axis[i];
        let g = if b.kind.is_rotational() {
            s.dot(&((p - data.pose[i].pos).cross(&force) + moment))
        } else {
            s.dot(&force)
        };
        tau[b.dof] += b.scale * g;
        next = b.parent;
    }
}
