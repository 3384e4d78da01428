//! Forward dynamics: the joint accelerations `qdd = M^-1 (tau - h)` under given torques, from
//! the bias forces (Kane's pass with `qdd = 0`), the composite-rigid-body mass matrix and its
//! tree-sparse factorisation. The replay in `verify` integrates it.

use crate::algorithm::kane::Loads;
use crate::algorithm::mass_matrix::{bias_forces, composite};
use crate::error::{Error, Result};
use crate::linalg::tree_cholesky;
use crate::multibody::data::Data;
use crate::multibody::model::{Model, Structure};

/// Joint accelerations under torques `tau` at `(q, qd)`: solves `M qdd = tau - h` by an
/// `L^T D L` factorisation that keeps the tree's sparsity (Featherstone, Rigid Body Dynamics
/// Algorithms, Sec. 6.5), left in `data` (`tree_cholesky`); `data.mass` is not touched
/// ([`crate::algorithm::mass_matrix::mass_matrix`] gives M). Fails when M is not positive definite (a moving body with no mass and no massive
/// children).
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    loads: &Loads,
    qdd: &mut [f64],
) -> Result<()> {
    let nv = model.nv();
    assert_eq!(tau.len(), nv, "tau has the wrong length");
    assert_eq!(qdd.len(), nv, "qdd has the wrong length");
    let mut h = std::mem::take(&mut data.tau_tmp);
    bias_forces(model, data, q, qd, loads, &mut h);
    for k in 0..nv {
        qdd[k] = tau[k] - h[k];
    }
    data.tau_tmp = h;
    // M goes straight into the factor buffer and is factorised there: `data.mass` stays as it was.
    let mut factor = std::mem::take(&mut data.factor);
    let form = factor_form(model);
    composite(model, data, form.needs_full(), &mut factor);
    let ok = tree_cholesky::factor_and_solve(form, &mut factor, qdd, &mut data.factor_scratch);
    data.factor = factor;
    if ok {
        Ok(())
    } else {
        Err(singular_mass_error(model))
    }
}

fn singular_mass_error(model: &Model) -> Error {
    let massless: Vec<&str> = model
        .bodies
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let sub = *i..model.bodies[*i].subtree_end;
            sub.map(|k| model.bodies[k].inertia.mass).sum::<f64>() <= 0.0
        })
        .map(|(_, b)| b.joint.as_str())
        .collect();
    let why = if massless.is_empty() {
        "the mass matrix is not positive definite".to_string()
    } else {
        format!(
            "the mass matrix is singular: joint(s) {} move no mass; give their links an <inertial>",
            massless.join(", ")
        )
    };
    Error::MassMatrix {
        model: model.name.clone(),
        joints: massless.iter().map(|s| s.to_string()).collect(),
        msg: why,
    }
}

/// The form of the mass matrix's factorisation for this model: tree-sparse for a branching tree
/// without mimic joints, dense otherwise.
fn factor_form(model: &Model) -> tree_cholesky::Form<'_> {
    match model.structure {
        Structure::Tree => tree_cholesky::Form::Tree(&model.parents),
        Structure::Chain | Structure::Mimic => tree_cholesky::Form::Dense(model.nv()),
    }
}

#[cfg(test)]
mod tests {
    use std::fmt::Write;

    use nalgebra::{DMatrix, DVector, Vector3};

    use super::*;
    use crate::algorithm::kane::inverse_dynamics;
    use crate::algorithm::mass_matrix::mass_matrix;
    use crate::linalg::tree_cholesky::LARGE;
    use crate::multibody::model::Structure;

