//! The task rows of one end-effector among several: its frame Jacobian over the selected rows,
//! with the rotational rows mapped as [`crate::ik::redundancy`] maps them (`J_l^-1(e) E J_w`, so
//! that a subset of `rx`, `ry`, `rz` controls exactly those components of the rotation vector
//! `e = log(R_d R^T)`), its commanded velocity `xi` and error `e`, and their time derivatives
//! along the motion. [`crate::ik::priority`] stacks or orders these blocks.

use nalgebra::{Matrix3, Matrix3xX, Matrix6xX, Vector3, Vector6};

use crate::algorithm::kinematics::{self, Data};
use crate::ik::effector::Effector;
use crate::ik::free_base::{self, FreeBase};
use crate::ik::path::Target;
use crate::multibody::model::Model;
use crate::spatial::{inv_left_jacobian, rotation_log};

/// One end-effector's rows and their scratch, allocated once.
#[derive(Debug, Clone)]
pub struct EffectorRows {
    pub effector: Effector,
    /// Whether a rotational row is selected (the orientation error matters).
    rotation_rows: bool,
    /// The six task rows (linear rows of the frame Jacobian, mapped rotational rows) and their
    /// derivative; the frame's angular rows `J_w`.
    pub jac: Matrix6xX<f64>,
    pub jdot: Matrix6xX<f64>,
    jw: Matrix3xX<f64>,
    rel: Matrix3<f64>,
    jinv: Matrix3<f64>,
    e_rot: Vector3<f64>,
    /// The target of the last evaluation.
    pub target: Target,
    /// Commanded task velocity and task error of the last evaluation (six entries each).
    pub xi: Vector6<f64>,
    pub e: Vector6<f64>,
    /// Their derivatives along the motion, after [`EffectorRows::rate`].
    pub xi_dot: Vector6<f64>,
    pub e_dot: Vector6<f64>,
}

impl EffectorRows {
    pub fn new(effector: &Effector, n: usize) -> EffectorRows {
        EffectorRows {
            rotation_rows: effector.rows.iter().any(|&r| r >= 3),
            effector: effector.clone(),
            jac: Matrix6xX::zeros(n),
            jdot: Matrix6xX::zeros(n),
            jw: Matrix3xX::zeros(n),
            rel: Matrix3::identity(),
            jinv: Matrix3::identity(),
            e_rot: Vector3::zeros(),
            target: effector.target(0.0),
            xi: Vector6::zeros(),
            e: Vector6::zeros(),
            xi_dot: Vector6::zeros(),
            e_dot: Vector6::zeros(),
        }
    }

    /// The rows, velocity and error at time `t` on the poses in `data` (with a free base, on
    /// the generalised Jacobian of `free`).
    pub fn evaluate(&mut self, model: &Model, data: &Data, t: f64, free: Option<&FreeBase>) {
        self.target = self.effector.target(t);
        let frame = self.effector.frame;
        free_base::jacobian(free, model, data, frame, &mut self.jac);
        let target = &self.target;
        let (e_pos, xi_rot) = if self.rotation_rows {
            let pose = kinematics::frame_pose(model, data, frame);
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
            let p = kinematics::frame_position(model, data, frame);
            (target.pos - p, target.omega)
        };
        self.xi = Vector6::new(target.vel.x, target.vel.y, target.vel.z, xi_rot.x, xi_rot.y, xi_rot.z);
        self.e = Vector6::new(e_pos.x, e_pos.y, e_pos.z, self.e_rot.x, self.e_rot.y, self.e_rot.z);
    }

    /// The errors over the selected position rows (m) and rotational rows (rad).
    pub fn errors(&self) -> (f64, f64) {
        let (mut p, mut o) = (0.0, 0.0);
        for &r in &self.effector.rows {
            if r < 3 {
                p += self.e[r] * self.e[r];
            } else {
                o += self.e[r] * self.e[r];
            }
        }
        (p.sqrt(), o.sqrt())
    }

    /// The full rotation angle between the target and the achieved orientation (rad).
    pub fn rotation_angle(&self) -> f64 {
        self.e_rot.norm()
    }

    /// The derivatives of the rows, the velocity and the error along the motion at joint rates
    /// `qd`, on the velocities in `data` (of the frame's chain at least). For the rotational
    /// rows `M J_w` with `M = J_l^-1(e) E`: `M' J_w + M J_w'`, where
    /// `M' = D(e)[e'] E + J_l^-1(e) [w_d - E w]x E` (`redundancy::RowRates`).
    pub fn rate(&mut self, model: &Model, data: &Data, qd: &[f64], free: Option<&mut FreeBase>) {
        free_base::jacobian_dot(free, model, data, self.effector.frame, &mut self.jdot);
        let (xi_dot, e_dot) = crate::ik::redundancy::RowRates {
            jac: &self.jac,
            jw: &self.jw,
            rel: &self.rel,
            jinv: &self.jinv,
            e_rot: &self.e_rot,
            rotation_rows: self.rotation_rows,
        }
        .rates(&mut self.jdot, qd, &self.target);
        self.xi_dot = xi_dot;
        self.e_dot = e_dot;
    }
}
