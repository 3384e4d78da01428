//! `Data`: the scratch space one computation writes into, sized for one [`Model`] and allocated
//! once, so that the engines' per-sample loops allocate nothing. Everything that never changes
//! during a motion (the tree, inertias, parents, the mass-matrix pattern) lives in the
//! [`Model`]; everything a pass computes lives here, as Pinocchio keeps `Model` and `Data`
//! apart.

use nalgebra::{DMatrix, Vector3};

use crate::multibody::model::Model;
use crate::spatial::{Pose, Sym3};

/// Per-computation scratch for one model ([`Data::new`]), reused from call to call.
#[derive(Debug, Clone)]
pub struct Data {
    /// Body frames in the world.
    pub pose: Vec<Pose>,
    /// World joint axes.
    pub axis: Vec<Vector3<f64>>,
    /// Angular velocity of each body.
    pub omega: Vec<Vector3<f64>>,
    /// Velocity of each body origin.
    pub vel: Vec<Vector3<f64>>,
    /// Angular acceleration of each body.
    pub alpha: Vec<Vector3<f64>>,
    /// Acceleration of each body origin.
    pub acc: Vec<Vector3<f64>>,
    /// World centre of mass of each body.
    pub com: Vec<Vector3<f64>>,
    /// Kane: total force and moment (about the body origin) of each subtree.
    pub(crate) force: Vec<Vector3<f64>>,
    pub(crate) moment: Vec<Vector3<f64>>,
    /// Composite rigid-body inertias about the world origin: mass, first moment, rotational.
    pub(crate) ic_mass: Vec<f64>,
    pub(crate) ic_first: Vec<Vector3<f64>>,
    pub(crate) ic_rot: Vec<Sym3>,
    /// Unit motion of each joint at the world origin: (angular, linear velocity).
    pub(crate) motion: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Joint-space mass matrix M(q) (filled by [`crate::algorithm::mass_matrix::mass_matrix`]; forward
    /// dynamics leaves it as it was and factorises into `factor`).
    pub mass: DMatrix<f64>,
    /// The `L^T D L` factors of M left by [`crate::algorithm::forward_dynamics::forward_dynamics`]
    /// (column-major nv x nv, [`crate::linalg::tree_cholesky`]), as Pinocchio's `data.U`, `data.D`.
    pub(crate) factor: Vec<f64>,
    /// Working memory of the blocked factorisation of large mass matrices.
    pub(crate) factor_scratch: Vec<std::mem::MaybeUninit<u8>>,
    /// Generalised-force scratch of length nv.
    pub(crate) tau_tmp: Vec<f64>,
    pub(crate) zeros: Vec<f64>,
    /// Sine and cosine of each body's joint value (the value itself for prismatic joints).
    pub(crate) trig: Vec<(f64, f64)>,
}

impl Data {
    /// Scratch sized for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.bodies.len();
        let nv = model.nv();
        let v3 = vec![Vector3::zeros(); n];
        Data {
            pose: vec![Pose::IDENTITY; n],
            axis: v3.clone(),
            omega: v3.clone(),
            vel: v3.clone(),
            alpha: v3.clone(),
            acc: v3.clone(),
            com: v3.clone(),
            force: v3.clone(),
            moment: v3.clone(),
            ic_mass: vec![0.0; n],
            ic_first: v3,
            ic_rot: vec![Sym3::default(); n],
            motion: vec![(Vector3::zeros(), Vector3::zeros()); n],
            mass: DMatrix::zeros(nv, nv),
            factor: vec![0.0; nv * nv],
            factor_scratch: vec![std::mem::MaybeUninit::uninit(); crate::linalg::tree_cholesky::scratch_bytes(nv)],
            tau_tmp: vec![0.0; nv],
            zeros: vec![0.0; nv],
            trig: vec![(0.0, 0.0); n],
        }
    }
}
