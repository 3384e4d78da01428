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
//! The m x m system is held in a fixed 6 x 6 frame and solved by a Cholesky factorisation of its
//! size ([`crate::task_cholesky`]), so nothing is allocated per sample.

use nalgebra::{Matrix6, Matrix6xX, SymmetricEigen, Vector3, Vector6};

use crate::task_cholesky::Factor;

use crate::kinematics::{self, Data};
use crate::model::Model;
use crate::path::Target;
use crate::spatial::{inv_left_jacobian, rotation_log};
use crate::task::{Acceleration, Method, Task};

/// Why a velocity could not be computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// `J W^-1 J^T` is singular and the method has no damping.
    Singular { sigma: f64 },
}

/// Which velocity evaluation [`Resolver::velocity`] makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluation {
    /// At an output sample: the poses of every body (so that the torques can follow on them,
    /// [`crate::kane::inverse_dynamics_at_poses`]) and the smallest singular value for the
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
}

/// Per-sample scratch of the resolver, allocated once.
#[derive(Debug, Clone)]
pub struct Resolver {
    rows: Vec<usize>,
    method: Method,
    winv: Vec<f64>,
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
    /// Full 6 x n frame Jacobian and its derivative.
    pub jac: Matrix6xX<f64>,
    pub jdot: Matrix6xX<f64>,
    /// Column k of J and of J-dot over the selected rows (row a of the task in entry a, zero
    /// past the m rows): the m x m products become sums of small outer products.
    sel: Vec<Vector6<f64>>,
    sel_dot: Vec<Vector6<f64>>,
    z: Vec<f64>,
    zd: Vec<f64>,
    // From the last velocity evaluation:
    a: Matrix6<f64>,
    /// Cholesky factor of `a` (damping included), for the acceleration to reuse.
    factor: Factor,
    y: Vector6<f64>,
    e_rot: Vector3<f64>,
    lambda2: f64,
    eig_min_vec: Vector6<f64>,
    sigma_min: f64,
}

