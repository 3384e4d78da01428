//! How contacts share the load: the joint torques τ and contact wrenches λ that satisfy the
//! equations of motion with the contacts as loops,
//!
//! ```text
//! M qdd + h = Sᵀ τ + Σ_c J_cᵀ λ_c
//! ```
//!
//! with `τ0 = M qdd + h` from Kane's inverse dynamics at `(q, qd, qdd)` under the task's loads,
//! `J_c` the contact's rows of the frame Jacobian (6 for a weld: its origin's velocity and its
//! angular velocity, world axes; 3 for a point: its origin's velocity) and `λ_c` the world's
//! wrench on the link (force, then moment about the link origin, world axes; a point contact
//! has the force only). `S` selects the actuated coordinates: an unactuated one (a free base's
//! six virtual coordinates) gets `τ = 0`, so its row `τ0_u = (Jᵀ λ)_u` is an equality
//! constraint on λ, and each actuated joint takes what the contacts leave, `τ_a = τ0_a − (Jᵀ
//! λ)_a`. When the constraint leaves λ free (two feet and a free base: 12 unknowns, 6 rows),
//! a criterion chooses:
//!
//! - [`Criterion::EffortShares`] (the default): the least `Σ_a ((τ_a + suit_a) / C_a)² + ε |λ|²`,
//!   the muscles' efforts as shares of their capacity `C_a` on the side in use, which is what a
//!   person does. ε is `1e-6` times the mean diagonal of the effort term's Hessian
//!   `Σ_a J_aJ_aᵀ / C_a²`: a millionth of what the joints weigh a wrench on average. It only
//!   decides what the efforts leave free (a straight leg carries any vertical force at no
//!   effort) and keeps the problem strictly convex; it moves an effort share by about a
//!   millionth of the λ it touches.
//! - [`Criterion::LeastNorm`]: the least `|λ|²` (forces in N and moments in N m as they are,
//!   as the grasp split does), whatever the joints pay.
//!
//! A joint with no capacity on the side in use (none in the crew file nor in the URDF) is
//! weighted as the weakest joint that has one, so the split spares it as much as that one; with
//! no capacity at all the weights are 1 (N m)⁻², the least sum of squared efforts. The side in
//! use is that of the effort: the first pass takes the sides of the efforts without contacts,
//! and the split is solved again with the sides of its result until they no longer change (at
//! most [`SIDE_PASSES`] passes).
//!
//! **A fixed base with contacts.** With today's root weld the base reaction is the rest,
//! `W_root = W0 − Σ_c T_c λ_c` (`W0` the reaction without contacts, `T_c` moving λ_c to the
//! root origin), and the joint equations alone leave λ free (two feet and a fixed base: a
//! redundant split). The weld is then one more support: its wrench enters the criterion as a
//! contact's does ([`Support`]: weight ε under effort shares, 1 under least norm), so a foot
//! is not left unloaded because the root could hold everything, nor the root because the feet
//! could.
//!
//! The solve is the equality-constrained least squares' KKT system `[H Cᵀ; C 0] [λ; ν] = [g;
//! d]` (H positive definite) by its Schur complement: a Cholesky factor of H, then of `C H⁻¹
//! Cᵀ`, whose dependent rows (point contacts all on one line cannot hold a moment about it)
//! are dropped, and one step of iterative refinement. Everything lives in [`ContactSplit`]'s
//! buffers, allocated once: the per-sample call allocates nothing. Equality only: no
//! unilateral (no pulling) or friction constraint, no force limit inside the split; the limits
//! are judged afterwards by the verdict.

use nalgebra::{DMatrix, Matrix6xX, Vector3, Vector6};

use crate::algorithm::kinematics::{self, Data};
use crate::linalg::dense_cholesky::DenseCholesky;
use crate::multibody::model::Model;

/// What a contact holds: a weld its link's pose (6 rows), a point its link origin (3 rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactKind {
    Weld,
    Point,
}

impl ContactKind {
    /// Rows of the contact's Jacobian and components of its wrench.
    pub fn rows(self) -> usize {
        match self {
            ContactKind::Weld => 6,
            ContactKind::Point => 3,
        }
    }

