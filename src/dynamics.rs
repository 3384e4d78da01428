//! The joint-space mass matrix M(q) (composite rigid bodies), the bias forces h(q, qd), and
//! forward dynamics `qdd = M^-1 (tau - h)` by a Cholesky-type factorisation: the replay in
//! `verify` runs on these.
//!
//! M is factorised as `L^T D L` in place. For a branching tree without mimic joints the factors
//! keep the tree's sparsity, so the cost follows the depth of the tree rather than nv^3; a chain
//! (or a model with mimic joints) takes the dense form, and from 48 degrees of freedom
//! on faer's blocked Cholesky.
//!
//! The composite inertias are kept about the world origin (mass m, first moment h = m c and
//! rotational inertia I_O), so a subtree moving with joint j's unit motion — angular `s`,
//! origin velocity `o x s` for a revolute joint, `0` and `s` for a prismatic one — has momentum
//! `p = m v_O + w x h`, `L = I_O w + h x v_O`, and `M[j,k] = S_j . (L, p)` over the subtree of k.

use std::mem::MaybeUninit;

use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt::factor::cholesky_in_place;
use faer::linalg::cholesky::llt::solve::solve_in_place_with_conj;
use faer::{Conj, MatMut, MatRef, Par};
use nalgebra::{Matrix3, Vector3};

use crate::error::{Error, Result};
use crate::kane::{self, Loads};
use crate::kinematics::{self, Data};
use crate::tree::Model;

/// Fills `data.mass` with M(q) (symmetric, nv x nv).
pub fn mass_matrix(model: &Model, data: &mut Data, q: &[f64]) {
    kinematics::positions(model, data, q);
    composite_mass_matrix(model, data, data.structure, true);
}

/// How the bodies map onto the degrees of freedom, which decides the pattern of M(q).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Structure {
    /// Body i is degree of freedom i and the tree is one chain: M is dense, and the bodies on
    /// the path of body i to the base are 0..=i.
    Chain,
    /// Body i is degree of freedom i in a branching tree: M[i][j] is zero unless one of i, j
    /// lies on the other's path to the base, and the factors of M keep that pattern.
    Tree,
    /// Mimic joints: several bodies share a degree of freedom, M has no pattern to use.
    Mimic,
}

impl Structure {
    pub(crate) fn of(model: &Model) -> Structure {
        if model.bodies.len() != model.nv() {
            return Structure::Mimic;
        }
        let mut chain = true;
        for (i, b) in model.bodies.iter().enumerate() {
            if b.dof != i {
                return Structure::Mimic;
            }
            chain &= b.parent == i.checked_sub(1);
        }
        if chain {
            Structure::Chain
        } else {
            Structure::Tree
        }
    }
}

/// Marks "no parent" in `Data::parent`.
pub(crate) const ROOT: usize = usize::MAX;

/// A symmetric 3 x 3 matrix by its six distinct entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Sym3 {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

impl Sym3 {
    /// `r t r^T` for the symmetric `t`, computing only the six distinct entries.
    #[inline(always)]
    fn rotated(r: &Matrix3<f64>, t: &Matrix3<f64>) -> Sym3 {
        let (txx, tyy, tzz, txy, txz, tyz) = (t.m11, t.m22, t.m33, t.m12, t.m13, t.m23);
        // Rows of a = r t.
        let row = |r1: f64, r2: f64, r3: f64| {
            (
                r1 * txx + r2 * txy + r3 * txz,
                r1 * txy + r2 * tyy + r3 * tyz,
                r1 * txz + r2 * tyz + r3 * tzz,
            )
        };
        let a1 = row(r.m11, r.m12, r.m13);
        let a2 = row(r.m21, r.m22, r.m23);
        let a3 = row(r.m31, r.m32, r.m33);
        Sym3 {
            xx: a1.0 * r.m11 + a1.1 * r.m12 + a1.2 * r.m13,
            yy: a2.0 * r.m21 + a2.1 * r.m22 + a2.2 * r.m23,
            zz: a3.0 * r.m31 + a3.1 * r.m32 + a3.2 * r.m33,
            xy: a1.0 * r.m21 + a1.1 * r.m22 + a1.2 * r.m23,
            xz: a1.0 * r.m31 + a1.1 * r.m32 + a1.2 * r.m33,
            yz: a2.0 * r.m31 + a2.1 * r.m32 + a2.2 * r.m33,
        }
    }

