//! The workspace's integration tests: the generated crate against the
//! independent oracle, the spec pins, the snapshots.
//!
//! One binary for the files of this folder: the generated crate they all
//! check (`drone-dynamics`, large) is linked once. Its global allocator is
//! the counting one of `allocations`, which counts per thread.

#[path = "../common/mod.rs"]
mod common;

mod airframes;
mod allocations;
mod api;
mod batch;
mod blocks;
mod dynamics;
mod hover;
mod jacobians;
mod quaternion;
mod registry;
mod single_precision;
mod snapshots;
mod sparsity;
mod spec;
mod step;
mod symbolic;
