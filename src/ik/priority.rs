//! Redundancy resolution for several end-effectors: their rows stacked into one system, or
//! ordered by strict priority, with the exact time derivative of the joint velocities.
//!
//! In scaled joint coordinates `s = W^(1/2) qd` (W the positive diagonal weight, identity unless
//! `weighted`), with each end-effector's rows scaled by the square root of its `weight`, the
//! scaled task rows `Jt_i` (`J_i W^(-1/2)`), commanded velocities `v_i = xi_i + K e_i`, and the
//! null-space goal `z` (posture and joint-limit pulls) as the starting point:
//!
//! ```text
//! x_0 = W^(1/2) z,   P_0 = I
//! for each level i:   B_i = J_i P_(i-1),   A_i = B_i B_i^T + lambda_i^2 I
//!                     y_i = A_i^-1 (v_i - J_i x_(i-1)),   x_i = x_(i-1) + B_i^T y_i
//!                     P_i = P_(i-1) - B_i^T A_i^-1 B_i
//! qd = W^(-1/2) x_N
//! ```
//!
//! `stacked` is one level holding every row: exactly `qd = z + W^-1 J^T (J W^-1 J^T)^-1
//! (v - J z)`, Eq. 15 of the paper over the stacked Jacobian. `ordered` is one level per
//! end-effector in list order (Siciliano and Slotine, "A general framework for managing
//! multiple tasks in highly redundant robotic systems", ICAR 1991): `P_1` is the exact
//! projector on the null space of the first task, so nothing below moves it, and each later
//! task does the best it can in what the ones above leave. The first level takes the damping of
//! the method (`damped`), the later ones a fixed `LOWER_DAMPING^2`, which keeps them finite
//! where they conflict with the tasks above (a rank-deficient `B_i`); a task that does not
//! conflict then keeps a velocity residual of relative size `LOWER_DAMPING^2 / sigma^2` that
//! the feedback corrects.
//!
//! Differentiating the recursion along the motion gives the consistent acceleration:
//!
//! ```text
//! B_i' = J_i' P + J_i P',   A_i' = B_i' B_i^T + B_i B_i'^T (+ (lambda^2)' I)
//! y_i' = A_i^-1 (v_i' - J_i' x - J_i x' - A_i' y_i),   x_i' = x' + B_i'^T y_i + B_i^T y_i'
//! C_i = A_i^-1 B_i,   C_i' = A_i^-1 (B_i' - A_i' C_i),   P_i' = P' - B_i'^T C_i - B_i^T C_i'
//! ```
//!
//! With `limits: keep` (`stacked` only) the resolver keeps the joints within their limits as
//! the one-end-effector resolver does ([`crate::ik::joint_limits`], [`crate::ik::redundancy`]): the
//! inverse weight `W^-1 = F(q) W0^-1` goes to 0 on a limit, where its square root has no
//! derivative, so the level is solved unscaled (`W^(1/2) = I` above) with
//! `B^T = W^-1 J^T`, `A = J B^T`, `qd = z + B^T y` and the goal `z = F z0 + p(q)`; the rates
//! gain `B^T' = W^-1 J'^T + W^-1' J^T`, `A' = J' B^T + J B^T'` and
//! `z' = F' qd z0 + F z0' + p'(q) qd`.
//!
//! Every matrix is allocated once, in [`MultiResolver::new`]; the per-sample evaluations only
//! write into them.

use nalgebra::{DMatrix, DVector};

use crate::algorithm::kinematics::{self, Data};
use crate::ik::effector::Effector;
use crate::ik::effector_rows::EffectorRows;
use crate::ik::free_base::FreeBase;
use crate::ik::joint_limits::{LimitMode, Shaper};
use crate::ik::redundancy::{Evaluation, Failure, StepInfo};
use crate::ik::settings::{Acceleration, Method, RedundancySettings, Tasks};
use crate::linalg::dense_cholesky::DenseCholesky;
use crate::multibody::model::Model;

/// The damping of the levels below the first under `ordered` (same units as the singular
/// values of the task rows: m/rad for position rows, 1 for rotational ones).
pub const LOWER_DAMPING: f64 = 1e-3;

