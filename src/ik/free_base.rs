//! Free-floating redundancy resolution: the one hook through which every resolver
//! ([`crate::ik::redundancy`], [`crate::ik::priority`] with [`crate::ik::effector_rows`]) works
//! on a free base unchanged.
//!
//! With no external wrench the base conserves the whole body's spatial momentum
//! (`h = A qd`, [`crate::algorithm::momentum`]); from rest, `A_b qd_b + A_m qd_m = 0`, so the
//! base rates follow the joint rates, `qd_b = B qd_m` with `B = -A_b^-1 A_m`. A frame's world
//! velocity is then `J_b qd_b + J_m qd_m = (J_m + J_b B) qd_m`: the generalised Jacobian
//! (Umetani and Yoshida 1989; SpaceDyn's `GJ = Jm - Js Hs^-1 Hm`, here with the momentum
//! matrix, whose base block `A_b = Ic S_b` is the base rows of M up to `S_b^T`). The resolvers
//! see it with the base columns zero, so they leave the base rates to this module, which
//! fills them after every solve. Its exact time derivative
//! `J_m' + J_b' B + J_b B'`, `B' = -A_b^-1 (A_m' + A_b' B)`, keeps the consistent accelerations
//! exact, and the base accelerations `qdd_b = B qdd_m + B' qd_m` are the base rows of the
//! equations of motion with zero base wrench, `M_bb qdd_b + M_bm qdd_m + h_b = 0`.

use nalgebra::{Matrix6, Matrix6xX};

use crate::algorithm::kinematics::{self, Data};
use crate::algorithm::momentum::{self, Scratch};
use crate::multibody::model::Model;

/// The base map `B` and its rate for one free model, with their scratch, allocated once.
#[derive(Debug, Clone)]
pub struct FreeBase {
    nb: usize,
    scratch: Scratch,
    a: Matrix6xX<f64>,
    a_dot: Matrix6xX<f64>,
    /// `B` and `B'` over all columns (the base columns zero).
    map: Matrix6xX<f64>,
    map_dot: Matrix6xX<f64>,
    ab_inv: Matrix6<f64>,
    /// The raw frame Jacobian, for the derivative's `J_b B'` term.
    raw: Matrix6xX<f64>,
    /// False when `A_b` is singular at the last placement (the base's rotation chart).
    regular: bool,
}

impl FreeBase {
    /// The hook for `model`, `None` for a fixed base.
    pub fn new(model: &Model) -> Option<FreeBase> {
        if !model.is_free() {
            return None;
        }
        let n = model.nv();
        let z = || Matrix6xX::zeros(n);
        Some(FreeBase {
            nb: model.base_dofs,
            scratch: Scratch::new(model),
            a: z(),
            a_dot: z(),
            map: z(),
            map_dot: z(),
            ab_inv: Matrix6::identity(),
            raw: z(),
            regular: true,
        })
    }

    /// False when the base's momentum block was singular at the last [`FreeBase::place`].
    pub fn regular(&self) -> bool {
        self.regular
    }

    /// Places every body at `q` and computes `B`.
    pub fn place(&mut self, model: &Model, data: &mut Data, q: &[f64]) {
        kinematics::positions(model, data, q);
        momentum::momentum_matrix(model, data, &mut self.scratch, &mut self.a, None);
        let ab: Matrix6<f64> = self.a.fixed_columns::<6>(0).into_owned();
        match ab.try_inverse() {
            Some(inv) => {
                self.ab_inv = inv;
                self.regular = true;
            }
            None => {
                self.ab_inv = Matrix6::zeros();
                self.regular = false;
            }
        }
        self.map.fill(0.0);
        for k in self.nb..model.nv() {
            let col = -(self.ab_inv * self.a.column(k));
            self.map.set_column(k, &col);
        }
    }

