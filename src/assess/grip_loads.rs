//! The loads of a Kane pass on a grasp task: the task's own, with the payload's push back on
//! each hand from the solved grip wrenches.

use nalgebra::Vector6;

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
}

impl GripLoads {
    /// A task's `loads`, with room for the hands of its `grasp` (none without one).
    pub fn new(loads: &Loads, grasp: Option<&Grasp>) -> GripLoads {
        let hands: Vec<usize> = grasp.iter().flat_map(|g| g.hands.iter().map(|h| h.frame)).collect();
        let mut loads = loads.clone();
        let own = loads.external.len();
        loads.external.reserve_exact(hands.len());
        GripLoads { loads, own, hands }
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
