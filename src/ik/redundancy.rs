//! Redundancy resolution (paper Eqs. 14-16): joint velocities that realise a task velocity,
//! and their exact time derivative.
//!
//! With the selected task rows J (m x n), a positive diagonal weight W (identity unless the
//! method is `weighted`), damping `lambda^2` (zero unless `damped`) and a null-space goal z(q),
//!
//! ```text
//! v  = xi_d + K e                           (closed-loop task velocity)
//! A  = J W^-1 J^T + lambda^2 I,   u = v - J z,   y = A^-1 u
//! qd = z + W^-1 J^T y                       (Eq. 15 with phi = z, in the W metric)
//! ```
//!
//! Differentiating along the motion gives the consistent acceleration
//!
//! ```text
//! qdd = z' + W^-1 (J'^T y + J^T y'),   y' = A^-1 (u' - A' y),
//! u'  = v' - J' z - J z',   A' = J' W^-1 J^T + J W^-1 J'^T + (lambda^2)' I,
//! ```
//!
//! which keeps the null-space term `(I - J+ J) J'^T y` that Eq. 16 drops with phi-dot = 0. The
//! paper's own choice, `J+ (v' - J' qd) + (I - J+ J) z'`, is kept as an option to compare.
//!
//! With `limits: keep` ([`crate::ik::joint_limits`]) the inverse weight is `W^-1(q) = F(q) W0^-1`,
//! F diagonal with the joints' limit factors, and the null-space goal is `z = F z0 + p(q)`, so
//! that the derivative gains the terms `W^-1' = F'(q) qd W0^-1` in `A'` and in `qdd`, and
//! `z' = F' qd z0 + F z0' + p'(q) qd`.
//!
//! The m x m system is held in a fixed 6 x 6 frame and solved by a Cholesky factorisation of its
//! size (`task_cholesky`), so nothing is allocated per sample.

use nalgebra::{Matrix3, Matrix3xX, Matrix6, Matrix6xX, SymmetricEigen, Vector3, Vector6};

use crate::linalg::task_cholesky::Factor;

use crate::algorithm::kinematics::{self, Data};
use crate::ik::effector::Effector;
use crate::ik::free_base::{self, FreeBase};
use crate::ik::joint_limits::{LimitMode, Shaper};
use crate::ik::path::Target;
use crate::ik::settings::{Acceleration, Method, RedundancySettings};
use crate::multibody::model::Model;
use crate::spatial::{inv_left_jacobian, rotation_log, skew};

/// Why a velocity could not be computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// `J W^-1 J^T` is singular and the method has no damping.
    Singular { sigma: f64 },
    /// `limits: keep`: `J W^-1 J^T` is singular because the limit factor of `joint` (the most
    /// held one) has taken it out of the task: the task cannot go on within the limits.
    JointLimit { joint: usize, value: f64, sigma: f64 },
}

/// Which velocity evaluation [`Resolver::velocity`] makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluation {
    /// At an output sample: the poses of every body (so that the torques can follow on them,
    /// [`crate::algorithm::kane::inverse_dynamics_at_poses`]) and the smallest singular value for the
    /// report.
    Sample,
    /// An integration stage between samples: only the bodies from the root to the controlled
    /// frame are placed, and the singular value is found only when the damping needs it.
    Stage,
}

/// What one velocity evaluation found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// Smallest singular value of the weighted task Jacobian (computed when asked for).
    pub sigma_min: f64,
    /// Damping `lambda^2` used.
    pub damping: f64,
    /// Position error norm over the selected position rows (m).
    pub position_error: f64,
    /// Orientation error norm over the selected rotation rows (rad).
    pub orientation_error: f64,
    /// The whole angle |log(R_d R^T)| between the target and the achieved orientation, the
    /// components not controlled included (rad; 0 without rotational rows).
    pub rotation_angle: f64,
}