    /// `B'` along the rates `qd` (base rates filled), on the poses of [`FreeBase::place`].
    pub fn rate(&mut self, model: &Model, data: &mut Data, qd: &[f64]) {
        kinematics::velocities_at_poses(model, data, qd);
        let a_dot = Some(&mut self.a_dot);
        momentum::momentum_matrix(model, data, &mut self.scratch, &mut self.a, a_dot);
        let ab_dot: Matrix6<f64> = self.a_dot.fixed_columns::<6>(0).into_owned();
        self.map_dot.fill(0.0);
        for k in self.nb..model.nv() {
            let col = -(self.ab_inv * (self.a_dot.column(k) + ab_dot * self.map.column(k)));
            self.map_dot.set_column(k, &col);
        }
    }

    /// Adds `jb * B` to the joint columns of `jac` and zeroes its base columns.
    fn fold(&self, jb: &Matrix6<f64>, map: &Matrix6xX<f64>, jac: &mut Matrix6xX<f64>) {
        for k in self.nb..jac.ncols() {
            let add = jb * map.column(k);
            let mut c = jac.column_mut(k);
            c += add;
        }
    }

    /// The generalised Jacobian of frame `f` into `jac` (poses of [`FreeBase::place`]).
    pub fn jacobian(&self, model: &Model, data: &Data, f: usize, jac: &mut Matrix6xX<f64>) {
        kinematics::frame_jacobian(model, data, f, jac);
        let jb: Matrix6<f64> = jac.fixed_columns::<6>(0).into_owned();
        self.fold(&jb, &self.map, jac);
        jac.fixed_columns_mut::<6>(0).fill(0.0);
    }

    /// The time derivative of the generalised Jacobian of frame `f` into `jdot` (after
    /// [`FreeBase::rate`]).
    pub fn jacobian_dot(&mut self, model: &Model, data: &Data, f: usize, jdot: &mut Matrix6xX<f64>) {
        kinematics::frame_jacobian_dot(model, data, f, jdot);
        kinematics::frame_jacobian(model, data, f, &mut self.raw);
        let jb_dot: Matrix6<f64> = jdot.fixed_columns::<6>(0).into_owned();
        let jb: Matrix6<f64> = self.raw.fixed_columns::<6>(0).into_owned();
        self.fold(&jb_dot, &self.map, jdot);
        self.fold(&jb, &self.map_dot, jdot);
        jdot.fixed_columns_mut::<6>(0).fill(0.0);
    }

    /// The base rates `qd_b = B qd_m` into `qd[0..6]`.
    pub fn base_rates(&self, qd: &mut [f64]) {
        let mut v = nalgebra::Vector6::zeros();
        for k in self.nb..qd.len() {
            v += self.map.column(k) * qd[k];
        }
        qd[..6].copy_from_slice(v.as_slice());
    }

    /// The base accelerations `qdd_b = B qdd_m + B' qd_m` into `qdd[0..6]`.
    pub fn base_accelerations(&self, qd: &[f64], qdd: &mut [f64]) {
        let mut v = nalgebra::Vector6::zeros();
        for k in self.nb..qd.len() {
            v += self.map.column(k) * qdd[k] + self.map_dot.column(k) * qd[k];
        }
        qdd[..6].copy_from_slice(v.as_slice());
    }
}

/// The frame Jacobian the resolvers use: the generalised one with a free base, the ordinary one
/// without.
pub fn jacobian(free: Option<&FreeBase>, model: &Model, data: &Data, f: usize, jac: &mut Matrix6xX<f64>) {
    match free {
        Some(fb) => fb.jacobian(model, data, f, jac),
        None => kinematics::frame_jacobian(model, data, f, jac),
    }
}

/// Its time derivative.
pub fn jacobian_dot(free: Option<&mut FreeBase>, model: &Model, data: &Data, f: usize, jdot: &mut Matrix6xX<f64>) {
    match free {
        Some(fb) => fb.jacobian_dot(model, data, f, jdot),
        None => kinematics::frame_jacobian_dot(model, data, f, jdot),
    }
}
