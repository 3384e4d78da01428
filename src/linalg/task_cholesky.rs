//! Cholesky factorisation of the small task-space systems `A y = u` of the redundancy resolver
//! (m x m with m <= 6 task rows, held in the leading block of a 6 x 6 matrix).
//!
//! nalgebra's `Cholesky` is written for any size and, measured on the 6-row arm task, its
//! factorisation and solves took a third of a solver sample. Here the size is a const generic,
//! chosen once per call from m, so every loop has a known trip count and unrolls; the factor is
//! kept, so the acceleration reuses the one the velocity made.

use nalgebra::{Matrix6, Vector6};

/// The lower Cholesky factor `L` (`A = L L^T`) of the leading m x m block of a symmetric
/// matrix, in the leading block of a 6 x 6 matrix (only its lower triangle is used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factor {
    m: usize,
    l: Matrix6<f64>,
    /// `1 / L_kk`: the solves multiply instead of dividing.
    inv_diag: Vector6<f64>,
}

impl Factor {
    /// The factor of the leading `m x m` block of `a` (only its lower triangle is read). `None`
    /// when the block is not positive definite, or, with `tolerance` > 0, when a pivot `L_kk^2`
    /// falls to `tolerance` times the largest diagonal entry or below (numerically singular).
    pub fn new(a: &Matrix6<f64>, m: usize, tolerance: f64) -> Option<Factor> {
        let mut f = Factor::identity(m);
        f.refactor(a, m, tolerance).then_some(f)
    }

    /// [`Factor::new`] in place (no 6 x 6 copies on the per-sample path): false, and the
    /// factor unusable, when the block is not positive definite (or singular to `tolerance`).
    pub fn refactor(&mut self, a: &Matrix6<f64>, m: usize, tolerance: f64) -> bool {
        self.m = m;
        match m {
            0 => true,
            1 => factor::<1>(a, tolerance, self),
            2 => factor::<2>(a, tolerance, self),
            3 => factor::<3>(a, tolerance, self),
            4 => factor::<4>(a, tolerance, self),
            5 => factor::<5>(a, tolerance, self),
            6 => factor::<6>(a, tolerance, self),
            _ => panic!("at most 6 task rows, got {m}"),
        }
    }

    /// A placeholder for a system of `m` rows not factorised yet (the identity).
    pub fn identity(m: usize) -> Factor {
        Factor {
            m,
            l: Matrix6::identity(),
            inv_diag: Vector6::repeat(1.0),
        }
    }

    /// The solution `x` of `A x = b` over the leading m rows (zero below them).
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        match self.m {
            0 => Vector6::zeros(),
            1 => solve::<1>(self, b),
            2 => solve::<2>(self, b),
            3 => solve::<3>(self, b),
            4 => solve::<4>(self, b),
            5 => solve::<5>(self, b),
            _ => solve::<6>(self, b),
        }
    }
}

#[inline(always)]
fn factor<const M: usize>(a: &Matrix6<f64>, tolerance: f64, f: &mut Factor) -> bool {
    let mut scale: f64 = 0.0;
    for k in 0..M {
        scale = scale.max(a[(k, k)].abs());
    }
    let floor = (tolerance * scale.max(1e-300)).max(0.0);
    let l = &mut f.l;
    for j in 0..M {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        // Not positive (or NaN), or numerically zero: not factorisable.
        if d.is_nan() || d <= floor {
            return false;
        }
        let pivot = d.sqrt();
        l[(j, j)] = pivot;
        let inv = 1.0 / pivot;
        f.inv_diag[j] = inv;
        for i in j + 1..M {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s * inv;
        }
    }
    true
}

#[inline(always)]
fn solve<const M: usize>(f: &Factor, b: &Vector6<f64>) -> Vector6<f64> {
    let (l, inv) = (&f.l, &f.inv_diag);
    // L z = b, then L^T x = z.
    let mut x = Vector6::zeros();
    for i in 0..M {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s * inv[i];
    }
    for i in (0..M).rev() {
        let mut s = x[i];
        for k in i + 1..M {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s * inv[i];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64, for inputs no one chose.
    fn next(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn solves_agree_with_nalgebra_and_reproduce_the_right_hand_side() {
        let mut state = 7;
        for m in 1..=6 {
            for _ in 0..50 {
                // A = B B^T + 0.1 I over the leading block, junk elsewhere (never read).
                let b = Matrix6::from_fn(|_, _| next(&mut state));
                let mut a = b * b.transpose();
                for k in 0..6 {
                    a[(k, k)] += 0.1;
                }
                let rhs = Vector6::from_fn(|i, _| if i < m { next(&mut state) } else { 0.0 });
                let f = Factor::new(&a, m, 1e-14).expect("positive definite");
                let x = f.solve(&rhs);
                let block = a.view((0, 0), (m, m)).into_owned();
                let expected = nalgebra::Cholesky::new(block.clone())
                    .unwrap()
                    .solve(&rhs.rows(0, m).into_owned());
                for i in 0..m {
                    assert!((x[i] - expected[i]).abs() <= 1e-12 * (1.0 + expected[i].abs()), "m {m}");
                }
                for i in m..6 {
                    assert_eq!(x[i], 0.0);
                }
                let residual = (block * x.rows(0, m) - rhs.rows(0, m)).norm();
                assert!(residual <= 1e-12 * (1.0 + rhs.norm()), "m {m}: residual {residual:e}");
            }
        }
    }

    #[test]
    fn singular_and_indefinite_blocks_are_refused() {
        // Rank one: v v^T.
        let v = Vector6::new(1.0, 2.0, -1.0, 0.5, 0.0, 3.0);
        let a = v * v.transpose();
        for m in 2..=6 {
            assert!(Factor::new(&a, m, 1e-14).is_none(), "m {m}");
        }
        assert!(Factor::new(&a, 1, 1e-14).is_some());
        let mut indefinite = Matrix6::identity();
        indefinite[(2, 2)] = -1.0;
        assert!(Factor::new(&indefinite, 3, 0.0).is_none());
        assert!(Factor::new(&indefinite, 2, 0.0).is_some());
        let mut nan = Matrix6::identity();
        nan[(1, 0)] = f64::NAN;
        assert!(Factor::new(&nan, 2, 0.0).is_none());
    }
}
