//! Integration tests of the bcbench harness, built into one binary.

mod bad_inputs;
mod binary;
mod check;
mod code_version;
mod common;
mod compare;
mod determinism;
mod end_to_end;
mod failures;
mod faults;
mod fuzz;
mod layouts;
mod manifest_errors;
mod pair_orders;
mod problems;
mod set_faults;
mod shard;
mod tuning;
