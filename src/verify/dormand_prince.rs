//! The adaptive integrator of the dynamic replay: Dormand-Prince 5(4) with error control (the
//! pair behind MATLAB's ode45), independent of the solver's fixed-step two-derivative
//! Runge-Kutta method.

use crate::algorithm::kinematics::Data;
use crate::error::{Error, Result};

/// Dormand-Prince 5(4) with error control, fixed to reach the end of each interval exactly.
pub struct DormandPrince {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    next: Vec<f64>,
    pub accepted: usize,
    pub rejected: usize,
}

/// Relative and absolute tolerances of the step control.
pub const RTOL: f64 = 1e-11;
pub const ATOL: f64 = 1e-12;

/// The Dormand-Prince tableau: nodes, stage weights (row 6: the fifth-order solution) and the
/// error weights (fifth minus fourth order).
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
// Fifth-order weights are A[6]; the error is their difference from the fourth order.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl DormandPrince {
    /// Stages for a state of `dim` entries.
    pub fn new(dim: usize) -> DormandPrince {
        DormandPrince {
            k: std::array::from_fn(|_| vec![0.0; dim]),
            tmp: vec![0.0; dim],
            next: vec![0.0; dim],
            accepted: 0,
            rejected: 0,
        }
    }

    /// Integrates `x` from `t0` to `t1`; returns the step size to try next.
    pub fn advance<F>(&mut self, x: &mut [f64], t0: f64, t1: f64, mut h: f64, data: &mut Data, f: &mut F) -> Result<f64>
    where
        F: FnMut(f64, &[f64], &mut [f64], &mut Data) -> Result<()>,
    {
        let dim = x.len();
        let mut t = t0;
        let mut proposal = h;
        while t < t1 - 1e-14 * t1.abs().max(1.0) {
            let last = t + h >= t1;
            let step = if last { t1 - t } else { h };
            f(t, x, &mut self.k[0], data)?;
            for s in 1..7 {
                for i in 0..dim {
                    let mut acc = 0.0;
                    for (r, a) in A[s].iter().enumerate().take(s) {
                        acc += a * self.k[r][i];
                    }
                    self.tmp[i] = x[i] + step * acc;
                }
                let (done, rest) = self.k.split_at_mut(s);
                let _ = done;
                f(t + C[s] * step, &self.tmp, &mut rest[0], data)?;
            }
            // tmp now holds the fifth-order solution (stage 7 is evaluated at it).
            let mut err = 0.0;
            for i in 0..dim {
                let mut e = 0.0;
                for (r, w) in E.iter().enumerate() {
                    e += w * self.k[r][i];
                }
                let sc = ATOL + RTOL * x[i].abs().max(self.tmp[i].abs());
                err += (step * e / sc).powi(2);
            }
            let err = (err / dim as f64).sqrt();
            if !err.is_finite() {
                return Err(Error::Check(format!("the dynamic replay diverged at t = {t:.4} s")));
            }
            let factor = (0.9 * err.powf(-0.2)).clamp(0.2, 5.0);
            if err <= 1.0 {
                self.next.copy_from_slice(&self.tmp);
                x.copy_from_slice(&self.next);
                t += step;
                self.accepted += 1;
                if !last {
                    h = step * factor;
                }
                proposal = if last { h.max(step * factor) } else { h };
            } else {
                self.rejected += 1;
                h = step * factor;
                if h < 1e-12 {
                    return Err(Error::Check(format!(
                        "the dynamic replay needs steps below 1e-12 s at t = {t:.4} s"
                    )));
                }
            }
        }
        Ok(proposal)
    }
}
