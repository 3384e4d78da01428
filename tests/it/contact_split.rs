//! The contact split ([`evasolve::algorithm::contact_split`]) checked by independent means: the
//! equations of motion `M qdd + h = Sᵀ τ + Jᵀ λ` recomputed from the outputs with the
//! composite-rigid-body mass matrix, the criterion's optimality condition (its gradient lies in
//! the range of the constraint rows), a second solver (the null-space method by SVD), a
//! symmetric two-foot stance on a free base (m g / 2 on each foot, no squeeze) and a statically
//! determinate bar on two point contacts (the lever rule). The free base is a chain of three
//! prismatic and three revolute massless virtual joints from the URDF root to the pelvis,
//! mechanically a free base.

use crate::common;

use common::Rng;
use evasolve::algorithm::contact_split::{
    contact_jacobian, root_transfer, ContactKind, ContactSplit, Criterion, Problem, Support,
};
use evasolve::algorithm::interface_loads::Interfaces;
use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::algorithm::kinematics::Data;
use evasolve::algorithm::mass_matrix::{bias_forces, mass_matrix};
use evasolve::multibody::model::Model;
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3, Vector6};

const G: f64 = 9.81;

fn link(name: &str, mass: f64, com_z: f64) -> String {
    if mass == 0.0 {
        return format!("<link name=\"{name}\"/>\n");
    }
    let i = 0.02 * mass;
    format!(
        "<link name=\"{name}\"><inertial><origin xyz=\"0 0 {com_z}\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{i}\" iyy=\"{i}\" izz=\"{}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n",
        i * 0.5
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, xyz: [f64; 3], axis: [f64; 3]) -> String {
    let limit = if kind == "fixed" {
        String::new()
    } else {
        "<limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"5\"/>".into()
    };
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/>{limit}</joint>\n",
        xyz[0], xyz[1], xyz[2], axis[0], axis[1], axis[2]
    )
}

/// The six virtual joints of a free base from `anchor` to `body`.
fn virtual_chain(anchor: &str, body: &str) -> String {
    let mut s = String::new();
    let names = ["v_x", "v_y", "v_z", "v_rx", "v_ry", "v_rz"];
    let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut parent = anchor.to_string();
    for (k, name) in names.iter().enumerate() {
        let child = if k == 5 {
            body.to_string()
        } else {
            format!("{name}_link")
        };
        if k < 5 {
            s += &link(&child, 0.0, 0.0);
        }
        let kind = if k < 3 { "prismatic" } else { "revolute" };
        s += &joint(name, kind, &parent, &child, [0.0; 3], axes[k % 3]);
        parent = child;
    }
    s
}

/// A biped: a 10 kg pelvis at the origin, legs of hip roll (x), hip pitch, knee and ankle
/// (y) down to feet 0.8 m below, 0.1 m either side. With `free`, the pelvis hangs from a
/// virtual chain; without, it is the URDF root (welded to the world).
fn biped(free: bool) -> String {
    let mut s = String::from("<robot name=\"biped\">\n");
    if free {
        s += &link("anchor", 0.0, 0.0);
        s += &virtual_chain("anchor", "pelvis");
    }
    s += &link("pelvis", 10.0, 0.05);
    for (side, y) in [("l", 0.1), ("r", -0.1)] {
        let n = |p: &str| format!("{side}_{p}");
        s += &link(&n("hip"), 0.5, 0.0);
        s += &link(&n("thigh"), 5.0, -0.2);
        s += &link(&n("shank"), 3.0, -0.2);
        s += &link(&n("foot"), 1.0, -0.02);
        let (x, yy) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        s += &joint(&n("hip_roll"), "revolute", "pelvis", &n("hip"), [0.0, y, 0.0], x);
        s += &joint(&n("hip_pitch"), "revolute", &n("hip"), &n("thigh"), [0.0; 3], yy);
        s += &joint(&n("knee"), "revolute", &n("thigh"), &n("shank"), [0.0, 0.0, -0.4], yy);
        s += &joint(&n("ankle"), "revolute", &n("shank"), &n("foot"), [0.0, 0.0, -0.4], yy);
    }
    s + "</robot>\n"
}