impl Resolver {
    /// Scratch for `task`.
    pub fn new(task: &Task) -> Resolver {
        let model = &task.model;
        let n = model.nv();
        let mid = model
            .dofs
            .iter()
            .map(|d| {
                if d.has_position_limits() {
                    0.5 * (d.lower + d.upper)
                } else {
                    f64::NAN
                }
            })
            .collect();
        Resolver {
            rows: task.rows.clone(),
            method: task.method.clone(),
            winv: task.weights.iter().map(|w| 1.0 / w).collect(),
            posture_gain: task.posture_gain,
            limit_gain: task.limit_gain,
            feedback: task.feedback,
            q0: task.q0.clone(),
            mid,
            frame: task.frame,
            chain: kinematics::chain_to(model, task.frame),
            rotation_rows: task.rows.iter().any(|&r| r >= 3),
            ready: false,
            jac: Matrix6xX::zeros(n),
            jdot: Matrix6xX::zeros(n),
            sel: vec![Vector6::zeros(); n],
            sel_dot: vec![Vector6::zeros(); n],
            z: vec![0.0; n],
            zd: vec![0.0; n],
            a: Matrix6::zeros(),
            factor: Factor::identity(task.rows.len()),
            y: Vector6::zeros(),
            e_rot: Vector3::zeros(),
            lambda2: 0.0,
            eig_min_vec: Vector6::zeros(),
            sigma_min: f64::NAN,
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
        kinematics::frame_jacobian(model, data, self.frame, &mut self.jac);
        // The orientation error only matters when a rotation row is controlled.
        let e_pos = if self.rotation_rows {
            let pose = kinematics::frame_pose(model, data, self.frame);
            self.e_rot = rotation_log(&(target.rot * pose.rot.transpose()));
            target.pos - pose.pos
        } else {
            self.e_rot = Vector3::zeros();
            target.pos - kinematics::frame_position(model, data, self.frame)
        };
        let xi = Vector6::new(
            target.vel.x,
            target.vel.y,
            target.vel.z,
            target.omega.x,
            target.omega.y,
            target.omega.z,
        );
        let e = Vector6::new(e_pos.x, e_pos.y, e_pos.z, self.e_rot.x, self.e_rot.y, self.e_rot.z);
        let m = self.m();
        let (mut pe, mut oe) = (0.0, 0.0);
        for &r in &self.rows {
            if r < 3 {
                pe += e[r] * e[r];
            } else {
                oe += e[r] * e[r];
            }
        }
        // Null-space goal z(q).
        for k in 0..n {
            let mut z = -self.posture_gain * (q[k] - self.q0[k]);
            if self.mid[k].is_finite() {
                z -= self.limit_gain * (q[k] - self.mid[k]);
            }
            self.z[k] = z;
        }
        // A = J W^-1 J^T over the selected rows, as a sum over the joints of w_k c_k c_k^T (c_k
        // column k over the rows; zero outside the leading m x m block), and J z alike.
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
        let damped = matches!(self.method, Method::Damped { .. });
        // The damping needs the exact smallest singular value only below its threshold. Beyond
        // two rows a Cholesky factorisation of A - threshold^2 I first tells whether it is above
        // (A - threshold^2 I positive definite); then the damping is zero, and the value is
        // estimated only for a sample's report (inverse iteration: never below the true value,
        // so never below the threshold either).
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
        let mut u = Vector6::zeros();
        for (k, &r) in self.rows.iter().enumerate() {
            self.a[(k, k)] += self.lambda2;
            u[k] = xi[r] + self.feedback * e[r] - jz[k];
        }
        if !self.factor.refactor(&self.a, m, 1e-14) {
            return Err(Failure::Singular { sigma: self.sigma_min });
        }
        let y = self.factor.solve(&u);
        self.y = y;
        self.ready = true;
        for k in 0..n {
            qd[k] = self.z[k] + self.winv[k] * self.sel[k].dot(&y);
        }
        Ok(StepInfo {
            sigma_min: self.sigma_min,
            damping: self.lambda2,
            position_error: pe.sqrt(),
            orientation_error: oe.sqrt(),
        })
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
        let m = self.m();
        assert!(self.ready, "acceleration() follows a successful velocity()");
        debug_assert_eq!(q.len(), n);
        kinematics::velocities_of_chain(model, data, qd, &self.chain);
        kinematics::frame_jacobian_dot(model, data, self.frame, &mut self.jdot);
        // Task velocity achieved, and the derivative of the task error.
        let mut jqd = Vector6::zeros();
        let mut jdqd = Vector6::zeros();
        for k in 0..n {
            jqd += self.jac.fixed_view::<6, 1>(0, k) * qd[k];
            jdqd += self.jdot.fixed_view::<6, 1>(0, k) * qd[k];
        }
        let e_pos_dot = target.vel - Vector3::new(jqd[0], jqd[1], jqd[2]);
        let e_rot_dot = if self.rotation_rows {
            let omega = Vector3::new(jqd[3], jqd[4], jqd[5]);
            let rel = target.rot * kinematics::frame_pose(model, data, self.frame).rot.transpose();
            inv_left_jacobian(&self.e_rot) * (target.omega - rel * omega)
        } else {
            Vector3::zeros()
        };
        let e_dot = Vector6::new(
            e_pos_dot.x,
            e_pos_dot.y,
            e_pos_dot.z,
            e_rot_dot.x,
            e_rot_dot.y,
            e_rot_dot.z,
        );
        let xi_dot = Vector6::new(
            target.acc.x,
            target.acc.y,
            target.acc.z,
            target.alpha.x,
            target.alpha.y,
            target.alpha.z,
        );
        // z' along the motion.
        for k in 0..n {
            let mut zd = -self.posture_gain * qd[k];
            if self.mid[k].is_finite() {
                zd -= self.limit_gain * qd[k];
            }
            self.zd[k] = zd;
        }
        let mut rhs = Vector6::zeros();
        // J z' and (consistent mode) J' over the rows, J' W^-1 J^T and J' z.
        let mut jzd = Vector6::zeros();
        for k in 0..n {
            jzd += self.sel[k] * self.zd[k];
        }
        match mode {
            Acceleration::Consistent => {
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
                for (a, &r) in self.rows.iter().enumerate() {
                    rhs[a] = xi_dot[r] + self.feedback * e_dot[r] - jdz[a] - jzd[a] - ay[a];
                }
                let y_dot = self.factor.solve(&rhs);
                for k in 0..n {
                    let s = self.sel_dot[k].dot(&self.y) + self.sel[k].dot(&y_dot);
                    qdd[k] = self.zd[k] + self.winv[k] * s;
                }
            }
            Acceleration::Paper => {
                for (a, &r) in self.rows.iter().enumerate() {
                    rhs[a] = xi_dot[r] + self.feedback * e_dot[r] - jdqd[r] - jzd[a];
                }
                let w = self.factor.solve(&rhs);
                for k in 0..n {
                    qdd[k] = self.zd[k] + self.winv[k] * self.sel[k].dot(&w);
                }
            }
        }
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
