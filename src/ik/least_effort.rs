//! `redundancy: {method: least-effort}`: at every evaluation, the null-space acceleration that
//! minimises the sum of squared effort shares, the hand following its path exactly.
//!
//! The velocity resolver ([`crate::ik::redundancy`]) realises the task with min-norm velocities
//! plus a null-space goal; least-effort adds to that goal a state `w` (one entry per joint)
//! whose rate `w'` it chooses. The consistent acceleration is affine in `w'`,
//! `qdd = qdd0 + P w'` with `P = N F` ([`Resolver::extra_rate_map`]: N the null-space
//! projector, F the `limits: keep` factors, so a held joint is not driven into its limit), and
//! so is the effort the muscles supply, `e = tau + suit = e0 + M P w'` (tau = M qdd + h). The
//! objective
//!
//! ```text
//! Phi(w') = sum_i ((e0 + M P w')_i / c_i)^2  +  beta |N qdd + k N qd|^2
//! ```
//!
//! with `c_i` the capacity on the side the effort is on, at the joint's angle and rate
//! ([`Capacity::at_rate`]), is a convex piecewise quadratic in `w'` with a continuous gradient
//! (each share term is zero with zero slope where the effort changes side). It is minimised by
//! Newton steps on the sides in use (a semi-smooth Newton method), each a linear least-squares
//! solve by Cholesky, until no effort changes side (normally one or two).
//!
//! The second term is the anti-whiplash damping: minimising the torque at each instant alone
//! lets the null-space velocity grow without bound on long runs (Hollerbach and Suh, "Redundancy
//! resolution of manipulators through torque optimization", IEEE J. Robot. Autom. 3, 1987). It
//! asks the null-space acceleration to be `-k` times the null-space velocity, a viscous damper
//! of rate `k` (the key `null_damping`, 1/s, default [`DEFAULT_NULL_DAMPING`]), weighted by
//! `beta`, the mean curvature of the share term over the null space
//! (`tr(P^T M R^2 M P) / tr(P^T P)`, R the diagonal of `1/c_i`), so that neither term swamps
//! the other whatever the units: a null-space velocity then decays at about `k/2`. `k = 0`
//! leaves the shares alone (`beta = 0`).
//!
//! Under `limits: keep` the extra goal is shaped like any null-space goal (`P = N F`), so a
//! joint in its limit zone is carried less and less by `w'`, and the resolver's push holds it
//! off its limit. A local method does not see a limit coming: where the least effort leads a
//! joint into its zone at speed, the shaping brakes it within the zone and the braking shows in
//! the torques (the verdict judges them like any others).
//!
//! Waived joints (`joint: none`) have no share; every other degree of freedom needs a capacity
//! (the task front end refuses least-effort otherwise). A side whose capacity is zero (a curve
//! beyond its range) counts with [`ZERO_CAPACITY_FLOOR`] of the other side. Everything works in
//! buffers allocated once: nothing is allocated per evaluation.

use nalgebra::DMatrix;

use crate::algorithm::kane::{self, Loads};
use crate::algorithm::kinematics::Data;
use crate::algorithm::mass_matrix::mass_matrix;
use crate::human::capacity::Capacity;
use crate::human::suit::Suit;
use crate::ik::redundancy::Resolver;
use crate::linalg::dense_cholesky::DenseCholesky;
use crate::multibody::model::Model;

/// The null-space damping rate when the task gives none (1/s).
pub const DEFAULT_NULL_DAMPING: f64 = 1.0;

/// A side of zero capacity counts as this fraction of the larger side's (or of 1 N m).
pub const ZERO_CAPACITY_FLOOR: f64 = 1e-6;

/// The most side updates of one evaluation.
const MAX_NEWTON: usize = 30;

/// What the muscles are judged against: the capacity and the suit's resistance.
#[derive(Debug, Clone, Copy)]
pub struct Strength<'a> {
    pub capacity: &'a Capacity,
    pub suit: &'a Suit,
    pub loads: &'a Loads,
}