    /// The task file's word.
    pub fn key(self) -> &'static str {
        match self {
            ContactKind::Weld => "weld",
            ContactKind::Point => "point",
        }
    }
}

/// How the split chooses among the λ that hold the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Criterion {
    /// The least sum of squared effort shares plus `ε |λ|²`.
    #[default]
    EffortShares,
    /// The least `|λ|²`.
    LeastNorm,
}

impl Criterion {
    /// The task file's word (`contact_split:`).
    pub fn key(self) -> &'static str {
        match self {
            Criterion::EffortShares => "effort-shares",
            Criterion::LeastNorm => "least-norm",
        }
    }

    /// The criterion named `key`.
    pub fn from_key(key: &str) -> Option<Criterion> {
        match key {
            "effort-shares" => Some(Criterion::EffortShares),
            "least-norm" => Some(Criterion::LeastNorm),
            _ => None,
        }
    }
}

/// How many times the split is solved again with the effort sides of its result.
pub const SIDE_PASSES: usize = 4;

/// The relative size of the λ regularisation under effort shares (see the module docs).
pub const REGULARISATION: f64 = 1e-6;

/// A support whose wrench is affine in λ, `W = w0 − T λ` (6 x m `transfer`): the root weld of a
/// fixed base, `w0` its reaction without contacts.
#[derive(Debug, Clone, Copy)]
pub struct Support<'a> {
    pub w0: &'a Vector6<f64>,
    pub transfer: &'a DMatrix<f64>,
}

/// One sample's problem: `tau0 = M qdd + h` (nv), the stacked contact Jacobian (m x nv), each
/// joint's capacity `(lower, upper)` (lower ≤ 0 ≤ upper; a side that is zero or not finite
/// means none), the suit's torques, and the fixed base's [`Support`] if there is one.
#[derive(Debug, Clone, Copy)]
pub struct Problem<'a> {
    pub tau0: &'a [f64],
    pub jacobian: &'a DMatrix<f64>,
    pub capacity: &'a [(f64, f64)],
    pub suit: &'a [f64],
    pub support: Option<Support<'a>>,
}

/// The split's results and its workspace, sized once for `nv` coordinates and `m` contact rows.
#[derive(Debug, Clone)]
pub struct ContactSplit {
    /// The joint torques: zero on the unactuated coordinates.
    pub tau: Vec<f64>,
    /// The contact wrenches, stacked in the Jacobian's row order.
    pub lambda: Vec<f64>,
    /// The weight of each coordinate's squared effort in the criterion (zero for unactuated
    /// coordinates and under least norm).
    pub weight: Vec<f64>,
    /// The weight of `|λ|²` and of the support's squared wrench.
    pub epsilon: f64,
    pub support_weight: f64,
    /// With a [`Support`], its wrench `w0 − T λ`.
    pub support_wrench: Vector6<f64>,
    /// The largest `|τ0_u − (Jᵀ λ)_u|` over the unactuated rows: what the contacts could not
    /// hold (zero, to rounding, when the motion is dynamically possible).
    pub unbalanced: f64,
    actuated: Vec<bool>,
    unactuated: Vec<usize>,
    hess: DMatrix<f64>,
    grad: Vec<f64>,
    h_factor: DenseCholesky,
    /// `H⁻¹ Cᵀ` (m x nu), then the Schur complement and its factor (nu x nu).
    y: DMatrix<f64>,
    schur: DMatrix<f64>,
    s_factor: DMatrix<f64>,
    dropped: Vec<bool>,
    nu_rhs: Vec<f64>,
    nu_keep: Vec<f64>,
    scratch: Vec<f64>,
    correction: Vec<f64>,
    side: Vec<bool>,
}

