//! `evasolve reach`: a posture within the joint limits that puts a frame's origin at a target
//! point on chosen rows (x, y, z), printed ready to paste into a task's `initial:`.
//!
//! The search is a bounded Levenberg-Marquardt iteration with an active set: each step is the
//! damped least-squares step `dq = -J_F^T (J_F J_F^T + lambda^2 I)^-1 e` over the free joints F
//! (those not held at a limit that the step would push them through), clipped to the limits,
//! accepted when it lowers the error (then lambda shrinks towards a Gauss-Newton step, whose
//! convergence is quadratic) and refused otherwise (lambda grows). It starts from the `--near`
//! posture, so that among the many postures of a redundant body it finds one close to that,
//! and restarts from seeded random postures within the limits when a start stalls at a local
//! minimum of the distance.

use std::fmt::Write;
use std::path::Path;

use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3};
use serde_json::{json, Value};

use crate::algorithm::kinematics::{self, Data};
use crate::error::{Error, Result};
use crate::ik::pose::parse_joint_values;
use crate::multibody::model::{JointKind, Model};
use crate::units::{parse_quantity, Dim};

/// What reach is asked for.
#[derive(Debug, Clone)]
pub struct Goal {
    pub frame: usize,
    /// Which of x, y, z (0, 1, 2) must match.
    pub rows: Vec<usize>,
    pub target: Vector3<f64>,
    /// The posture to start from (clipped to the limits).
    pub near: Vec<f64>,
}

/// The answer.
#[derive(Debug, Clone)]
pub struct Reached {
    pub robot: String,
    pub frame: String,
    pub rows: Vec<usize>,
    pub target: Vector3<f64>,
    /// The posture, in degree-of-freedom order: name, kind, value (rad or m).
    pub joints: Vec<(String, JointKind, f64)>,
    /// Each joint's limits (infinite when it has none).
    pub limits: Vec<(f64, f64)>,
    /// Where the frame is at that posture.
    pub position: Vector3<f64>,
    /// Distance to the target on the rows (m).
    pub distance: f64,
    /// The tolerance the distance is held to.
    pub tolerance: f64,
}

/// Distance below which a posture reaches the target (m).
pub const TOLERANCE: f64 = 1e-9;

/// Limits of each degree of freedom; joints without position limits get `near +- pi` for the
/// restarts and no bound for the steps.
fn bounds(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let lo = model
        .dofs
        .iter()
        .map(|d| {
            if d.has_position_limits() {
                d.lower
            } else {
                f64::NEG_INFINITY
            }
        })
        .collect();
    let hi = model
        .dofs
        .iter()
        .map(|d| {
            if d.has_position_limits() {
                d.upper
            } else {
                f64::INFINITY
            }
        })
        .collect();
    (lo, hi)
}