/// A 7 kg bar on a free base with two tips on its axis, at x = -a and x = b.
fn bar(a: f64, b: f64) -> String {
    let mut s = String::from("<robot name=\"bar\">\n");
    s += &link("anchor", 0.0, 0.0);
    s += &virtual_chain("anchor", "bar");
    s += &link("bar", 7.0, 0.0);
    s += &link("tip_a", 0.0, 0.0);
    s += &link("tip_b", 0.0, 0.0);
    s += &joint("to_a", "fixed", "bar", "tip_a", [-a, 0.0, 0.0], [1.0, 0.0, 0.0]);
    s += &joint("to_b", "fixed", "bar", "tip_b", [b, 0.0, 0.0], [1.0, 0.0, 0.0]);
    s + "</robot>\n"
}

fn model(text: &str) -> Model {
    evasolve::parsers::urdf::parse(text, "test.urdf").unwrap_or_else(|e| panic!("{e}"))
}

/// The coordinates of joints whose names start with `v_` are unactuated.
fn actuated(m: &Model) -> Vec<bool> {
    m.dofs.iter().map(|d| !d.name.starts_with("v_")).collect()
}

struct Case {
    model: Model,
    contacts: Vec<(usize, ContactKind)>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    capacity: Vec<(f64, f64)>,
    suit: Vec<f64>,
}

impl Case {
    fn new(text: &str, contacts: &[(&str, ContactKind)]) -> Case {
        let model = model(text);
        let n = model.nv();
        let contacts = contacts
            .iter()
            .map(|(l, k)| (model.frame(l).unwrap_or_else(|| panic!("no {l}")), *k))
            .collect();
        Case {
            model,
            contacts,
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            capacity: vec![(-100.0, 100.0); n],
            suit: vec![0.0; n],
        }
    }

    fn rows(&self) -> usize {
        self.contacts.iter().map(|c| c.1.rows()).sum()
    }

    /// τ0 by Kane, the stacked Jacobian, and the data at the poses.
    fn setup(&self) -> (Vec<f64>, DMatrix<f64>, Data) {
        let m = &self.model;
        let mut data = Data::new(m);
        let mut tau0 = vec![0.0; m.nv()];
        let loads = Loads::gravity(Vector3::new(0.0, 0.0, -G));
        inverse_dynamics(m, &mut data, &self.q, &self.qd, &self.qdd, &loads, &mut tau0);
        let mut jac = DMatrix::zeros(self.rows(), m.nv());
        let mut scratch = Matrix6xX::zeros(m.nv());
        contact_jacobian(m, &data, &self.contacts, &mut scratch, &mut jac);
        (tau0, jac, data)
    }

    fn split(&self, criterion: Criterion) -> (ContactSplit, Vec<f64>, DMatrix<f64>) {
        let (tau0, jac, _) = self.setup();
        let mut split = ContactSplit::new(&actuated(&self.model), self.rows());
        let problem = Problem {
            tau0: &tau0,
            jacobian: &jac,
            capacity: &self.capacity,
            suit: &self.suit,
            support: None,
        };
        split.solve(&problem, criterion);
        (split, tau0, jac)
    }

    fn randomise(&mut self, seed: u64) {
        let mut r = Rng::new(seed);
        let act = actuated(&self.model);
        for (i, a) in act.iter().enumerate() {
            let s = if *a { 0.4 } else { 0.05 };
            self.q[i] = r.uniform(-s, s);
            self.qd[i] = r.uniform(-1.0, 1.0);
            self.qdd[i] = r.uniform(-2.0, 2.0);
            self.capacity[i] = (-r.uniform(20.0, 200.0), r.uniform(20.0, 200.0));
            self.suit[i] = r.uniform(-5.0, 5.0);
        }
    }
}