/// Under `limits: keep` and `damped`, the most inverse-iteration steps past the usual 12 that the
/// smallest eigenvector of the first level may take to converge.
const KEEP_DAMPED_STEPS: usize = 2000;

/// Pivot tolerance of the factorisations, relative to the largest diagonal entry.
const PIVOT: f64 = 1e-14;

/// One priority level: some end-effectors' rows and the scratch of their solve.
#[derive(Debug, Clone)]
struct Level {
    /// Indices of its end-effectors.
    members: Vec<usize>,
    /// Scaled rows, transposed (n x m), and their derivative.
    jt: DMatrix<f64>,
    jt_dot: DMatrix<f64>,
    /// `B^T = P J^T` (n x m) and its derivative.
    bt: DMatrix<f64>,
    bt_dot: DMatrix<f64>,
    /// `A` (m x m; undamped until the damping is added) and its derivative.
    a: DMatrix<f64>,
    a_dot: DMatrix<f64>,
    factor: DenseCholesky,
    /// `B` and `B'` (m x n), for the products `B^T C` as `gemm_tr`.
    b: DMatrix<f64>,
    b_dot: DMatrix<f64>,
    /// `C = A^-1 B` (m x n) and its derivative.
    c: DMatrix<f64>,
    c_dot: DMatrix<f64>,
    v: DVector<f64>,
    v_dot: DVector<f64>,
    y: DVector<f64>,
    y_dot: DVector<f64>,
    /// The damping `lambda^2` used, and for the first level the smallest eigenvalue's vector.
    lambda2: f64,
    eig: DVector<f64>,
}

/// `limits: keep`: the level's `B^T = W^-1 J^T` and `A = J B^T` (symmetric) from its unscaled
/// rows, `winv` the shaped inverse weights.
fn weighted_rows(level: &mut Level, winv: &[f64]) {
    let (n, m) = level.jt.shape();
    for a in 0..m {
        for k in 0..n {
            level.bt[(k, a)] = winv[k] * level.jt[(k, a)];
        }
    }
    level.a.gemm_tr(1.0, &level.jt, &level.bt, 0.0);
    symmetrise(&mut level.a);
}

/// `limits: keep`: the rates `B^T' = W^-1 J'^T + W^-1' J^T` and `A' = J' B^T + J B^T'`
/// (symmetric), `winv_dot` the inverse weights' rate.
fn weighted_rates(level: &mut Level, winv: &[f64], winv_dot: &[f64]) {
    let (n, m) = level.jt.shape();
    for a in 0..m {
        for k in 0..n {
            level.bt_dot[(k, a)] = winv[k] * level.jt_dot[(k, a)] + winv_dot[k] * level.jt[(k, a)];
        }
    }
    level.a_dot.gemm_tr(1.0, &level.jt_dot, &level.bt, 0.0);
    level.a_dot.gemm_tr(1.0, &level.jt, &level.bt_dot, 1.0);
    symmetrise(&mut level.a_dot);
}

/// Replaces the square `a` by its symmetric part, so that rounding leaves no asymmetry.
fn symmetrise(a: &mut DMatrix<f64>) {
    let m = a.nrows();
    for r in 0..m {
        for c in 0..r {
            let s = 0.5 * (a[(r, c)] + a[(c, r)]);
            a[(r, c)] = s;
            a[(c, r)] = s;
        }
    }
}

impl Level {
    fn new(members: Vec<usize>, m: usize, n: usize) -> Level {
        Level {
            members,
            jt: DMatrix::zeros(n, m),
            jt_dot: DMatrix::zeros(n, m),
            bt: DMatrix::zeros(n, m),
            bt_dot: DMatrix::zeros(n, m),
            a: DMatrix::zeros(m, m),
            a_dot: DMatrix::zeros(m, m),
            factor: DenseCholesky::new(m),
            b: DMatrix::zeros(m, n),
            b_dot: DMatrix::zeros(m, n),
            c: DMatrix::zeros(m, n),
            c_dot: DMatrix::zeros(m, n),
            v: DVector::zeros(m),
            v_dot: DVector::zeros(m),
            y: DVector::zeros(m),
            y_dot: DVector::zeros(m),
            lambda2: 0.0,
            eig: DVector::from_element(m, 1.0 / (m as f64).sqrt()),
        }
    }
}

