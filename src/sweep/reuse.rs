//! What a sweep keeps of one solved motion for the variants that share it (their motion keys
//! have the same values, [`super::keys::Class`]): the solution, the regressor of the payloads'
//! bodies along it (built when first needed) and the clearance of each payload shape met.
//!
//! A variant's torques then come one of three ways, each giving its row exactly as its own solve
//! would, to the last bit:
//!
//! - **the same**: no key that changes the torques differs from the solved variant's;
//! - **by the regressor**: only payloads' mass properties differ (a fixed base, no contacts):
//!   `tau = tau_solved + Y (pi - pi_solved)` at every sample, a 10-term product per joint,
//!   within rounding of Kane's pass; the row reads the torques only through the extremes over
//!   time of `|tau|`, `|tau + suit|` and the effort margin, so every sample whose bound could
//!   reach an extreme is recomputed exactly by Kane's pass (a handful), and the
//!   extremes and their samples are those of the exact torques;
//! - **by Kane's pass** at every sample ([`crate::solve::retorque`]): gravity, loads, a grasp,
//!   contacts, or when the regressor's checks fail.

use std::sync::{Arc, Mutex, OnceLock};

use crate::algorithm::kinematics::Data;
use crate::assess::clearance::{self, Check, Clearance, Penetration};
use crate::assess::feasibility::{self, effort_margin_at, Verdict};
use crate::solve::reuse::{self, Regressor};
use crate::solve::Solution;
use crate::task::Task;

/// The clearance of one payload shape along the motion (`None`: the task has no payload).
pub(super) type Judged = Option<(Clearance, Vec<Penetration>)>;

/// Most distinct payload shapes whose clearance one motion keeps (a sweep of `payload.box`
/// meets a new one at every variant: those are judged without being kept).
const SHAPES_KEPT: usize = 8;

/// One solved motion and what its variants reuse.
#[derive(Debug)]
pub struct Motion {
    /// The bits of the values of the keys that change the motion.
    pub(super) signature: Vec<u64>,
    /// The values of every key of the solved variant.
    pub(super) values: Vec<f64>,
    /// The solved variant's task and solution.
    pub(super) task: Task,
    pub(super) sol: Solution,
    regressor: OnceLock<Option<Regressor>>,
    /// The solved task's suit torques and capacities along the motion.
    judging: OnceLock<Judging>,
    /// The verdict's angle and rate items along the motion (its effort items are not used).
    kinematic: OnceLock<Verdict>,
    /// Each payload shape met with the robot it was judged on (its frames) and its clearance.
    clearance: Mutex<Vec<(Check, crate::multibody::model::Model, Judged)>>,
}

impl Motion {
    pub(super) fn new(signature: Vec<u64>, values: &[f64], task: Task, sol: Solution) -> Arc<Motion> {
        Arc::new(Motion {
            signature,
            values: values.to_vec(),
            task,
            sol,
            regressor: OnceLock::new(),
            kinematic: OnceLock::new(),
            judging: OnceLock::new(),
            clearance: Mutex::new(Vec::new()),
        })
    }

