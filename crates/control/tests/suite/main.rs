//! The control crate's integration tests.
//!
//! One binary for the files of this folder: the generic code they share
//! (models, controllers, the simulator) is compiled and linked once.

mod airframes;
mod discretize;
mod hover;
mod mixer;
mod riccati;
mod trim;