/// Per-sample scratch of the several-end-effector resolver, allocated once.
#[derive(Debug, Clone)]
pub struct MultiResolver {
    method: Method,
    tasks: Tasks,
    /// `W^(-1/2)` per joint (1 under `limits: keep`, whose weights are in `winv`).
    d: Vec<f64>,
    /// `limits: keep`: the limit factors and pushes and their rates, and the shaped inverse
    /// weights `W^-1 = F W0^-1`.
    keep: bool,
    limits: Shaper,
    winv: Vec<f64>,
    posture_gain: f64,
    limit_gain: f64,
    feedback: f64,
    q0: Vec<f64>,
    mid: Vec<f64>,
    /// The bodies from the root to any end-effector, parents first.
    chain: Vec<usize>,
    pub rows: Vec<EffectorRows>,
    levels: Vec<Level>,
    /// Scaled goal and its rate; running `x`, `x'`, `P`, `P'`.
    z: DVector<f64>,
    zd: DVector<f64>,
    x: DVector<f64>,
    xd: DVector<f64>,
    p: DMatrix<f64>,
    pd: DMatrix<f64>,
    /// Scratch for the smallest singular value (inverse iteration) and the damping's test.
    sigma_factor: DenseCholesky,
    shifted: DMatrix<f64>,
    iter: DVector<f64>,
    sigma_min: f64,
    ready: bool,
    /// With a free base, the generalised Jacobian's map ([`crate::ik::free_base`]).
    free: Option<FreeBase>,
}

impl MultiResolver {
    /// The resolver with a free base's coordinates as ordinary unknowns, without the momentum
    /// map ([`crate::ik::free_base`]): contacts hold the body, and momentum is not conserved.
    pub fn without_momentum_map(mut self) -> MultiResolver {
        self.free = None;
        self
    }

    /// Scratch for any number of end-effectors on `model`, resolved by `settings`, with `q0`
    /// the posture the null-space goal pulls towards.
    pub fn new(model: &Model, effectors: &[Effector], settings: &RedundancySettings, q0: &[f64]) -> MultiResolver {
        let n = model.nv();
        let rows: Vec<EffectorRows> = effectors.iter().map(|e| EffectorRows::new(e, n)).collect();
        let groups: Vec<Vec<usize>> = match settings.tasks {
            Tasks::Stacked => vec![(0..rows.len()).collect()],
            Tasks::Ordered => (0..rows.len()).map(|k| vec![k]).collect(),
        };
        let levels: Vec<Level> = groups
            .into_iter()
            .map(|g| {
                let m = g.iter().map(|&k| effectors[k].rows.len()).sum();
                Level::new(g, m, n)
            })
            .collect();
        let m0 = levels[0].a.nrows();
        let mut chain: Vec<usize> = effectors
            .iter()
            .flat_map(|e| kinematics::chain_to(model, e.frame))
            .collect();
        chain.sort_unstable();
        chain.dedup();
        let mid = crate::ik::redundancy::mid_range(model);
        let keep = settings.limits == LimitMode::Keep;
        assert!(
            !keep || levels.len() == 1,
            "limits: keep is refused under tasks: ordered when the task is read"
        );
        let winv0: Vec<f64> = settings.weights.iter().map(|w| 1.0 / w).collect();
        MultiResolver {
            method: settings.method.clone(),
            tasks: settings.tasks,
            d: if keep {
                vec![1.0; n]
            } else {
                settings.weights.iter().map(|w| 1.0 / w.sqrt()).collect()
            },
            keep,
            winv: winv0.clone(),
            limits: Shaper::new(model, winv0),
            posture_gain: settings.posture_gain,
            limit_gain: settings.limit_gain,
            feedback: settings.feedback,
            q0: q0.to_vec(),
            mid,
            chain,
            rows,
            levels,
            z: DVector::zeros(n),
            zd: DVector::zeros(n),
            x: DVector::zeros(n),
            xd: DVector::zeros(n),
            p: DMatrix::zeros(n, n),
            pd: DMatrix::zeros(n, n),
            sigma_factor: DenseCholesky::new(m0),
            shifted: DMatrix::zeros(m0, m0),
            iter: DVector::zeros(m0),
            sigma_min: f64::NAN,
            ready: false,
            free: FreeBase::new(model),
        }
    }

