//! Task-space targets over time: where the end-effector must be, with its exact velocity and
//! acceleration, so that the solver's accelerations are exact derivatives.
//!
//! - `circle` follows the paper's Eqs. 1-4: `theta = pi + omega t`,
//!   `x = x0 + r (1 + cos theta)`, `y = y0 + r sin theta` in the chosen plane (the hand starts
//!   on the circle and the centre lies `r` away along the plane's first axis), counter-clockwise
//!   about the plane normal unless `direction: cw`.
//! - `line` goes to a point with a minimum-jerk time law `s = 10 u^3 - 15 u^4 + 6 u^5`, and can
//!   turn the orientation to a target about one fixed axis with the same law.
//! - `waypoints` and `samples` pass through points with the minimum-jerk quintic spline (C4
//!   inside, zero velocity and acceleration at both ends, so C2 into the rest before and the hold
//!   after it), or with `end: clamped-cubic` the older clamped cubic (C2 inside, acceleration
//!   jumps at both ends), holding the last point afterwards.
//! - `carried` is a frame rigidly fixed to a moving body (a hand on a payload held with several
//!   hands, [`crate::grasp`]): with the body's centre of mass at `c`, turned by `R`, and the
//!   frame at `r` in the body's axes, `p = c + R r`, `v = v_c + w x R r`,
//!   `a = a_c + alpha x R r + w x (w x R r)`, and the frame turns with the body.

use nalgebra::{Matrix3, Vector3};

use crate::spatial::{axis_angle, left_jacobian};

/// The target at one instant: position, velocity, acceleration of the controlled point, and the
/// orientation with its angular velocity and acceleration (world axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    pub pos: Vector3<f64>,
    pub vel: Vector3<f64>,
    pub acc: Vector3<f64>,
    pub rot: Matrix3<f64>,
    pub omega: Vector3<f64>,
    pub alpha: Vector3<f64>,
}

/// How a spline ends, and so how it meets the rest before and the hold after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SplineEnd {
    /// The minimum-jerk (quintic, C4) spline through the points with zero velocity and zero
    /// acceleration at both ends: C2 into the rest before and the hold after it.
    #[default]
    Rest,
    /// The clamped cubic spline (zero end velocity, non-zero end acceleration): C2 inside, but its
    /// acceleration jumps at the first point and into the hold. Kept for motions that must match
    /// evasolve's older output (`end: clamped-cubic`).
    ClampedCubic,
}

/// A spline through `(t_k, p_k)` stored as piecewise quintic Hermite: the position, velocity and
/// acceleration at every knot. A segment is the unique quintic with those six values at its two
/// ends, so the spline is C2 whatever the knot values; [`Spline::new`] chooses them to minimise
/// the integral of the squared jerk (Flash and Hogan's minimum-jerk motion through via points),
/// which makes it a C4 quintic spline, and with two knots it is exactly the minimum-jerk law of
/// a `line`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    times: Vec<f64>,
    points: Vec<Vector3<f64>>,
    vel: Vec<Vector3<f64>>,
    acc: Vec<Vector3<f64>>,
}

/// The coefficients `c3, c4, c5` of the quintic `p0 + v0 s + a0 s^2 / 2 + c3 s^3 + c4 s^4 + c5 s^5`
/// on `[0, h]` that ends at `(p1, v1, a1)`.
fn quintic_tail(h: f64, x: &[Vector3<f64>; 6]) -> [Vector3<f64>; 3] {
    let [p0, v0, a0, p1, v1, a1] = *x;
    let d0 = p1 - p0 - v0 * h - a0 * (h * h / 2.0);
    let d1 = (v1 - v0 - a0 * h) * h;
    let d2 = (a1 - a0) * (h * h);
    let (h3, h4, h5) = (h * h * h, h * h * h * h, h * h * h * h * h);
    [
        (d0 * 10.0 - d1 * 4.0 + d2 * 0.5) / h3,
        (d0 * -15.0 + d1 * 7.0 - d2) / h4,
        (d0 * 6.0 - d1 * 3.0 + d2 * 0.5) / h5,
    ]
}