/// Per-sample scratch of the resolver, allocated once.
#[derive(Debug, Clone)]
pub struct Resolver {
    rows: Vec<usize>,
    method: Method,
    winv: Vec<f64>,
    /// `limits: keep`: the limit factors and pushes and their rates.
    keep: bool,
    limits: Shaper,
    posture_gain: f64,
    limit_gain: f64,
    feedback: f64,
    q0: Vec<f64>,
    /// Middle of the range of each limited joint, NaN for unlimited ones.
    mid: Vec<f64>,
    frame: usize,
    /// The bodies from the root to the controlled frame.
    chain: Vec<usize>,
    /// Whether a rotation row is controlled (the orientation error matters).
    rotation_rows: bool,
    /// Whether the last velocity evaluation succeeded (its poses, factor and `y` are there for
    /// an acceleration to use).
    ready: bool,
    /// The task rows over all six: the frame Jacobian's linear rows (world axes) and the
    /// rotational task rows `J_l^-1(e) E J_w` (`Resolver::task_error`), and their derivative.
    pub jac: Matrix6xX<f64>,
    pub jdot: Matrix6xX<f64>,
    /// The frame Jacobian's angular rows `J_w` (world angular velocity).
    jw: Matrix3xX<f64>,
    /// Column k of J and of J-dot over the selected rows (row a of the task in entry a, zero
    /// past the m rows): the m x m products become sums of small outer products.
    sel: Vec<Vector6<f64>>,
    sel_dot: Vec<Vector6<f64>>,
    z: Vec<f64>,
    zd: Vec<f64>,
    /// A null-space goal added to the posture and limit pulls before the limit shaping, and
    /// its rate: the state that `least-effort` integrates ([`crate::ik::least_effort`]); zero
    /// otherwise.
    extra: Vec<f64>,
    extra_rate: Vec<f64>,
    // From the last velocity evaluation:
    a: Matrix6<f64>,
    /// Cholesky factor of `a` (damping included), for the acceleration to reuse.
    factor: Factor,
    y: Vector6<f64>,
    e_rot: Vector3<f64>,
    /// `E = R_d R^T` and `J_l^-1(e)` at the last velocity evaluation.
    rel: Matrix3<f64>,
    jinv: Matrix3<f64>,
    lambda2: f64,
    eig_min_vec: Vector6<f64>,
    sigma_min: f64,
    /// With a free base, the generalised Jacobian's map ([`crate::ik::free_base`]).
    free: Option<FreeBase>,
}

impl Resolver {
    /// Scratch for one end-effector's rows on `model`, resolved by `settings`, with `q0` the
    /// posture the null-space goal pulls towards.
    pub fn new(model: &Model, effector: &Effector, settings: &RedundancySettings, q0: &[f64]) -> Resolver {
        let n = model.nv();
        let mid = mid_range(model);
        let winv: Vec<f64> = settings.weights.iter().map(|w| 1.0 / w).collect();
        Resolver {
            rows: effector.rows.clone(),
            method: settings.method.clone(),
            winv: winv.clone(),
            keep: settings.limits == LimitMode::Keep,
            limits: Shaper::new(model, winv),
            posture_gain: settings.posture_gain,
            limit_gain: settings.limit_gain,
            feedback: settings.feedback,
            q0: q0.to_vec(),
            mid,
            frame: effector.frame,
            chain: kinematics::chain_to(model, effector.frame),
            rotation_rows: effector.rows.iter().any(|&r| r >= 3),
            ready: false,
            jac: Matrix6xX::zeros(n),
            jdot: Matrix6xX::zeros(n),
            jw: Matrix3xX::zeros(n),
            sel: vec![Vector6::zeros(); n],
            sel_dot: vec![Vector6::zeros(); n],
            z: vec![0.0; n],
            zd: vec![0.0; n],
            extra: vec![0.0; n],
            extra_rate: vec![0.0; n],
            a: Matrix6::zeros(),
            factor: Factor::identity(effector.rows.len()),
            y: Vector6::zeros(),
            e_rot: Vector3::zeros(),
            rel: Matrix3::identity(),
            jinv: Matrix3::identity(),
            lambda2: 0.0,
            eig_min_vec: Vector6::zeros(),
            sigma_min: f64::NAN,
            free: FreeBase::new(model),
        }
    }

    fn m(&self) -> usize {
        self.rows.len()
    }

