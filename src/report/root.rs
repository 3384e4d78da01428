//! The free base's columns of `trajectory.csv`: the root link's pose (position, unit quaternion
//! scalar last, as Pinocchio writes a free-flyer configuration), its twist (the root origin's
//! linear velocity and the angular velocity, world axes, unlike Pinocchio's local frame) and
//! its acceleration (the root origin's and the angular, world axes), from which the base rows of
//! the equations of motion can be recomputed without evasolve.

use crate::algorithm::kinematics;
use crate::multibody::base;
use crate::multibody::data::Data;
use crate::multibody::model::Model;

/// The column names, in order.
pub const COLUMNS: [&str; 19] = [
    "root.x", "root.y", "root.z", "root.qx", "root.qy", "root.qz", "root.qw", "root.vx", "root.vy", "root.vz",
    "root.wx", "root.wy", "root.wz", "root.ax", "root.ay", "root.az", "root.dwx", "root.dwy", "root.dwz",
];

/// Appends the root's columns at `(q, qd, qdd)` of a free model.
pub fn push(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut Vec<f64>) {
    kinematics::accelerations(model, data, q, qd, qdd);
    let root = model.base_dofs - 1;
    let p = data.pose[root].pos;
    let quat = base::root_quaternion(q);
    let (v, w) = (data.vel[root], data.omega[root]);
    let (a, dw) = (data.acc[root], data.alpha[root]);
    out.extend_from_slice(&[p.x, p.y, p.z]);
    out.extend_from_slice(&quat);
    for x in [v, w, a, dw] {
        out.extend_from_slice(&[x.x, x.y, x.z]);
    }
}

/// How far a free base drifted over the run: the root's largest rotation from its start
/// attitude (and when), the whole-body centre of mass's largest displacement (and when), and
/// the largest change of the spatial momentum about the world origin against the largest
/// momentum any one body carried (the relative drift a conserving solve keeps at rounding level).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    /// Rad, and s.
    pub attitude: (f64, f64),
    /// M, and s.
    pub com: (f64, f64),
    /// N s and N m s.
    pub linear_momentum: f64,
    pub angular_momentum: f64,
    /// The largest |p| + |L| of one body over the run (N s + N m s), the scale of the drift.
    pub momentum_scale: f64,
}

impl Drift {
    /// The momentum's relative drift: (|dp| + |dL|) / scale (0 when nothing moved).
    pub fn relative_momentum(&self) -> f64 {
        let d = self.linear_momentum + self.angular_momentum;
        if self.momentum_scale > 0.0 {
            d / self.momentum_scale
        } else {
            d
        }
    }
}

/// The drift of `sol`'s free base on `model`, `None` for a fixed base.
pub fn drift(model: &Model, sol: &crate::solve::Solution) -> Option<Drift> {
    if !model.is_free() || sol.is_empty() {
        return None;
    }
    let n = sol.nv;
    let mut data = Data::new(model);
    let mut out = Drift {
        attitude: (0.0, 0.0),
        com: (0.0, 0.0),
        linear_momentum: 0.0,
        angular_momentum: 0.0,
        momentum_scale: 0.0,
    };
    let (mut com0, mut h0) = (nalgebra::Vector3::zeros(), nalgebra::Vector6::zeros());
    for k in 0..sol.len() {
        let (q, qd) = (&sol.q[k * n..(k + 1) * n], &sol.qd[k * n..(k + 1) * n]);
        kinematics::velocities(model, &mut data, q, qd);
        let com = kinematics::center_of_mass(model, &data);
        let h = crate::algorithm::momentum::momentum(model, &data);
        for i in 0..model.bodies.len() {
            let hb = crate::algorithm::momentum::body_inertia(model, &data, i)
                * crate::algorithm::momentum::body_velocity(&data, i);
            let size = hb.fixed_rows::<3>(0).norm() + hb.fixed_rows::<3>(3).norm();
            out.momentum_scale = out.momentum_scale.max(size);
        }
        if k == 0 {
            (com0, h0) = (com, h);
        }
        let t = sol.time[k];
        let turn = base::attitude_change(&sol.q[..n], q);
        if turn > out.attitude.0 {
            out.attitude = (turn, t);
        }
        let moved = (com - com0).norm();
        if moved > out.com.0 {
            out.com = (moved, t);
        }
        let dh = h - h0;
        out.linear_momentum = out.linear_momentum.max(dh.fixed_rows::<3>(0).norm());
        out.angular_momentum = out.angular_momentum.max(dh.fixed_rows::<3>(3).norm());
    }
    Some(out)
}

/// The drift as summary.json's `free_base` entry (`null` for a fixed base).
pub fn drift_json(model: &Model, sol: &crate::solve::Solution) -> serde_json::Value {
    match drift(model, sol) {
        None => serde_json::Value::Null,
        Some(d) => serde_json::json!({
            "attitude_drift_deg": d.attitude.0.to_degrees(),
            "attitude_drift_time": d.attitude.1,
            "com_drift": d.com.0,
            "com_drift_time": d.com.1,
            "linear_momentum_drift": d.linear_momentum,
            "angular_momentum_drift": d.angular_momentum,
            "momentum_relative_drift": d.relative_momentum(),
            "units": {"attitude_drift_deg": "deg", "attitude_drift_time": "s", "com_drift": "m", "com_drift_time": "s",
                      "linear_momentum_drift": "N s", "angular_momentum_drift": "N m s (about the world origin)",
                      "momentum_relative_drift": "1 (of the largest momentum one body carried)"},
        }),
    }
}

/// The drift as the report's lines (empty for a fixed base).
pub fn drift_lines(model: &Model, sol: &crate::solve::Solution) -> String {
    match drift(model, sol) {
        None => String::new(),
        // Contacts push on the body: its momentum is not conserved, so its drift means nothing.
        Some(d) if !sol.contact.is_empty() => format!(
            "free base: attitude drift {:.2} deg at t = {:.2} s; centre of mass drift {:.3e} m; momentum not conserved (the contacts hold the body)\n",
            d.attitude.0.to_degrees(),
            d.attitude.1,
            d.com.0,
        ),
        Some(d) => format!(
            "free base: attitude drift {:.2} deg at t = {:.2} s; centre of mass drift {:.3e} m; momentum drift {:.1e} (relative)\n",
            d.attitude.0.to_degrees(),
            d.attitude.1,
            d.com.0,
            d.relative_momentum()
        ),
    }
}
