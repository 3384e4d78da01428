//! How several hands share the payload's required wrench: the least-norm solution of the grasp
//! equilibrium `G w = W`, and an internal squeeze in the null space of G.
//!
//! Hand i's wrench `w_i = [f_i; m_i]` (moment about its own origin `p_i`) acts on the payload's
//! centre of mass `c` as `G_i w_i = [f_i; m_i + (p_i - c) x f_i]`. Every `G_i` is invertible, so
//! `G W^-1 G^T = sum_i G_i G_i^T / rho_i` is positive definite for any number of hands, and
//! the least `sum_i rho_i |w_i|^2` under `G w = W` is `w_i = G_i^T mu / rho_i` with
//! `(sum_i G_i G_i^T / rho_i) mu = W` (the Lagrange conditions; with all `rho_i = 1` this is
//! `w = G^+ W`). Forces in N and moments in N m enter the norm as they are.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::spatial::skew;

/// The most hands a grasp may have (the split's scratch is on the stack).
pub const MAX_HANDS: usize = 8;

/// `G_i = [I 0; [r]x I]` for a hand at `r = p_i - c` from the centre of mass.
pub fn grasp_block(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut g = Matrix6::identity();
    g.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(r));
    g
}

/// The hands' wrench at the centre of mass `c`: `sum_i G_i w_i`.
pub fn resultant(points: &[Vector3<f64>], c: &Vector3<f64>, w: &[Vector6<f64>]) -> Vector6<f64> {
    points.iter().zip(w).map(|(p, w)| grasp_block(&(p - c)) * w).sum()
}

/// The least-norm split of `wrench` (about `c`, world axes) among hands at `points` with
/// weights `rho` (one per hand, positive), into `out`.
pub fn split(points: &[Vector3<f64>], c: &Vector3<f64>, wrench: &Vector6<f64>, rho: &[f64], out: &mut [Vector6<f64>]) {
    let mut a = Matrix6::zeros();
    for (p, r) in points.iter().zip(rho) {
        // G_i G_i^T = [I, S^T; S, S S^T + I] with S = [p - c]x.
        let s = skew(&(p - c));
        let mut b = Matrix6::identity();
        b.fixed_view_mut::<3, 3>(0, 3).copy_from(&s.transpose());
        b.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        b.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(s * s.transpose() + Matrix3::identity()));
        a += b / *r;
    }
    let mu = a
        .cholesky()
        .expect("sum of G_i G_i^T is positive definite")
        .solve(wrench);
    for ((p, r), w) in points.iter().zip(rho).zip(out.iter_mut()) {
        // G_i^T mu = [mu_f - (p - c) x mu_m; mu_m].
        let (mf, mm) = (mu.fixed_rows::<3>(0), mu.fixed_rows::<3>(3));
        let f = mf - (p - c).cross(&mm);
        *w = Vector6::new(f.x, f.y, f.z, mm.x, mm.y, mm.z) / *r;
    }
}

/// Adds a squeeze of `force` (N) between the hands at `a` and `b` to their wrenches (the first
/// two of `out`): each hand pushes towards the other, which adds no net force and no moment.
pub fn add_squeeze(a: &Vector3<f64>, b: &Vector3<f64>, force: f64, out: &mut [Vector6<f64>]) {
    let d = b - a;
    let len = d.norm();
    if len == 0.0 {
        return;
    }
    let u = d * (force / len);
    for k in 0..3 {
        out[0][k] += u[k];
        out[1][k] -= u[k];
    }
}