    /// Joint velocities `qd` at `(q, t)`; leaves in `data` the poses at `q` (of every body for
    /// [`Evaluation::Sample`], of the end-effectors' chains for [`Evaluation::Stage`]). The
    /// errors of [`StepInfo`] are those the `max_path_error` stop applies to: the worst over
    /// every end-effector under `stacked`, the first one's under `ordered`
    /// ([`MultiResolver::errors`] gives each).
    pub fn velocity(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        t: f64,
        evaluation: Evaluation,
        qd: &mut [f64],
    ) -> Result<StepInfo, Failure> {
        let n = model.nv();
        if evaluation == Evaluation::Sample {
            kinematics::positions(model, data, q);
        } else {
            kinematics::positions_of_chain(model, data, q, &self.chain);
        }
        self.ready = false;
        if let Some(fb) = &mut self.free {
            fb.place(model, data, q);
        }
        for r in &mut self.rows {
            r.evaluate(model, data, t, self.free.as_ref());
        }
        self.null_space_goal(q);
        self.x.copy_from(&self.z);
        let last = self.levels.len() - 1;
        for i in 0..self.levels.len() {
            self.fill_rows(i);
            let level = &mut self.levels[i];
            if self.keep {
                weighted_rows(level, &self.winv);
            } else if i == 0 {
                level.bt.copy_from(&level.jt);
                level.a.gemm_tr(1.0, &level.bt, &level.bt, 0.0);
            } else {
                // P is symmetric: P J^T as P^T J^T.
                level.bt.gemm_tr(1.0, &self.p, &level.jt, 0.0);
                level.a.gemm_tr(1.0, &level.bt, &level.bt, 0.0);
            }
            if i == 0 {
                self.first_damping(evaluation == Evaluation::Sample);
            } else {
                self.levels[i].lambda2 = LOWER_DAMPING * LOWER_DAMPING;
            }
            let level = &mut self.levels[i];
            for k in 0..level.a.nrows() {
                level.a[(k, k)] += level.lambda2;
            }
            if !level.factor.factor(&level.a, PIVOT) {
                return Err(self.singular(q));
            }
            // y = A^-1 (v - J x), x += B^T y.
            level.y.copy_from(&level.v);
            level.y.gemv_tr(-1.0, &level.jt, &self.x, 1.0);
            level.factor.solve(level.y.as_mut_slice());
            self.x.gemv(1.0, &level.bt, &level.y, 1.0);
            if i < last {
                level.b.tr_copy_from(&level.bt);
                level.c.copy_from(&level.b);
                level.factor.solve_columns(&mut level.c);
                if i == 0 {
                    self.p.fill_with_identity();
                }
                self.p.gemm_tr(-1.0, &level.b, &level.c, 1.0);
            }
        }
        for k in 0..n {
            qd[k] = self.d[k] * self.x[k];
        }
        if let Some(fb) = &self.free {
            fb.base_rates(qd);
        }
        self.ready = true;
        Ok(self.info())
    }

    /// The failure of a singular first level at `q`: under `limits: keep`, when the weights
    /// without the limit factors would have solved it, the limit of the most held joint;
    /// otherwise a singular posture.
    fn singular(&mut self, q: &[f64]) -> Failure {
        if let Some((joint, _)) = self.most_held() {
            if self.regular_without_limits() {
                return Failure::JointLimit {
                    joint,
                    value: q[joint],
                    sigma: self.sigma_min,
                };
            }
        }
        Failure::Singular { sigma: self.sigma_min }
    }

    /// Whether `J W0^-1 J^T` (the weights without the limit factors, damping included) has a
    /// Cholesky factorisation: a singular `J W^-1 J^T` is then the limits' doing.
    fn regular_without_limits(&mut self) -> bool {
        let level = &self.levels[0];
        let (n, m) = level.jt.shape();
        for i in 0..m {
            for j in 0..=i {
                let mut s = 0.0;
                for k in 0..n {
                    s += level.jt[(k, i)] * self.limits.winv0[k] * level.jt[(k, j)];
                }
                self.shifted[(i, j)] = s;
                self.shifted[(j, i)] = s;
            }
            self.shifted[(i, i)] += level.lambda2;
        }
        self.sigma_factor.factor(&self.shifted, PIVOT)
    }