    /// Joint velocities `qd` at `(q, target)`; leaves in `data` the poses at `q` (of every body
    /// for [`Evaluation::Sample`], of the controlled frame's chain for [`Evaluation::Stage`]).
    /// A sample also finds the smallest singular value (a stage only for `damped`).
    pub fn velocity(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        target: &Target,
        evaluation: Evaluation,
        qd: &mut [f64],
    ) -> Result<StepInfo, Failure> {
        let n = model.nv();
        let want_sigma = evaluation == Evaluation::Sample;
        if want_sigma {
            kinematics::positions(model, data, q);
        } else {
            kinematics::positions_of_chain(model, data, q, &self.chain);
        }
        self.ready = false;
        if let Some(fb) = &mut self.free {
            fb.place(model, data, q);
        }
        free_base::jacobian(self.free.as_ref(), model, data, self.frame, &mut self.jac);
        let (xi, e) = self.task_error(model, data, target);
        if self.keep {
            self.limits.shape(q, &mut self.winv);
        }
        self.null_space_goal(q);
        let jz = self.assemble(n);
        self.damping(want_sigma);
        let m = self.m();
        let mut u = Vector6::zeros();
        for (k, &r) in self.rows.iter().enumerate() {
            self.a[(k, k)] += self.lambda2;
            u[k] = xi[r] + self.feedback * e[r] - jz[k];
        }
        if !self.factor.refactor(&self.a, m, 1e-14) {
            if let Some((joint, _)) = self.most_held().filter(|_| self.regular_without_limits()) {
                return Err(Failure::JointLimit {
                    joint,
                    value: q[joint],
                    sigma: self.sigma_min,
                });
            }
            return Err(Failure::Singular { sigma: self.sigma_min });
        }
        let y = self.factor.solve(&u);
        self.y = y;
        self.ready = true;
        for k in 0..n {
            qd[k] = self.z[k] + self.winv[k] * self.sel[k].dot(&y);
        }
        if let Some(fb) = &self.free {
            fb.base_rates(qd);
        }
        let (mut pe, mut oe) = (0.0, 0.0);
        for &r in &self.rows {
            if r < 3 {
                pe += e[r] * e[r];
            } else {
                oe += e[r] * e[r];
            }
        }
        Ok(StepInfo {
            sigma_min: self.sigma_min,
            damping: self.lambda2,
            position_error: pe.sqrt(),
            orientation_error: oe.sqrt(),
            rotation_angle: self.e_rot.norm(),
        })
    }

    /// The task velocity `xi` and error `e` (six entries each, rows as in the task) at the poses
    /// in `data`, and the task's rotational rows in `jac`.
    ///
    /// The rotational error is the rotation vector `e = log(R_d R^T)` (world axes), and what a
    /// subset of `rx`, `ry`, `rz` controls is exactly the selected components of `e`: with
    /// `E = R_d R^T` turning at `w_d - E w` (w = J_w qd the frame's world angular velocity),
    /// `e' = J_l^-1(e) (w_d - E w)`, so the rotational task rows are those of
    /// `J_l^-1(e) E J_w` and their commanded velocity is `J_l^-1(e) w_d + K e`. Each selected
    /// component then obeys `e_r' = -K e_r` whatever the components not selected do. With all
    /// three rows the rows span the same space as `J_w`'s and the result is that of the
    /// classical `J_w qd = w_d + K e` up to terms of order |e|.
    fn task_error(&mut self, model: &Model, data: &Data, target: &Target) -> (Vector6<f64>, Vector6<f64>) {
        let (e_pos, xi_rot) = if self.rotation_rows {
            let pose = kinematics::frame_pose(model, data, self.frame);
            self.rel = target.rot * pose.rot.transpose();
            self.e_rot = rotation_log(&self.rel);
            self.jinv = inv_left_jacobian(&self.e_rot);
            let map = self.jinv * self.rel;
            for k in 0..self.jac.ncols() {
                let w = Vector3::new(self.jac[(3, k)], self.jac[(4, k)], self.jac[(5, k)]);
                self.jw.set_column(k, &w);
                self.jac.fixed_view_mut::<3, 1>(3, k).copy_from(&(map * w));
            }
            (target.pos - pose.pos, self.jinv * target.omega)
        } else {
            self.e_rot = Vector3::zeros();
            let p = kinematics::frame_position(model, data, self.frame);
            (target.pos - p, target.omega)
        };
        let xi = Vector6::new(target.vel.x, target.vel.y, target.vel.z, xi_rot.x, xi_rot.y, xi_rot.z);
        let e = Vector6::new(e_pos.x, e_pos.y, e_pos.z, self.e_rot.x, self.e_rot.y, self.e_rot.z);
        (xi, e)
    }