/// The 6x6 matrix `Q` of one segment's jerk energy `x^T Q x = int_0^h jerk^2 ds` in its end
/// values `x = (p0, v0, a0, p1, v1, a1)` (one axis), by three-point Gauss-Legendre quadrature,
/// exact for the quartic `jerk^2`.
fn jerk_energy(h: f64) -> nalgebra::Matrix6<f64> {
    let r = (0.6f64).sqrt();
    let nodes = [
        (0.5 * (1.0 - r), 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 * (1.0 + r), 5.0 / 18.0),
    ];
    let mut q = nalgebra::Matrix6::zeros();
    for (u, w) in nodes {
        let s = u * h;
        // The jerk is linear in x: its coefficients are the jerks of the six unit inputs.
        let b = nalgebra::Vector6::from_fn(|i, _| {
            let mut x = [Vector3::zeros(); 6];
            x[i] = Vector3::x();
            let [c3, c4, c5] = quintic_tail(h, &x);
            (c3 * 6.0 + c4 * (24.0 * s) + c5 * (60.0 * s * s)).x
        });
        q += b * b.transpose() * (w * h);
    }
    q
}

impl Spline {
    /// The minimum-jerk spline ([`SplineEnd::Rest`]); `times` strictly increasing, at least two.
    pub fn new(times: Vec<f64>, points: Vec<Vector3<f64>>) -> Spline {
        Spline::with_end(times, points, SplineEnd::Rest)
    }

    /// The spline with the given ends.
    pub fn with_end(times: Vec<f64>, points: Vec<Vector3<f64>>, end: SplineEnd) -> Spline {
        let n = times.len();
        assert!(n >= 2 && points.len() == n);
        let (vel, acc) = match end {
            SplineEnd::Rest => min_jerk_knots(&times, &points),
            SplineEnd::ClampedCubic => clamped_cubic_knots(&times, &points),
        };
        Spline {
            times,
            points,
            vel,
            acc,
        }
    }

    /// The knot times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Position, velocity and acceleration at `t` (held constant outside the knots).
    pub fn eval(&self, t: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let n = self.times.len();
        // Held before the first knot and after the last; at the knots themselves the spline's
        // own (one-sided) acceleration, so that the start of the motion is consistent.
        if t < self.times[0] {
            return (self.points[0], Vector3::zeros(), Vector3::zeros());
        }
        if t > self.times[n - 1] {
            return (self.points[n - 1], Vector3::zeros(), Vector3::zeros());
        }
        let k = match self
            .times
            .binary_search_by(|x| x.partial_cmp(&t).expect("finite times"))
        {
            Ok(k) => k.min(n - 2),
            Err(k) => k - 1,
        };
        let h = self.times[k + 1] - self.times[k];
        let x = [
            self.points[k],
            self.vel[k],
            self.acc[k],
            self.points[k + 1],
            self.vel[k + 1],
            self.acc[k + 1],
        ];
        let [c3, c4, c5] = quintic_tail(h, &x);
        let s = t - self.times[k];
        let (p0, v0, a0) = (x[0], x[1], x[2]);
        let pos = p0 + (v0 + (a0 * 0.5 + (c3 + (c4 + c5 * s) * s) * s) * s) * s;
        let vel = v0 + (a0 + (c3 * 3.0 + (c4 * 4.0 + c5 * (5.0 * s)) * s) * s) * s;
        let acc = a0 + (c3 * 6.0 + (c4 * 12.0 + c5 * (20.0 * s)) * s) * s;
        (pos, vel, acc)
    }
}