    /// `limits: keep`: among the joints that move a task row (a non-zero row of the stacked
    /// `J^T`), the one whose limit factor was the smallest below 1 at the last velocity
    /// evaluation, with that factor; `None` when they were all clear of their zones, or without
    /// `limits: keep`.
    pub fn most_held(&self) -> Option<(usize, f64)> {
        if !self.keep {
            return None;
        }
        let jt = &self.levels[0].jt;
        self.limits.most_held(|k| jt.row(k).iter().any(|&x| x != 0.0))
    }

    /// The scaled null-space goal `W^(1/2) z` at `q`: posture and joint-limit pulls (under
    /// `limits: keep`, after the limit factors and inverse weights are shaped at `q`, scaled by
    /// the factors and with the inward pushes added).
    fn null_space_goal(&mut self, q: &[f64]) {
        if self.keep {
            self.limits.shape(q, &mut self.winv);
        }
        for k in 0..q.len() {
            let mut v = -self.posture_gain * (q[k] - self.q0[k]);
            if self.mid[k].is_finite() {
                v -= self.limit_gain * (q[k] - self.mid[k]);
            }
            if self.keep {
                v = self.limits.goal(k, v);
            }
            self.z[k] = v / self.d[k];
        }
    }

    /// Each end-effector's errors at the last evaluation: position (m), orientation (rad).
    pub fn errors(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.rows.iter().map(EffectorRows::errors)
    }

    fn info(&self) -> StepInfo {
        let checked = match self.tasks {
            Tasks::Stacked => self.rows.len(),
            Tasks::Ordered => 1,
        };
        let (mut pe, mut oe) = (0.0f64, 0.0f64);
        for (p, o) in self.errors().take(checked) {
            pe = pe.max(p);
            oe = oe.max(o);
        }
        StepInfo {
            sigma_min: self.sigma_min,
            damping: self.levels[0].lambda2,
            position_error: pe,
            orientation_error: oe,
            rotation_angle: self.rows.iter().map(EffectorRows::rotation_angle).fold(0.0, f64::max),
        }
    }

    /// The scaled rows of level `i` (transposed) and their commanded velocity, from the
    /// end-effectors' blocks; `dot` for their derivatives.
    fn fill_rows(&mut self, i: usize) {
        let level = &mut self.levels[i];
        let mut a = 0;
        for &e in &level.members {
            let r = &self.rows[e];
            let w = r.effector.weight.sqrt();
            for &row in &r.effector.rows {
                for (k, d) in self.d.iter().enumerate() {
                    level.jt[(k, a)] = w * d * r.jac[(row, k)];
                }
                level.v[a] = w * (r.xi[row] + self.feedback * r.e[row]);
                a += 1;
            }
        }
    }

    fn fill_rates(&mut self, i: usize) {
        let level = &mut self.levels[i];
        let mut a = 0;
        for &e in &level.members {
            let r = &self.rows[e];
            let w = r.effector.weight.sqrt();
            for &row in &r.effector.rows {
                for (k, d) in self.d.iter().enumerate() {
                    level.jt_dot[(k, a)] = w * d * r.jdot[(row, k)];
                }
                level.v_dot[a] = w * (r.xi_dot[row] + self.feedback * r.e_dot[row]);
                a += 1;
            }
        }
    }

    /// The first level's smallest singular value (when asked or when the damping needs it)
    /// and its damping `lambda^2`, from the undamped `A` in the level.
    fn first_damping(&mut self, want_sigma: bool) {
        let level = &self.levels[0];
        let m = level.a.nrows();
        let clear = match self.method {
            Method::Damped { threshold, .. } => {
                self.shifted.copy_from(&level.a);
                for k in 0..m {
                    self.shifted[(k, k)] -= threshold * threshold;
                }
                self.sigma_factor.factor(&self.shifted, 0.0)
            }
            _ => false,
        };
        let damped = matches!(self.method, Method::Damped { .. });
        if want_sigma || (damped && !clear) {
            self.sigma_min = self.smallest_eigenvalue().max(0.0).sqrt();
        } else {
            self.sigma_min = if clear { f64::INFINITY } else { f64::NAN };
        }
        self.levels[0].lambda2 = match self.method {
            Method::Damped { max, threshold } if self.sigma_min < threshold => {
                let r = self.sigma_min / threshold;
                max * max * (1.0 - r * r)
            }
            _ => 0.0,
        };
    }

