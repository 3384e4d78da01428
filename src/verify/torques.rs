//! The cross-algorithm torque check: Kane's torques (the solution's) against the mass-matrix
//! route `M(q) qdd + h(q, qd)` (composite rigid bodies and the recursive bias forces) at every
//! sample.

use crate::algorithm::kinematics::Data;
use crate::algorithm::mass_matrix;
use crate::solve::Solution;
use crate::task::Task;

/// The torques `M(q) qdd + h(q, qd)` at every sample (flat, samples x nv) and their largest
/// difference from Kane's, relative to the largest of Kane's torques.
pub fn mass_matrix_torques(task: &Task, sol: &Solution, data: &mut Data) -> (Vec<f64>, f64) {
    let model = &task.model;
    let n = model.nv();
    let len = sol.len();
    let mut tau_mm = Vec::with_capacity(len * n);
    let mut h = vec![0.0; n];
    for k in 0..len {
        let range = k * n..(k + 1) * n;
        let (q, qd, qdd) = (sol.q_at(k), &sol.qd[range.clone()], &sol.qdd[range]);
        mass_matrix::bias_forces(model, data, q, qd, &task.loads, &mut h);
        mass_matrix::mass_matrix(model, data, q);
        for (i, hi) in h.iter().enumerate() {
            let mut s = *hi;
            for (j, a) in qdd.iter().enumerate() {
                s += data.mass[(i, j)] * a;
            }
            tau_mm.push(s);
        }
    }
    let diff = relative_difference(&sol.tau, &tau_mm);
    (tau_mm, diff)
}

/// The largest difference between two torque series, relative to the largest of the first.
pub fn relative_difference(tau: &[f64], other: &[f64]) -> f64 {
    let scale = tau.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1e-12);
    let diff = tau.iter().zip(other).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    diff / scale
}

/// Subtracts the contacts' share `Σ J_cᵀ λ_c` (the solution's `contact` columns) from the
/// mass-matrix torques `tau_mm` (flat, samples x nv), and zeroes the base rows of a free base
/// when the contacts balance them (they are unactuated, so the split's torques are zero there).
pub fn remove_contact_torques(task: &Task, sol: &Solution, data: &mut Data, tau_mm: &mut [f64]) {
    use crate::algorithm::contact_split::contact_jacobian;
    let model = &task.model;
    let n = model.nv();
    let pairs: Vec<_> = task.contacts.iter().map(|c| (c.frame, c.kind)).collect();
    let m: usize = pairs.iter().map(|p| p.1.rows()).sum();
    let mut jac = nalgebra::DMatrix::zeros(m, n);
    let mut scratch = nalgebra::Matrix6xX::zeros(n);
    for k in 0..sol.len() {
        crate::algorithm::kinematics::positions(model, data, sol.q_at(k));
        contact_jacobian(model, data, &pairs, &mut scratch, &mut jac);
        let lambda = &sol.contact[k * m..(k + 1) * m];
        for i in 0..n {
            let jl: f64 = (0..m).map(|r| jac[(r, i)] * lambda[r]).sum();
            tau_mm[k * n + i] -= jl;
        }
    }
}
