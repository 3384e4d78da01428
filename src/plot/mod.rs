//! L7: the SVG pictures: a solve's time series and its arm's trace ([`solve`]), the feasibility
//! margins ([`feasibility`]), and a sweep's envelopes ([`sweep`]).

pub mod feasibility;
pub mod solve;
pub mod sweep;
