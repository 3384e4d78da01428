//! A solved motion's torques for another task with the same motion: one that differs only in
//! the inertias of some bodies (a payload's mass, centre or inertia on a fixed base), through
//! the regressor of those bodies ([`crate::algorithm::regressor`]): `tau = tau_solved + Y (pi -
//! pi_solved)` at every sample, exact in real arithmetic, within rounding of Kane's own pass in
//! floating point; and the exact torque of one sample ([`exact_torques_at`]) where the last bit
//! matters.

use crate::algorithm::kane;
use crate::algorithm::kinematics::{self, Data};
use crate::algorithm::regressor::{self, PARAMS};
use crate::solve::Solution;
use crate::task::Task;

/// The regressors of some bodies along a solved motion.
#[derive(Debug, Clone)]
pub struct Regressor {
    /// The bodies whose inertias may differ.
    pub bodies: Vec<usize>,
    /// Their parameters in the solved task.
    base: Vec<[f64; PARAMS]>,
    nv: usize,
    /// `y[((k * bodies) + b) * nv * PARAMS + d * PARAMS + p]`.
    y: Vec<f64>,
    /// The largest `|y|` over the samples, `[(b * nv + d) * PARAMS + p]`.
    y_max: Vec<f64>,
}

impl Regressor {
    /// The regressors of `bodies` along `sol`, the solution of `task`.
    pub fn new(task: &Task, sol: &Solution, bodies: &[usize]) -> Regressor {
        let model = &task.model;
        let nv = sol.nv;
        let per = nv * PARAMS;
        let mut y = vec![0.0; sol.len() * bodies.len() * per];
        let mut data = Data::new(model);
        for k in 0..sol.len() {
            let rows = k * nv..(k + 1) * nv;
            kinematics::positions(model, &mut data, &sol.q[rows.clone()]);
            kinematics::accelerations_at_poses(model, &mut data, &sol.qd[rows.clone()], &sol.qdd[rows]);
            for (b, &body) in bodies.iter().enumerate() {
                let at = (k * bodies.len() + b) * per;
                regressor::body_regressor(model, &data, body, &task.loads.gravity, &mut y[at..at + per]);
            }
        }
        let mut y_max = vec![0.0f64; bodies.len() * per];
        for row in y.chunks_exact(bodies.len() * per) {
            for (m, v) in y_max.iter_mut().zip(row) {
                *m = m.max(v.abs());
            }
        }
        Regressor {
            y_max,
            bodies: bodies.to_vec(),
            base: bodies
                .iter()
                .map(|&b| regressor::params(&model.bodies[b].inertia))
                .collect(),
            nv,
            y,
        }
    }

    /// The change of the bodies' parameters from `solved` (the task the regressor was built
    /// on) to `variant`, when that is all that changes the torques: the same bodies, loads and
    /// massless bodies, every other body's inertia bit for bit, no contacts (whose split is not
    /// affine in the torques) and a grasp, if any, unchanged by the caller's keys. `None`
    /// otherwise.
    pub fn change(&self, solved: &Task, variant: &Task) -> Option<Vec<[f64; PARAMS]>> {
        let (a, b) = (&solved.model, &variant.model);
        if a.bodies.len() != b.bodies.len()
            || a.massless != b.massless
            || solved.loads != variant.loads
            || !variant.contacts.is_empty()
            || solved.grasp.is_some() != variant.grasp.is_some()
        {
            return None;
        }
        for (i, (x, y)) in a.bodies.iter().zip(&b.bodies).enumerate() {
            if !self.bodies.contains(&i) && x.inertia != y.inertia {
                return None;
            }
        }
        for w in &variant.loads.external {
            if a.frames.get(w.frame).map(|f| f.offset) != b.frames.get(w.frame).map(|f| f.offset) {
                return None;
            }
        }
        Some(
            self.bodies
                .iter()
                .zip(&self.base)
                .map(|(&i, base)| {
                    let p = regressor::params(&b.bodies[i].inertia);
                    std::array::from_fn(|j| p[j] - base[j])
                })
                .collect(),
        )
    }

    /// The torques of `sol` (the solved task's) changed by the parameters `change`
    /// ([`Regressor::change`]) into `tau` (samples x nv). Allocates nothing.
    pub fn torques(&self, sol: &Solution, change: &[[f64; PARAMS]], tau: &mut [f64]) {
        let (nv, nb) = (self.nv, self.bodies.len());
        let per = nv * PARAMS;
        tau.copy_from_slice(&sol.tau);
        for (k, (tau, y)) in tau.chunks_exact_mut(nv).zip(self.y.chunks_exact(nb * per)).enumerate() {
            debug_assert!(k < sol.len());
            for (dp, y) in change.iter().zip(y.chunks_exact(per)) {
                for (t, row) in tau.iter_mut().zip(y.chunks_exact(PARAMS)) {
                    let mut sum = 0.0;
                    for p in 0..PARAMS {
                        sum += row[p] * dp[p];
                    }
                    *t += sum;
                }
            }
        }
    }

    /// For each degree of freedom, a bound over the samples on the size of the change's terms,
    /// `sum_p |Y_dp change_p|` (for bounds on the rounding).
    pub fn term_bound(&self, change: &[[f64; PARAMS]], out: &mut [f64]) {
        let nv = self.nv;
        out.fill(0.0);
        for (b, dp) in change.iter().enumerate() {
            for (d, o) in out.iter_mut().enumerate() {
                let m = &self.y_max[(b * nv + d) * PARAMS..(b * nv + d + 1) * PARAMS];
                *o += (0..PARAMS).map(|p| m[p] * dp[p].abs()).sum::<f64>();
            }
        }
    }
}

/// The torques of sample `k` of `sol` for `task` (whose motion `sol` is, without contacts), as
/// the solve computes them: the poses, Kane's pass on them and the grasp's share, the calls of
/// [`crate::solve::sample`] in its order, so the bits are the solve's. `grip` holds a wrench per
/// grasp hand. Allocates nothing.
pub fn exact_torques_at(
    task: &Task,
    sol: &Solution,
    k: usize,
    data: &mut Data,
    grip: &mut [nalgebra::Vector6<f64>],
    tau: &mut [f64],
) {
    let model = &task.model;
    let nv = sol.nv;
    let rows = k * nv..(k + 1) * nv;
    kinematics::positions(model, data, &sol.q[rows.clone()]);
    kane::inverse_dynamics_at_poses(model, data, &sol.qd[rows.clone()], &sol.qdd[rows], &task.loads, tau);
    if let Some(g) = &task.grasp {
        g.grip(sol.time[k], &task.loads.gravity, grip);
        g.add_torques(model, data, grip, tau);
    }
}