impl ContactSplit {
    /// Workspace for `m` contact rows on a model whose coordinates are `actuated` (one flag per
    /// coordinate).
    pub fn new(actuated: &[bool], m: usize) -> ContactSplit {
        let nv = actuated.len();
        let unactuated: Vec<usize> = (0..nv).filter(|&i| !actuated[i]).collect();
        let nu = unactuated.len();
        ContactSplit {
            tau: vec![0.0; nv],
            lambda: vec![0.0; m],
            weight: vec![0.0; nv],
            epsilon: 0.0,
            support_weight: 0.0,
            support_wrench: Vector6::zeros(),
            unbalanced: 0.0,
            actuated: actuated.to_vec(),
            unactuated,
            hess: DMatrix::zeros(m, m),
            grad: vec![0.0; m],
            h_factor: DenseCholesky::new(m),
            y: DMatrix::zeros(m, nu),
            schur: DMatrix::zeros(nu, nu),
            s_factor: DMatrix::zeros(nu, nu),
            dropped: vec![false; nu],
            nu_rhs: vec![0.0; nu],
            nu_keep: vec![0.0; nu],
            scratch: vec![0.0; m.max(nu)],
            correction: vec![0.0; m],
            side: vec![false; nv],
        }
    }

    /// Contact rows the workspace was sized for.
    pub fn rows(&self) -> usize {
        self.lambda.len()
    }

    /// Solves `problem` by `criterion` into [`ContactSplit::tau`], [`ContactSplit::lambda`] and
    /// the rest. Allocates nothing.
    pub fn solve(&mut self, problem: &Problem, criterion: Criterion) {
        let nv = self.tau.len();
        assert_eq!(problem.tau0.len(), nv, "tau0 has the wrong length");
        assert_eq!(problem.jacobian.nrows(), self.rows(), "the Jacobian has the wrong rows");
        assert_eq!(problem.jacobian.ncols(), nv, "the Jacobian has the wrong columns");
        // Sides of the efforts without contacts.
        for i in 0..nv {
            self.side[i] = problem.tau0[i] + problem.suit[i] >= 0.0;
        }
        for _ in 0..SIDE_PASSES {
            self.weigh(problem, criterion);
            self.solve_weighted(problem);
            let mut changed = false;
            for i in 0..nv {
                let upper = self.tau[i] + problem.suit[i] >= 0.0;
                // A zero effort keeps its side: no chattering between equal weights.
                if upper != self.side[i] && self.tau[i] + problem.suit[i] != 0.0 {
                    self.side[i] = upper;
                    changed = true;
                }
            }
            if criterion == Criterion::LeastNorm || !changed {
                break;
            }
        }
    }

    /// The weights of the efforts on their current sides, ε and the support's weight.
    fn weigh(&mut self, problem: &Problem, criterion: Criterion) {
        let nv = self.tau.len();
        let usable = |c: f64| c.is_finite() && c != 0.0;
        let side_of = |i: usize, upper: bool| {
            let (lo, hi) = problem.capacity[i];
            if upper {
                hi.abs()
            } else {
                lo.abs()
            }
        };
        let weakest = (0..nv)
            .filter(|&i| self.actuated[i])
            .flat_map(|i| [side_of(i, true), side_of(i, false)])
            .filter(|c| usable(*c))
            .fold(f64::INFINITY, f64::min);
        for i in 0..nv {
            self.weight[i] = if !self.actuated[i] || criterion == Criterion::LeastNorm {
                0.0
            } else {
                let c = side_of(i, self.side[i]);
                let c = if usable(c) { c } else { weakest };
                if c.is_finite() {
                    1.0 / (c * c)
                } else {
                    1.0
                }
            };
        }
        let (eps, support) = match criterion {
            Criterion::LeastNorm => (1.0, 1.0),
            Criterion::EffortShares => {
                let m = self.rows();
                let j = problem.jacobian;
                let mut trace = 0.0;
                for r in 0..m {
                    for i in 0..nv {
                        trace += self.weight[i] * j[(r, i)] * j[(r, i)];
                    }
                }
                let e = if m > 0 && trace > 0.0 {
                    REGULARISATION * trace / m as f64
                } else {
                    1.0
                };
                (e, e)
            }
        };
        self.epsilon = eps;
        self.support_weight = support;
    }