/// `|M qdd + h − Sᵀ τ − Jᵀ λ|∞` over `|M qdd + h|∞`, with M by composite rigid bodies.
fn equation_residual(case: &Case, split: &ContactSplit, jac: &DMatrix<f64>) -> f64 {
    let m = &case.model;
    let mut data = Data::new(m);
    mass_matrix(m, &mut data, &case.q);
    let mass = DMatrix::from_column_slice(m.nv(), m.nv(), data.mass.as_slice());
    let mut h = vec![0.0; m.nv()];
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -G));
    bias_forces(m, &mut data, &case.q, &case.qd, &loads, &mut h);
    let lhs = mass * DVector::from_column_slice(&case.qdd) + DVector::from_column_slice(&h);
    let rhs = DVector::from_column_slice(&split.tau) + jac.transpose() * DVector::from_column_slice(&split.lambda);
    (&lhs - rhs).amax() / lhs.amax()
}

/// The criterion's gradient at the split's λ, from the outputs: `−2 Σ_a w_a (τ_a + suit_a) J_a
/// + 2 ε λ`.
fn gradient(case: &Case, split: &ContactSplit, jac: &DMatrix<f64>) -> DVector<f64> {
    let mut g = DVector::from_column_slice(&split.lambda) * (2.0 * split.epsilon);
    for i in 0..case.model.nv() {
        let e = split.tau[i] + case.suit[i];
        g -= jac.column(i) * (2.0 * split.weight[i] * e);
    }
    g
}

/// An orthonormal basis of the null space of the constraint rows `C = J_uᵀ`, by SVD.
fn null_space(case: &Case, jac: &DMatrix<f64>) -> DMatrix<f64> {
    let act = actuated(&case.model);
    let cols: Vec<_> = (0..case.model.nv())
        .filter(|&i| !act[i])
        .map(|i| jac.column(i).into_owned())
        .collect();
    let ct = DMatrix::from_columns(&cols); // m x nu
    let svd = ct.clone().svd(true, false);
    let u = svd.u.unwrap();
    let tol = 1e-10 * svd.singular_values.max();
    let rank = svd.singular_values.iter().filter(|s| **s > tol).count();
    let m = jac.nrows();
    // The full U of Cᵀ's SVD: complete the thin one to m columns by Gram-Schmidt.
    let mut basis: Vec<DVector<f64>> = (0..rank).map(|k| u.column(k).into_owned()).collect();
    let mut null = Vec::new();
    for e in 0..m {
        let mut v = DVector::zeros(m);
        v[e] = 1.0;
        for b in &basis {
            let d = b.dot(&v);
            v -= b * d;
        }
        if v.norm() > 1e-6 {
            v /= v.norm();
            basis.push(v.clone());
            null.push(v);
        }
    }
    DMatrix::from_columns(&null)
}

#[test]
fn symmetric_stance_puts_half_the_weight_on_each_foot_under_both_criteria() {
    let feet = [("l_foot", ContactKind::Weld), ("r_foot", ContactKind::Weld)];
    let case = Case::new(&biped(true), &feet);
    let weight = case.model.total_mass() * G;
    assert!((case.model.total_mass() - 29.0).abs() < 1e-12);
    for criterion in [Criterion::EffortShares, Criterion::LeastNorm] {
        let (split, _, jac) = case.split(criterion);
        let (l, r) = (&split.lambda[0..6], &split.lambda[6..12]);
        for f in [l, r] {
            assert!(
                (f[2] - weight / 2.0).abs() <= 1e-9 * weight,
                "{criterion:?}: fz {}",
                f[2]
            );
            for k in [0, 1, 3, 4, 5] {
                assert!(f[k].abs() <= 1e-9 * weight, "{criterion:?}: component {k} is {}", f[k]);
            }
        }
        assert!(split.unbalanced <= 1e-9 * weight);
        assert!(equation_residual(&case, &split, &jac) <= 1e-9);
        assert!(split.tau[..6].iter().all(|t| *t == 0.0), "the base is not actuated");
    }
}