    /// The smallest eigenvalue of the first level's undamped `A` and its vector (kept in the
    /// level), by inverse iteration warm-started from the previous vector and the Rayleigh
    /// quotient.
    fn smallest_eigenvalue(&mut self) -> f64 {
        let level = &mut self.levels[0];
        let m = level.a.nrows();
        self.shifted.copy_from(&level.a);
        let trace: f64 = (0..m).map(|k| level.a[(k, k)]).sum();
        let shift = 1e-13 * trace.abs().max(1e-300);
        for k in 0..m {
            self.shifted[(k, k)] += shift;
        }
        if !self.sigma_factor.factor(&self.shifted, 0.0) {
            return 0.0;
        }
        if level.eig.norm().is_nan() || level.eig.norm() <= 0.5 {
            level.eig.fill(1.0 / (m as f64).sqrt());
        }
        // Under `limits: keep` with `damped` the damping's rate needs the vector itself, and the
        // limit factors can bring two eigenvalues close: iterate on until its residual is small.
        let extra = match self.method {
            Method::Damped { .. } if self.keep => KEEP_DAMPED_STEPS,
            _ => 0,
        };
        for step in 0..12 + extra {
            if step >= 12 {
                self.iter.gemv(1.0, &level.a, &level.eig, 0.0);
                let value = level.eig.dot(&self.iter);
                self.iter.axpy(-value, &level.eig, 1.0);
                if self.iter.norm() <= 1e-13 * trace.abs() {
                    break;
                }
            }
            self.sigma_factor.solve(level.eig.as_mut_slice());
            let norm = level.eig.norm();
            if !(norm.is_finite() && norm > 0.0) {
                level.eig.fill(1.0 / (m as f64).sqrt());
                return 0.0;
            }
            level.eig /= norm;
        }
        self.iter.gemv(1.0, &level.a, &level.eig, 0.0);
        level.eig.dot(&self.iter)
    }

    /// Joint accelerations for the velocities `qd` just returned by
    /// [`MultiResolver::velocity`] at the same `(q, t)`: the exact time derivative of `qd`
    /// along the motion (module documentation), or under `stacked` the paper's Eq. 16 over the
    /// stacked rows.
    pub fn acceleration(&mut self, model: &Model, data: &mut Data, qd: &[f64], mode: Acceleration, qdd: &mut [f64]) {
        assert!(self.ready, "acceleration() follows a successful velocity()");
        let n = model.nv();
        kinematics::velocities_of_chain(model, data, qd, &self.chain);
        if let Some(fb) = &mut self.free {
            fb.rate(model, data, qd);
        }
        for r in &mut self.rows {
            r.rate(model, data, qd, self.free.as_mut());
        }
        for k in 0..n {
            let mut zd = -self.posture_gain * qd[k];
            if self.mid[k].is_finite() {
                zd -= self.limit_gain * qd[k];
            }
            if self.keep {
                zd = self.limits.goal_rate(k, zd, qd[k]);
            }
            self.zd[k] = zd / self.d[k];
        }
        if mode == Acceleration::Paper && self.levels.len() == 1 {
            self.paper(qd, qdd);
        } else {
            self.exact(qdd);
        }
        if let Some(fb) = &self.free {
            fb.base_accelerations(qd, qdd);
        }
    }

    /// The exact time derivative of the joint velocities (after the rows' rates).
    fn exact(&mut self, qdd: &mut [f64]) {
        let n = qdd.len();
        self.x.copy_from(&self.z);
        self.xd.copy_from(&self.zd);
        let last = self.levels.len() - 1;
        for i in 0..self.levels.len() {
            self.fill_rates(i);
            self.level_rate(i, i < last);
        }
        for k in 0..n {
            qdd[k] = self.d[k] * self.xd[k];
        }
    }

