//! A payload held by several hands: a closed kinematic chain that a URDF tree cannot hold.
//!
//! The payload is a free rigid body. Its centre of mass follows a path and its orientation is
//! held or follows the path's own turn ([`Payload`]); each hand stays rigidly attached at its
//! initial pose relative to the payload, so each hand's target is a frame carried by the payload
//! ([`crate::ik::path::Path::Carried`]). The dynamics close the loop in three steps:
//!
//! 1. [`payload::Payload::required_wrench`]: the wrench the hands together must apply to the payload,
//!    `m (a_c - g)` and `I alpha + w x I w` about its centre of mass (Newton-Euler, world axes);
//! 2. [`split`]: how the hands share it. With `w_i` the wrench hand i exerts on the payload
//!    (force, moment about the hand frame's origin `p_i`, world axes) and the grasp matrix
//!    `G = [G_1 .. G_k]`, `G_i = [I 0; [p_i - c]x I]`, the equilibrium is `G w = W`; the split
//!    is the least-norm solution `w = G^+ W` (or the least `sum_i rho_i |w_i|^2` for weights
//!    `rho_i`), to which an internal squeeze along the line between two hands may be added: it
//!    lies in the null space of G;
//! 3. [`torques`]: `tau = ID(q, qd, qdd) + sum_i J_i^T w_i`, with `ID` the robot's own inverse
//!    dynamics and `J_i` hand i's frame Jacobian (the payload pushes back on hand i with `-w_i`).

pub mod payload;
pub mod split;
pub mod torques;

use nalgebra::{Matrix3, Vector3, Vector6};

pub use payload::Payload;

use crate::algorithm::kinematics::{self, Data};
use crate::multibody::model::Model;

/// One hand of a grasp: its frame, and where it holds the payload.
#[derive(Debug, Clone, PartialEq)]
pub struct Hand {
    /// The hand's frame (a URDF link).
    pub frame: usize,
    /// The frame's origin in the payload's axes, from the payload's centre of mass.
    pub offset: Vector3<f64>,
    /// The frame's orientation in the payload's axes: `R_hand = R_payload rot`.
    pub rot: Matrix3<f64>,
}

/// A payload held by several hands.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    pub payload: Payload,
    pub hands: Vec<Hand>,
    /// Each hand's weight in the split (1 for all unless given): a larger weight gives that hand
    /// a smaller share.
    pub weights: Vec<f64>,
    /// Internal squeeze (N) between the first two hands, pressing them into the payload when
    /// positive.
    pub squeeze: f64,
    /// The payload's box sides along its axes (m), when the task gives them (`box`): what the
    /// animation draws; the dynamics use the inertia.
    pub sides: Option<Vector3<f64>>,
}

impl Grasp {
    /// A grasp of `payload` by the frames `hands` (at most [`split::MAX_HANDS`]), each attached
    /// where it is at `q0`.
    pub fn new(model: &Model, q0: &[f64], payload: Payload, hands: &[usize]) -> Grasp {
        assert!(hands.len() <= split::MAX_HANDS, "at most {} hands", split::MAX_HANDS);
        let mut data = Data::new(model);
        kinematics::positions(model, &mut data, q0);
        let hands = hands
            .iter()
            .map(|&f| {
                let pose = kinematics::frame_pose(model, &data, f);
                Hand {
                    frame: f,
                    offset: payload.rot0.tr_mul(&(pose.pos - payload.com0)),
                    rot: payload.rot0.tr_mul(&pose.rot),
                }
            })
            .collect::<Vec<_>>();
        Grasp {
            payload,
            weights: vec![1.0; hands.len()],
            hands,
            squeeze: 0.0,
            sides: None,
        }
    }

    /// The path of hand `i`: a frame carried by the payload.
    pub fn hand_path(&self, i: usize) -> crate::ik::path::Path {
        crate::ik::path::Path::Carried {
            body: Box::new(self.payload.path.clone()),
            body_rot0: self.payload.rot0,
            offset: self.hands[i].offset,
        }
    }

    /// The hands' wrenches on the payload at time `t`, into `out` (one per hand): the payload's
    /// required wrench under `gravity`, split among the hands where the payload puts them.
    pub fn grip(&self, t: f64, gravity: &Vector3<f64>, out: &mut [Vector6<f64>]) {
        let m = self.payload.path.at(t, &self.payload.rot0);
        let wrench = self.payload.required_wrench(&m, gravity);
        let mut points = [Vector3::zeros(); split::MAX_HANDS];
        for (p, h) in points.iter_mut().zip(&self.hands) {
            *p = m.pos + m.rot * h.offset;
        }
        let k = self.hands.len();
        split::split(&points[..k], &m.pos, &wrench, &self.weights, out);
        if self.squeeze != 0.0 && k >= 2 {
            split::add_squeeze(&points[0], &points[1], self.squeeze, out);
        }
    }

    /// Adds `sum_i J_i^T w_i` to `tau` on the poses in `data` (from the sample's kinematics).
    pub fn add_torques(&self, model: &Model, data: &Data, grip: &[Vector6<f64>], tau: &mut [f64]) {
        for (h, w) in self.hands.iter().zip(grip) {
            torques::add_jacobian_transpose(model, data, h.frame, w, tau);
        }
    }
}
