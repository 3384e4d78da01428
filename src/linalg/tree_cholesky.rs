//! The Cholesky-type factorisation of the mass matrix, `M = L^T D L`, in place, and the solve
//! `M x = b` with it: the one place forward dynamics factorises M.
//!
//! For a branching tree without mimic joints the factors keep the tree's sparsity (Featherstone,
//! Rigid Body Dynamics Algorithms, Sec. 6.5), so the cost follows the depth of the tree rather
//! than nv^3; a chain (or a model with mimic joints) takes the dense form, and from [`LARGE`]
//! degrees of freedom on faer's blocked Cholesky.

use std::mem::MaybeUninit;

use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt::factor::cholesky_in_place;
use faer::linalg::cholesky::llt::solve::solve_in_place_with_conj;
use faer::{Conj, MatMut, MatRef, Par};

/// The parent of a root in a parent list (the same value as `multibody::model::NO_PARENT`).
pub(crate) const NO_PARENT: usize = usize::MAX;

/// Which form the factorisation takes, chosen by the caller from the model's structure.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Form<'a> {
    /// A branching tree without mimic joints, whose body i is degree of freedom i, with its
    /// parents ([`NO_PARENT`] for the base): the factors keep the tree's sparsity.
    Tree(&'a [usize]),
    /// Any other structure with `nv` degrees of freedom: dense, blocked from [`LARGE`] on.
    Dense(usize),
}

impl Form<'_> {
    /// Whether the factorisation wants all of M ([`crate::algorithm::mass_matrix::composite`]
    /// with `full`): the blocked form reads the lower triangle, the others the upper one along
    /// the tree's paths.
    pub(crate) fn needs_full(self) -> bool {
        matches!(self, Form::Dense(nv) if nv >= LARGE)
    }
}

/// Factorises the column-major `mass` (M, as [`crate::algorithm::mass_matrix::composite`] wrote it for
/// [`Form::needs_full`]) in place and solves `M x = b` (b in, x out). False when M is not positive
/// definite.
pub(crate) fn factor_and_solve(form: Form, mass: &mut [f64], b: &mut [f64], scratch: &mut [MaybeUninit<u8>]) -> bool {
    match form {
        Form::Tree(parents) => solve_tree(parents, mass, b),
        Form::Dense(nv) if nv >= LARGE => solve_blocked(nv, mass, b, scratch),
        Form::Dense(nv) => solve_dense(nv, mass, b),
    }
}

/// Factorises `M = L^T D L` in place and solves `M x = b` (b in, x out), for a model whose
/// body i is degree of freedom i, with `parent` its parents ([`NO_PARENT`] for the base): `L[k][j]` is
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
        while i != NO_PARENT {
            let a = col_k[i] / d;
            let col_i = &mut head[i * nv..(i + 1) * nv];
            let mut j = i;
            while j != NO_PARENT {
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
        while j != NO_PARENT {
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
        while j != NO_PARENT {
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
pub(crate) fn scratch_bytes(nv: usize) -> usize {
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