/// Knot velocities and accelerations of the minimum-jerk spline with rest at both ends: the
/// interior ones minimise the summed [`jerk_energy`], a block-tridiagonal symmetric positive
/// definite system in `(v_k, a_k)` (2x2 blocks, the three axes as three right-hand sides)
/// solved by block Gaussian elimination in O(n).
fn min_jerk_knots(times: &[f64], points: &[Vector3<f64>]) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    use nalgebra::{Matrix2, Matrix2x3};
    let n = times.len();
    let mut vel = vec![Vector3::zeros(); n];
    let mut acc = vec![Vector3::zeros(); n];
    if n <= 2 {
        return (vel, acc);
    }
    let q: Vec<_> = (0..n - 1).map(|j| jerk_energy(times[j + 1] - times[j])).collect();
    let m = n - 2;
    let mut diag = Vec::with_capacity(m);
    let mut upper = Vec::with_capacity(m);
    let mut rhs = Vec::with_capacity(m);
    for k in 1..n - 1 {
        let (a, b) = (&q[k - 1], &q[k]);
        let d: Matrix2<f64> = a.fixed_view::<2, 2>(4, 4) + b.fixed_view::<2, 2>(1, 1);
        let mut r = Matrix2x3::zeros();
        for i in 0..2 {
            let v = points[k - 1] * a[(4 + i, 0)]
                + points[k] * (a[(4 + i, 3)] + b[(1 + i, 0)])
                + points[k + 1] * b[(1 + i, 3)];
            r.set_row(i, &nalgebra::RowVector3::new(-v.x, -v.y, -v.z));
        }
        diag.push(d);
        upper.push(b.fixed_view::<2, 2>(1, 4).into_owned());
        rhs.push(r);
    }
    // Forward elimination (the lower block of row i is the transpose of upper[i - 1]).
    for i in 1..m {
        let l = upper[i - 1].transpose() * diag[i - 1].try_inverse().expect("positive definite");
        diag[i] -= l * upper[i - 1];
        let prev = rhs[i - 1];
        rhs[i] -= l * prev;
    }
    let mut x = vec![Matrix2x3::zeros(); m];
    for i in (0..m).rev() {
        let r = if i + 1 < m {
            rhs[i] - upper[i] * x[i + 1]
        } else {
            rhs[i]
        };
        x[i] = diag[i].try_inverse().expect("positive definite") * r;
    }
    for (i, xi) in x.iter().enumerate() {
        vel[i + 1] = Vector3::new(xi[(0, 0)], xi[(0, 1)], xi[(0, 2)]);
        acc[i + 1] = Vector3::new(xi[(1, 0)], xi[(1, 1)], xi[(1, 2)]);
    }
    (vel, acc)
}

/// Knot velocities and accelerations of the clamped cubic spline (zero velocity at the ends),
/// from its tridiagonal system for the knot second derivatives (Thomas algorithm).
fn clamped_cubic_knots(times: &[f64], points: &[Vector3<f64>]) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let n = times.len();
    let h: Vec<f64> = (0..n - 1).map(|k| times[k + 1] - times[k]).collect();
    let mut diag = vec![0.0; n];
    let mut upper = vec![0.0; n];
    let mut lower = vec![0.0; n];
    let mut rhs = vec![Vector3::zeros(); n];
    diag[0] = h[0] / 3.0;
    upper[0] = h[0] / 6.0;
    rhs[0] = (points[1] - points[0]) / h[0];
    for k in 1..n - 1 {
        lower[k] = h[k - 1] / 6.0;
        diag[k] = (h[k - 1] + h[k]) / 3.0;
        upper[k] = h[k] / 6.0;
        rhs[k] = (points[k + 1] - points[k]) / h[k] - (points[k] - points[k - 1]) / h[k - 1];
    }
    lower[n - 1] = h[n - 2] / 6.0;
    diag[n - 1] = h[n - 2] / 3.0;
    rhs[n - 1] = -(points[n - 1] - points[n - 2]) / h[n - 2];
    for k in 1..n {
        let w = lower[k] / diag[k - 1];
        diag[k] -= w * upper[k - 1];
        let prev = rhs[k - 1];
        rhs[k] -= prev * w;
    }
    let mut second = vec![Vector3::zeros(); n];
    second[n - 1] = rhs[n - 1] / diag[n - 1];
    for k in (0..n - 1).rev() {
        second[k] = (rhs[k] - second[k + 1] * upper[k]) / diag[k];
    }
    // The cubic's slope at each knot, from the segment to its right (the last from its left).
    let mut vel = vec![Vector3::zeros(); n];
    for k in 1..n - 1 {
        vel[k] = (points[k + 1] - points[k]) / h[k] - (second[k] * 2.0 + second[k + 1]) * (h[k] / 6.0);
    }
    (vel, second)
}

