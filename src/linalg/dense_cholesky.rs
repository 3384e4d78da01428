//! The Cholesky factorisation `A = L L^T` of a symmetric positive definite matrix of any size,
//! in a buffer allocated once, with solves in place: what the several-end-effector resolver
//! ([`crate::ik::priority`]) factors at every evaluation without allocating.

use nalgebra::DMatrix;

/// The lower factor of an `m x m` matrix.
#[derive(Debug, Clone)]
pub struct DenseCholesky {
    l: DMatrix<f64>,
}

impl DenseCholesky {
    /// Scratch for `m x m` matrices.
    pub fn new(m: usize) -> DenseCholesky {
        DenseCholesky {
            l: DMatrix::zeros(m, m),
        }
    }

    /// Factors `a` (its lower triangle is read); false when it is not positive definite or a
    /// pivot `L_kk^2` falls to `tolerance` times the largest diagonal entry or below.
    pub fn factor(&mut self, a: &DMatrix<f64>, tolerance: f64) -> bool {
        let m = self.l.nrows();
        let scale = (0..m).map(|k| a[(k, k)]).fold(0.0f64, f64::max);
        let l = &mut self.l;
        for j in 0..m {
            let mut d = a[(j, j)];
            for k in 0..j {
                d -= l[(j, k)] * l[(j, k)];
            }
            if !(d > tolerance * scale && d.is_finite()) {
                return false;
            }
            let djj = d.sqrt();
            l[(j, j)] = djj;
            for i in j + 1..m {
                let mut s = a[(i, j)];
                for k in 0..j {
                    s -= l[(i, k)] * l[(j, k)];
                }
                l[(i, j)] = s / djj;
            }
        }
        true
    }

    /// Solves `A x = b` in place (`b` of length m).
    pub fn solve(&self, b: &mut [f64]) {
        let l = &self.l;
        let m = l.nrows();
        for i in 0..m {
            let mut s = b[i];
            for k in 0..i {
                s -= l[(i, k)] * b[k];
            }
            b[i] = s / l[(i, i)];
        }
        for i in (0..m).rev() {
            let mut s = b[i];
            for k in i + 1..m {
                s -= l[(k, i)] * b[k];
            }
            b[i] = s / l[(i, i)];
        }
    }

    /// Solves `A X = B` in place, column by column (`b` with m rows).
    pub fn solve_columns(&self, b: &mut DMatrix<f64>) {
        let m = self.l.nrows();
        for col in b.as_mut_slice().chunks_exact_mut(m) {
            self.solve(col);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_symmetric_positive_definite_system() {
        let g = DMatrix::from_fn(4, 4, |i, j| ((i * 7 + j * 3) % 5) as f64 - 1.5);
        let a = &g * g.transpose() + DMatrix::identity(4, 4) * 0.3;
        let mut c = DenseCholesky::new(4);
        assert!(c.factor(&a, 1e-14));
        let x = nalgebra::DVector::from_vec(vec![0.3, -1.0, 2.0, 0.5]);
        let mut b = (&a * &x).as_slice().to_vec();
        c.solve(&mut b);
        for k in 0..4 {
            assert!((b[k] - x[k]).abs() < 1e-12, "{b:?}");
        }
        let singular = g.columns(0, 2) * g.columns(0, 2).transpose();
        assert!(!c.factor(&singular, 1e-14));
    }
}