    /// One level of the derivative recursion, updating `x`, `x'` and (when a level follows)
    /// `P`, `P'`.
    fn level_rate(&mut self, i: usize, more: bool) {
        let level = &mut self.levels[i];
        let m = level.a.nrows();
        if self.keep {
            weighted_rates(level, &self.winv, &self.limits.winv_dot);
        } else {
            if i == 0 {
                level.bt_dot.copy_from(&level.jt_dot);
            } else {
                // P and P' are symmetric.
                level.bt_dot.gemm_tr(1.0, &self.pd, &level.jt, 0.0);
                level.bt_dot.gemm_tr(1.0, &self.p, &level.jt_dot, 1.0);
            }
            // A' = G + G^T with G = B' B^T.
            level.a_dot.gemm_tr(1.0, &level.bt_dot, &level.bt, 0.0);
            for r in 0..m {
                for c in 0..r {
                    let s = level.a_dot[(r, c)] + level.a_dot[(c, r)];
                    level.a_dot[(r, c)] = s;
                    level.a_dot[(c, r)] = s;
                }
                level.a_dot[(r, r)] *= 2.0;
            }
        }
        if let (0, Method::Damped { max, threshold }) = (i, &self.method) {
            if self.sigma_min < *threshold {
                // sigma^2 is the smallest eigenvalue of the undamped A: its rate is e^T A' e.
                self.iter.gemv(1.0, &level.a_dot, &level.eig, 0.0);
                let l2_dot = -max * max * level.eig.dot(&self.iter) / (threshold * threshold);
                for k in 0..m {
                    level.a_dot[(k, k)] += l2_dot;
                }
            }
        }
        // y' = A^-1 (v' - J' x - J x' - A' y).
        level.y_dot.copy_from(&level.v_dot);
        level.y_dot.gemv_tr(-1.0, &level.jt_dot, &self.x, 1.0);
        level.y_dot.gemv_tr(-1.0, &level.jt, &self.xd, 1.0);
        level.y_dot.gemv(-1.0, &level.a_dot, &level.y, 1.0);
        level.factor.solve(level.y_dot.as_mut_slice());
        self.xd.gemv(1.0, &level.bt_dot, &level.y, 1.0);
        self.xd.gemv(1.0, &level.bt, &level.y_dot, 1.0);
        self.x.gemv(1.0, &level.bt, &level.y, 1.0);
        if more {
            // C' = A^-1 (B' - A' C), P' -= B'^T C + B^T C', P -= B^T C.
            // (Products as gemm_tr, on the transposes kept: A' is symmetric.)
            level.b_dot.tr_copy_from(&level.bt_dot);
            level.c_dot.copy_from(&level.b_dot);
            level.c_dot.gemm_tr(-1.0, &level.a_dot, &level.c, 1.0);
            level.factor.solve_columns(&mut level.c_dot);
            if i == 0 {
                self.p.fill_with_identity();
                self.pd.fill(0.0);
            }
            self.pd.gemm_tr(-1.0, &level.b_dot, &level.c, 1.0);
            self.pd.gemm_tr(-1.0, &level.b, &level.c_dot, 1.0);
            self.p.gemm_tr(-1.0, &level.b, &level.c, 1.0);
        }
    }

    /// The paper's Eq. 16 over the stacked rows: `qdd = z' + W^-1 J^T A^-1 (v' - J' qd - J z')`.
    fn paper(&mut self, qd: &[f64], qdd: &mut [f64]) {
        self.fill_rates(0);
        for (k, x) in self.x.iter_mut().enumerate() {
            *x = qd[k] / self.d[k];
        }
        let level = &mut self.levels[0];
        level.y_dot.copy_from(&level.v_dot);
        level.y_dot.gemv_tr(-1.0, &level.jt_dot, &self.x, 1.0);
        level.y_dot.gemv_tr(-1.0, &level.jt, &self.zd, 1.0);
        level.factor.solve(level.y_dot.as_mut_slice());
        self.xd.copy_from(&self.zd);
        self.xd.gemv(1.0, &level.bt, &level.y_dot, 1.0);
        for (k, a) in qdd.iter_mut().enumerate() {
            *a = self.d[k] * self.xd[k];
        }
    }
}