/// The kinds of path a task can ask for, resolved against the initial pose.
#[derive(Debug, Clone, PartialEq)]
pub enum Path {
    Circle {
        start: Vector3<f64>,
        radius: f64,
        /// Angular rate (rad/s), negative for clockwise.
        omega: f64,
        /// In-plane unit axes: the centre lies along `u`, counter-clockwise turns `u` to `v`.
        u: Vector3<f64>,
        v: Vector3<f64>,
    },
    Line {
        start: Vector3<f64>,
        end: Vector3<f64>,
        duration: f64,
        /// Rotation vector from the initial orientation to the target one (world axes).
        turn: Vector3<f64>,
    },
    /// Positions through a spline; `turn`, when given, is a spline of the rotation vector psi
    /// with the target orientation `exp(psi) R0` (R0 the initial orientation).
    Spline { pos: Spline, turn: Option<Spline> },
    /// A frame carried by a moving body: `body` is the path of the body's centre of mass and its
    /// orientation, from the body's initial orientation `body_rot0`; `offset` is the frame's
    /// origin in the body's axes. The frame keeps its initial orientation relative to the body.
    Carried {
        body: Box<Path>,
        body_rot0: Matrix3<f64>,
        offset: Vector3<f64>,
    },
}

/// Minimum-jerk time law on [0, 1]: value, first and second derivative per unit of `u`.
fn min_jerk(u: f64) -> (f64, f64, f64) {
    if u <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if u >= 1.0 {
        return (1.0, 0.0, 0.0);
    }
    let (u2, u3) = (u * u, u * u * u);
    (
        10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2,
        30.0 * u2 - 60.0 * u3 + 30.0 * u3 * u,
        60.0 * u - 180.0 * u2 + 120.0 * u3,
    )
}

impl Path {
    /// Times inside the path where its jerk jumps (spline knots, the end of a line): the
    /// torques have a kink there, which the replay's interpolation must not smooth across.
    pub fn breaks(&self) -> Vec<f64> {
        match self {
            Path::Circle { .. } => Vec::new(),
            Path::Line { duration, .. } => vec![0.0, *duration],
            Path::Spline { pos, .. } => pos.times().to_vec(),
            Path::Carried { body, .. } => body.breaks(),
        }
    }