    /// A URDF of `n` revolute links; link i hangs from `parent(i)`, and every `mimic`-th joint
    /// follows the one before it.
    fn urdf(n: usize, parent: impl Fn(usize) -> usize, mimic: Option<usize>) -> String {
        let mut s = String::from("<robot name=\"t\"><link name=\"l0\"/>");
        for i in 1..=n {
            let axis = ["0 0 1", "0 1 0", "1 0 0", "0.6 0 0.8"][i % 4];
            let _ = write!(
                s,
                "<link name=\"l{i}\"><inertial><origin xyz=\"0.02 0.01 0.05\" rpy=\"0.1 0.2 {}\"/>\
                 <mass value=\"{}\"/><inertia ixx=\"0.02\" ixy=\"0.001\" ixz=\"0\" iyy=\"0.015\" iyz=\"0\" \
                 izz=\"0.01\"/></inertial></link><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
                 <child link=\"l{i}\"/><origin xyz=\"0.01 0 0.1\" rpy=\"0.3 0 0\"/><axis xyz=\"{axis}\"/>\
                 <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>",
                0.1 * i as f64,
                1.0 + 0.1 * (i % 5) as f64,
                parent(i)
            );
            if mimic.is_some_and(|k| i > 1 && i % k == 0) {
                let _ = write!(s, "<mimic joint=\"j{}\" multiplier=\"0.7\" offset=\"0.1\"/>", i - 1);
            }
            s.push_str("</joint>");
        }
        s.push_str("</robot>");
        s
    }

    fn check(name: &str, text: &str, structure: Structure) {
        let model = crate::parsers::urdf::parse(text, name).unwrap();
        assert_eq!(model.structure, structure, "{name}");
        let n = model.nv();
        let mut data = Data::new(&model);
        let wave = |k: usize, a: f64| (a * (k as f64 + 1.0)).sin();
        let q: Vec<f64> = (0..n).map(|k| 2.0 * wave(k, 0.7)).collect();
        let qd: Vec<f64> = (0..n).map(|k| wave(k, 1.3)).collect();
        let qdd: Vec<f64> = (0..n).map(|k| wave(k, 2.1)).collect();
        let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
        // M column by column from the inverse dynamics.
        mass_matrix(&model, &mut data, &q);
        let m = data.mass.clone();
        let mut reference = DMatrix::zeros(n, n);
        let mut col = vec![0.0; n];
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            inverse_dynamics(&model, &mut data, &q, &vec![0.0; n], &e, &Loads::default(), &mut col);
            reference.set_column(k, &DVector::from_column_slice(&col));
        }
        assert!((&m - &reference).norm() <= 1e-11 * m.norm(), "{name}: mass matrix");
        let mut tau = vec![0.0; n];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
        let mut back = vec![0.0; n];
        for _ in 0..2 {
            // Twice: the second call starts from the factors the first left in `data`; M stays.
            forward_dynamics(&model, &mut data, &q, &qd, &tau, &loads, &mut back).unwrap();
            assert_eq!(data.mass, m, "{name}: forward dynamics changed M");
            let err = (DVector::from_column_slice(&back) - DVector::from_column_slice(&qdd)).norm();
            assert!(
                err <= 1e-9 * DVector::from_column_slice(&qdd).norm(),
                "{name}: FD(ID) error {err:e}"
            );
        }
    }

    #[test]
    fn every_factorisation_inverts_the_inverse_dynamics() {
        for n in [5, LARGE + 12] {
            check(&format!("chain {n}"), &urdf(n, |i| i - 1, None), Structure::Chain);
            // Two branches from the first link.
            let half = n / 2;
            let tree = urdf(n, |i| if i == half + 1 { 1 } else { i - 1 }, None);
            check(&format!("tree {n}"), &tree, Structure::Tree);
            check(
                &format!("mimic chain {n}"),
                &urdf(n, |i| i - 1, Some(4)),
                Structure::Mimic,
            );
        }
    }

    #[test]
    fn a_massless_leaf_is_reported() {
        // On the first link (a tree) and on the last (a chain), short and long.
        for (n, on) in [(3, 1), (3, 3), (LARGE + 2, 1), (LARGE + 2, LARGE + 2)] {
            let tip = format!(
                "<link name=\"tip\"/><joint name=\"jt\" type=\"continuous\"><parent link=\"l{on}\"/>\
                 <child link=\"tip\"/><axis xyz=\"0 0 1\"/></joint></robot>"
            );
            let text = urdf(n, |i| i - 1, None).replace("</robot>", &tip);
            let model = crate::parsers::urdf::parse(&text, "leaf").unwrap();
            let nv = model.nv();
            let mut data = Data::new(&model);
            let mut out = vec![0.0; nv];
            let z = vec![0.0; nv];
            let err = forward_dynamics(&model, &mut data, &z, &z, &z, &Loads::default(), &mut out).unwrap_err();
            assert!(err.to_string().contains("jt"), "{err}");
        }
    }
}
