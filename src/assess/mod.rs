//! L6: judging a solution: the feasibility verdict against the astronaut's capacity.

pub mod feasibility;