    /// The null-space goal z(q): posture and joint-limit pulls (under `limits: keep`, scaled by
    /// the joints' limit factors and with their inward pushes added).
    fn null_space_goal(&mut self, q: &[f64]) {
        for (k, z) in self.z.iter_mut().enumerate() {
            let mut v = -self.posture_gain * (q[k] - self.q0[k]);
            if self.mid[k].is_finite() {
                v -= self.limit_gain * (q[k] - self.mid[k]);
            }
            v += self.extra[k];
            if self.keep {
                v = self.limits.goal(k, v);
            }
            *z = v;
        }
    }

    /// Whether `J W0^-1 J^T` (the weights without the limit factors, damping included) has a
    /// Cholesky factorisation: a singular `J W^-1 J^T` is then the limits' doing.
    fn regular_without_limits(&self) -> bool {
        let m = self.m();
        let mut a0 = Matrix6::zeros();
        for (c, w) in self.sel.iter().zip(&self.limits.winv0) {
            a0 += (c * *w) * c.transpose();
        }
        for k in 0..m {
            a0[(k, k)] += self.lambda2;
        }
        Factor::new(&a0, m, 1e-14).is_some()
    }

    /// `limits: keep`: among the joints that move the task (a non-zero column of J), the one
    /// whose limit factor was the smallest below 1 at the last velocity evaluation, with that
    /// factor (0 on the limit); `None` when they were all clear of their zones, or without
    /// `limits: keep`.
    pub fn most_held(&self) -> Option<(usize, f64)> {
        if !self.keep {
            return None;
        }
        self.limits.most_held(|k| self.sel[k].norm_squared() > 0.0)
    }

    /// `A = J W^-1 J^T` over the selected rows, as a sum over the joints of `w_k c_k c_k^T` (c_k
    /// column k over the rows; zero outside the leading m x m block), with the selected columns
    /// kept in `sel`; returns `J z`.
    fn assemble(&mut self, n: usize) -> Vector6<f64> {
        let m = self.m();
        let a = &mut self.a;
        a.fill(0.0);
        let mut jz = Vector6::zeros();
        for k in 0..n {
            let c = select(&self.rows, &self.jac, k);
            self.sel[k] = c;
            let wc = c * self.winv[k];
            for i in 0..m {
                for j in 0..=i {
                    a[(i, j)] += wc[i] * c[j];
                }
            }
            jz += c * self.z[k];
        }
        for i in 0..m {
            for j in 0..i {
                a[(j, i)] = a[(i, j)];
            }
        }
        jz
    }

    /// The smallest singular value (when needed) and the damping `lambda^2` of the method.
    ///
    /// The damping needs the exact smallest singular value only below its threshold. Beyond two
    /// rows a Cholesky factorisation of `A - threshold^2 I` first tells whether it is above
    /// (positive definite); then the damping is zero, and the value is estimated only for a
    /// sample's report (inverse iteration: never below the true value, so never below the
    /// threshold either).
    fn damping(&mut self, want_sigma: bool) {
        let m = self.m();
        let damped = matches!(self.method, Method::Damped { .. });
        let clear = match self.method {
            Method::Damped { threshold, .. } if m > 2 => exceeds(&self.a, m, threshold * threshold),
            _ => false,
        };
        if damped && !clear || want_sigma {
            let (value, vector) = smallest_eigen(&self.a, m, damped && !clear, &self.eig_min_vec);
            self.sigma_min = value.max(0.0).sqrt();
            self.eig_min_vec = vector;
        } else {
            // Not needed: no damping (clear of the threshold, or another method).
            self.sigma_min = if clear { f64::INFINITY } else { f64::NAN };
        }
        self.lambda2 = match self.method {
            Method::Damped { max, threshold } if self.sigma_min < threshold => {
                let r = self.sigma_min / threshold;
                max * max * (1.0 - r * r)
            }
            _ => 0.0,
        };
    }

