//! Torques between samples for the dynamic replay: cubic Hermite interpolants whose slopes are
//! fourth-order differences on a five-point stencil that never crosses a break of the path
//! (a spline knot, where the torque's derivatives jump).

/// Weights of the derivative at 0 of the Lagrange interpolant through integer `nodes`.
fn derivative_weights(nodes: &[i64], w: &mut [f64]) {
    for (i, &xi) in nodes.iter().enumerate() {
        let mut sum = 0.0;
        for (m, &xm) in nodes.iter().enumerate() {
            if m == i {
                continue;
            }
            let mut prod = 1.0 / (xi - xm) as f64;
            for (l, &xl) in nodes.iter().enumerate() {
                if l != i && l != m {
                    prod *= (0 - xl) as f64 / (xi - xl) as f64;
                }
            }
            sum += prod;
        }
        w[i] = sum;
    }
}

/// Slopes of the samples `v` (flat, `len x n`, spacing `h`) at both ends of every interval, by
/// fourth-order differences on a five-point stencil that stays inside the interval's smooth
/// segment (`segment_of[k]` = the sample range `lo..=hi` of the segment holding interval k).
/// Returns (slope at the start, slope at the end) per interval, flat `(len-1) x n`.
fn interval_slopes(v: &[f64], n: usize, h: f64, segment_of: &[(usize, usize)]) -> (Vec<f64>, Vec<f64>) {
    let intervals = segment_of.len();
    let mut start = vec![0.0; intervals * n];
    let mut end = vec![0.0; intervals * n];
    let mut nodes = [0i64; 5];
    let mut w = [0.0; 5];
    let mut slope_at = |k: usize, (lo, hi): (usize, usize), out: &mut [f64]| {
        let count = (hi - lo + 1).min(5);
        let first = k.saturating_sub(count / 2).max(lo).min(hi + 1 - count);
        for (i, node) in nodes.iter_mut().enumerate().take(count) {
            *node = (first + i) as i64 - k as i64;
        }
        derivative_weights(&nodes[..count], &mut w[..count]);
        for (j, o) in out.iter_mut().enumerate() {
            *o = (0..count).map(|i| w[i] * v[(first + i) * n + j]).sum::<f64>() / h;
        }
    };
    for (k, &seg) in segment_of.iter().enumerate() {
        slope_at(k, seg, &mut start[k * n..(k + 1) * n]);
        slope_at(k + 1, seg, &mut end[k * n..(k + 1) * n]);
    }
    (start, end)
}

/// For every interval between samples, the range of samples `lo..=hi` of the smooth segment
/// (between two consecutive breaks) that holds it.
fn segments(time: &[f64], breaks: &[f64]) -> Vec<(usize, usize)> {
    let len = time.len();
    let eps = 1e-9 * time[len - 1].abs().max(1.0);
    let mut cuts: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|&b| b > time[0] + eps && b < time[len - 1] - eps)
        .collect();
    cuts.sort_by(f64::total_cmp);
    let mut out = Vec::with_capacity(len - 1);
    let mut c = 0;
    for k in 0..len - 1 {
        let mid = 0.5 * (time[k] + time[k + 1]);
        while c < cuts.len() && cuts[c] < mid {
            c += 1;
        }
        let left = if c > 0 { cuts[c - 1] } else { f64::NEG_INFINITY };
        let right = cuts.get(c).copied().unwrap_or(f64::INFINITY);
        let lo = (0..=k).rev().take_while(|&i| time[i] >= left - eps).last().unwrap_or(k);
        let hi = (k + 1..len)
            .take_while(|&i| time[i] <= right + eps)
            .last()
            .unwrap_or(k + 1);
        out.push((lo, hi));
    }
    out
}

/// Cubic Hermite interpolation on [0, h] at fraction `s`.
#[inline]
pub(crate) fn hermite(p0: f64, m0: f64, p1: f64, m1: f64, h: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * p0 + (s3 - 2.0 * s2 + s) * h * m0 + (-2.0 * s3 + 3.0 * s2) * p1 + (s3 - s2) * h * m1
}

/// The solved torques as a function of time: the samples and the slopes at both ends of every
/// interval.
#[derive(Debug, Clone)]
pub struct TorqueSpline {
    n: usize,
    dt: f64,
    len: usize,
    slope0: Vec<f64>,
    slope1: Vec<f64>,
}

impl TorqueSpline {
    /// The spline through `tau` (flat, samples x n) at the sample `time`s, spacing `dt`, with
    /// the path's `breaks`. Needs at least two samples.
    pub fn new(tau: &[f64], n: usize, time: &[f64], dt: f64, breaks: &[f64]) -> TorqueSpline {
        let segment_of = segments(time, breaks);
        let (slope0, slope1) = interval_slopes(tau, n, dt, &segment_of);
        TorqueSpline {
            n,
            dt,
            len: time.len(),
            slope0,
            slope1,
        }
    }

    /// The torques at time `t` into `out`.
    pub fn at(&self, tau: &[f64], t: f64, out: &mut [f64]) {
        let (n, dt) = (self.n, self.dt);
        let k = ((t / dt).floor().max(0.0) as usize).min(self.len - 2);
        let s = ((t - k as f64 * dt) / dt).clamp(0.0, 1.0);
        for (j, o) in out.iter_mut().enumerate() {
            let (a, b) = (k * n + j, (k + 1) * n + j);
            *o = hermite(tau[a], self.slope0[a], tau[b], self.slope1[a], dt, s);
        }
    }
}