/// The scratch of the least-effort choice, allocated once for a model.
#[derive(Debug, Clone)]
pub struct LeastEffort {
    /// The damping rate k (1/s).
    pub null_damping: f64,
    /// `P = dqdd/dw'` and the null-space projector N.
    p: DMatrix<f64>,
    null: DMatrix<f64>,
    /// `M P`.
    mp: DMatrix<f64>,
    hess: DMatrix<f64>,
    chol: DenseCholesky,
    /// Effort at `w' = 0`, suit included, and the chosen one.
    e0: Vec<f64>,
    effort: Vec<f64>,
    /// `N (qdd0 + k qd)`: the damping target's offset.
    d: Vec<f64>,
    qdd0: Vec<f64>,
    tau: Vec<f64>,
    /// Per joint: the capacities (lower, upper) at the state, and whether it is judged.
    lower: Vec<f64>,
    upper: Vec<f64>,
    judged: Vec<bool>,
    /// `1 / c_i` on the side in use (0 for a waived joint).
    r: Vec<f64>,
    /// The chosen rate of the extra goal.
    pub rate: Vec<f64>,
    /// `beta` of the last evaluation.
    pub beta: f64,
    /// Newton steps of the last evaluation.
    pub newton_steps: usize,
}

impl LeastEffort {
    /// Scratch for `model`, damping at `null_damping` (1/s); `judged[i]` false for a waived
    /// joint.
    pub fn new(model: &Model, null_damping: f64, capacity: &Capacity) -> LeastEffort {
        let n = model.nv();
        let z = || vec![0.0; n];
        LeastEffort {
            null_damping,
            p: DMatrix::zeros(n, n),
            null: DMatrix::zeros(n, n),
            mp: DMatrix::zeros(n, n),
            hess: DMatrix::zeros(n, n),
            chol: DenseCholesky::new(n),
            e0: z(),
            effort: z(),
            d: z(),
            qdd0: z(),
            tau: z(),
            lower: z(),
            upper: z(),
            judged: (0..n).map(|i| capacity.joints[i].is_some()).collect(),
            r: z(),
            rate: z(),
            beta: 0.0,
            newton_steps: 0,
        }
    }