    /// The split with the current weights: H, g, the KKT solve, then τ and the residuals.
    fn solve_weighted(&mut self, problem: &Problem) {
        let m = self.rows();
        let nv = self.tau.len();
        let j = problem.jacobian;
        // H = Σ_a w_a J_a J_aᵀ + ε I (+ ρ Tᵀ T), g = Σ_a w_a (τ0_a + suit_a) J_a (+ ρ Tᵀ w0).
        self.hess.fill(0.0);
        self.grad.fill(0.0);
        for i in 0..nv {
            let w = self.weight[i];
            if w == 0.0 {
                continue;
            }
            let a = problem.tau0[i] + problem.suit[i];
            for r in 0..m {
                let wr = w * j[(r, i)];
                if wr == 0.0 {
                    continue;
                }
                self.grad[r] += wr * a;
                for s in 0..=r {
                    self.hess[(r, s)] += wr * j[(s, i)];
                }
            }
        }
        if let Some(sup) = problem.support {
            let t = sup.transfer;
            let rho = self.support_weight;
            for k in 0..6 {
                for r in 0..m {
                    let tr = rho * t[(k, r)];
                    self.grad[r] += tr * sup.w0[k];
                    for s in 0..=r {
                        self.hess[(r, s)] += tr * t[(k, s)];
                    }
                }
            }
        }
        for r in 0..m {
            self.hess[(r, r)] += self.epsilon;
            for s in 0..r {
                self.hess[(s, r)] = self.hess[(r, s)];
            }
        }
        let ok = self.h_factor.factor(&self.hess, 0.0);
        debug_assert!(ok, "H is positive definite by its ε I");
        self.schur_factor(j);
        // λ from the KKT system, then one refinement step on its residual.
        for r in 0..m {
            self.correction[r] = self.grad[r];
        }
        for (k, &u) in self.unactuated.iter().enumerate() {
            self.nu_rhs[k] = problem.tau0[u];
        }
        self.kkt_solve(j);
        self.lambda.copy_from_slice(&self.correction);
        self.refine(problem);
        self.finish(problem);
    }

    /// `Y = H⁻¹ Cᵀ` and the factor of `C Y`, dropping its dependent rows.
    fn schur_factor(&mut self, j: &DMatrix<f64>) {
        let m = self.rows();
        for (k, &u) in self.unactuated.iter().enumerate() {
            for r in 0..m {
                self.y[(r, k)] = j[(r, u)];
            }
        }
        self.h_factor.solve_columns(&mut self.y);
        for (a, &ua) in self.unactuated.iter().enumerate() {
            for b in 0..self.unactuated.len() {
                self.schur[(a, b)] = (0..m).map(|r| j[(r, ua)] * self.y[(r, b)]).sum();
            }
        }
        factor_dropping(&self.schur, &mut self.s_factor, &mut self.dropped, 1e-10);
    }

    /// Solves `[H Cᵀ; C 0] [x; ν] = [self.correction; self.nu_rhs]` in place: `x` into
    /// `self.correction`, ν into `self.scratch`.
    fn kkt_solve(&mut self, j: &DMatrix<f64>) {
        let m = self.rows();
        let nu = self.unactuated.len();
        // x0 = H⁻¹ b, then (C Y) ν = C x0 − d, x = x0 − Y ν.
        self.h_factor.solve(&mut self.correction);
        for (k, &u) in self.unactuated.iter().enumerate() {
            let cx: f64 = (0..m).map(|r| j[(r, u)] * self.correction[r]).sum();
            self.scratch[k] = cx - self.nu_rhs[k];
        }
        solve_dropping(&self.s_factor, &self.dropped, &mut self.scratch[..nu]);
        for r in 0..m {
            let ynu: f64 = (0..nu).map(|k| self.y[(r, k)] * self.scratch[k]).sum();
            self.correction[r] -= ynu;
        }
    }

    /// One step of iterative refinement against the KKT residual `r1 = g − H λ − Cᵀ ν`,
    /// `r2 = d − C λ` (ν the multipliers the solve left in `self.scratch`).
    fn refine(&mut self, problem: &Problem) {
        let m = self.rows();
        let j = problem.jacobian;
        let nu = self.unactuated.len();
        self.nu_keep[..nu].copy_from_slice(&self.scratch[..nu]);
        for r in 0..m {
            let hl: f64 = (0..m).map(|s| self.hess[(r, s)] * self.lambda[s]).sum();
            let cn: f64 = (0..nu).map(|k| j[(r, self.unactuated[k])] * self.nu_keep[k]).sum();
            self.correction[r] = self.grad[r] - hl - cn;
        }
        for (k, &u) in self.unactuated.iter().enumerate() {
            let cl: f64 = (0..m).map(|r| j[(r, u)] * self.lambda[r]).sum();
            self.nu_rhs[k] = problem.tau0[u] - cl;
        }
        self.kkt_solve(j);
        for r in 0..m {
            self.lambda[r] += self.correction[r];
        }
    }