    /// The clearance of `task` (a variant of this motion) along it, judged once per payload
    /// shape.
    pub(super) fn clearance(&self, task: &Task) -> Judged {
        let check = Check::new(task);
        let kept = self.clearance.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, _, judged)) = kept.iter().find(|(c, m, _)| c.same_shapes(m, &check, &task.model)) {
            return judged.clone();
        }
        drop(kept);
        let judged = clearance::judge_with(task, &self.sol, &check);
        let mut kept = self.clearance.lock().unwrap_or_else(|e| e.into_inner());
        if kept.len() < SHAPES_KEPT {
            kept.push((check, task.model.clone(), judged.clone()));
        }
        judged
    }

    /// The solved task's suit torques and capacity bounds at every sample and degree of
    /// freedom (samples x nv), for the variants with the same suit and capacity.
    fn judging(&self) -> &Judging {
        self.judging.get_or_init(|| {
            let (sol, task) = (&self.sol, &self.task);
            let n = sol.nv;
            let idx = 0..sol.q.len();
            Judging {
                suit: idx
                    .clone()
                    .map(|i| task.suit.torque(i % n, sol.q[i], sol.qd[i]))
                    .collect(),
                bounds: idx.map(|i| task.capacity.at_rate(i % n, sol.q[i], sol.qd[i])).collect(),
            }
        })
    }

    /// The verdict's items that depend on the motion alone (angles against the ranges, rates
    /// against the limits, per joint in [`Verdict::joints`] and [`Verdict::limiting`]); its
    /// effort items are the solved variant's and not to be used.
    pub(super) fn kinematic_verdict(&self) -> &Verdict {
        self.kinematic
            .get_or_init(|| feasibility::assess(&self.task.model, &self.sol, &self.sol.tau, &self.task.capacity, None))
    }

    /// The regressor of the payloads' bodies along the motion (`None`: no payload on a body).
    fn regressor(&self) -> Option<&Regressor> {
        self.regressor
            .get_or_init(|| {
                let model = &self.task.model;
                let mut bodies: Vec<usize> = model
                    .payloads
                    .iter()
                    .filter_map(|p| model.frames[p.frame].body)
                    .collect();
                bodies.sort_unstable();
                bodies.dedup();
                (!bodies.is_empty()).then(|| Regressor::new(&self.task, &self.sol, &bodies))
            })
            .as_ref()
    }
}

/// A motion's suit torques and capacity bounds (`None`: no capacity), samples x nv.
#[derive(Debug)]
struct Judging {
    suit: Vec<f64>,
    bounds: Vec<Option<(f64, f64)>>,
}

/// A thread's buffers for the regressed torques, kept from variant to variant.
#[derive(Debug, Clone, Default)]
pub struct Buffers {
    /// The variant's torques, exact at least at the candidates (samples x nv).
    pub(super) tau: Vec<f64>,
    size: Vec<f64>,
    /// The suit's torques (when the variant's suit or capacity are not the motion's) and the
    /// efforts `tau + suit` (samples x nv).
    suit: Vec<f64>,
    effort: Vec<f64>,
    low: Vec<f64>,
    /// The samples where some extreme of the row may be ([`candidates`]), in order.
    pub(super) candidates: Vec<usize>,
    candidate: Vec<bool>,
    exact: Vec<f64>,
    grip: Vec<nalgebra::Vector6<f64>>,
    data: Option<Data>,
}

/// Relative bound on the regressor's rounding against Kane's pass: both are within a few ulps
/// of the same real number, relative to the sizes of their terms; this leaves six orders of
/// magnitude more, and each exactly recomputed sample checks it ([`CHECKED`]).
const BOUND: f64 = 1e-9;

/// The largest difference, relative to the bound, between the regressor and Kane's pass at a
/// recomputed sample before the regressor is not trusted for the variant.
const CHECKED: f64 = 1e-3;

/// Into `buf.tau`: the torques of `task` (a variant of `motion` whose torques differ only by its
/// payloads' mass properties) from the regressor, exact (Kane's pass, bit for bit the solve's)
/// at every sample where `|tau|`, `|tau + suit|` or the effort margin of some joint could be
/// at its extreme, within the bound. `false` when the regressor does not apply or its checks
/// fail (the caller then recomputes every sample).
pub(super) fn regressed_torques(motion: &Motion, task: &Task, buf: &mut Buffers) -> bool {
    let Some(reg) = motion.regressor() else {
        return false;
    };
    let Some(change) = reg.change(&motion.task, task) else {
        return false;
    };
    let sol = &motion.sol;
    let (n, samples) = (sol.nv, sol.len());
    let len = n * samples;
    buf.tau.resize(len, 0.0);
    buf.size.resize(n, 0.0);
    reg.torques(sol, &change, &mut buf.tau);
    reg.term_bound(&change, &mut buf.size);
    if !buf.tau.iter().all(|t| t.abs() < 1e300) {
        return false;
    }
    let peak = |v: &[f64], d: usize| (0..samples).map(|k| v[k * n + d].abs()).fold(0.0, f64::max);
    let global = (0..n).map(|d| peak(&buf.tau, d)).fold(0.0, f64::max);
    let delta: Vec<f64> = (0..n)
        .map(|d| BOUND * (peak(&buf.tau, d) + peak(&sol.tau, d) + buf.size[d] + global) + f64::MIN_POSITIVE)
        .collect();
    candidates(motion, task, &delta, buf);
    // The exact torques at the candidates, checked against the regressor's.
    let data = buf.data.get_or_insert_with(|| Data::new(&task.model));
    let hands = sol.grip.len().checked_div(samples).unwrap_or(0);
    buf.grip.resize(hands, nalgebra::Vector6::zeros());
    buf.exact.resize(n, 0.0);
    for k in 0..samples {
        if !buf.candidate[k] {
            continue;
        }
        reuse::exact_torques_at(task, sol, k, data, &mut buf.grip, &mut buf.exact);
        for d in 0..n {
            let approx = &mut buf.tau[k * n + d];
            let close = (buf.exact[d] - *approx).abs() <= CHECKED * delta[d];
            if !close {
                return false;
            }
            *approx = buf.exact[d];
        }
    }
    true
}

