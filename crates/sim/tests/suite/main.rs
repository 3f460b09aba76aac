//! The simulator's integration tests.
//!
//! One binary for the files of this folder: the generic code they share
//! (models, controllers, the simulator) is compiled and linked once.

#[path = "../common/mod.rs"]
mod common;

mod airframes;
mod closed_loop;
mod controller;
mod flip;
mod integrate;
mod output;
