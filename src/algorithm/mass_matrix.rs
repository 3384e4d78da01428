//! The joint-space mass matrix M(q) by composite rigid bodies, and the bias forces h(q, qd):
//! with Kane's inverse dynamics these give the equations of motion `M qdd + h = tau` that the
//! replay in `verify` integrates.
//!
//! The composite inertias are kept about the world origin (mass m, first moment h = m c and
//! rotational inertia I_O), so a subtree moving with joint j's unit motion — angular `s`,
//! origin velocity `o x s` for a revolute joint, `0` and `s` for a prismatic one — has momentum
//! `p = m v_O + w x h`, `L = I_O w + h x v_O`, and `M[j,k] = S_j . (L, p)` over the subtree of k.

use nalgebra::Vector3;

use crate::algorithm::kane::{self, Loads};
use crate::algorithm::kinematics;
use crate::multibody::data::Data;
use crate::multibody::model::{Model, Structure, NO_PARENT};
use crate::spatial::Sym3;

/// Fills `data.mass` with M(q) (symmetric, nv x nv).
pub fn mass_matrix(model: &Model, data: &mut Data, q: &[f64]) {
    kinematics::positions(model, data, q);
    let mut mass = std::mem::take(&mut data.mass);
    composite(model, data, true, mass.as_mut_slice());
    data.mass = mass;
}

/// Body i's own terms of the mass matrix from its pose: its parent, its joint's unit motion
/// and its inertia about the world origin (mass, first moment, rotational inertia).
#[inline(always)]
fn body_terms(model: &Model, data: &mut Data, i: usize) {
    let b = &model.bodies[i];
    let s = data.axis[i];
    data.motion[i] = if b.kind.is_rotational() {
        (s, data.pose[i].pos.cross(&s))
    } else {
        (Vector3::zeros(), s)
    };
    let m = b.inertia.mass;
    if model.massless[i] {
        data.ic_mass[i] = 0.0;
        data.ic_first[i] = Vector3::zeros();
        data.ic_rot[i] = Sym3::default();
        return;
    }
    let c = data.com[i];
    let mc = c * m;
    // Rotational inertia about the world origin: R I R^T + m (|c|^2 1 - c c^T).
    let mut ir = Sym3::rotated(&data.pose[i].rot, &b.inertia.tensor);
    let (xx, yy, zz) = (mc.x * c.x, mc.y * c.y, mc.z * c.z);
    ir.xx += yy + zz;
    ir.yy += xx + zz;
    ir.zz += xx + yy;
    ir.xy -= mc.x * c.y;
    ir.xz -= mc.x * c.z;
    ir.yz -= mc.y * c.z;
    data.ic_mass[i] = m;
    data.ic_first[i] = mc;
    data.ic_rot[i] = ir;
}

/// M(q) from the poses already in `data`, into the column-major `mass` (nv x nv). With `full` all of
/// M is written; without, for [`Structure::Chain`] and [`Structure::Tree`], only the entries
/// (j, i) with j on the path of i to the base, in the upper triangle, which is all the
/// factorisation reads.
pub(crate) fn composite(model: &Model, data: &mut Data, full: bool, mass: &mut [f64]) {
    let n = model.bodies.len();
    let nv = model.nv();
    for i in 0..n {
        body_terms(model, data, i);
    }
    let structure = model.structure;
    // A chain writes every entry; mimic joints add into theirs.
    if structure == Structure::Mimic || (full && structure == Structure::Tree) {
        mass.fill(0.0);
    }
    let motion = &data.motion[..n];
    let parent = &model.parents[..n];
    // Leaves first: when body i comes, its descendants are already in its composite inertia.
    for i in (0..n).rev() {
        let (w, v) = motion[i];
        let (m, h, ir) = (data.ic_mass[i], data.ic_first[i], data.ic_rot[i]);
        let up = parent[i];
        if up != NO_PARENT {
            data.ic_mass[up] += m;
            data.ic_first[up] += h;
            data.ic_rot[up].add(&ir);
        }
        // Momentum of the subtree of i moving with joint i's unit motion; M[j][i] is its
        // component along the unit motion of each joint j on the path to the base.
        let p = v * m + w.cross(&h);
        let l = ir.mul(&w) + h.cross(&v);
        let entry = |j: usize| {
            let (wj, vj) = motion[j];
            wj.dot(&l) + vj.dot(&p)
        };
        match structure {
            Structure::Chain => {
                let column = &mut mass[i * nv..(i + 1) * nv];
                let mut j = i;
                while j != NO_PARENT {
                    column[j] = entry(j);
                    j = parent[j];
                }
            }
            Structure::Tree => {
                // Few entries on the paths: mirror them here rather than the whole triangle.
                let mut j = i;
                while j != NO_PARENT {
                    let value = entry(j);
                    mass[i * nv + j] = value;
                    if full {
                        mass[j * nv + i] = value;
                    }
                    j = parent[j];
                }
            }
            Structure::Mimic => {
                let bi = &model.bodies[i];
                let mut j = i;
                while j != NO_PARENT {
                    let bj = &model.bodies[j];
                    let value = entry(j) * bi.scale * bj.scale;
                    let (di, dj) = (bi.dof, bj.dof);
                    // Off the diagonal of the body matrix, (i, j) and (j, i) both count, even
                    // when the two bodies share a degree of freedom.
                    mass[di * nv + dj] += value;
                    if j != i {
                        mass[dj * nv + di] += value;
                    }
                    j = parent[j];
                }
            }
        }
    }
    if full && structure == Structure::Chain {
        // Mirror the upper triangle.
        for i in 1..nv {
            let (head, tail) = mass.split_at_mut(i * nv);
            for (j, y) in tail[..i].iter().enumerate() {
                head[j * nv + i] = *y;
            }
        }
    }
}

/// Bias forces h(q, qd): Coriolis, centrifugal, gravity and external loads, the torques that
/// give zero acceleration.
pub fn bias_forces(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], loads: &Loads, h: &mut [f64]) {
    let zeros = std::mem::take(&mut data.zeros);
    kane::inverse_dynamics(model, data, q, qd, &zeros, loads, h);
    data.zeros = zeros;
}
