//! The loads of a Kane pass on a grasp task: the task's own, with the payload's push back on
//! each hand from the solved grip wrenches.

use nalgebra::{Vector3, Vector6};

use crate::algorithm::contact_split::ContactKind;

use crate::algorithm::kane::{Loads, Wrench};
use crate::grasp::Grasp;
use crate::solve::Solution;

/// The task's loads with the payload's push back on each hand, `-w_i`, as the last external
/// loads: what a Kane pass needs for the base reaction and the interface loads of a grasp task
/// (the tree alone does not carry the payload).
#[derive(Debug, Clone)]
pub struct GripLoads {
    /// The task's loads, followed by one wrench per hand once [`GripLoads::set`] has run.
    pub loads: Loads,
    /// The task's own external loads.
    own: usize,
    /// The hands' frames, in the grasp's order.
    hands: Vec<usize>,
    /// The contacts' frames and kinds ([`crate::task::contacts`]), whose wrenches from the
    /// world (`sol.contact`) are loads on the tree too.
    contacts: Vec<(usize, ContactKind)>,
}

impl GripLoads {
    /// A task's `loads`, with room for the hands of its `grasp` (none without one).
    pub fn new(loads: &Loads, grasp: Option<&Grasp>) -> GripLoads {
        let hands: Vec<usize> = grasp.iter().flat_map(|g| g.hands.iter().map(|h| h.frame)).collect();
        let mut loads = loads.clone();
        let own = loads.external.len();
        loads.external.reserve_exact(hands.len());
        GripLoads {
            loads,
            own,
            hands,
            contacts: Vec::new(),
        }
    }

    /// A task's loads with its grasp's hands and its contacts.
    pub fn of_task(task: &crate::task::Task) -> GripLoads {
        let mut g = GripLoads::new(&task.loads, task.grasp.as_ref());
        g.contacts = task.contacts.iter().map(|c| (c.frame, c.kind)).collect();
        g.loads.external.reserve_exact(g.contacts.len());
        g
    }

    /// Sets the loads of sample `k` of `sol`: the hands' from its grip wrenches and the
    /// contacts' from its contact wrenches; allocates nothing.
    pub fn set_sample(&mut self, sol: &Solution, k: usize) -> &Loads {
        let h = self.hands.len();
        self.set(&sol.grip[k * h..(k + 1) * h]);
        let m: usize = self.contacts.iter().map(|c| c.1.rows()).sum();
        if m == 0 {
            return &self.loads;
        }
        let lambda = &sol.contact[k * m..(k + 1) * m];
        let mut row = 0;
        for &(frame, kind) in &self.contacts {
            let l = &lambda[row..row + kind.rows()];
            let moment = if kind == ContactKind::Weld {
                Vector3::new(l[3], l[4], l[5])
            } else {
                Vector3::zeros()
            };
            self.loads.external.push(Wrench {
                frame,
                force: Vector3::new(l[0], l[1], l[2]),
                moment,
            });
            row += kind.rows();
        }
        &self.loads
    }

    /// Number of hands.
    pub fn hands(&self) -> usize {
        self.hands.len()
    }

    /// The hands' frames.
    pub fn frames(&self) -> &[usize] {
        &self.hands
    }

    /// Sets the hands' loads from the grip wrenches `grip` of one sample (hand i on the
    /// payload); allocates nothing.
    pub fn set(&mut self, grip: &[Vector6<f64>]) -> &Loads {
        self.loads.external.truncate(self.own);
        for (&frame, w) in self.hands.iter().zip(grip) {
            self.loads.external.push(Wrench {
                frame,
                force: -w.fixed_rows::<3>(0).into_owned(),
                moment: -w.fixed_rows::<3>(3).into_owned(),
            });
        }
        &self.loads
    }

    /// The grip wrenches of sample `k` of `sol`.
    pub fn grip_of<'a>(&self, sol: &'a Solution, k: usize) -> &'a [Vector6<f64>] {
        let h = self.hands.len();
        &sol.grip[k * h..(k + 1) * h]
    }
}
