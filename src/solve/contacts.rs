//! The contacts' share of the load at a sample: Kane's torques become the split of
//! [`crate::algorithm::contact_split`] between the joints and the contacts, with the task's
//! capacities (at the sample's joint values) and suit torques. On a fixed base the root weld is
//! one more support ([`Support`]), its reaction without contacts from the interface pass; on a
//! free base its six coordinates are unactuated.

use nalgebra::{DMatrix, Matrix6xX, Vector6};

use crate::algorithm::contact_split::{self, ContactKind, ContactSplit, Problem, Support};
use crate::algorithm::interface_loads::Wrench;
use crate::algorithm::kinematics::Data;
use crate::task::Task;

/// The split's workspace for one task, allocated once.
#[derive(Debug, Clone)]
pub struct ContactWork {
    pub split: ContactSplit,
    pairs: Vec<(usize, ContactKind)>,
    jac: DMatrix<f64>,
    scratch: Matrix6xX<f64>,
    transfer: DMatrix<f64>,
    capacity: Vec<(f64, f64)>,
    suit: Vec<f64>,
    joints: Vec<Wrench>,
}

impl ContactWork {
    /// The workspace for `task`, `None` without contacts.
    pub fn new(task: &Task) -> Option<ContactWork> {
        if task.contacts.is_empty() {
            return None;
        }
        let model = &task.model;
        let n = model.nv();
        let pairs: Vec<(usize, ContactKind)> = task.contacts.iter().map(|c| (c.frame, c.kind)).collect();
        let m = pairs.iter().map(|p| p.1.rows()).sum();
        let actuated: Vec<bool> = (0..n).map(|d| d >= model.base_dofs).collect();
        Some(ContactWork {
            split: ContactSplit::new(&actuated, m),
            pairs,
            jac: DMatrix::zeros(m, n),
            scratch: Matrix6xX::zeros(n),
            transfer: DMatrix::zeros(6, m),
            capacity: vec![(0.0, 0.0); n],
            suit: vec![0.0; n],
            joints: vec![Wrench::default(); task.interfaces.len()],
        })
    }

    /// Contact rows (the length of [`ContactSplit::lambda`]).
    pub fn rows(&self) -> usize {
        self.split.rows()
    }

    /// After Kane's pass on `data` at `(q, qd)` with the task's loads, which left `tau`: the
    /// split into `tau` (the joints' share) and `self.split.lambda`. Returns what the contacts
    /// could not hold ([`ContactSplit::unbalanced`]) relative to the largest of Kane's torques
    /// (1 N m at least). Allocates nothing.
    pub fn apply(&mut self, task: &Task, data: &Data, q: &[f64], qd: &[f64], tau: &mut [f64]) -> f64 {
        let model = &task.model;
        contact_split::contact_jacobian(model, data, &self.pairs, &mut self.scratch, &mut self.jac);
        for d in 0..model.nv() {
            self.capacity[d] = task.capacity.at(d, q[d]).unwrap_or((0.0, 0.0));
            self.suit[d] = if d < model.base_dofs {
                0.0
            } else {
                task.suit.torque(d, q[d], qd[d])
            };
        }
        let w0 = if model.is_free() {
            Vector6::zeros()
        } else {
            let root = task.interfaces.compute(model, data, &task.loads, &mut self.joints);
            // The root link of a fixed base is the world's frame: its origin is the world's.
            let origin = nalgebra::Vector3::zeros();
            contact_split::root_transfer(model, data, &self.pairs, &origin, &mut self.transfer);
            Vector6::new(
                root.force.x,
                root.force.y,
                root.force.z,
                root.moment.x,
                root.moment.y,
                root.moment.z,
            )
        };
        let support = (!model.is_free()).then_some(Support {
            w0: &w0,
            transfer: &self.transfer,
        });
        let problem = Problem {
            tau0: tau,
            jacobian: &self.jac,
            capacity: &self.capacity,
            suit: &self.suit,
            support,
        };
        let scale = tau.iter().fold(1.0f64, |a, t| a.max(t.abs()));
        self.split.solve(&problem, task.contact_split);
        tau.copy_from_slice(&self.split.tau);
        self.split.unbalanced / scale
    }
}