    /// τ from λ, the support's wrench and the unbalanced residual.
    fn finish(&mut self, problem: &Problem) {
        let m = self.rows();
        let j = problem.jacobian;
        self.unbalanced = 0.0;
        for i in 0..self.tau.len() {
            let jl: f64 = (0..m).map(|r| j[(r, i)] * self.lambda[r]).sum();
            let rest = problem.tau0[i] - jl;
            if self.actuated[i] {
                self.tau[i] = rest;
            } else {
                self.tau[i] = 0.0;
                self.unbalanced = self.unbalanced.max(rest.abs());
            }
        }
        self.support_wrench = match problem.support {
            Some(sup) => {
                let mut w = *sup.w0;
                for k in 0..6 {
                    w[k] -= (0..m).map(|r| sup.transfer[(k, r)] * self.lambda[r]).sum::<f64>();
                }
                w
            }
            None => Vector6::zeros(),
        };
    }
}

/// The Cholesky factor of the positive semi-definite `a` into `l`, a row whose pivot falls to
/// `tolerance` times the largest diagonal entry or below marked in `dropped` (a constraint
/// that depends on the earlier ones).
fn factor_dropping(a: &DMatrix<f64>, l: &mut DMatrix<f64>, dropped: &mut [bool], tolerance: f64) {
    let n = a.nrows();
    let scale = (0..n).map(|k| a[(k, k)]).fold(0.0f64, f64::max);
    l.fill(0.0);
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        dropped[j] = !(d > tolerance * scale && d.is_finite());
        if dropped[j] {
            continue;
        }
        let djj = d.sqrt();
        l[(j, j)] = djj;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / djj;
        }
    }
}

/// Solves with [`factor_dropping`]'s factor in place, the dropped unknowns zero.
fn solve_dropping(l: &DMatrix<f64>, dropped: &[bool], b: &mut [f64]) {
    let n = b.len();
    for i in 0..n {
        if dropped[i] {
            b[i] = 0.0;
            continue;
        }
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        if dropped[i] {
            continue;
        }
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// The contacts' rows of the frame Jacobians, stacked into `out` (m x nv) on the poses in
/// `data` (after [`kinematics::positions`]): `frames[c]` with `kinds[c]`; `scratch` is one
/// 6 x nv frame Jacobian.
pub fn contact_jacobian(
    model: &Model,
    data: &Data,
    contacts: &[(usize, ContactKind)],
    scratch: &mut Matrix6xX<f64>,
    out: &mut DMatrix<f64>,
) {
    let mut row = 0;
    for &(f, kind) in contacts {
        kinematics::frame_jacobian(model, data, f, scratch);
        for k in 0..kind.rows() {
            for i in 0..model.nv() {
                out[(row + k, i)] = scratch[(k, i)];
            }
        }
        row += kind.rows();
    }
}

/// The transfer of the contacts' wrenches to the root origin `root` (6 x m into `out`): a
/// wrench `[f; m]` at `p` is `[f; m + (p − root) x f]` there.
pub fn root_transfer(
    model: &Model,
    data: &Data,
    contacts: &[(usize, ContactKind)],
    root: &Vector3<f64>,
    out: &mut DMatrix<f64>,
) {
    out.fill(0.0);
    let mut col = 0;
    for &(f, kind) in contacts {
        let r = kinematics::frame_position(model, data, f) - root;
        let s = crate::spatial::skew(&r);
        for a in 0..3 {
            out[(a, col + a)] = 1.0;
            for b in 0..3 {
                out[(3 + a, col + b)] = s[(a, b)];
            }
            if kind == ContactKind::Weld {
                out[(3 + a, col + 3 + a)] = 1.0;
            }
        }
        col += kind.rows();
    }
}