/// Into `buf`: the torques of `motion`'s solution (those of `task`, which differs from the
/// solved variant only in what judges the motion) and the candidates of the row's extremes.
pub(super) fn same_torques(motion: &Motion, task: &Task, buf: &mut Buffers) {
    buf.tau.clear();
    buf.tau.extend_from_slice(&motion.sol.tau);
    let delta = vec![0.0; motion.sol.nv];
    candidates(motion, task, &delta, buf);
}

/// The smallest and largest effort margin ([`effort_margin_at`]) over the efforts within `de`
/// of `e`: those of the ends, and of zero (either side) when the interval holds it, since the
/// margin is monotone in the effort on each side of zero (in floating point too).
fn margin_range(e: f64, de: f64, lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = (e - de, e + de);
    let m = |x: f64| effort_margin_at(x, lo, hi).0;
    let (mut low, mut high) = (m(a).min(m(b)), m(a).max(m(b)));
    if a <= 0.0 && b >= 0.0 {
        for x in [0.0, -f64::MIN_POSITIVE, f64::MIN_POSITIVE] {
            low = low.min(m(x));
            high = high.max(m(x));
        }
    }
    (low, high)
}

/// Marks in `buf.candidate` every sample where, for some joint `d`, the exact torque could be
/// the largest `|tau|`, the largest `|tau + suit|` or the smallest effort margin, given the
/// regressor's torques in `buf.tau` within `delta[d]` of the exact ones. A sample not marked
/// is strictly inside every extreme whatever the rounding, so the extremes over time, their
/// samples (first or last of ties as the verdict takes them) and every sign of the verdict are
/// those of the exact torques once the marked samples are exact. The margin is monotone in the
/// effort on each side of zero (also in floating point), so its range over an interval of
/// efforts is that of its ends and of zero.
fn candidates(motion: &Motion, task: &Task, delta: &[f64], buf: &mut Buffers) {
    let sol = &motion.sol;
    let (n, samples) = (sol.nv, sol.len());
    let len = n * samples;
    buf.candidate.clear();
    buf.candidate.resize(samples, false);
    let kept = motion.judging();
    let same = task.suit == motion.task.suit && task.capacity == motion.task.capacity;
    let (suit, bounds) = if same {
        (&kept.suit[..], Some(&kept.bounds[..]))
    } else {
        buf.suit.resize(len, 0.0);
        for i in 0..len {
            buf.suit[i] = task.suit.torque(i % n, sol.q[i], sol.qd[i]);
        }
        (&buf.suit[..], None)
    };
    let bound = |i: usize| match bounds {
        Some(b) => b[i],
        None => task.capacity.at_rate(i % n, sol.q[i], sol.qd[i]),
    };
    // The joints whose effort margin is judged.
    let judged: Vec<bool> = (0..n)
        .map(|d| d >= task.model.base_dofs && task.capacity.joints[d].is_some())
        .collect();
    // One pass: the efforts, the largest |tau| and |effort| of each joint, the margin at each
    // sample's effort (in `low`), the sample where it is smallest and the smallest capacity
    // met (the margin's steepest slope in the effort is 100 / |capacity| on a side the
    // capacity acts, 100 on one it cannot).
    buf.effort.resize(len, 0.0);
    buf.low.resize(len, f64::INFINITY);
    let (mut top_t, mut top_e) = (vec![0.0f64; n], vec![0.0f64; n]);
    let (mut smallest, mut least_capacity) = (vec![(f64::INFINITY, usize::MAX); n], vec![f64::INFINITY; n]);
    for k in 0..samples {
        for d in 0..n {
            let i = k * n + d;
            let e = buf.tau[i] + suit[i];
            buf.effort[i] = e;
            top_t[d] = top_t[d].max(buf.tau[i].abs());
            top_e[d] = top_e[d].max(e.abs());
            if !judged[d] {
                continue;
            }
            let Some((lo, hi)) = bound(i) else {
                buf.low[i] = f64::INFINITY;
                continue;
            };
            let p = effort_margin_at(e, lo, hi).0;
            buf.low[i] = p;
            if p < smallest[d].0 {
                smallest[d] = (p, k);
            }
            least_capacity[d] = least_capacity[d].min(lo.abs().min(hi.abs()));
        }
    }
    // The most the smallest exact margin of each joint can be: the top of the range at the
    // sample where the margin is smallest.
    let upper: Vec<f64> = (0..n)
        .map(|d| {
            let (_, k) = smallest[d];
            match (k < samples).then(|| bound(k * n + d)).flatten() {
                Some((lo, hi)) => margin_range(buf.effort[k * n + d], 2.0 * delta[d], lo, hi).1,
                None => f64::NEG_INFINITY,
            }
        })
        .collect();
    let steepest: Vec<f64> = least_capacity.iter().map(|c| (100.0 / c).max(100.0)).collect();
    for k in 0..samples {
        let mut mark = false;
        for d in 0..n {
            let i = k * n + d;
            let (dt, de) = (delta[d], 2.0 * delta[d]);
            let e = buf.effort[i];
            if buf.tau[i].abs() >= top_t[d] - 2.0 * dt || e.abs() >= top_e[d] - 2.0 * de {
                mark = true;
                continue;
            }
            if !judged[d] || mark {
                continue;
            }
            // Away from zero effort the range is within `steepest * de` of the sample's own
            // margin (and its rounding): a margin far above `upper` cannot be the smallest.
            let slack = steepest[d] * de * (1.0 + 1e-6) + 1e-12 * (buf.low[i].abs() + 100.0);
            if e.abs() > de && buf.low[i] - slack > upper[d] {
                continue;
            }
            if let Some((lo, hi)) = bound(i) {
                mark |= margin_range(e, de, lo, hi).0 <= upper[d];
            }
        }
        buf.candidate[k] = mark;
    }
    buf.candidates.clear();
    buf.candidates.extend((0..samples).filter(|&k| buf.candidate[k]));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The regressor applies to another payload mass along the paper's circle, a few samples
    /// are recomputed, and those are the variant's own solve's torques bit for bit.
    #[test]
    fn another_mass_takes_the_regressor_and_few_exact_samples() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/spartan_circle_300kg.yaml");
        let text = std::fs::read_to_string(&path).unwrap();
        let dir = path.parent().unwrap();
        let solved = crate::task::parse(&text, "t.yaml", dir, "t").unwrap();
        let other = crate::task::parse(&text.replace("  mass: 300 ", "  mass: 950.5 "), "t.yaml", dir, "t").unwrap();
        let sol = crate::solve::solve(&solved).unwrap();
        let full = crate::solve::solve(&other).unwrap();
        let motion = Motion::new(Vec::new(), &[], solved, sol);
        let mut buf = Buffers::default();
        assert!(regressed_torques(&motion, &other, &mut buf));
        let n = full.nv;
        assert!(
            !buf.candidates.is_empty() && buf.candidates.len() < full.len() / 50,
            "{}",
            buf.candidates.len()
        );
        for &k in &buf.candidates {
            for d in 0..n {
                assert_eq!(
                    buf.tau[k * n + d].to_bits(),
                    full.tau[k * n + d].to_bits(),
                    "sample {k}"
                );
            }
        }
        // Elsewhere the regressor's torques are within rounding of the solve's.
        let scale = full.tau.iter().fold(0.0f64, |a, t| a.max(t.abs()));
        let worst = buf
            .tau
            .iter()
            .zip(&full.tau)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(worst <= 1e-12 * scale, "{worst} of {scale}");
    }
}