    /// Joint accelerations for the velocities `qd` just returned by [`Resolver::velocity`] at
    /// the same `(q, target)`: the exact time derivative of `qd` along the motion (or the
    /// paper's). Only the controlled chain's velocities are computed, on the poses the velocity
    /// evaluation left.
    pub fn acceleration(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        target: &Target,
        mode: Acceleration,
        qdd: &mut [f64],
    ) {
        let n = model.nv();
        assert!(self.ready, "acceleration() follows a successful velocity()");
        debug_assert_eq!(q.len(), n);
        kinematics::velocities_of_chain(model, data, qd, &self.chain);
        if let Some(fb) = &mut self.free {
            fb.rate(model, data, qd);
        }
        free_base::jacobian_dot(self.free.as_mut(), model, data, self.frame, &mut self.jdot);
        let (xi_dot, e_dot) = self.task_error_rate(qd, target);
        // z' along the motion, and J z'.
        let mut jzd = Vector6::zeros();
        for k in 0..n {
            let mut zd = -self.posture_gain * qd[k];
            if self.mid[k].is_finite() {
                zd -= self.limit_gain * qd[k];
            }
            zd += self.extra_rate[k];
            if self.keep {
                zd = self.limits.goal_rate(k, zd, qd[k]);
            }
            self.zd[k] = zd;
            jzd += self.sel[k] * zd;
        }
        match mode {
            Acceleration::Consistent => self.consistent(n, &xi_dot, &e_dot, &jzd, qdd),
            Acceleration::Paper => {
                let mut jdqd = Vector6::zeros();
                for k in 0..n {
                    jdqd += self.jdot.fixed_view::<6, 1>(0, k) * qd[k];
                }
                let mut rhs = Vector6::zeros();
                for (a, &r) in self.rows.iter().enumerate() {
                    rhs[a] = xi_dot[r] + self.feedback * e_dot[r] - jdqd[r] - jzd[a];
                }
                let w = self.factor.solve(&rhs);
                for k in 0..n {
                    qdd[k] = self.zd[k] + self.winv[k] * self.sel[k].dot(&w);
                }
            }
        }
        if let Some(fb) = &self.free {
            fb.base_accelerations(qd, qdd);
        }
    }

    /// The time derivatives of the task velocity and of the task error along the motion, and
    /// in `jdot` the derivative of the task rows: for the rotational rows `M J_w` with
    /// `M = J_l^-1(e) E`, `M' J_w + M J_w'`, where `M' = D(e)[e'] E + J_l^-1(e) [w_d - E w]x E`
    /// and `D(e)[e']` is the directional derivative of `J_l^-1` (see [`Resolver::task_error`]).
    fn task_error_rate(&mut self, qd: &[f64], target: &Target) -> (Vector6<f64>, Vector6<f64>) {
        RowRates {
            jac: &self.jac,
            jw: &self.jw,
            rel: &self.rel,
            jinv: &self.jinv,
            e_rot: &self.e_rot,
            rotation_rows: self.rotation_rows,
        }
        .rates(&mut self.jdot, qd, target)
    }

    /// The consistent acceleration `qdd = z' + W^-1 (J'^T y + J^T y')` with
    /// `y' = A^-1 (u' - A' y)` (module documentation).
    fn consistent(
        &mut self,
        n: usize,
        xi_dot: &Vector6<f64>,
        e_dot: &Vector6<f64>,
        jzd: &Vector6<f64>,
        qdd: &mut [f64],
    ) {
        let m = self.m();
        let mut g = Matrix6::zeros();
        let mut jdz = Vector6::zeros();
        for k in 0..n {
            let c = select(&self.rows, &self.jdot, k);
            self.sel_dot[k] = c;
            let (wc, sk) = (c * self.winv[k], &self.sel[k]);
            for i in 0..m {
                for j in 0..m {
                    g[(i, j)] += wc[i] * sk[j];
                }
            }
            jdz += c * self.z[k];
        }
        let mut a_dot = g + g.transpose();
        if self.keep {
            // The inverse weights' own rate: sum of w_k' c_k c_k^T.
            for k in 0..n {
                let (wc, sk) = (self.sel[k] * self.limits.winv_dot[k], &self.sel[k]);
                for i in 0..m {
                    for j in 0..m {
                        a_dot[(i, j)] += wc[i] * sk[j];
                    }
                }
            }
        }
        if let Method::Damped { max, threshold } = self.method {
            if self.sigma_min < threshold {
                // sigma^2 is the smallest eigenvalue of J W^-1 J^T: its rate is e^T A0' e.
                let s2_dot = self.eig_min_vec.dot(&(a_dot * self.eig_min_vec));
                let l2_dot = -max * max * s2_dot / (threshold * threshold);
                for k in 0..m {
                    a_dot[(k, k)] += l2_dot;
                }
            }
        }
        let ay = a_dot * self.y;
        let mut rhs = Vector6::zeros();
        for (a, &r) in self.rows.iter().enumerate() {
            rhs[a] = xi_dot[r] + self.feedback * e_dot[r] - jdz[a] - jzd[a] - ay[a];
        }
        let y_dot = self.factor.solve(&rhs);
        for k in 0..n {
            let s = self.sel_dot[k].dot(&self.y) + self.sel[k].dot(&y_dot);
            qdd[k] = self.zd[k] + self.winv[k] * s;
            if self.keep {
                qdd[k] += self.limits.winv_dot[k] * self.sel[k].dot(&self.y);
            }
        }
    }
}

