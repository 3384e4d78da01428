//! Task-space targets over time: where the end-effector must be, with its exact velocity and
//! acceleration, so that the solver's accelerations are exact derivatives.
//!
//! - `circle` follows the paper's Eqs. 1-4: `theta = pi + omega t`,
//!   `x = x0 + r (1 + cos theta)`, `y = y0 + r sin theta` in the chosen plane (the hand starts
//!   on the circle and the centre lies `r` away along the plane's first axis), counter-clockwise
//!   about the plane normal unless `direction: cw`.
//! - `line` goes to a point with a minimum-jerk time law `s = 10 u^3 - 15 u^4 + 6 u^5`, and can
//!   turn the orientation to a target about one fixed axis with the same law.
//! - `waypoints` and `samples` pass through points with a clamped cubic spline (zero velocity at
//!   both ends, continuous acceleration), holding the last point afterwards.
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

/// A clamped cubic spline through `(t_k, p_k)`: zero velocity at the ends, C2 inside.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    times: Vec<f64>,
    points: Vec<Vector3<f64>>,
    /// Second derivatives at the knots.
    second: Vec<Vector3<f64>>,
}

impl Spline {
    /// Builds the spline; `times` strictly increasing, at least two points.
    pub fn new(times: Vec<f64>, points: Vec<Vector3<f64>>) -> Spline {
        let n = times.len();
        assert!(n >= 2 && points.len() == n);
        // Tridiagonal system for the knot second derivatives M_k with clamped ends (s' = 0).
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
        // Thomas algorithm.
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
        Spline { times, points, second }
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
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let h = t1 - t0;
        let (a, b) = ((t1 - t) / h, (t - t0) / h);
        let (m0, m1) = (self.second[k], self.second[k + 1]);
        let (p0, p1) = (self.points[k], self.points[k + 1]);
        let pos = p0 * a + p1 * b + (m0 * (a * a * a - a) + m1 * (b * b * b - b)) * (h * h / 6.0);
        let vel = (p1 - p0) / h + (m1 * (3.0 * b * b - 1.0) - m0 * (3.0 * a * a - 1.0)) * (h / 6.0);
        let acc = m0 * a + m1 * b;
        (pos, vel, acc)
    }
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
            Path::Spline { pos, .. } => pos.times.clone(),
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
