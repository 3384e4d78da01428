//! Every integration test in one binary: one compile and one link instead of one per file, which
//! is most of the test build's time. Run one file's tests with `cargo test --release --test it
//! <file>::` (for example `--test it verify::`).
//!
//! The counting allocator (tests/common/alloc.rs) counts per thread, so installing it for the
//! whole binary is what the allocation-free tests need and costs the others nothing measurable.

#[path = "../common/mod.rs"]
mod common;

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

mod animation;
mod animation_up;
mod architecture;
mod bad_task;
mod bad_urdf;
mod body_model;
mod clearance;
mod contact_arrows;
mod contact_replay;
mod contact_split;
mod contacts_task;
mod crew_body;
mod damped_departure;
mod dynamics_cli;
mod dynamics_of_solve;
mod dynamics_task;
mod engine;
mod feasibility;
mod free_base;
mod fuzz_regressions;
mod grasp;
mod handrail;
mod inspect_cli;
mod integration_step;
mod interface_loads;
mod least_effort;
mod limits_keep;
mod limits_keep_multi;
mod multi_effector;
mod new_user_messages;
mod no_alloc;
mod no_alloc_least_effort;
mod no_alloc_solver;
mod number_text;
mod opensim;
mod optimize;
mod outputs;
mod paper_table;
mod pipes;
mod plots;
mod pose_reach;
mod properties;
mod robot_warnings;
mod rotation_rows;
mod solve;
mod strength;
mod suit_preset;
mod sweep;
mod sweep_portable;
mod sweep_reuse;
mod task_api;
mod task_payload;
mod urdf_quirks;
mod verdict;
mod verify;
mod verify_stiff;
mod waypoint_hold;