    #[inline(always)]
    fn add(&mut self, o: &Sym3) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.zz += o.zz;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yz += o.yz;
    }

    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }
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
    if data.massless[i] {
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

/// M(q) from the poses already in `data`, into the column-major `data.mass`. With `full` all of
/// M is written; without, for [`Structure::Chain`] and [`Structure::Tree`], only the entries
/// (j, i) with j on the path of i to the base, in the upper triangle, which is all the
/// factorisation reads.
fn composite_mass_matrix(model: &Model, data: &mut Data, structure: Structure, full: bool) {
    let n = model.bodies.len();
    let nv = model.nv();
    for i in 0..n {
        body_terms(model, data, i);
    }
    let mass = data.mass.as_mut_slice();
    // A chain writes every entry; mimic joints add into theirs.
    if structure == Structure::Mimic || (full && structure == Structure::Tree) {
        mass.fill(0.0);
    }
    let motion = &data.motion[..n];
    let parent = &data.parent[..n];
    // Leaves first: when body i comes, its descendants are already in its composite inertia.
    for i in (0..n).rev() {
        let (w, v) = motion[i];
        let (m, h, ir) = (data.ic_mass[i], data.ic_first[i], data.ic_rot[i]);
        let up = parent[i];
        if up != ROOT {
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
                while j != ROOT {
                    column[j] = entry(j);
                    j = parent[j];
                }
            }
            Structure::Tree => {
                // Few entries on the paths: mirror them here rather than the whole triangle.
                let mut j = i;
                while j != ROOT {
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
                while j != ROOT {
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

/// Joint accelerations under torques `tau` at `(q, qd)`: solves `M qdd = tau - h` by an
/// `L^T D L` factorisation that keeps the tree's sparsity (Featherstone, Rigid Body Dynamics
/// Algorithms, Sec. 6.5). Afterwards `data.mass` holds those factors, not M ([`mass_matrix`]
/// gives M). Fails when M is not positive definite (a moving body with no mass and no massive
/// children).
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    loads: &Loads,
    qdd: &mut [f64],
) -> Result<()> {
    let nv = model.nv();
    assert_eq!(tau.len(), nv, "tau has the wrong length");
    assert_eq!(qdd.len(), nv, "qdd has the wrong length");
    let mut h = std::mem::take(&mut data.tau_tmp);
    bias_forces(model, data, q, qd, loads, &mut h);
    for k in 0..nv {
        qdd[k] = tau[k] - h[k];
    }
    data.tau_tmp = h;
    let structure = data.structure;
    let large = structure != Structure::Tree && nv >= LARGE;
    composite_mass_matrix(model, data, structure, large);
    let mass = data.mass.as_mut_slice();
    let ok = match structure {
        Structure::Tree => solve_tree(&data.parent, mass, qdd),
        _ if large => solve_blocked(nv, mass, qdd, &mut data.solve_scratch),
        Structure::Chain | Structure::Mimic => solve_dense(nv, mass, qdd),
    };
    if ok {
        Ok(())
    } else {
        Err(singular_mass_error(model))
    }
}

/// Factorises `M = L^T D L` in place and solves `M x = b` (b in, x out), for a model whose
/// body i is degree of freedom i, with `parent` its parents (`ROOT` for the base): `L[k][j]` is
/// non-zero only for j on the path of k to the base. M is read from the upper triangle of the
/// column-major `mass` (entry (j, k), j <= k, at `j + k nv`), which receives `L[k][j]` and D on
/// the diagonal. False when M is not positive definite.
fn solve_tree(parent: &[usize], mass: &mut [f64], b: &mut [f64]) -> bool {
    let nv = b.len();
    for k in (0..nv).rev() {
        let d = mass[k * nv + k];
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let (head, tail) = mass.split_at_mut(k * nv);
        let col_k = &mut tail[..nv];
        let mut i = parent[k];
        while i != ROOT {
            let a = col_k[i] / d;
            let col_i = &mut head[i * nv..(i + 1) * nv];
            let mut j = i;
            while j != ROOT {
                col_i[j] -= a * col_k[j];
                j = parent[j];
            }
            col_k[i] = a;
            i = parent[i];
        }
    }
    // L^T y = b, then D z = y, then L x = z.
    for k in (0..nv).rev() {
        let col_k = &mass[k * nv..(k + 1) * nv];
        let bk = b[k];
        let mut j = parent[k];
        while j != ROOT {
            b[j] -= col_k[j] * bk;
            j = parent[j];
        }
    }
    for k in 0..nv {
        b[k] /= mass[k * nv + k];
    }
    for k in 0..nv {
        let col_k = &mass[k * nv..(k + 1) * nv];
        let mut sum = 0.0;
        let mut j = parent[k];
        while j != ROOT {
            sum += col_k[j] * b[j];
            j = parent[j];
        }
        b[k] -= sum;
    }
    true
}

/// From this many degrees of freedom on, a dense M is factorised by faer's blocked Cholesky.
pub(crate) const LARGE: usize = 48;

/// Scratch that [`solve_blocked`] needs for `nv` degrees of freedom, in bytes.
pub(crate) fn blocked_scratch_bytes(nv: usize) -> usize {
    if nv < LARGE {
        return 0;
    }
    faer::linalg::cholesky::llt::factor::cholesky_in_place_scratch::<f64>(nv, Par::Seq, Default::default())
        .unaligned_bytes_required()
}

/// `M = L L^T` by faer from the lower triangle of the column-major `mass`, then `M x = b`.
fn solve_blocked(nv: usize, mass: &mut [f64], b: &mut [f64], scratch: &mut [MaybeUninit<u8>]) -> bool {
    let stack = MemStack::new(scratch);
    let a = MatMut::from_column_major_slice_mut(mass, nv, nv);
    if cholesky_in_place(a, Default::default(), Par::Seq, stack, Default::default()).is_err() {
        return false;
    }
    let l = MatRef::from_column_major_slice(mass, nv, nv);
    let rhs = MatMut::from_column_major_slice_mut(b, nv, 1);
    solve_in_place_with_conj(l, Conj::No, rhs, Par::Seq, stack);
    true
}

/// The dense form of [`solve_tree`] (every j < k on the path): `M = L^T D L` from the upper
/// triangle of `mass`, column by column, so the inner loops run over contiguous memory.
fn solve_dense(nv: usize, mass: &mut [f64], b: &mut [f64]) -> bool {
    for k in (0..nv).rev() {
        let d = mass[k * nv + k];
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let (head, tail) = mass.split_at_mut(k * nv);
        let col_k = &mut tail[..nv];
        for i in (0..k).rev() {
            let a = col_k[i] / d;
            let col_i = &mut head[i * nv..i * nv + i + 1];
            for (x, y) in col_i.iter_mut().zip(&col_k[..=i]) {
                *x -= a * y;
            }
            col_k[i] = a;
        }
    }
    for k in (0..nv).rev() {
        let col_k = &mass[k * nv..k * nv + k];
        let bk = b[k];
        for (x, l) in b[..k].iter_mut().zip(col_k) {
            *x -= l * bk;
        }
    }
    for k in 0..nv {
        b[k] /= mass[k * nv + k];
    }
    for k in 0..nv {
        let col_k = &mass[k * nv..k * nv + k];
        let sum: f64 = col_k.iter().zip(&b[..k]).map(|(l, x)| l * x).sum();
        b[k] -= sum;
    }
    true
}

fn singular_mass_error(model: &Model) -> Error {
    let massless: Vec<&str> = model
        .bodies
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let sub = *i..model.bodies[*i].subtree_end;
            sub.map(|k| model.bodies[k].inertia.mass).sum::<f64>() <= 0.0
        })
        .map(|(_, b)| b.joint.as_str())
        .collect();
    let why = if massless.is_empty() {
        "the mass matrix is not positive definite".to_string()
    } else {
        format!(
            "the mass matrix is singular: joint(s) {} move no mass; give their links an <inertial>",
            massless.join(", ")
        )
    };
    Error::input(&model.name, "forward dynamics", why)
}

#[cfg(test)]
mod tests {
    use std::fmt::Write;

    use nalgebra::{DMatrix, DVector, Vector3};

    use super::*;
    use crate::kane::inverse_dynamics;

    /// A URDF of `n` revolute links; link i hangs from `parent(i)`, and every `mimic`-th joint
    /// follows the one before it.
    fn urdf(n: usize, parent: impl Fn(usize) -> usize, mimic: Option<usize>) -> String {
        let mut s = String::from("<robot name=\"t\"><link name=\"l0\"/>");
        for i in 1..=n {
            let axis = ["0 0 1", "0 1 0", "1 0 0", "0.6 0 0.8"][i % 4];
            let _ = write!(
                s,
                "<link name=\"l{i}\"><inertial><origin xyz=\"0.02 0.01 0.05\" rpy=\"0.1 0.2 {}\"/>\
                 <mass value=\"{}\"/><inertia ixx=\"0.02\" ixy=\"0.001\" ixz=\"0\" iyy=\"0.015\" iyz=\"0\" \
                 izz=\"0.01\"/></inertial></link><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
                 <child link=\"l{i}\"/><origin xyz=\"0.01 0 0.1\" rpy=\"0.3 0 0\"/><axis xyz=\"{axis}\"/>\
                 <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>",
                0.1 * i as f64,
                1.0 + 0.1 * (i % 5) as f64,
                parent(i)
            );
            if mimic.is_some_and(|k| i > 1 && i % k == 0) {
                let _ = write!(s, "<mimic joint=\"j{}\" multiplier=\"0.7\" offset=\"0.1\"/>", i - 1);
            }
            s.push_str("</joint>");
        }
        s.push_str("</robot>");
        s
    }

    fn check(name: &str, text: &str, structure: Structure) {
        let model = crate::urdf::parse(text, name).unwrap();
        assert_eq!(Structure::of(&model), structure, "{name}");
        let n = model.nv();
        let mut data = Data::new(&model);
        let wave = |k: usize, a: f64| (a * (k as f64 + 1.0)).sin();
        let q: Vec<f64> = (0..n).map(|k| 2.0 * wave(k, 0.7)).collect();
        let qd: Vec<f64> = (0..n).map(|k| wave(k, 1.3)).collect();
        let qdd: Vec<f64> = (0..n).map(|k| wave(k, 2.1)).collect();
        let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
        // M column by column from the inverse dynamics.
        mass_matrix(&model, &mut data, &q);
        let m = data.mass.clone();
        let mut reference = DMatrix::zeros(n, n);
        let mut col = vec![0.0; n];
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            inverse_dynamics(&model, &mut data, &q, &vec![0.0; n], &e, &Loads::default(), &mut col);
            reference.set_column(k, &DVector::from_column_slice(&col));
        }
        assert!((&m - &reference).norm() <= 1e-11 * m.norm(), "{name}: mass matrix");
        let mut tau = vec![0.0; n];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
        let mut back = vec![0.0; n];
        for _ in 0..2 {
            // Twice: the second call starts from the factors the first left in `data.mass`.
            forward_dynamics(&model, &mut data, &q, &qd, &tau, &loads, &mut back).unwrap();
            let err = (DVector::from_column_slice(&back) - DVector::from_column_slice(&qdd)).norm();
            assert!(
                err <= 1e-9 * DVector::from_column_slice(&qdd).norm(),
                "{name}: FD(ID) error {err:e}"
            );
        }
    }

    #[test]
    fn every_factorisation_inverts_the_inverse_dynamics() {
        for n in [5, LARGE + 12] {
            check(&format!("chain {n}"), &urdf(n, |i| i - 1, None), Structure::Chain);
            // Two branches from the first link.
            let half = n / 2;
            let tree = urdf(n, |i| if i == half + 1 { 1 } else { i - 1 }, None);
            check(&format!("tree {n}"), &tree, Structure::Tree);
            check(
                &format!("mimic chain {n}"),
                &urdf(n, |i| i - 1, Some(4)),
                Structure::Mimic,
            );
        }
    }

    #[test]
    fn a_massless_leaf_is_reported() {
        // On the first link (a tree) and on the last (a chain), short and long.
        for (n, on) in [(3, 1), (3, 3), (LARGE + 2, 1), (LARGE + 2, LARGE + 2)] {
            let tip = format!(
                "<link name=\"tip\"/><joint name=\"jt\" type=\"continuous\"><parent link=\"l{on}\"/>\
                 <child link=\"tip\"/><axis xyz=\"0 0 1\"/></joint></robot>"
            );
            let text = urdf(n, |i| i - 1, None).replace("</robot>", &tip);
            let model = crate::urdf::parse(&text, "leaf").unwrap();
            let nv = model.nv();
            let mut data = Data::new(&model);
            let mut out = vec![0.0; nv];
            let z = vec![0.0; nv];
            let err = forward_dynamics(&model, &mut data, &z, &z, &z, &Loads::default(), &mut out).unwrap_err();
            assert!(err.to_string().contains("jt"), "{err}");
        }
    }
}
