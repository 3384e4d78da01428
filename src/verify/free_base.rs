//! The free base's check on the dynamic replay: forward dynamics of the whole free body under
//! the solved joint torques (zero on the base coordinates, which are unactuated) must keep the
//! spatial momentum it starts with. The momentum is summed body by body
//! ([`crate::algorithm::momentum::momentum`]), not through the momentum matrix the resolver
//! used, at every replayed sample.

use super::Check;
use crate::algorithm::kinematics::{self, Data};
use crate::algorithm::momentum;
use crate::task::Task;

/// The momentum's relative drift tolerance over the run.
pub const MOMENTUM_RELATIVE: f64 = 1e-9;

const NAME: &str = "dynamic replay: free-base momentum drift, relative to the largest body momentum";

/// The check on the replayed states `q`, `qd` (flat, samples x nv); not run when the dynamic
/// replay did not run.
pub fn momentum_check(task: &Task, q: &[f64], qd: &[f64], data: &mut Data) -> Check {
    let model = &task.model;
    let n = model.nv();
    if q.is_empty() {
        return Check {
            not_run: Some("the dynamic replay did not run".into()),
            ..Check::measured(NAME, 0.0, MOMENTUM_RELATIVE, "")
        };
    }
    let (mut h0, mut worst, mut scale) = (nalgebra::Vector6::zeros(), 0.0f64, 0.0f64);
    for k in 0..q.len() / n {
        kinematics::velocities(model, data, &q[k * n..(k + 1) * n], &qd[k * n..(k + 1) * n]);
        let h = momentum::momentum(model, data);
        for i in 0..model.bodies.len() {
            let hb = momentum::body_inertia(model, data, i) * momentum::body_velocity(data, i);
            scale = scale.max(hb.fixed_rows::<3>(0).norm() + hb.fixed_rows::<3>(3).norm());
        }
        if k == 0 {
            h0 = h;
        }
        let dh = h - h0;
        worst = worst.max(dh.fixed_rows::<3>(0).norm() + dh.fixed_rows::<3>(3).norm());
    }
    let value = if scale > 0.0 { worst / scale } else { worst };
    Check::measured(NAME, value, MOMENTUM_RELATIVE, "")
}
