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
//! The m x m system is solved in a fixed 6 x 6 frame (unused rows padded with the identity), so
//! nothing is allocated per sample.

use nalgebra::{Cholesky, Matrix6, Matrix6xX, SMatrix, SymmetricEigen, Vector3, Vector6};

use crate::kinematics::{self, Data};
use crate::path::Target;
use crate::spatial::{inv_left_jacobian, rotation_log};
use crate::task::{Acceleration, Method, Task};
use crate::tree::Model;

/// Why a velocity could not be computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// `J W^-1 J^T` is singular and the method has no damping.
    Singular { sigma: f64 },
}

/// Which velocity evaluation [`Resolver::velocity`] makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Evaluation {
    /// At an output sample: the poses of every body (so that [`Resolver::acceleration`] and
    /// the torques can follow on them) and the smallest singular value for the report.
    Sample,
    /// A Runge-Kutta stage between samples: only the bodies from the root to the controlled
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
    /// Whether the last velocity evaluation placed every body.
    all_placed: bool,
    /// Full 6 x n frame Jacobian and its derivative.
    pub jac: Matrix6xX<f64>,
    pub jdot: Matrix6xX<f64>,
    z: Vec<f64>,
    zd: Vec<f64>,
    // From the last velocity evaluation:
    a: Matrix6<f64>,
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
            all_placed: false,
            jac: Matrix6xX::zeros(n),
            jdot: Matrix6xX::zeros(n),
            z: vec![0.0; n],
            zd: vec![0.0; n],
            a: Matrix6::zeros(),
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

    /// `left W^-1 right^T` over the selected rows, zero outside the leading m x m block.
    fn weighted_gram(&self, left: &Matrix6xX<f64>, right: &Matrix6xX<f64>) -> Matrix6<f64> {
        let mut g = Matrix6::zeros();
        let n = self.winv.len();
        for (a, &ra) in self.rows.iter().enumerate() {
            for (b, &rb) in self.rows.iter().enumerate() {
                let mut s = 0.0;
                for k in 0..n {
                    s += left[(ra, k)] * right[(rb, k)] * self.winv[k];
                }
                g[(a, b)] = s;
            }
        }
        g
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
        self.all_placed = want_sigma;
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
        // A = J W^-1 J^T, symmetric, in its leading m x m block (the rest stays zero).
        for a in 0..m {
            let ra = self.rows[a];
            for b in a..m {
                let rb = self.rows[b];
                let mut s = 0.0;
                for (k, w) in self.winv.iter().enumerate() {
                    s += self.jac[(ra, k)] * self.jac[(rb, k)] * w;
                }
                self.a[(a, b)] = s;
                self.a[(b, a)] = s;
            }
        }
        let damped = matches!(self.method, Method::Damped { .. });
        if want_sigma || damped {
            let (value, vector) = smallest_eigen(&self.a, m, damped, &self.eig_min_vec);
            self.sigma_min = value.max(0.0).sqrt();
            self.eig_min_vec = vector;
        } else {
            self.sigma_min = f64::NAN;
        }
        self.lambda2 = match self.method {
            Method::Damped { max, threshold } if self.sigma_min < threshold => {
                let r = self.sigma_min / threshold;
                max * max * (1.0 - r * r)
            }
            _ => 0.0,
        };
        let mut u = Vector6::zeros();
        for k in 0..m {
            self.a[(k, k)] += self.lambda2;
            let r = self.rows[k];
            let mut jz = 0.0;
            for j in 0..n {
                jz += self.jac[(r, j)] * self.z[j];
            }
            u[k] = xi[r] + self.feedback * e[r] - jz;
        }
        let Some(y) = solve_block(&self.a, &u, m, true) else {
            return Err(Failure::Singular { sigma: self.sigma_min });
        };
        self.y = y;
        for k in 0..n {
            let mut s = 0.0;
            for (a, &r) in self.rows.iter().enumerate() {
                s += self.jac[(r, k)] * self.y[a];
            }
            qd[k] = self.z[k] + self.winv[k] * s;
        }
        Ok(StepInfo {
            sigma_min: self.sigma_min,
            damping: self.lambda2,
            position_error: pe.sqrt(),
            orientation_error: oe.sqrt(),
        })
    }

    /// Joint accelerations for the velocities `qd` just returned by an [`Evaluation::Sample`]
    /// of [`Resolver::velocity`] at the same `(q, target)`; leaves in `data` the body
    /// velocities on its poses, so the torques can follow
    /// ([`crate::kane::inverse_dynamics_at_poses`]).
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
        assert!(self.all_placed, "acceleration() follows a velocity() sample evaluation");
        debug_assert_eq!(q.len(), n);
        kinematics::velocities_at_poses(model, data, qd);
        kinematics::frame_jacobian_dot(model, data, self.frame, &mut self.jdot);
        // Task velocity achieved, and the derivative of the task error.
        let mut jqd = Vector6::zeros();
        let mut jdqd = Vector6::zeros();
        for r in 0..6 {
            let (mut s, mut sd) = (0.0, 0.0);
            for k in 0..n {
                s += self.jac[(r, k)] * qd[k];
                sd += self.jdot[(r, k)] * qd[k];
            }
            jqd[r] = s;
            jdqd[r] = sd;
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
        match mode {
            Acceleration::Consistent => {
                let g = self.weighted_gram(&self.jdot, &self.jac);
                let mut a_dot = g + g.transpose();
                for k in m..6 {
                    a_dot[(k, k)] = 0.0;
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
                for (a, &r) in self.rows.iter().enumerate() {
                    let (mut jdz, mut jzd) = (0.0, 0.0);
                    for k in 0..n {
                        jdz += self.jdot[(r, k)] * self.z[k];
                        jzd += self.jac[(r, k)] * self.zd[k];
                    }
                    rhs[a] = xi_dot[r] + self.feedback * e_dot[r] - jdz - jzd - ay[a];
                }
                let y_dot = solve_block(&self.a, &rhs, m, false).expect("factorised in velocity()");
                for k in 0..n {
                    let mut s = 0.0;
                    for (a, &r) in self.rows.iter().enumerate() {
                        s += self.jdot[(r, k)] * self.y[a] + self.jac[(r, k)] * y_dot[a];
                    }
                    qdd[k] = self.zd[k] + self.winv[k] * s;
                }
            }
            Acceleration::Paper => {
                for (a, &r) in self.rows.iter().enumerate() {
                    let mut jzd = 0.0;
                    for k in 0..n {
                        jzd += self.jac[(r, k)] * self.zd[k];
                    }
                    rhs[a] = xi_dot[r] + self.feedback * e_dot[r] - jdqd[r] - jzd;
                }
                let w = solve_block(&self.a, &rhs, m, false).expect("factorised in velocity()");
                for k in 0..n {
                    let mut s = 0.0;
                    for (a, &r) in self.rows.iter().enumerate() {
                        s += self.jac[(r, k)] * w[a];
                    }
                    qdd[k] = self.zd[k] + self.winv[k] * s;
                }
            }
        }
    }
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
            // Closed form; the entries are squared lengths, far from overflow, so plain square
            // roots do what `hypot` would at a fraction of its cost.
            let (p, r, d) = (a0[(0, 0)], a0[(0, 1)], a0[(1, 1)]);
            let half = 0.5 * (p - d);
            let root = (half * half + r * r).sqrt();
            let value = 0.5 * (p + d) - root;
            // Eigenvector of the smaller eigenvalue, from the better-conditioned row.
            let (x, y) = if half >= 0.0 { (r, value - p) } else { (value - d, r) };
            let norm = (x * x + y * y).sqrt();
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

/// Solves `a x = b` on the leading `m x m` block of `a` by a fixed-size Cholesky factorisation
/// (monomorphised per m, so small task spaces cost what they should). With `check`, a pivot
/// below 1e-14 of the largest diagonal entry counts as singular.
fn solve_block(a: &Matrix6<f64>, b: &Vector6<f64>, m: usize, check: bool) -> Option<Vector6<f64>> {
    fn go<const M: usize>(a: &Matrix6<f64>, b: &Vector6<f64>, check: bool) -> Option<Vector6<f64>> {
        let block: SMatrix<f64, M, M> = a.fixed_view::<M, M>(0, 0).into_owned();
        let chol = Cholesky::new(block)?;
        if check {
            let scale = (0..M).fold(0.0f64, |s, k| s.max(block[(k, k)].abs())).max(1e-300);
            let l = chol.l_dirty();
            if (0..M).any(|k| l[(k, k)] * l[(k, k)] <= 1e-14 * scale) {
                return None;
            }
        }
        let x = chol.solve(&b.fixed_rows::<M>(0).into_owned());
        let mut out = Vector6::zeros();
        out.fixed_rows_mut::<M>(0).copy_from(&x);
        Some(out)
    }
    match m {
        1 => go::<1>(a, b, check),
        2 => go::<2>(a, b, check),
        3 => go::<3>(a, b, check),
        4 => go::<4>(a, b, check),
        5 => go::<5>(a, b, check),
        _ => go::<6>(a, b, check),
    }
}

/// The smallest eigenvalue of the leading `m x m` block of the symmetric positive semi-definite
/// `a` and its vector, by four steps of inverse iteration from `start` and the Rayleigh
/// quotient (which never falls below the true value and converges quadratically in the vector).
fn inverse_iteration(a: &Matrix6<f64>, m: usize, start: &Vector6<f64>) -> (f64, Vector6<f64>) {
    fn go<const M: usize>(a: &Matrix6<f64>, start: &Vector6<f64>) -> (f64, Vector6<f64>) {
        let block: SMatrix<f64, M, M> = a.fixed_view::<M, M>(0, 0).into_owned();
        let shift = 1e-13 * block.trace().abs().max(1e-300);
        let Some(chol) = Cholesky::new(block + SMatrix::<f64, M, M>::identity() * shift) else {
            return (0.0, *start);
        };
        let mut x: SMatrix<f64, M, 1> = start.fixed_rows::<M>(0).into_owned();
        if x.norm().is_nan() || x.norm() <= 0.5 {
            x = SMatrix::<f64, M, 1>::repeat(1.0 / (M as f64).sqrt());
        }
        for _ in 0..4 {
            x = chol.solve(&x);
            let n = x.norm();
            if !(n.is_finite() && n > 0.0) {
                return (0.0, *start);
            }
            x /= n;
        }
        let value = (x.transpose() * block * x)[(0, 0)];
        let mut out = Vector6::zeros();
        out.fixed_rows_mut::<M>(0).copy_from(&x);
        (value, out)
    }
    match m {
        1 => go::<1>(a, start),
        2 => go::<2>(a, start),
        3 => go::<3>(a, start),
        4 => go::<4>(a, start),
        5 => go::<5>(a, start),
        _ => go::<6>(a, start),
    }
}