struct Search<'a> {
    model: &'a Model,
    goal: &'a Goal,
    data: Data,
    jac: Matrix6xX<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Search<'_> {
    fn error(&mut self, q: &[f64]) -> DVector<f64> {
        kinematics::positions(self.model, &mut self.data, q);
        let p = kinematics::frame_position(self.model, &self.data, self.goal.frame);
        DVector::from_iterator(
            self.goal.rows.len(),
            self.goal.rows.iter().map(|&r| p[r] - self.goal.target[r]),
        )
    }

    /// The damped step over the free joints at `q` (after [`Search::error`] at `q`).
    fn step(&mut self, q: &[f64], e: &DVector<f64>, lambda: f64) -> DVector<f64> {
        let n = q.len();
        kinematics::frame_jacobian(self.model, &self.data, self.goal.frame, &mut self.jac);
        let j = DMatrix::from_fn(self.goal.rows.len(), n, |r, c| self.jac[(self.goal.rows[r], c)]);
        let mut free = vec![true; n];
        let mut dq = DVector::zeros(n);
        for _ in 0..=n {
            let mut jf = j.clone();
            for c in 0..n {
                if !free[c] {
                    jf.column_mut(c).fill(0.0);
                }
            }
            let mut a = &jf * jf.transpose();
            for k in 0..a.nrows() {
                a[(k, k)] += lambda * lambda;
            }
            let Some(chol) = a.cholesky() else {
                return DVector::zeros(n);
            };
            dq = -(jf.transpose() * chol.solve(e));
            // Joints at a limit that the step pushes outward leave the free set.
            let mut changed = false;
            for c in 0..n {
                let pinned = (q[c] <= self.lo[c] && dq[c] < 0.0) || (q[c] >= self.hi[c] && dq[c] > 0.0);
                if free[c] && pinned {
                    free[c] = false;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        dq
    }

    fn clip(&self, q: &mut [f64]) {
        for c in 0..q.len() {
            q[c] = q[c].clamp(self.lo[c], self.hi[c]);
        }
    }

    /// Levenberg-Marquardt from `start`: the posture reached and its distance.
    fn descend(&mut self, start: &[f64]) -> (Vec<f64>, f64) {
        let mut q = start.to_vec();
        self.clip(&mut q);
        let mut e = self.error(&q);
        let mut lambda = 1e-2;
        for _ in 0..500 {
            if e.norm() < TOLERANCE * 1e-3 {
                break;
            }
            let dq = self.step(&q, &e, lambda);
            let mut trial: Vec<f64> = q.iter().zip(dq.iter()).map(|(a, b)| a + b).collect();
            self.clip(&mut trial);
            let et = self.error(&trial);
            if et.norm() < e.norm() {
                q = trial;
                e = et;
                lambda = (lambda / 4.0).max(1e-12);
            } else {
                lambda *= 4.0;
                if lambda > 1e4 {
                    break;
                }
                // The Jacobian step() needs is at q again.
                self.error(&q);
            }
        }
        let d = e.norm();
        (q, d)
    }

    /// Moves a posture that reaches the target towards `near` while keeping it: a step along
    /// the projection of `near - q` onto the null space of the free joints' Jacobian, then
    /// Gauss-Newton steps back onto the target; kept while the posture gets nearer to `near`
    /// and the target stays within a thousandth of the tolerance, halved when refused.
    fn settle(&mut self, mut q: Vec<f64>, near: &[f64]) -> Vec<f64> {
        let n = q.len();
        let m = self.goal.rows.len();
        let far = |q: &[f64]| q.iter().zip(near).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
        let mut alpha = 1.0;
        for _ in 0..300 {
            self.error(&q);
            kinematics::frame_jacobian(self.model, &self.data, self.goal.frame, &mut self.jac);
            let mut jf = DMatrix::from_fn(m, n, |r, c| self.jac[(self.goal.rows[r], c)]);
            let mut z = DVector::from_fn(n, |c, _| near[c] - q[c]);
            for c in 0..n {
                if (q[c] <= self.lo[c] && z[c] < 0.0) || (q[c] >= self.hi[c] && z[c] > 0.0) {
                    z[c] = 0.0;
                    jf.column_mut(c).fill(0.0);
                }
            }
            let mut a = &jf * jf.transpose();
            for k in 0..m {
                a[(k, k)] += 1e-12;
            }
            let Some(chol) = a.cholesky() else { break };
            let nz = &z - jf.transpose() * chol.solve(&(&jf * &z));
            if nz.norm() < 1e-10 {
                break;
            }
            let mut trial: Vec<f64> = q.iter().zip(nz.iter()).map(|(a, b)| a + alpha * b).collect();
            self.clip(&mut trial);
            let mut e = self.error(&trial);
            for _ in 0..30 {
                if e.norm() < TOLERANCE * 1e-3 {
                    break;
                }
                let dq = self.step(&trial, &e, 1e-9);
                for c in 0..n {
                    trial[c] += dq[c];
                }
                self.clip(&mut trial);
                e = self.error(&trial);
            }
            if e.norm() < TOLERANCE * 1e-3 && far(&trial) < far(&q) * (1.0 - 1e-12) {
                q = trial;
                alpha = (alpha * 2.0).min(1.0);
            } else {
                alpha /= 2.0;
                if alpha < 1e-4 {
                    break;
                }
            }
        }
        q
    }
}

/// The posture of `model` nearest (by the search above) to reaching `goal`.
pub fn reach(model: &Model, goal: &Goal) -> (Vec<f64>, f64) {
    let (lo, hi) = bounds(model);
    let mut search = Search {
        model,
        goal,
        data: Data::new(model),
        jac: Matrix6xX::zeros(model.nv()),
        lo,
        hi,
    };
    let mut best = search.descend(&goal.near);
    let mut rng = crate::multibody::sampling::Rng::new(0x5eed_f1ea);
    for _ in 0..60 {
        if best.1 < TOLERANCE * 1e-2 {
            break;
        }
        let start: Vec<f64> = (0..model.nv())
            .map(|c| {
                let (l, h) = (search.lo[c], search.hi[c]);
                if l.is_finite() && h.is_finite() {
                    rng.uniform(l, h)
                } else {
                    goal.near[c] + rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)
                }
            })
            .collect();
        let found = search.descend(&start);
        if found.1 < best.1 {
            best = found;
        }
    }
    if best.1 < TOLERANCE * 1e-3 {
        let mut near = goal.near.clone();
        search.clip(&mut near);
        let q = search.settle(best.0, &near);
        let d = search.error(&q).norm();
        best = (q, d);
    }
    best
}

/// Parses `--to x,y,z` (metres, or with m, cm, mm).
pub fn parse_target(text: &str) -> Result<Vector3<f64>> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let bad = || Error::input("", "--to", format!("'{text}' is not three numbers x,y,z (m)"));
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut v = Vector3::zeros();
    for k in 0..3 {
        let (x, dim) = parse_quantity(parts[k]).map_err(|_| bad())?;
        if !matches!(dim, Dim::Plain | Dim::Length) {
            return Err(bad());
        }
        v[k] = x;
    }
    Ok(v)
}

