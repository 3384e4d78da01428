//! URDF text into `evasolve::parsers::urdf::parse`, then kinematics and Kane's torques of what it accepts.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| evasolve_fuzz::urdf_parse(data));