#[test]
fn the_split_satisfies_the_equations_and_the_optimality_condition_and_a_second_solver() {
    for seed in 0..8u64 {
        let mut contacts = vec![("l_foot", ContactKind::Weld), ("r_foot", ContactKind::Weld)];
        if seed % 2 == 1 {
            contacts[1].1 = ContactKind::Point;
        }
        let mut case = Case::new(&biped(true), &contacts);
        case.randomise(seed);
        for criterion in [Criterion::EffortShares, Criterion::LeastNorm] {
            let (split, tau0, jac) = case.split(criterion);
            let what = format!("seed {seed}, {criterion:?}");
            let res = equation_residual(&case, &split, &jac);
            assert!(res <= 1e-9, "{what}: equations off by {res:e}");
            // KKT: the gradient has no component in the constraint's null space.
            let null = null_space(&case, &jac);
            let g = gradient(&case, &split, &jac);
            let scale = g
                .amax()
                .max(2.0 * split.epsilon * DVector::from_column_slice(&split.lambda).amax());
            let off = (null.transpose() * &g).amax();
            assert!(
                off <= 1e-8 * scale,
                "{what}: gradient off the constraint range by {off:e} of {scale:e}"
            );
            // The weights are on the sides the efforts use.
            if criterion == Criterion::EffortShares {
                for i in 6..case.model.nv() {
                    let e = split.tau[i] + case.suit[i];
                    let c = if e >= 0.0 {
                        case.capacity[i].1
                    } else {
                        case.capacity[i].0
                    };
                    assert!(
                        (split.weight[i] * c * c - 1.0).abs() < 1e-12,
                        "{what}: joint {i} on the wrong side"
                    );
                }
            }
            // The null-space method: λ = λp + N z, the least criterion over z by SVD.
            let brute = null_space_method(&case, &split, &tau0, &jac, &null);
            let gap = (brute - DVector::from_column_slice(&split.lambda)).amax();
            let size = DVector::from_column_slice(&split.lambda).amax();
            assert!(
                gap <= 1e-8 * size,
                "{what}: λ differs from the null-space method by {gap:e}"
            );
        }
    }
}

/// The criterion's minimiser with `split`'s weights, by the null-space method.
fn null_space_method(
    case: &Case,
    split: &ContactSplit,
    tau0: &[f64],
    jac: &DMatrix<f64>,
    null: &DMatrix<f64>,
) -> DVector<f64> {
    let act = actuated(&case.model);
    let n = case.model.nv();
    let un: Vec<usize> = (0..n).filter(|&i| !act[i]).collect();
    let c = DMatrix::from_fn(un.len(), jac.nrows(), |k, r| jac[(r, un[k])]);
    let d = DVector::from_iterator(un.len(), un.iter().map(|&u| tau0[u]));
    let lp = c.svd(true, true).solve(&d, 1e-12).unwrap();
    // Residuals sqrt(w_a) (τ0_a + s_a − J_aᵀ (λp + N z)) and sqrt(ε) (λp + N z), stacked.
    let m = jac.nrows();
    let rows = n + m;
    let mut a = DMatrix::zeros(rows, null.ncols());
    let mut b = DVector::zeros(rows);
    for i in 0..n {
        let w = split.weight[i].sqrt();
        let jt = jac.column(i).transpose();
        b[i] = w * (tau0[i] + case.suit[i] - (&jt * &lp)[0]);
        a.row_mut(i).copy_from(&(jt * null * w));
    }
    let se = split.epsilon.sqrt();
    for r in 0..m {
        b[n + r] = -se * lp[r];
        a.row_mut(n + r).copy_from(&(null.row(r) * se));
    }
    let z = a.svd(true, true).solve(&b, 1e-14).unwrap();
    lp + null * z
}

#[test]
fn a_bar_on_two_points_follows_the_lever_rule() {
    let (a, b) = (0.3, 0.5);
    let tips = [("tip_a", ContactKind::Point), ("tip_b", ContactKind::Point)];
    let case = Case::new(&bar(a, b), &tips);
    let w = 7.0 * G;
    for criterion in [Criterion::EffortShares, Criterion::LeastNorm] {
        let (split, _, jac) = case.split(criterion);
        let l = &split.lambda;
        assert!(
            (l[2] - w * b / (a + b)).abs() <= 1e-9 * w,
            "{criterion:?}: tip a {}",
            l[2]
        );
        assert!(
            (l[5] - w * a / (a + b)).abs() <= 1e-9 * w,
            "{criterion:?}: tip b {}",
            l[5]
        );
        for k in [0, 1, 3, 4] {
            assert!(l[k].abs() <= 1e-9 * w, "{criterion:?}: squeeze {k} is {}", l[k]);
        }
        // The moment about the bar's axis is not held by the points, nor asked for.
        assert!(split.unbalanced <= 1e-9 * w);
        assert!(equation_residual(&case, &split, &jac) <= 1e-9);
    }
}

