//! Steps in the solved accelerations: where `qdd` (and so the torques) jumps between two
//! neighbouring samples rather than changing smoothly.
//!
//! A replay that integrates across such a step makes an error that grows linearly with the
//! window (the step's impulse is misplaced within one sample), not exponentially as the
//! open-loop growth would; the replay hint names the step instead of the window.

use crate::solve::Solution;

/// How much larger than the neighbouring sample-to-sample changes a change must be to count as
/// a step: a smooth `qdd` changes by about `qddd / rate` per sample on both sides.
const STEP_FACTOR: f64 = 8.0;

/// Samples either side whose changes are the step's neighbours.
const NEIGHBOURS: usize = 3;

/// The largest step in one degree of freedom's acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// The degree of freedom (index into the model's velocities).
    pub dof: usize,
    /// The times of the two samples it lies between (s).
    pub from: f64,
    pub to: f64,
    /// `qdd[to] - qdd[from]` (rad/s^2 or m/s^2).
    pub size: f64,
}

/// The largest step in `qdd`, if any change between neighbouring samples is more than
/// `STEP_FACTOR` times every change within `NEIGHBOURS` samples of it and more than 1e-9
/// of the largest `|qdd|`.
pub fn largest_step(sol: &Solution) -> Option<Jump> {
    let (n, len) = (sol.nv, sol.len());
    if n == 0 || len < 3 {
        return None;
    }
    let peak = sol.qdd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut best: Option<Jump> = None;
    for d in 0..n {
        let change = |k: usize| sol.qdd[(k + 1) * n + d] - sol.qdd[k * n + d];
        for k in 0..len - 1 {
            let c = change(k).abs();
            if c <= 1e-9 * peak || best.is_some_and(|b| c <= b.size.abs()) {
                continue;
            }
            let lo = k.saturating_sub(NEIGHBOURS);
            let hi = (k + NEIGHBOURS).min(len - 2);
            let around = (lo..=hi)
                .filter(|&j| j != k)
                .fold(0.0f64, |m, j| m.max(change(j).abs()));
            if c > STEP_FACTOR * around {
                best = Some(Jump {
                    dof: d,
                    from: sol.time[k],
                    to: sol.time[k + 1],
                    size: change(k),
                });
            }
        }
    }
    best
}
