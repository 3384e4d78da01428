//! The inertial-parameter regressor of one body: Kane's torques are affine in each body's ten
//! inertial parameters `pi = (m, m c, I_o)` (mass, first moment `m c` and the inertia about the
//! body origin, body axes), `tau = tau_rest + Y(q, qd, qdd) pi`, so a payload's mass, centre of
//! mass or inertia changes the torques of a known motion by one small matrix-vector product per
//! sample (a sweep over a payload's mass, [`crate::solve::reuse`]).
//!
//! The body's inertia wrench about its origin `o` (world axes), with `R` its rotation, `w`,
//! `alpha` its angular velocity and acceleration, `a` the origin's acceleration and `g` gravity,
//! `u = R (m c)` and `J = R I_o R^T`:
//!
//!   F = m (a - g) + alpha x u + w x (w x u),   N = J alpha + w x J w + u x (a - g),
//!
//! the same wrench as [`crate::algorithm::kane`]'s `m (a_c - g)` and `I alpha + w x I w + (c - o)
//! x m (a_c - g)` with the parallel-axis theorem. Each joint `j` on the path from the body to
//! the root then takes `s_j . (N + (o - o_j) x F)` (revolute) or `s_j . F` (prismatic), times its
//! mimic scale, as Kane's backward pass accumulates it.

use nalgebra::{Matrix3, Vector3};

use crate::algorithm::kinematics::Data;
use crate::multibody::model::{Inertia, Model};

/// Number of inertial parameters of a body.
pub const PARAMS: usize = 10;

/// The inertial parameters `(m, m cx, m cy, m cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz)` of `inertia`
/// (its tensor about the centre of mass), the inertia about the body origin, body axes.
pub fn params(inertia: &Inertia) -> [f64; PARAMS] {
    let m = inertia.mass;
    let c = inertia.com;
    let h = c * m;
    let io = inertia.tensor + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
    [
        m,
        h.x,
        h.y,
        h.z,
        io[(0, 0)],
        io[(0, 1)],
        io[(0, 2)],
        io[(1, 1)],
        io[(1, 2)],
        io[(2, 2)],
    ]
}

/// The symmetric basis matrix of inertia parameter `p` (4..10 of [`params`]).
fn basis(p: usize) -> Matrix3<f64> {
    let mut b = Matrix3::zeros();
    let (i, j) = match p {
        4 => (0, 0),
        5 => (0, 1),
        6 => (0, 2),
        7 => (1, 1),
        8 => (1, 2),
        _ => (2, 2),
    };
    b[(i, j)] = 1.0;
    b[(j, i)] = 1.0;
    b
}

/// Body `body`'s regressor at the sample whose kinematics are in `data` (poses, velocities and
/// accelerations: [`crate::algorithm::kinematics::positions`] then
/// [`crate::algorithm::kinematics::accelerations_at_poses`]): `out[d * PARAMS + p]` is the torque
/// of degree of freedom `d` per unit of parameter `p` (length `nv * PARAMS`). Allocates nothing.
pub fn body_regressor(model: &Model, data: &Data, body: usize, gravity: &Vector3<f64>, out: &mut [f64]) {
    assert_eq!(out.len(), model.nv() * PARAMS, "regressor has the wrong length");
    out.fill(0.0);
    let rot = data.pose[body].rot;
    let (w, alpha) = (data.omega[body], data.alpha[body]);
    let ag = data.acc[body] - gravity;
    let (wl, al) = (rot.tr_mul(&w), rot.tr_mul(&alpha));
    let mut wrench = [(Vector3::zeros(), Vector3::zeros()); PARAMS];
    wrench[0] = (ag, Vector3::zeros());
    for (axis, column) in wrench.iter_mut().enumerate().skip(1).take(3) {
        let u = rot.column(axis - 1).into_owned();
        *column = (alpha.cross(&u) + w.cross(&w.cross(&u)), u.cross(&ag));
    }
    for (p, column) in wrench.iter_mut().enumerate().skip(4) {
        let b = basis(p);
        *column = (Vector3::zeros(), rot * (b * al + wl.cross(&(b * wl))));
    }
    let origin = data.pose[body].pos;
    let mut next = Some(body);
    while let Some(i) = next {
        let b = &model.bodies[i];
        let s = data.axis[i];
        let r = origin - data.pose[i].pos;
        let row = &mut out[b.dof * PARAMS..(b.dof + 1) * PARAMS];
        for (p, (f, n)) in wrench.iter().enumerate() {
            let t = if b.kind.is_rotational() {
                s.dot(&(n + r.cross(f)))
            } else {
                s.dot(f)
            };
            row[p] += b.scale * t;
        }
        next = b.parent;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::kane::{self, Loads};
    use crate::algorithm::kinematics;

    /// The torques' change from one inertia of the hand to another is the regressor times the
    /// change of parameters, against two passes of Kane's method (which takes the mass, centre
    /// and tensor about the centre, not the parameters), at a posture and rates with every term
    /// non-zero and gravity on.
    #[test]
    fn regressor_times_parameters_is_kanes_torque_change() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/astronaut_emu.urdf");
        let model = crate::parsers::urdf::load(&path).unwrap();
        let n = model.nv();
        let body = model.bodies.len() - 1;
        let q: Vec<f64> = (0..n).map(|d| 0.3 + 0.2 * d as f64).collect();
        let qd: Vec<f64> = (0..n).map(|d| 0.5 - 0.15 * d as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|d| -0.4 + 0.3 * d as f64).collect();
        let loads = Loads::gravity(Vector3::new(0.3, -9.81, 1.2));
        let mut data = Data::new(&model);
        let torques = |m: &Model, data: &mut Data| {
            let mut tau = vec![0.0; n];
            kane::inverse_dynamics(m, data, &q, &qd, &qdd, &loads, &mut tau);
            tau
        };
        let before = torques(&model, &mut data);
        let mut other = model.clone();
        let inertia = &mut other.bodies[body].inertia;
        let old = params(inertia);
        inertia.mass += 250.0;
        inertia.com += Vector3::new(0.12, -0.05, 0.3);
        inertia.tensor += Matrix3::new(20.0, 1.5, -2.0, 1.5, 31.0, 0.7, -2.0, 0.7, 12.0);
        let new = params(inertia);
        other.massless[body] = false;
        let after = torques(&other, &mut data);
        kinematics::positions(&model, &mut data, &q);
        kinematics::accelerations_at_poses(&model, &mut data, &qd, &qdd);
        let mut y = vec![0.0; n * PARAMS];
        body_regressor(&model, &data, body, &loads.gravity, &mut y);
        let scale = after.iter().chain(&before).fold(0.0f64, |a, t| a.max(t.abs()));
        assert!(scale > 10.0, "{scale}");
        for d in 0..n {
            let change: f64 = (0..PARAMS).map(|p| y[d * PARAMS + p] * (new[p] - old[p])).sum();
            let want = after[d] - before[d];
            assert!(
                (change - want).abs() <= 1e-12 * scale,
                "dof {d}: {change} against {want}"
            );
        }
    }
}
