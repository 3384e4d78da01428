//! How fast the open-loop dynamics amplify a difference, and the replay window that follows.
//!
//! Replaying solved torques open loop is an initial-value problem: on a system that is
//! unstable open loop (a standing body under gravity, a raised arm) any difference, even
//! round-off, grows like `e^(lambda t)`, where lambda is the largest real part of the
//! eigenvalues of the dynamics linearised about the solved motion. The replay therefore restarts
//! from the solved state every `GROWTH_EXPONENT / lambda` seconds, so that an error can grow at
//! most `e^GROWTH_EXPONENT`-fold within a window; a stable system (lambda T below the exponent
//! over the whole run) keeps one window.

use nalgebra::{DMatrix, Schur};

use crate::algorithm::kinematics::Data;
use crate::algorithm::{forward_dynamics, mass_matrix};
use crate::error::Result;
use crate::solve::Solution;
use crate::task::Task;

/// The most an error may grow within one replay window: `e^GROWTH_EXPONENT` (about 20-fold).
pub const GROWTH_EXPONENT: f64 = 3.0;

/// Samples of the solved motion at which the dynamics are linearised (evenly spaced, first and
/// last included).
const PROBES: usize = 9;

/// Where the replay window came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindowSource {
    /// `replay_window` in the task.
    Task,
    /// Chosen from the measured growth rate.
    Automatic,
}

/// The replay window and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Samples per window (the replay restarts from the solved state at multiples of it).
    pub samples: usize,
    /// The same in seconds.
    pub seconds: f64,
    /// Whether the whole run is one window.
    pub single: bool,
    pub source: WindowSource,
    /// Largest open-loop growth rate found along the motion (1/s), and the time of that sample.
    pub growth: f64,
    pub growth_time: f64,
    /// Length of the run (s).
    pub duration: f64,
}

impl Window {
    /// The window `task` asks for, or the automatic one for the growth rate `growth` (1/s).
    pub fn choose(task: &Task, len: usize, growth: f64, growth_time: f64) -> Window {
        let duration = (len.saturating_sub(1)) as f64 / task.rate;
        let (seconds, source) = match task.replay_window {
            Some(w) => (w, WindowSource::Task),
            None => (automatic_seconds(growth, duration), WindowSource::Automatic),
        };
        let samples = ((seconds * task.rate).round() as usize).max(1);
        Window {
            samples,
            seconds: samples as f64 / task.rate,
            single: samples + 1 >= len,
            source,
            growth,
            growth_time,
            duration,
        }
    }

    /// The same window restarted every `samples` samples instead (after a diverged replay).
    pub fn with_samples(&self, samples: usize, rate: f64) -> Window {
        Window {
            samples,
            seconds: samples as f64 / rate,
            single: false,
            ..*self
        }
    }

    /// The window the growth rate alone would choose (s), for hints.
    pub fn automatic(&self, duration: f64) -> f64 {
        automatic_seconds(self.growth, duration)
    }

    /// One line saying which window the replay used and why.
    pub fn describe(&self) -> String {
        let growth = format!(
            "open-loop growth {:.3} /s at t = {:.3} s",
            self.growth, self.growth_time
        );
        match (self.source, self.single) {
            (WindowSource::Task, true) => format!("replay in one window (replay_window in the task): {growth}"),
            (WindowSource::Task, false) => {
                format!("replay restarted every {:.4} s (replay_window in the task): {growth}", self.seconds)
            }
            (WindowSource::Automatic, true) => format!(
                "replay in one window: {growth}; over the {:.4} s run an error grows at most e^{:.2}",
                self.duration,
                self.growth * self.duration
            ),
            (WindowSource::Automatic, false) => format!(
                "replay restarted every {:.4} s: {growth} (an error may grow e^{GROWTH_EXPONENT} = {:.0}-fold per window)",
                self.seconds,
                GROWTH_EXPONENT.exp()
            ),
        }
    }
}

fn automatic_seconds(growth: f64, duration: f64) -> f64 {
    if growth * duration <= GROWTH_EXPONENT {
        duration
    } else {
        GROWTH_EXPONENT / growth
    }
}

/// The largest real part of the eigenvalues of the open-loop dynamics linearised about the
/// solved state at evenly spaced samples, and the time of the sample where it is largest.
/// Fails (with forward dynamics' error) when forward dynamics is impossible.
pub fn open_loop_growth(task: &Task, sol: &Solution, data: &mut Data) -> Result<(f64, f64)> {
    let len = sol.len();
    let probes = PROBES.min(len);
    let mut worst = (f64::NEG_INFINITY, 0.0);
    for p in 0..probes {
        let k = if probes > 1 { p * (len - 1) / (probes - 1) } else { 0 };
        let rate = growth_at(task, sol, k, data)?;
        if rate > worst.0 {
            worst = (rate, sol.time[k]);
        }
    }
    Ok((worst.0.max(0.0), worst.1))
}

/// The largest real part of the eigenvalues of `A = [[0, I], [K, 0]]`, the dynamics linearised
/// about the posture of sample `k` held at rest by its static torques (gravity and loads):
/// `K = dqdd/dq = -M^-1 dh(q, 0)/dq`, by central differences of forward dynamics. This is the
/// toppling of a standing or reaching body under gravity that makes open-loop replays drift.
/// The terms that depend on the motion (Coriolis forces, the torques' own acceleration) are
/// left out: frozen in time they suggest growth of the order of the joint speeds that a replay
/// does not show (on the paper's circle in microgravity 1.3 /s, where one 20 s window keeps the
/// error at 3e-9 m).
pub fn growth_at(task: &Task, sol: &Solution, k: usize, data: &mut Data) -> Result<f64> {
    let model = &task.model;
    let n = model.nv();
    let q0 = sol.q_at(k);
    let rest = vec![0.0; n];
    let mut hold = vec![0.0; n];
    mass_matrix::bias_forces(model, data, q0, &rest, &task.loads, &mut hold);
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for j in 0..n {
        a[(j, n + j)] = 1.0;
    }
    let mut q = q0.to_vec();
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    for c in 0..n {
        let h = 1e-6 * (1.0 + q0[c].abs());
        q[c] = q0[c] + h;
        forward_dynamics::forward_dynamics(model, data, &q, &rest, &hold, &task.loads, &mut plus)?;
        q[c] = q0[c] - h;
        forward_dynamics::forward_dynamics(model, data, &q, &rest, &hold, &task.loads, &mut minus)?;
        q[c] = q0[c];
        for i in 0..n {
            a[(n + i, c)] = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    Ok(largest_real_part(a))
}

/// The largest real part of the eigenvalues of `a` (real Schur form); infinite when the Schur
/// iteration does not converge or an entry is not finite, so that the replay window shrinks to
/// one sample rather than trusting a long one.
pub fn largest_real_part(a: DMatrix<f64>) -> f64 {
    if a.iter().any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    match Schur::try_new(a, 1e-14, 10_000) {
        Some(schur) => schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max),
        None => f64::INFINITY,
    }
}
