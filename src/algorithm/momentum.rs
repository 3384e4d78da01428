//! The whole body's spatial momentum about the world origin, `h = A(q) qd`, its matrix A (the
//! momentum matrix, Pinocchio's centroidal momentum matrix moved to the world origin) and the
//! matrix's time derivative along the motion.
//!
//! Spatial vectors here put the linear part first, as the frame Jacobians do: a motion is
//! `(v_O, w)` (the velocity of the body point at the world origin, the angular velocity), a
//! momentum `(p, L_O)`. A body's spatial inertia about the origin is
//! `I = [[m 1, -[h]x], [[h]x, I_O]]` with `h = m c` and `I_O = R I_c R^T + m (|c|^2 1 - c c^T)`.
//! Column j of A is the momentum of joint j's subtree moving with the joint's unit motion
//! `s_j`: `a_j = Ic_j s_j`, `Ic_j` the subtree's composite inertia (Featherstone, Rigid Body
//! Dynamics Algorithms, 2008, sec. 9.2; Orin and Goswami 2008 for the centroidal form). Its
//! derivative is `Ic_j' s_j + Ic_j (V_j x s_j)`, with `I_k' = V_k x* I_k - I_k V_k x` for each
//! body moving at spatial velocity `V_k`.
//!
//! With the base rows of the equations of motion, `M_b. qd = S_b^T h` ([`crate::multibody::base`]):
//! a free base with no external wrench conserves `h`.

use nalgebra::{Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};

use crate::multibody::data::Data;
use crate::multibody::model::Model;
use crate::spatial::skew;

/// Per-body scratch of the momentum matrix, allocated once for one model.
#[derive(Debug, Clone)]
pub struct Scratch {
    /// Composite spatial inertias about the world origin, leaves first accumulated.
    ic: Vec<Matrix6<f64>>,
    /// Their time derivatives.
    ic_dot: Vec<Matrix6<f64>>,
}

impl Scratch {
    /// Scratch for `model`.
    pub fn new(model: &Model) -> Scratch {
        let n = model.bodies.len();
        Scratch {
            ic: vec![Matrix6::zeros(); n],
            ic_dot: vec![Matrix6::zeros(); n],
        }
    }
}

/// Body `i`'s spatial inertia about the world origin, at the poses in `data`.
pub fn body_inertia(model: &Model, data: &Data, i: usize) -> Matrix6<f64> {
    let b = &model.bodies[i];
    let m = b.inertia.mass;
    let rot = &data.pose[i].rot;
    let c = data.pose[i].pos + rot * b.inertia.com;
    let io = rot * b.inertia.tensor * rot.transpose() + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m;
    let h = skew(&(c * m));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-h));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&h);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&io);
    out
}

/// Body `i`'s spatial velocity at the world origin `(v_O, w)`, from the velocities in `data`.
pub fn body_velocity(data: &Data, i: usize) -> Vector6<f64> {
    let w = data.omega[i];
    let v = data.vel[i] + data.pose[i].pos.cross(&w);
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// The unit motion of body `i`'s joint at the world origin, from the poses in `data`.
fn joint_motion(model: &Model, data: &Data, i: usize) -> Vector6<f64> {
    let s = data.axis[i];
    let v = if model.bodies[i].kind.is_rotational() {
        data.pose[i].pos.cross(&s)
    } else {
        s
    };
    let w = if model.bodies[i].kind.is_rotational() {
        s
    } else {
        Vector3::zeros()
    };
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// The motion cross-product matrix `V x` (linear part first).
fn cross_motion(v: &Vector6<f64>) -> Matrix6<f64> {
    let lin = skew(&Vector3::new(v[0], v[1], v[2]));
    let ang = skew(&Vector3::new(v[3], v[4], v[5]));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&ang);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&lin);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&ang);
    out
}

/// The whole body's spatial momentum `(p, L_O)` about the world origin, summed body by body
/// from the poses and velocities in `data`.
pub fn momentum(model: &Model, data: &Data) -> Vector6<f64> {
    (0..model.bodies.len())
        .map(|i| body_inertia(model, data, i) * body_velocity(data, i))
        .sum()
}

/// The momentum matrix A (6 x nv) at the poses in `data` into `a`, and with `rate` its time
/// derivative along the velocities in `data` into `a_dot`.
pub fn momentum_matrix(
    model: &Model,
    data: &Data,
    scratch: &mut Scratch,
    a: &mut Matrix6xX<f64>,
    a_dot: Option<&mut Matrix6xX<f64>>,
) {
    let n = model.bodies.len();
    let rate = a_dot.is_some();
    for i in 0..n {
        scratch.ic[i] = body_inertia(model, data, i);
        if rate {
            let x = cross_motion(&body_velocity(data, i));
            let ic = &scratch.ic[i];
            scratch.ic_dot[i] = -x.transpose() * ic - ic * x;
        }
    }
    for i in (0..n).rev() {
        if let Some(p) = model.bodies[i].parent {
            let (ic, icd) = (scratch.ic[i], scratch.ic_dot[i]);
            scratch.ic[p] += ic;
            if rate {
                scratch.ic_dot[p] += icd;
            }
        }
    }
    a.fill(0.0);
    for i in 0..n {
        let b = &model.bodies[i];
        let col = scratch.ic[i] * joint_motion(model, data, i) * b.scale;
        let mut c = a.column_mut(b.dof);
        c += col;
    }
    if let Some(a_dot) = a_dot {
        a_dot.fill(0.0);
        for i in 0..n {
            let b = &model.bodies[i];
            let s = joint_motion(model, data, i);
            let s_dot = cross_motion(&body_velocity(data, i)) * s;
            let col = (scratch.ic_dot[i] * s + scratch.ic[i] * s_dot) * b.scale;
            let mut c = a_dot.column_mut(b.dof);
            c += col;
        }
    }
}
