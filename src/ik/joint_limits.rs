//! Joint limits kept by the redundancy resolution itself (`redundancy: { limits: keep }`).
//!
//! Each limited joint i has a zone of width `d_i` inside each of its limits. In the zone the
//! resolver's inverse weight of the joint is scaled by a factor `f_i(q_i)` that falls smoothly
//! from 1 at the zone's inner edge to 0 on the limit, and a null-space velocity `p_i(q_i)` pushes
//! the joint inward, rising smoothly from 0 at the inner edge to `gain * d_i` on the limit:
//!
//! ```text
//! s(t) = 10 t^3 - 15 t^4 + 6 t^5 on [0, 1] (0 below, 1 above),  C2 at both ends
//! a = s((q - lower) / d),  b = s((upper - q) / d)
//! f(q) = a b,              W^-1(q) = f(q) W0^-1
//! p(q) = gain d (b - a)    (positive near the lower limit, negative near the upper)
//! ```
//!
//! With `qd = z + W^-1 J^T y` and the null-space goal `z_i = f_i z0_i + p_i`
//! ([`crate::ik::redundancy`]), a joint on its limit has `qd_i = p_i`, which points inward: the task
//! is then carried by the other joints, and a joint can reach its limit only where they cannot
//! carry it, where `J W^-1 J^T` becomes singular and the solve stops naming the joint. Everything
//! is a smooth function of q, so the velocities stay continuous and their exact time derivative
//! needs only `f'` and `p'`: `d/dt W^-1 = f'(q) qd W0^-1`, `p' = p'(q) qd`.

use crate::multibody::model::{JointKind, Model};

/// The zone's width on revolute joints (rad): 10 deg, or a quarter of the range when smaller.
pub const REVOLUTE_ZONE: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// The zone's width on prismatic joints (m): 20 mm, or a quarter of the range when smaller.
pub const PRISMATIC_ZONE: f64 = 0.02;
/// The inward push on a limit per unit of zone width (1/s): a revolute joint with the full
/// 10 deg zone leaves its limit at 5 deg/s, less as it moves in ([`Zone::shaping`]).
pub const PUSH_GAIN: f64 = 0.5;
/// How far past a limit (rad or m) a solved joint may be, integration error included, before the
/// solve stops.
pub const TOLERANCE: f64 = 1e-9;

/// What the resolution does with the joint limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitMode {
    /// The motion ignores the limits; violations are reported afterwards (the default).
    #[default]
    Report,
    /// The motion keeps every joint within its limits (module documentation).
    Keep,
}

/// The zone of one limited joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    pub lower: f64,
    pub upper: f64,
    /// Width of the zone inside each limit (rad or m).
    pub width: f64,
}

/// The weight factor and the push of a joint at one value, with their derivatives in q.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shaping {
    /// `f(q)` in [0, 1] and `df/dq`.
    pub factor: f64,
    pub factor_dq: f64,
    /// `p(q)` (rad/s or m/s) and `dp/dq` (1/s).
    pub push: f64,
    pub push_dq: f64,
}

impl Shaping {
    /// No limit: factor 1, no push.
    pub const FREE: Shaping = Shaping {
        factor: 1.0,
        factor_dq: 0.0,
        push: 0.0,
        push_dq: 0.0,
    };
}

/// The quintic smooth step on [0, 1] and its derivative, constant outside.
pub fn smooth_step(t: f64) -> (f64, f64) {
    if t <= 0.0 {
        (0.0, 0.0)
    } else if t >= 1.0 {
        (1.0, 0.0)
    } else {
        let t2 = t * t;
        (
            t2 * t * (10.0 + t * (-15.0 + 6.0 * t)),
            30.0 * t2 * (1.0 - t) * (1.0 - t),
        )
    }
}

impl Zone {
    /// The zone of `lower .. upper` for a joint of `kind`, `None` without a range.
    pub fn new(kind: JointKind, lower: f64, upper: f64) -> Option<Zone> {
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return None;
        }
        let base = if kind == JointKind::Prismatic {
            PRISMATIC_ZONE
        } else {
            REVOLUTE_ZONE
        };
        Some(Zone {
            lower,
            upper,
            width: base.min(0.25 * (upper - lower)),
        })
    }

    /// The weight factor and the inward push at `q`.
    pub fn shaping(&self, q: f64) -> Shaping {
        let d = self.width;
        let (a, da) = smooth_step((q - self.lower) / d);
        let (b, db) = smooth_step((self.upper - q) / d);
        // da/dq = da / d, db/dq = -db / d.
        Shaping {
            factor: a * b,
            factor_dq: (da * b - a * db) / d,
            push: PUSH_GAIN * d * (b - a),
            push_dq: -PUSH_GAIN * (db + da),
        }
    }

    /// How far `q` is past the nearer limit (positive outside, rad or m).
    pub fn excess(&self, q: f64) -> f64 {
        (self.lower - q).max(q - self.upper)
    }
}

/// The zones of every degree of freedom of `model` (`None` for the unlimited ones).
pub fn zones(model: &Model) -> Vec<Option<Zone>> {
    model.dofs.iter().map(|d| Zone::new(d.kind, d.lower, d.upper)).collect()
}