    /// The target at time `t`; `rot0` is the initial orientation the rotational rows hold.
    pub fn at(&self, t: f64, rot0: &Matrix3<f64>) -> Target {
        let zero = Vector3::zeros();
        match self {
            Path::Circle {
                start,
                radius,
                omega,
                u,
                v,
            } => {
                let theta = std::f64::consts::PI + omega * t;
                let (s, c) = theta.sin_cos();
                Target {
                    pos: start + (u * (1.0 + c) + v * s) * *radius,
                    vel: (-u * s + v * c) * (radius * omega),
                    acc: (u * c + v * s) * (-radius * omega * omega),
                    rot: *rot0,
                    omega: zero,
                    alpha: zero,
                }
            }
            Path::Line {
                start,
                end,
                duration,
                turn,
            } => {
                let (s, sd, sdd) = min_jerk(t / duration);
                let (sd, sdd) = (sd / duration, sdd / (duration * duration));
                let angle = turn.norm();
                let rot = if angle > 0.0 {
                    axis_angle(&(turn / angle), s * angle) * rot0
                } else {
                    *rot0
                };
                Target {
                    pos: start + (end - start) * s,
                    vel: (end - start) * sd,
                    acc: (end - start) * sdd,
                    rot,
                    omega: turn * sd,
                    alpha: turn * sdd,
                }
            }
            Path::Spline { pos: spline, turn } => {
                let (pos, vel, acc) = spline.eval(t);
                let (rot, omega, alpha) = match turn {
                    None => (*rot0, zero, zero),
                    Some(turn) => {
                        let (psi, psi_d, psi_dd) = turn.eval(t);
                        let angle = psi.norm();
                        let rot = if angle > 0.0 {
                            axis_angle(&(psi / angle), angle) * rot0
                        } else {
                            *rot0
                        };
                        let jl = left_jacobian(&psi);
                        // d/dt J_l(psi(t)) psi' by a central difference along psi' (the error is
                        // of order 1e-12 of the angular acceleration).
                        let s = 1e-6;
                        let djl = (left_jacobian(&(psi + psi_d * s)) - left_jacobian(&(psi - psi_d * s))) / (2.0 * s);
                        (rot, jl * psi_d, jl * psi_dd + djl * psi_d)
                    }
                };
                Target {
                    pos,
                    vel,
                    acc,
                    rot,
                    omega,
                    alpha,
                }
            }
            Path::Carried {
                body,
                body_rot0,
                offset,
            } => carried(&body.at(t, body_rot0), body_rot0, offset, rot0),
        }
    }
}

