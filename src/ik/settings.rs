//! The settings of redundancy resolution, apart from any file format: how joint velocities are
//! chosen among those that realise the task (Eq. 15), which accelerations go to the torques
//! (Eq. 16), how several end-effectors are combined, and the null-space gains. The task front
//! end fills them from YAML (`redundancy:`); a program can build them directly.

use crate::ik::joint_limits::LimitMode;

/// How the joint velocities are chosen among all that realise the task velocity (Eq. 15).
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// `qd = J+ v`: the least joint velocity, the paper's choice.
    MinNorm,
    /// Damped least squares, damping `lambda^2 = max^2 (1 - (sigma/threshold)^2)` below the
    /// threshold singular value, zero above it.
    Damped { max: f64, threshold: f64 },
    /// Least `qd^T W qd` for a positive diagonal W (a large weight makes a joint move less).
    Weighted,
    /// Min-norm velocities plus a null-space velocity chosen through its acceleration: at every
    /// evaluation the null-space acceleration that minimises the sum of squared effort shares
    /// `sum ((tau_i + suit_i) / capacity_i)^2` ([`crate::ik::least_effort`]), with a damping
    /// of the null-space velocity at `null_damping` (1/s) against Hollerbach and Suh's (1987)
    /// whiplash; 0 turns it off.
    LeastEffort { null_damping: f64 },
}

/// Which joint accelerations go to the torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acceleration {
    /// The exact time derivative of the solved joint velocities.
    Consistent,
    /// The paper's Eq. 16 with phi-dot from the null-space goals only:
    /// `J+ (v-dot - J-dot qd) + (I - J+ J) z-dot`.
    Paper,
}

/// How the rows of several end-effectors are resolved together (`redundancy.tasks`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tasks {
    /// All rows as one system, solved by the task's [`Method`].
    #[default]
    Stacked,
    /// Strict priority in list order: each end-effector acts in the null space of those before
    /// it ([`crate::ik::priority`]).
    Ordered,
}

/// Everything a resolver needs to know beyond the model and the end-effectors.
#[derive(Debug, Clone, PartialEq)]
pub struct RedundancySettings {
    /// How the joint velocities are chosen (Eq. 15).
    pub method: Method,
    /// How several end-effectors' rows are resolved together.
    pub tasks: Tasks,
    /// Per-joint weights (1 unless `weighted`).
    pub weights: Vec<f64>,
    /// Gain of the null-space pull towards the initial posture (1/s).
    pub posture_gain: f64,
    /// Gain of the null-space push away from the joint limits (1/s).
    pub limit_gain: f64,
    /// Whether the resolution keeps the joints within their limits.
    pub limits: LimitMode,
    /// Closed-loop gain on the task error (1/s); 0 for open loop.
    pub feedback: f64,
}