    /// The least-effort acceleration at `(q, qd)` just returned by [`Resolver::velocity`] (an
    /// [`crate::ik::redundancy::Evaluation::Sample`], so that every body is placed): sets the
    /// resolver's extra rate to the chosen `w'` (also in [`LeastEffort::rate`]) and writes the
    /// consistent acceleration into `qdd`.
    #[allow(clippy::too_many_arguments)]
    pub fn accelerate(
        &mut self,
        model: &Model,
        data: &mut Data,
        resolver: &mut Resolver,
        q: &[f64],
        qd: &[f64],
        target: &crate::ik::path::Target,
        strength: Strength,
        qdd: &mut [f64],
    ) {
        let n = model.nv();
        self.rate.iter_mut().for_each(|x| *x = 0.0);
        resolver.set_extra_rate(&self.rate);
        let mode = crate::ik::settings::Acceleration::Consistent;
        resolver.acceleration(model, data, q, qd, target, mode, &mut self.qdd0);
        resolver.extra_rate_map(&mut self.p, true);
        resolver.extra_rate_map(&mut self.null, false);
        kane::inverse_dynamics_at_poses(model, data, qd, &self.qdd0, strength.loads, &mut self.tau);
        mass_matrix(model, data, q);
        // By hand: nalgebra's dynamic gemm packs its operands in heap buffers.
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += data.mass[(i, k)] * self.p[(k, j)];
                }
                self.mp[(i, j)] = s;
            }
        }
        for i in 0..n {
            self.e0[i] = self.tau[i] + strength.suit.torque(i, q[i], qd[i]);
            let (lo, hi) = strength.capacity.at_rate(i, q[i], qd[i]).unwrap_or((0.0, 0.0));
            let floor = ZERO_CAPACITY_FLOOR * lo.abs().max(hi.abs()).max(1.0);
            self.lower[i] = lo.abs().max(floor);
            self.upper[i] = hi.abs().max(floor);
        }
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += self.null[(i, j)] * (self.qdd0[j] + self.null_damping * qd[j]);
            }
            self.d[i] = s;
        }
        self.effort.copy_from_slice(&self.e0);
        self.sides();
        self.beta = if self.null_damping == 0.0 {
            0.0
        } else {
            self.mean_curvature()
        };
        self.newton_steps = 0;
        while self.newton_steps < MAX_NEWTON {
            self.newton_steps += 1;
            if !self.newton() {
                break;
            }
        }
        resolver.set_extra_rate(&self.rate);
        for i in 0..n {
            let mut s = self.qdd0[i];
            for j in 0..n {
                s += self.p[(i, j)] * self.rate[j];
            }
            qdd[i] = s;
        }
    }

    /// `1/c_i` on the side of the current effort (0 for a waived joint).
    fn sides(&mut self) -> bool {
        let mut changed = false;
        for i in 0..self.r.len() {
            let r = if !self.judged[i] {
                0.0
            } else if self.effort[i] >= 0.0 {
                1.0 / self.upper[i]
            } else {
                1.0 / self.lower[i]
            };
            changed |= r != self.r[i];
            self.r[i] = r;
        }
        changed
    }

    /// The share term's mean curvature over the null space, `tr(P^T M R^2 M P) / tr(P^T P)`.
    fn mean_curvature(&self) -> f64 {
        let n = self.r.len();
        let (mut num, mut den) = (0.0, 0.0);
        for j in 0..n {
            for i in 0..n {
                num += (self.r[i] * self.mp[(i, j)]).powi(2);
                den += self.p[(i, j)].powi(2);
            }
        }
        if den > 0.0 {
            num / den
        } else {
            0.0
        }
    }

    /// One Newton step on the current sides: solves the least squares for `w'`, updates the
    /// efforts and the sides; true when a side changed (another step is due).
    fn newton(&mut self) -> bool {
        let n = self.r.len();
        let mut trace = 0.0;
        for a in 0..n {
            for b in 0..=a {
                let mut h = 0.0;
                for i in 0..n {
                    let r2 = self.r[i] * self.r[i];
                    h += r2 * self.mp[(i, a)] * self.mp[(i, b)] + self.beta * self.p[(i, a)] * self.p[(i, b)];
                }
                self.hess[(a, b)] = h;
            }
            trace += self.hess[(a, a)];
        }
        // The task directions (outside P's range) have no curvature: a tiny ridge holds them at 0.
        let ridge = 1e-12 * trace / n as f64 + 1e-300;
        for a in 0..n {
            self.hess[(a, a)] += ridge;
            let mut g = 0.0;
            for i in 0..n {
                g += self.r[i] * self.r[i] * self.mp[(i, a)] * self.e0[i] + self.beta * self.p[(i, a)] * self.d[i];
            }
            self.rate[a] = -g;
        }
        if !self.chol.factor(&self.hess, 0.0) {
            self.rate.iter_mut().for_each(|x| *x = 0.0);
            return false;
        }
        self.chol.solve(&mut self.rate);
        for i in 0..n {
            let mut e = self.e0[i];
            for j in 0..n {
                e += self.mp[(i, j)] * self.rate[j];
            }
            self.effort[i] = e;
        }
        self.sides()
    }

    /// The objective at extra rate `wd` on the last evaluation's matrices, the sides taken from
    /// the efforts at `wd`, for checks: the share term `sum (e_i / c_i)^2` and the damping
    /// term.
    pub fn objective(&self, wd: &[f64]) -> (f64, f64) {
        let n = self.r.len();
        let (mut shares, mut rest) = (0.0, 0.0);
        for i in 0..n {
            let (mut e, mut a) = (self.e0[i], self.d[i]);
            for j in 0..n {
                e += self.mp[(i, j)] * wd[j];
                a += self.p[(i, j)] * wd[j];
            }
            if self.judged[i] {
                let c = if e >= 0.0 { self.upper[i] } else { self.lower[i] };
                shares += (e / c).powi(2);
            }
            rest += self.beta * a * a;
        }
        (shares, rest)
    }
}