/// Parses `--rows x,y`.
pub fn parse_rows(text: &str) -> Result<Vec<usize>> {
    let mut rows = Vec::new();
    for r in text.split(',').map(str::trim) {
        let k = match r {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return Err(Error::input("", "--rows", format!("'{r}' is not x, y or z"))),
        };
        if rows.contains(&k) {
            return Err(Error::input("", "--rows", format!("'{r}' is given twice")));
        }
        rows.push(k);
    }
    rows.sort_unstable();
    Ok(rows)
}

/// `evasolve reach ROBOT --frame F --to X,Y,Z --rows R --near J=V,...`.
pub fn run(robot: &Path, frame: &str, to: &str, rows: &str, near: &str) -> Result<Reached> {
    let model = crate::parsers::urdf::load(robot)?;
    let file = robot.display().to_string();
    let f = model.frame(frame).ok_or_else(|| {
        let hint = crate::util::suggest::did_you_mean(model.closest_frame(frame));
        Error::input(&file, "--frame", format!("no link '{frame}'{hint}"))
    })?;
    let target = parse_target(to)?;
    let rows = parse_rows(rows)?;
    let mut q0 = vec![0.0; model.nv()];
    for (k, v) in parse_joint_values(&model, &file, "--near", near)? {
        q0[k] = v;
    }
    let goal = Goal {
        frame: f,
        rows,
        target,
        near: q0,
    };
    let (q, distance) = reach(&model, &goal);
    let mut data = Data::new(&model);
    kinematics::positions(&model, &mut data, &q);
    Ok(Reached {
        robot: model.name.clone(),
        frame: frame.to_string(),
        rows: goal.rows.clone(),
        target,
        joints: model
            .dofs
            .iter()
            .zip(&q)
            .map(|(d, &v)| (d.name.clone(), d.kind, v))
            .collect(),
        limits: {
            let (lo, hi) = bounds(&model);
            lo.into_iter().zip(hi).collect()
        },
        position: kinematics::frame_position(&model, &data, f),
        distance,
        tolerance: TOLERANCE,
    })
}

fn trimmed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// `v` with `decimals` decimals, stepped towards the inside of `[lo, hi]` (in the units `back`
/// converts to) when rounding would carry it across a limit: a posture at a limit stays within
/// it once pasted into a task.
fn inside(v: f64, decimals: usize, lo: f64, hi: f64, back: fn(f64) -> f64) -> String {
    let unit = 10f64.powi(-(decimals as i32));
    let mut text = trimmed(v, decimals);
    for k in 1..4 {
        let x: f64 = text.parse().unwrap_or(v);
        if back(x) > hi {
            text = trimmed(v - k as f64 * unit, decimals);
        } else if back(x) < lo {
            text = trimmed(v + k as f64 * unit, decimals);
        } else {
            break;
        }
    }
    text
}

impl Reached {
    /// `initial: { ankle: 21.0 deg, ... }`, precise enough that pasting it keeps the frame
    /// within a few 1e-12 m of where it is.
    pub fn initial_line(&self) -> String {
        let items: Vec<String> = self
            .joints
            .iter()
            .zip(&self.limits)
            .map(|((n, k, v), &(lo, hi))| {
                if k.is_rotational() {
                    format!("{n}: {} deg", inside(v.to_degrees(), 10, lo, hi, f64::to_radians))
                } else {
                    format!("{n}: {}", inside(*v, 12, lo, hi, |x| x))
                }
            })
            .collect();
        format!("initial: {{ {} }}", items.join(", "))
    }

    fn rows_text(&self) -> String {
        self.rows
            .iter()
            .map(|&r| ["x", "y", "z"][r])
            .collect::<Vec<_>>()
            .join(",")
    }

    /// `None` when the target is reached, else the one-line failure.
    pub fn failure(&self) -> Option<String> {
        (self.distance > self.tolerance).then(|| {
            format!(
                "no posture within the joint limits puts '{}' at [{}, {}, {}] on rows {}: the closest reaches {:.6e} m from it",
                self.frame,
                self.target.x,
                self.target.y,
                self.target.z,
                self.rows_text(),
                self.distance
            )
        })
    }

    /// What `evasolve reach` prints.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let p = self.position;
        let _ = writeln!(
            s,
            "{} at [{:.9}, {:.9}, {:.9}] m, {:.3e} m from the target on rows {}",
            self.frame,
            p.x,
            p.y,
            p.z,
            self.distance,
            self.rows_text()
        );
        let _ = writeln!(s, "{}", self.initial_line());
        s
    }

    /// The same as JSON: joint values in radians (or metres) and in the task's text form.
    pub fn json(&self) -> Value {
        let joints: serde_json::Map<String, Value> =
            self.joints.iter().map(|(n, _, v)| (n.clone(), json!(v))).collect();
        json!({
            "robot": self.robot,
            "frame": self.frame,
            "target": [self.target.x, self.target.y, self.target.z],
            "rows": self.rows.iter().map(|&r| ["x", "y", "z"][r]).collect::<Vec<_>>(),
            "reached": self.distance <= self.tolerance,
            "distance": self.distance,
            "position": [self.position.x, self.position.y, self.position.z],
            "joints": joints,
            "initial": self.initial_line(),
        })
    }
}