impl Resolver {
    /// Sets the extra null-space goal `w` (rad/s or m/s per joint) that the next
    /// [`Resolver::velocity`] adds to the posture and limit pulls.
    pub fn set_extra_goal(&mut self, w: &[f64]) {
        self.extra.copy_from_slice(w);
    }

    /// Sets the rate `w'` of the extra goal that the next [`Resolver::acceleration`] uses.
    pub fn set_extra_rate(&mut self, wd: &[f64]) {
        self.extra_rate.copy_from_slice(wd);
    }

    /// The map `P = dqdd/dw'` of the consistent acceleration at the last evaluation: qdd is
    /// affine in the extra goal's rate, `qdd = qdd(0) + P w'`, with
    /// `P = (I - W^-1 J^T A^-1 J) F`, the null-space projector (W metric) times the limit
    /// factors F (1 without `limits: keep`); N alone when `shaped` is false. Into `out`
    /// (n x n), allocation-free.
    pub fn extra_rate_map(&self, out: &mut nalgebra::DMatrix<f64>, shaped: bool) {
        let n = self.sel.len();
        for j in 0..n {
            let f = if self.keep && shaped {
                self.limits.factor(j)
            } else {
                1.0
            };
            let x = self.factor.solve(&self.sel[j]);
            for i in 0..n {
                let delta = if i == j { 1.0 } else { 0.0 };
                out[(i, j)] = f * (delta - self.winv[i] * self.sel[i].dot(&x));
            }
        }
    }
}

/// The directional derivative of `J_l^-1` at `phi` along `d`: the rate of
/// [`inv_left_jacobian`]`(phi(t))` when `phi' = d`. With `K = [phi]x`, `a = |phi|` and
/// `J_l^-1 = I - K/2 + c(a) K^2`, `c(a) = 1/a^2 - (1 + cos a) / (2 a sin a)`, it is
/// `-[d]x/2 + (c'(a)/a) (phi . d) K^2 + c(a) ([d]x K + K [d]x)`.
pub fn inv_left_jacobian_rate(phi: &Vector3<f64>, d: &Vector3<f64>) -> Matrix3<f64> {
    let a = phi.norm();
    let (k, kd) = (skew(phi), skew(d));
    let (c, c_rate) = if a < 0.1 {
        // Series: c = 1/12 + a^2/720 + a^4/30240 + a^6/1209600, c'/a = 1/360 + a^2/7560 + a^4/201600.
        let a2 = a * a;
        (
            1.0 / 12.0 + a2 / 720.0 + a2 * a2 / 30240.0 + a2 * a2 * a2 / 1209600.0,
            1.0 / 360.0 + a2 / 7560.0 + a2 * a2 / 201600.0,
        )
    } else {
        let (s, half) = (a.sin(), 0.5 * a);
        let cot = 1.0 / half.tan();
        let csc2 = 1.0 / (half.sin() * half.sin());
        let c = 1.0 / (a * a) - (1.0 + a.cos()) / (2.0 * a * s);
        let c_prime = -2.0 / (a * a * a) + (a * csc2 + 2.0 * cot) / (4.0 * a * a);
        (c, c_prime / a)
    };
    kd * -0.5 + k * k * (c_rate * phi.dot(d)) + (kd * k + k * kd) * c
}

