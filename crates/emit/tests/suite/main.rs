//! The emitter's integration tests (the stress tests and the snapshots are binaries of their own).
//!
//! One binary for the files of this folder: the generic code they share
//! (models, controllers, the simulator) is compiled and linked once.

#[path = "../common/mod.rs"]
mod common;

mod compile;
mod emit;
mod errors;
mod evaluate;
mod opt_quadrotor;
mod opt_robustness;
mod real_ir;
mod robustness;
mod symbolic;
