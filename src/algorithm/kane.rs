//! Inverse dynamics by Kane's method (paper Eqs. 17-21) as one O(n) backward recursion.
//!
//! For body i the generalised inertia force is `F_i = m_i (a_ci - g) - f_ext` and the inertia
//! moment `M_i = I_i alpha_i + w_i x I_i w_i - n_ext`. The partial velocities of joint j are
//! `s_j x (c_i - o_j)` and `s_j` for the bodies of its subtree and zero elsewhere, so Eq. 21's
//! double sum collapses to `tau_j = s_j . N_j` (revolute) or `s_j . F_j` (prismatic), with
//! `F_j`, `N_j` the subtree's total force and moment about the joint origin, accumulated from
//! the leaves: `N_parent += N_child + (o_child - o_parent) x F_child`.

use nalgebra::{Matrix3, Vector3};

use crate::algorithm::kinematics::{self, Data};
use crate::multibody::model::{Inertia, Model};

/// A force and moment applied to a frame (a push on the payload, say): world axes, the moment
/// about the frame origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    pub frame: usize,
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// What acts on the robot besides its joints: gravity (m/s^2, world; zero in microgravity) and
/// external wrenches.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Loads {
    pub gravity: Vector3<f64>,
    pub external: Vec<Wrench>,
}

impl Loads {
    /// Gravity alone.
    pub fn gravity(g: Vector3<f64>) -> Loads {
        Loads {
            gravity: g,
            external: Vec::new(),
        }
    }
}

/// Joint torques (N m, or N for prismatic joints) that produce `qdd` at `(q, qd)` under
/// `loads`, written into `tau` (length nv). Mimic joints add `multiplier * s . N` to the torque
/// of the joint they follow.
pub fn inverse_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    loads: &Loads,
    tau: &mut [f64],
) {
    kinematics::accelerations(model, data, q, qd, qdd);
    backward(model, data, loads, tau);
}

/// [`inverse_dynamics`] on the poses already in `data` (from [`kinematics::positions`] or a
/// richer pass at the same `q`): the solver has them from its velocity step, so only the
/// velocities, accelerations and the force pass are computed.
pub fn inverse_dynamics_at_poses(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    qdd: &[f64],
    loads: &Loads,
    tau: &mut [f64],
) {
    kinematics::accelerations_at_poses(model, data, qd, qdd);
    backward(model, data, loads, tau);
}

/// Inertia force `m (a_c - g)` and moment `I alpha + w x I w + (c - o) x m (a_c - g)` about the
/// body origin o, of a body turned by `rot` with centre of mass `rc = c - o` (world axes),
/// angular velocity `w`, angular acceleration `alpha` and origin acceleration `acc`.
#[inline(always)]
fn inertia_wrench(
    inertia: &Inertia,
    rot: &Matrix3<f64>,
    rc: &Vector3<f64>,
    w: &Vector3<f64>,
    alpha: &Vector3<f64>,
    acc: &Vector3<f64>,
    gravity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let a_c = acc + alpha.cross(rc) + w.cross(&w.cross(rc));
    let f = (a_c - gravity) * inertia.mass;
    // I alpha + w x I w in body axes, turned back to the world once.
    let (wl, al) = (rot.tr_mul(w), rot.tr_mul(alpha));
    let iw = inertia.tensor * wl;
    let m = rot * (inertia.tensor * al + wl.cross(&iw));
    (f, rc.cross(&f) + m)
}

/// The force pass on the kinematics already in `data`: each body's inertia force and moment
/// and the external loads, then each subtree's totals from the leaves, and the joint torques
/// from them.
fn backward(model: &Model, data: &mut Data, loads: &Loads, tau: &mut [f64]) {
    assert_eq!(tau.len(), model.nv(), "tau has the wrong length");
    for (i, b) in model.bodies.iter().enumerate() {
        if model.massless[i] {
            data.force[i] = Vector3::zeros();
            data.moment[i] = Vector3::zeros();
            continue;
        }
        let rc = data.com[i] - data.pose[i].pos;
        let (f, n) = inertia_wrench(
            &b.inertia,
            &data.pose[i].rot,
            &rc,
            &data.omega[i],
            &data.alpha[i],
            &data.acc[i],
            &loads.gravity,
        );
        data.force[i] = f;
        data.moment[i] = n;
    }
    for wrench in &loads.external {
        let frame = &model.frames[wrench.frame];
        let Some(b) = frame.body else { continue };
        let r = data.pose[b].rot * frame.offset.pos;
        data.force[b] -= wrench.force;
        data.moment[b] -= r.cross(&wrench.force) + wrench.moment;
    }
    tau.fill(0.0);
    for i in (0..model.bodies.len()).rev() {
        let b = &model.bodies[i];
        let (f, n) = (data.force[i], data.moment[i]);
        let s = data.axis[i];
        tau[b.dof] += b.scale * if b.kind.is_rotational() { s.dot(&n) } else { s.dot(&f) };
        if let Some(p) = b.parent {
            let r = data.pose[i].pos - data.pose[p].pos;
            data.force[p] += f;
            data.moment[p] += n + r.cross(&f);
        }
    }
}

/// Kinetic energy of the robot (after [`kinematics::velocities`]).
pub fn kinetic_energy(model: &Model, data: &Data) -> f64 {
    let mut e = 0.0;
    for (i, b) in model.bodies.iter().enumerate() {
        let rc = data.com[i] - data.pose[i].pos;
        let w = data.omega[i];
        let vc = data.vel[i] + w.cross(&rc);
        let wl = data.pose[i].rot.tr_mul(&w);
        e += 0.5 * b.inertia.mass * vc.norm_squared() + 0.5 * wl.dot(&(b.inertia.tensor * wl));
    }
    e
}

/// Potential energy in `gravity` (after [`kinematics::positions`]), zero at the world origin.
pub fn potential_energy(model: &Model, data: &Data, gravity: &Vector3<f64>) -> f64 {
    let mut e = -model.base_inertia.mass * gravity.dot(&model.base_inertia.com);
    for (i, b) in model.bodies.iter().enumerate() {
        e -= b.inertia.mass * gravity.dot(&data.com[i]);
    }
    e
}