#[test]
fn a_motion_the_contacts_cannot_hold_is_reported_unbalanced() {
    // A bar on two points turning about its own axis: no contact force gives that moment.
    let tips = [("tip_a", ContactKind::Point), ("tip_b", ContactKind::Point)];
    let mut case = Case::new(&bar(0.3, 0.5), &tips);
    case.qdd[3] = 2.0;
    let (split, tau0, _) = case.split(Criterion::LeastNorm);
    assert!(
        (split.unbalanced - tau0[3].abs()).abs() < 1e-9 * tau0[3].abs(),
        "{}",
        split.unbalanced
    );
    assert!(tau0[3].abs() > 0.01);
}

#[test]
fn a_fixed_base_splits_as_a_free_base_with_a_weld_at_the_root() {
    // Fixed: two feet and the root weld as a support. Free: the same with a third weld on the
    // pelvis. Under least norm both minimise the same sum over the same three wrenches.
    let feet = [("l_foot", ContactKind::Weld), ("r_foot", ContactKind::Weld)];
    let mut fixed = Case::new(&biped(false), &feet);
    let with_root = [feet[0], feet[1], ("pelvis", ContactKind::Weld)];
    let mut free = Case::new(&biped(true), &with_root);
    free.randomise(42);
    for i in 0..6 {
        free.q[i] = 0.0;
        free.qd[i] = 0.0;
        free.qdd[i] = 0.0;
    }
    let n = fixed.model.nv();
    fixed.q.copy_from_slice(&free.q[6..]);
    fixed.qd.copy_from_slice(&free.qd[6..]);
    fixed.qdd.copy_from_slice(&free.qdd[6..]);
    let (split_free, _, _) = free.split(Criterion::LeastNorm);
    let (tau0, jac, data) = fixed.setup();
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -G));
    let base = Interfaces::new(&fixed.model, &[])
        .unwrap()
        .compute(&fixed.model, &data, &loads, &mut []);
    let w0 = Vector6::new(
        base.force.x,
        base.force.y,
        base.force.z,
        base.moment.x,
        base.moment.y,
        base.moment.z,
    );
    let mut transfer = DMatrix::zeros(6, 12);
    root_transfer(&fixed.model, &data, &fixed.contacts, &Vector3::zeros(), &mut transfer);
    let mut split = ContactSplit::new(&vec![true; n], 12);
    let problem = Problem {
        tau0: &tau0,
        jacobian: &jac,
        capacity: &fixed.capacity,
        suit: &fixed.suit,
        support: Some(Support {
            w0: &w0,
            transfer: &transfer,
        }),
    };
    split.solve(&problem, Criterion::LeastNorm);
    let scale = w0.amax();
    for r in 0..12 {
        let gap = (split.lambda[r] - split_free.lambda[r]).abs();
        assert!(
            gap <= 1e-9 * scale,
            "foot row {r}: {} against {}",
            split.lambda[r],
            split_free.lambda[r]
        );
    }
    for k in 0..6 {
        let gap = (split.support_wrench[k] - split_free.lambda[12 + k]).abs();
        assert!(
            gap <= 1e-9 * scale,
            "root row {k}: {} against {}",
            split.support_wrench[k],
            split_free.lambda[12 + k]
        );
    }
    for i in 0..n {
        assert!(
            (split.tau[i] - split_free.tau[6 + i]).abs() <= 1e-9 * scale,
            "joint {i}"
        );
    }
    // Both feet carry load: neither the root nor one foot takes it all.
    assert!(split.lambda[2] > 0.1 * scale && split.lambda[8] > 0.1 * scale);
}
