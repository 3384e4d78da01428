//! The time loop's side of `redundancy: {method: least-effort}` ([`crate::ik::least_effort`]):
//! the extra null-space goal `w` is a state next to the joint values, its rate chosen at every
//! evaluation. The joint values go on with the two-derivative Runge-Kutta step of
//! [`crate::solve`] (the chosen acceleration is the exact derivative of the velocities), and
//! `w` with the explicit midpoint rule on the same two evaluations per step,
//! `w+ = w + h w'(Y, w + h/2 w'(q, w))`.

use nalgebra::Matrix3;

use crate::algorithm::kane;
use crate::algorithm::kinematics::{self, Data};
use crate::ik::least_effort::{LeastEffort, Strength};
use crate::ik::path::Target;
use crate::ik::redundancy::{Evaluation, Failure, Resolver, StepInfo};
use crate::task::Task;

use super::{Solution, State, Stepper};

/// One end-effector resolved by least effort, with the state `w` and the rates of the step.
pub(super) struct Effortful {
    resolver: Resolver,
    effort: LeastEffort,
    rot0: Matrix3<f64>,
    target: Target,
    /// `w` at the start of the current step and at the sample (where a rejected interval
    /// restarts), the midpoint's, and the rates at the start and at the midpoint.
    w: Vec<f64>,
    w_sample: Vec<f64>,
    w_mid: Vec<f64>,
    rate_start: Vec<f64>,
    rate_sample: Vec<f64>,
    rate_mid: Vec<f64>,
    t_start: f64,
    t_sample: f64,
    /// Whether the next stage is a step's midpoint (else a step's start).
    mid_next: bool,
}

impl Effortful {
    pub(super) fn new(task: &Task, rot0: Matrix3<f64>, null_damping: f64) -> Effortful {
        let n = task.model.nv();
        let z = || vec![0.0; n];
        Effortful {
            resolver: task.resolver(),
            effort: LeastEffort::new(&task.model, null_damping, &task.capacity),
            target: task.path.at(0.0, &rot0),
            rot0,
            w: z(),
            w_sample: z(),
            w_mid: z(),
            rate_start: z(),
            rate_sample: z(),
            rate_mid: z(),
            t_start: 0.0,
            t_sample: 0.0,
            mid_next: false,
        }
    }

    /// Velocities and the least-effort acceleration at `(q, w, target)`.
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        task: &Task,
        resolver: &mut Resolver,
        effort: &mut LeastEffort,
        data: &mut Data,
        q: &[f64],
        w: &[f64],
        target: &Target,
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> std::result::Result<StepInfo, Failure> {
        let model = &task.model;
        resolver.set_extra_goal(w);
        let info = resolver.velocity(model, data, q, target, Evaluation::Sample, qd)?;
        let strength = Strength {
            capacity: &task.capacity,
            suit: &task.suit,
            loads: &task.loads,
        };
        effort.accelerate(model, data, resolver, q, qd, target, strength, qdd);
        Ok(info)
    }
}

impl Stepper for Effortful {
    fn sample(
        &mut self,
        task: &Task,
        data: &mut Data,
        t: f64,
        st: &mut State,
    ) -> std::result::Result<StepInfo, Failure> {
        self.target = task.path.at(t, &self.rot0);
        let (r, e) = (&mut self.resolver, &mut self.effort);
        let info = Self::evaluate(task, r, e, data, &st.q, &self.w, &self.target, &mut st.qd, &mut st.qdd)?;
        kane::inverse_dynamics_at_poses(&task.model, data, &st.qd, &st.qdd, &task.loads, &mut st.tau);
        self.rate_start.copy_from_slice(&self.effort.rate);
        self.t_start = t;
        self.mid_next = true;
        Ok(info)
    }

    fn consistent(&mut self, _task: &Task, _data: &mut Data, st: &mut State) {
        // The sample's acceleration is the consistent one (least-effort refuses `paper`).
        st.g0.copy_from_slice(&st.qdd);
    }

    fn stage(
        &mut self,
        task: &Task,
        data: &mut Data,
        q: &[f64],
        t: f64,
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> std::result::Result<StepInfo, Failure> {
        let tg = task.path.at(t, &self.rot0);
        let (r, e) = (&mut self.resolver, &mut self.effort);
        if self.mid_next {
            let half = t - self.t_start;
            for k in 0..self.w.len() {
                self.w_mid[k] = self.w[k] + half * self.rate_start[k];
            }
            let info = Self::evaluate(task, r, e, data, q, &self.w_mid, &tg, qd, qdd)?;
            self.rate_mid.copy_from_slice(&self.effort.rate);
            self.mid_next = false;
            Ok(info)
        } else {
            let info = Self::evaluate(task, r, e, data, q, &self.w, &tg, qd, qdd)?;
            self.rate_start.copy_from_slice(&self.effort.rate);
            self.t_start = t;
            self.mid_next = true;
            Ok(info)
        }
    }

    fn record(&self, task: &Task, data: &Data, t: f64, st: &State, info: &StepInfo, sol: &mut Solution) {
        let ee = kinematics::frame_position(&task.model, data, task.frame);
        sol.push(t, st, ee, &self.target, info);
    }

    fn most_held(&self) -> Option<(usize, f64)> {
        self.resolver.most_held()
    }

    fn interval_begin(&mut self) {
        self.w_sample.copy_from_slice(&self.w);
        self.rate_sample.copy_from_slice(&self.rate_start);
        self.t_sample = self.t_start;
    }

    fn interval_restart(&mut self) {
        self.w.copy_from_slice(&self.w_sample);
        self.rate_start.copy_from_slice(&self.rate_sample);
        self.t_start = self.t_sample;
        self.mid_next = true;
    }

    fn step_taken(&mut self, h: f64) {
        for k in 0..self.w.len() {
            self.w[k] += h * self.rate_mid[k];
        }
    }
}