/// Each joint's mid-range, the goal of `joint_limits` (NaN for a joint without position
/// limits).
pub(crate) fn mid_range(model: &crate::multibody::model::Model) -> Vec<f64> {
    model
        .dofs
        .iter()
        .map(|d| {
            if d.has_position_limits() {
                0.5 * (d.lower + d.upper)
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// What the derivative of one end-effector's task rows needs, shared by the one- and the
/// several-end-effector resolvers: the rows' Jacobian `jac` (linear rows on top), the angular
/// rows `jw`, the frame map `rel` (E), `jinv` (`J_l^-1(e)`) and the rotation error `e_rot`.
pub(crate) struct RowRates<'a> {
    pub jac: &'a Matrix6xX<f64>,
    pub jw: &'a Matrix3xX<f64>,
    pub rel: &'a Matrix3<f64>,
    pub jinv: &'a Matrix3<f64>,
    pub e_rot: &'a Vector3<f64>,
    pub rotation_rows: bool,
}

impl RowRates<'_> {
    /// The time derivatives of the task velocity and of the task error along the motion at
    /// joint rates `qd`, and in `jdot` (holding the frame's J-dot) the derivative of the task
    /// rows: for the rotational rows `M J_w` with `M = J_l^-1(e) E`, `M' J_w + M J_w'`, where
    /// `M' = D(e)[e'] E + J_l^-1(e) [w_d - E w]x E`.
    pub fn rates(&self, jdot: &mut Matrix6xX<f64>, qd: &[f64], target: &Target) -> (Vector6<f64>, Vector6<f64>) {
        let n = qd.len();
        let mut v = Vector3::zeros();
        for k in 0..n {
            v += self.jac.fixed_view::<3, 1>(0, k) * qd[k];
        }
        let e_pos_dot = target.vel - v;
        let (e_rot_dot, xi_rot_dot) = if self.rotation_rows {
            let mut w = Vector3::zeros();
            for k in 0..n {
                w += self.jw.column(k) * qd[k];
            }
            let turn = target.omega - self.rel * w;
            let e_rot_dot = self.jinv * turn;
            let d = inv_left_jacobian_rate(self.e_rot, &e_rot_dot);
            let map = self.jinv * self.rel;
            let map_dot = d * self.rel + self.jinv * skew(&turn) * self.rel;
            for k in 0..n {
                let wd = Vector3::new(jdot[(3, k)], jdot[(4, k)], jdot[(5, k)]);
                let row = map_dot * self.jw.column(k) + map * wd;
                jdot.fixed_view_mut::<3, 1>(3, k).copy_from(&row);
            }
            (e_rot_dot, d * target.omega + self.jinv * target.alpha)
        } else {
            (Vector3::zeros(), target.alpha)
        };
        let xi_dot = Vector6::new(
            target.acc.x,
            target.acc.y,
            target.acc.z,
            xi_rot_dot.x,
            xi_rot_dot.y,
            xi_rot_dot.z,
        );
        let e_dot = Vector6::new(
            e_pos_dot.x,
            e_pos_dot.y,
            e_pos_dot.z,
            e_rot_dot.x,
            e_rot_dot.y,
            e_rot_dot.z,
        );
        (xi_dot, e_dot)
    }
}

/// Column `k` of `jac` over the task `rows` (entry a holds row `rows[a]`), zero past them.
#[inline(always)]
fn select(rows: &[usize], jac: &Matrix6xX<f64>, k: usize) -> Vector6<f64> {
    let col = jac.fixed_view::<6, 1>(0, k);
    let mut c = Vector6::zeros();
    for (a, &r) in rows.iter().enumerate() {
        c[a] = col[r];
    }
    c
}

/// The smallest eigenvalue of `J W^-1 J^T` (the leading `m x m` block of `a0`, zero outside it)
/// and its eigenvector: the square of the task Jacobian's smallest singular value. `exact` (the
/// damped method, whose damping and its derivative depend on it) uses a full symmetric
/// eigendecomposition beyond 2 rows; otherwise, for the report only, inverse iteration
/// warm-started from `start`, the previous sample's vector.
fn smallest_eigen(a0: &Matrix6<f64>, m: usize, exact: bool, start: &Vector6<f64>) -> (f64, Vector6<f64>) {
    if !exact && m > 2 {
        return inverse_iteration(a0, m, start);
    }
    match m {
        1 => (a0[(0, 0)], Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
        2 => {
            // Closed form. The entries are squared lengths (over the weights), nearly always far
            // from overflow: plain square roots then, `hypot` only for extreme weights.
            let (p, r, d) = (a0[(0, 0)], a0[(0, 1)], a0[(1, 1)]);
            let half = 0.5 * (p - d);
            let hypot = |x: f64, y: f64| {
                if x.abs().max(y.abs()) < 1e150 {
                    (x * x + y * y).sqrt()
                } else {
                    x.hypot(y)
                }
            };
            let root = hypot(half, r);
            let value = 0.5 * (p + d) - root;
            // Eigenvector of the smaller eigenvalue, from the better-conditioned row.
            let (x, y) = if half >= 0.0 { (r, value - p) } else { (value - d, r) };
            let norm = hypot(x, y);
            let (x, y) = if norm > 0.0 && norm.is_finite() {
                (x / norm, y / norm)
            } else {
                (0.0, 1.0)
            };
            (value, Vector6::new(x, y, 0.0, 0.0, 0.0, 0.0))
        }
        _ => {
            let mut padded = *a0;
            let pad = 1.0 + (0..m).map(|k| a0[(k, k)]).sum::<f64>();
            for k in m..6 {
                padded[(k, k)] = pad;
            }
            let eig = SymmetricEigen::new(padded);
            let idx = eig.eigenvalues.imin();
            (eig.eigenvalues[idx], eig.eigenvectors.column(idx).into())
        }
    }
}

/// Whether every eigenvalue of the leading `m x m` block of the symmetric `a` exceeds `level`:
/// `a - level I` has a Cholesky factorisation.
fn exceeds(a: &Matrix6<f64>, m: usize, level: f64) -> bool {
    let mut shifted = *a;
    for k in 0..m {
        shifted[(k, k)] -= level;
    }
    Factor::new(&shifted, m, 0.0).is_some()
}

/// The smallest eigenvalue of the leading `m x m` block of the symmetric positive semi-definite
/// `a` and its vector, by four steps of inverse iteration from `start` and the Rayleigh
/// quotient (which never falls below the true value and converges quadratically in the vector).
fn inverse_iteration(a: &Matrix6<f64>, m: usize, start: &Vector6<f64>) -> (f64, Vector6<f64>) {
    let mut shifted = *a;
    let trace: f64 = (0..m).map(|k| a[(k, k)]).sum();
    let shift = 1e-13 * trace.abs().max(1e-300);
    for k in 0..m {
        shifted[(k, k)] += shift;
    }
    let Some(factor) = Factor::new(&shifted, m, 0.0) else {
        return (0.0, *start);
    };
    let mut x = Vector6::from_fn(|i, _| if i < m { start[i] } else { 0.0 });
    if x.norm().is_nan() || x.norm() <= 0.5 {
        x = Vector6::from_fn(|i, _| if i < m { 1.0 / (m as f64).sqrt() } else { 0.0 });
    }
    for _ in 0..4 {
        x = factor.solve(&x);
        let n = x.norm();
        if !(n.is_finite() && n > 0.0) {
            return (0.0, *start);
        }
        x /= n;
    }
    // Outside the leading block a is zero and x too, so the whole product is the block's.
    (x.dot(&(a * x)), x)
}

#[cfg(test)]
mod rate_tests {
    use super::*;

    /// The directional derivative of `J_l^-1` against central differences, across the series
    /// switch at 0.1 rad and up to near pi.
    #[test]
    fn inv_left_jacobian_rate_is_the_derivative() {
        for (phi, d) in [
            (Vector3::new(1e-5, -2e-5, 3e-6), Vector3::new(0.3, 0.1, -0.7)),
            (Vector3::new(0.05, 0.06, -0.04), Vector3::new(-0.2, 0.5, 0.4)),
            (Vector3::new(0.07, -0.03, 0.0), Vector3::new(1.0, 0.0, 0.0)),
            (Vector3::new(0.4, -1.1, 0.6), Vector3::new(0.3, 0.2, -0.5)),
            (Vector3::new(2.0, 1.5, -1.0), Vector3::new(-0.1, 0.4, 0.2)),
        ] {
            let h = 1e-6;
            let fd = (inv_left_jacobian(&(phi + d * h)) - inv_left_jacobian(&(phi - d * h))) / (2.0 * h);
            let exact = inv_left_jacobian_rate(&phi, &d);
            let err = (fd - exact).amax();
            assert!(err < 1e-8 * (1.0 + exact.amax()), "phi {phi:?}: {err:e}\n{fd}\n{exact}");
        }
    }
}
