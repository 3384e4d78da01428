//! L0: small tools with no knowledge of robots: "did you mean" suggestions ([`suggest`]),
//! numbers as text ([`fmt`]), and reading and atomically writing files ([`io`]).

pub mod fmt;
pub mod io;
pub mod suggest;