/// The target of a frame at `offset` (body axes) on a body whose centre of mass follows `b`;
/// the frame's initial orientation `rot0` is kept relative to the body, whose initial
/// orientation is `body_rot0`: `R_frame = R_body body_rot0^T rot0`.
#[inline]
fn carried(b: &Target, body_rot0: &Matrix3<f64>, offset: &Vector3<f64>, rot0: &Matrix3<f64>) -> Target {
    let r = b.rot * offset;
    let wr = b.omega.cross(&r);
    Target {
        pos: b.pos + r,
        vel: b.vel + wr,
        acc: b.acc + b.alpha.cross(&r) + b.omega.cross(&wr),
        rot: b.rot * body_rot0.tr_mul(rot0),
        omega: b.omega,
        alpha: b.alpha,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(path: &Path, times: &[f64]) {
        let r0 = Matrix3::identity();
        let h = 1e-5;
        for &t in times {
            let (a, b, c) = (path.at(t - h, &r0), path.at(t, &r0), path.at(t + h, &r0));
            assert!(((c.pos - a.pos) / (2.0 * h) - b.vel).norm() < 1e-7, "velocity at {t}");
            assert!(
                ((c.vel - a.vel) / (2.0 * h) - b.acc).norm() < 1e-6,
                "acceleration at {t}"
            );
            assert!(
                ((c.omega - a.omega) / (2.0 * h) - b.alpha).norm() < 1e-6,
                "angular acceleration at {t}"
            );
        }
    }

    #[test]
    fn circle_starts_at_the_start_with_the_centre_along_u() {
        let p = Path::Circle {
            start: Vector3::new(1.0, 2.0, 0.0),
            radius: 0.075,
            omega: 2.0 * std::f64::consts::PI / 20.0,
            u: Vector3::x(),
            v: Vector3::y(),
        };
        let r0 = Matrix3::identity();
        assert!((p.at(0.0, &r0).pos - Vector3::new(1.0, 2.0, 0.0)).norm() < 1e-15);
        assert!((p.at(10.0, &r0).pos - Vector3::new(1.15, 2.0, 0.0)).norm() < 1e-12);
        // Counter-clockwise: a quarter period in, the point is below the centre (theta = 3 pi / 2).
        assert!((p.at(5.0, &r0).pos - Vector3::new(1.075, 1.925, 0.0)).norm() < 1e-12);
        check_derivatives(&p, &[0.3, 4.0, 17.0]);
    }

    #[test]
    fn line_and_spline_derivatives_are_exact() {
        let line = Path::Line {
            start: Vector3::new(0.0, 0.0, 0.0),
            end: Vector3::new(0.3, -0.2, 0.1),
            duration: 4.0,
            turn: Vector3::new(0.0, 0.2, 0.5),
        };
        check_derivatives(&line, &[0.5, 2.0, 3.9]);
        let times = vec![0.0, 1.0, 2.5, 4.0];
        let spline = Path::Spline {
            pos: Spline::new(
                times.clone(),
                vec![
                    Vector3::zeros(),
                    Vector3::new(0.1, 0.2, 0.0),
                    Vector3::new(0.3, 0.1, -0.1),
                    Vector3::new(0.2, 0.0, 0.0),
                ],
            ),
            turn: Some(Spline::new(
                times,
                vec![
                    Vector3::zeros(),
                    Vector3::new(0.3, 0.0, 0.2),
                    Vector3::new(-0.2, 0.5, 0.1),
                    Vector3::new(0.0, 0.4, 0.0),
                ],
            )),
        };
        check_derivatives(&spline, &[0.2, 0.99, 1.7, 3.2]);
        check_carried(&line);
        check_carried(&spline);
        // Velocity and acceleration are continuous across the knots.
        let r0 = Matrix3::identity();
        for knot in [1.0, 2.5] {
            let (a, b) = (spline.at(knot - 1e-9, &r0), spline.at(knot + 1e-9, &r0));
            assert!(
                (a.vel - b.vel).norm() < 1e-7 && (a.acc - b.acc).norm() < 1e-7,
                "knot {knot}: {a:?} {b:?}"
            );
        }
        // It passes through its knots with zero end velocity.
        let r0 = Matrix3::identity();
        assert!((spline.at(2.5, &r0).pos - Vector3::new(0.3, 0.1, -0.1)).norm() < 1e-12);
        assert!(spline.at(0.0, &r0).vel.norm() < 1e-12 && spline.at(4.0 - 1e-12, &r0).vel.norm() < 1e-9);
    }

    fn knots() -> (Vec<f64>, Vec<Vector3<f64>>) {
        (
            vec![0.0, 1.0, 2.5, 4.0, 4.3],
            vec![
                Vector3::zeros(),
                Vector3::new(0.1, 0.2, 0.0),
                Vector3::new(0.3, 0.1, -0.1),
                Vector3::new(0.2, 0.0, 0.0),
                Vector3::new(0.25, -0.05, 0.02),
            ],
        )
    }

    /// The k-th derivative of the spline's acceleration, by central differences of `eval`.
    fn acc_derivative(s: &Spline, t: f64, side: f64) -> (Vector3<f64>, Vector3<f64>) {
        // One-sided (side = -1 left, +1 right) first and second derivatives of the acceleration.
        let h = 1e-4;
        let a = |k: f64| s.eval(t + side * k * h).2;
        let jerk = (a(2.0) * -1.0 + a(1.0) * 4.0 - a(0.0) * 3.0) / (2.0 * h) * side;
        let snap = (a(3.0) * -1.0 + a(2.0) * 4.0 - a(1.0) * 5.0 + a(0.0) * 2.0) / (h * h);
        (jerk, snap)
    }

    #[test]
    fn rest_spline_passes_its_points_at_rest_and_is_c4_inside() {
        let (times, pts) = knots();
        let s = Spline::new(times.clone(), pts.clone());
        for (t, p) in times.iter().zip(&pts) {
            assert!((s.eval(*t).0 - p).norm() < 1e-14, "passes through its point at {t}");
        }
        for t in [0.0, 4.3] {
            let (_, v, a) = s.eval(t);
            assert!(v.norm() < 1e-13 && a.norm() < 1e-12, "rest at {t}: v {v:?} a {a:?}");
        }
        // Velocity, acceleration, jerk and snap agree on both sides of every interior knot.
        for &t in &times[1..4] {
            let (l, r) = (s.eval(t - 1e-10), s.eval(t + 1e-10));
            assert!((l.1 - r.1).norm() < 1e-8 && (l.2 - r.2).norm() < 1e-8, "C2 at {t}");
            let ((jl, sl), (jr, sr)) = (acc_derivative(&s, t, -1.0), acc_derivative(&s, t, 1.0));
            let scale = 1.0 + jl.norm();
            assert!((jl - jr).norm() < 1e-5 * scale, "jerk at {t}: {jl:?} {jr:?}");
            assert!(
                (sl - sr).norm() < 1e-2 * (1.0 + sl.norm()),
                "snap at {t}: {sl:?} {sr:?}"
            );
        }
        // The old clamped cubic's jerk jumps at the same knots, so the test above can fail.
        let c = Spline::with_end(times.clone(), pts, SplineEnd::ClampedCubic);
        let ((jl, _), (jr, _)) = (acc_derivative(&c, 1.0, -1.0), acc_derivative(&c, 1.0, 1.0));
        assert!((jl - jr).norm() > 1e-2, "the cubic's jerk jumps at its knots");
    }

    #[test]
    fn two_point_rest_spline_is_the_minimum_jerk_line() {
        let (a, b) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.4, 0.5, -0.6));
        let s = Spline::new(vec![0.0, 3.0], vec![a, b]);
        for t in [0.0, 0.4, 1.5, 2.9, 3.0] {
            let (m, md, mdd) = min_jerk(t / 3.0);
            let (p, v, acc) = s.eval(t);
            assert!((p - (a + (b - a) * m)).norm() < 1e-14);
            assert!((v - (b - a) * (md / 3.0)).norm() < 1e-14);
            assert!((acc - (b - a) * (mdd / 9.0)).norm() < 1e-13);
        }
    }

    #[test]
    fn clamped_cubic_is_the_old_spline() {
        // Cubic inside each segment (constant jerk), zero end velocity, C2 at the knots, and
        // non-zero end accelerations (the jump into the hold `end: clamped-cubic` keeps).
        let (times, pts) = knots();
        let s = Spline::with_end(times.clone(), pts, SplineEnd::ClampedCubic);
        let (j1, _) = acc_derivative(&s, 0.2, 1.0);
        let (j2, _) = acc_derivative(&s, 0.8, 1.0);
        assert!(
            (j1 - j2).norm() < 1e-6 * (1.0 + j1.norm()),
            "constant jerk in a segment"
        );
        assert!(s.eval(0.0).1.norm() < 1e-14 && s.eval(4.3).1.norm() < 1e-12);
        assert!(s.eval(0.0).2.norm() > 0.1 && s.eval(4.3).2.norm() > 0.1);
        for &t in &times[1..4] {
            let (l, r) = (s.eval(t - 1e-10), s.eval(t + 1e-10));
            assert!((l.1 - r.1).norm() < 1e-8 && (l.2 - r.2).norm() < 1e-8, "C2 at {t}");
        }
    }

    /// Every path kind's position, velocity and acceleration at its ends and joins: the
    /// continuity the README states (`line`, `waypoints`, `samples` start and end at rest with
    /// zero acceleration; `circle` starts moving; `carried` has its body's).
    #[test]
    fn every_path_kind_is_continuous_at_its_ends_and_joins() {
        let r0 = Matrix3::identity();
        let (times, pts) = knots();
        let line = Path::Line {
            start: Vector3::zeros(),
            end: Vector3::new(0.3, -0.2, 0.1),
            duration: 4.0,
            turn: Vector3::new(0.0, 0.2, 0.5),
        };
        let spline = Path::Spline {
            pos: Spline::new(times.clone(), pts.clone()),
            turn: Some(Spline::new(times.clone(), pts.iter().map(|p| p * 2.0).collect())),
        };
        let carried = |body: &Path| Path::Carried {
            body: Box::new(body.clone()),
            body_rot0: crate::spatial::rpy_matrix([0.3, -0.2, 0.5]),
            offset: Vector3::new(0.4, -0.3, 0.2),
        };
        for (name, path, end) in [
            ("line", line.clone(), 4.0),
            ("waypoints", spline.clone(), 4.3),
            ("carried line", carried(&line), 4.0),
            ("carried waypoints", carried(&spline), 4.3),
        ] {
            let mut joins = path.breaks();
            joins.push(end);
            for t in joins {
                let (l, r) = (path.at(t - 1e-9, &r0), path.at(t + 1e-9, &r0));
                let jump = (l.pos - r.pos).norm() + (l.rot - r.rot).norm();
                let djump = (l.vel - r.vel).norm() + (l.omega - r.omega).norm();
                let ddjump = (l.acc - r.acc).norm() + (l.alpha - r.alpha).norm();
                assert!(
                    jump < 1e-8 && djump < 1e-7 && ddjump < 1e-6,
                    "{name} at {t}: {jump} {djump} {ddjump}"
                );
            }
            for t in [0.0, end] {
                let p = path.at(t, &r0);
                let rest = p.vel.norm() + p.omega.norm() + p.acc.norm() + p.alpha.norm();
                assert!(rest < 1e-10, "{name} at rest at {t}: {rest}");
            }
            check_derivatives(&path, &[0.5, 2.0, 4.1]);
        }
        // A circle starts on its circle at full speed (the paper's Eqs. 1-4): its velocity and
        // acceleration at t = 0 are the analytic r omega and r omega^2, smooth for all t.
        let omega = 2.0 * std::f64::consts::PI / 20.0;
        let circle = Path::Circle {
            start: Vector3::zeros(),
            radius: 0.075,
            omega,
            u: Vector3::x(),
            v: Vector3::y(),
        };
        let c = circle.at(0.0, &r0);
        assert!((c.vel - Vector3::new(0.0, -0.075 * omega, 0.0)).norm() < 1e-15);
        assert!((c.acc - Vector3::new(0.075 * omega * omega, 0.0, 0.0)).norm() < 1e-15);
        check_derivatives(&circle, &[1e-5, 10.0, 20.0 - 1e-5]);
    }

    /// A frame carried by a body on `body`: its derivatives are exact (finite differences of
    /// its own position and orientation), and it stays at its offset in the body's axes.
    fn check_carried(body: &Path) {
        let body_rot0 = crate::spatial::rpy_matrix([0.3, -0.2, 0.5]);
        let offset = Vector3::new(0.4, -0.3, 0.2);
        let path = Path::Carried {
            body: Box::new(body.clone()),
            body_rot0,
            offset,
        };
        let rot0 = crate::spatial::rpy_matrix([-0.1, 0.7, 0.2]);
        let h = 1e-5;
        for t in [0.3, 1.2, 2.7] {
            let (a, b, c) = (path.at(t - h, &rot0), path.at(t, &rot0), path.at(t + h, &rot0));
            assert!(((c.pos - a.pos) / (2.0 * h) - b.vel).norm() < 1e-7, "velocity at {t}");
            assert!(
                ((c.vel - a.vel) / (2.0 * h) - b.acc).norm() < 1e-6,
                "acceleration at {t}"
            );
            // The angular velocity from the rotation's own difference: (R+ - R-) R^T / 2h.
            let w = (c.rot - a.rot) * b.rot.transpose() / (2.0 * h);
            let w = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            assert!((w - b.omega).norm() < 1e-7, "angular velocity at {t}");
            let p = body.at(t, &body_rot0);
            assert!((p.rot.tr_mul(&(b.pos - p.pos)) - offset).norm() < 1e-12);
            assert!((p.rot.tr_mul(&b.rot) - body_rot0.tr_mul(&rot0)).norm() < 1e-12);
        }
    }
}
