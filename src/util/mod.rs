//! L0: small tools with no knowledge of robots: the seeded random numbers of the sweeps and
//! property checks.

pub mod sampling;
