//! The `dronegen` binary's integration tests, through the binary.
//!
//! One binary for the files of this folder: the generic code they share
//! (models, controllers, the simulator) is compiled and linked once.

#[path = "../common/mod.rs"]
mod common;

mod airframes;
mod cli;
mod flight;
mod mpc;
mod single;
mod step;