/// The limit shaping of a resolver under `limits: keep`, shared by the one- and the
/// several-end-effector resolvers ([`crate::ik::redundancy`], [`crate::ik::priority`]): each joint's
/// zone, its factor and push at the last velocity evaluation, the inverse weights before the
/// factors (`W0^-1`), the goal before shaping (`z0`) and the inverse weights' rate. Allocated
/// once; the per-sample calls only write into it.
#[derive(Debug, Clone)]
pub struct Shaper {
    zones: Vec<Option<Zone>>,
    shaping: Vec<Shaping>,
    /// `W0^-1` per joint.
    pub winv0: Vec<f64>,
    z0: Vec<f64>,
    /// `d/dt W^-1 = F' qd W0^-1` per joint, after [`Shaper::goal_rate`].
    pub winv_dot: Vec<f64>,
}

impl Shaper {
    /// The shaping of `model`'s joints with the inverse weights `winv0`.
    pub fn new(model: &Model, winv0: Vec<f64>) -> Shaper {
        let n = model.nv();
        Shaper {
            zones: zones(model),
            shaping: vec![Shaping::FREE; n],
            winv0,
            z0: vec![0.0; n],
            winv_dot: vec![0.0; n],
        }
    }

    /// Each joint's factor and push at `q`, and the shaped inverse weights
    /// `W^-1 = F(q) W0^-1` into `winv`.
    pub fn shape(&mut self, q: &[f64], winv: &mut [f64]) {
        for (k, zone) in self.zones.iter().enumerate() {
            let s = zone.map_or(Shaping::FREE, |z| z.shaping(q[k]));
            winv[k] = self.winv0[k] * s.factor;
            self.shaping[k] = s;
        }
    }

    /// The shaped null-space goal of joint `k`, `z = f z0 + p`, from its goal `z0` before
    /// shaping (kept for the rate).
    pub fn goal(&mut self, k: usize, z0: f64) -> f64 {
        self.z0[k] = z0;
        let s = &self.shaping[k];
        s.factor * z0 + s.push
    }

    /// The rate of joint `k`'s shaped goal along the motion, `z' = f z0' + (f' z0 + p') qd`,
    /// from the rate `z0d` of its goal before shaping and its velocity `qd`; keeps the inverse
    /// weight's rate `W0^-1 f' qd`.
    pub fn goal_rate(&mut self, k: usize, z0d: f64, qd: f64) -> f64 {
        let s = &self.shaping[k];
        self.winv_dot[k] = self.winv0[k] * s.factor_dq * qd;
        s.factor * z0d + (s.factor_dq * self.z0[k] + s.push_dq) * qd
    }

    /// Joint `k`'s limit factor `f(q)` at the last evaluation: how much of its goal the shaped
    /// goal keeps (1 clear of the zones, 0 on a limit).
    pub fn factor(&self, k: usize) -> f64 {
        self.shaping[k].factor
    }

    /// Among the joints for which `moves` holds (those that move the task), the one whose
    /// factor was the smallest below 1 at the last evaluation, with that factor (0 on the
    /// limit); `None` when they were all clear of their zones.
    pub fn most_held(&self, moves: impl Fn(usize) -> bool) -> Option<(usize, f64)> {
        let (k, s) = self
            .shaping
            .iter()
            .enumerate()
            .filter(|(k, _)| moves(*k))
            .min_by(|a, b| a.1.factor.total_cmp(&b.1.factor))?;
        (s.factor < 1.0).then_some((k, s.factor))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derivatives in q against central differences, across the zone and its edges.
    #[test]
    fn shaping_derivatives_are_the_derivatives() {
        let z = Zone::new(JointKind::Revolute, -0.5, 0.4).unwrap();
        assert!((z.width - REVOLUTE_ZONE).abs() < 1e-15);
        let h = 1e-7;
        let mut q = -0.52;
        while q < 0.42 {
            let (s, m, p) = (z.shaping(q), z.shaping(q - h), z.shaping(q + h));
            let fd_f = (p.factor - m.factor) / (2.0 * h);
            let fd_p = (p.push - m.push) / (2.0 * h);
            assert!(
                (fd_f - s.factor_dq).abs() < 1e-6,
                "f' at {q}: {fd_f} vs {}",
                s.factor_dq
            );
            assert!((fd_p - s.push_dq).abs() < 1e-6, "p' at {q}: {fd_p} vs {}", s.push_dq);
            q += 0.00731;
        }
    }

    /// On a limit the factor is 0 and the push points inward with its full size; outside the
    /// zones the factor is 1 and there is no push.
    #[test]
    fn limits_and_middle() {
        let z = Zone::new(JointKind::Revolute, 0.0, 2.0).unwrap();
        let lo = z.shaping(0.0);
        assert_eq!(lo.factor, 0.0);
        assert!((lo.push - PUSH_GAIN * z.width).abs() < 1e-15);
        let hi = z.shaping(2.0);
        assert_eq!(hi.factor, 0.0);
        assert!((hi.push + PUSH_GAIN * z.width).abs() < 1e-15);
        assert_eq!(z.shaping(1.0), Shaping::FREE);
        assert!(Zone::new(JointKind::Revolute, 0.0, 0.0).is_none());
        assert!(Zone::new(JointKind::Revolute, f64::NEG_INFINITY, 1.0).is_none());
        // A narrow range: a quarter of it.
        let n = Zone::new(JointKind::Prismatic, 0.0, 0.04).unwrap();
        assert!((n.width - 0.01).abs() < 1e-15);
    }
}
