//! Model predictive control on the generated drone model, through TinyMPC
//! ([`tinympc_rs`]: ADMM on a linear model, `f32`, `no_std`).
//!
//! - [`hover_model()`]: the prediction model, the exact Jacobians of one RK4
//!   step of the generated single-precision model (`drone_dynamics::f32`)
//!   at the hover trim;
//! - [`HoverMpc`]: the hover controller, a [`dronegen_sim::Controller`] for
//!   the Euler-angle model of any rotor table, with the hover LQR's costs
//!   and the rotor speeds boxed in `[0, n_max]`;
//! - [`solver`]: the per-period solve alone, `no_std` (without the default
//!   feature `std`, which the design needs: the trim and the LQR in `f64`,
//!   the simulator's `Controller`), for a flight controller that receives
//!   the design's [`SolverDesign`]; `make embedded` runs it on a Cortex-M4F;
//! - [`Mppi`]: sampling-based MPC (MPPI) on the generated model's batch
//!   RK4 step, for the Euler-angle model of any rotor table, the rotor
//!   speeds in the same box.
//!
//! docs/mpc.md has the design and the measured behaviour.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

#[cfg(feature = "std")]
pub mod controller;
#[cfg(feature = "std")]
pub mod hover_model;
#[cfg(feature = "std")]
pub mod mppi;
pub mod solver;

#[cfg(feature = "std")]
pub use controller::{HoverMpc, MpcError, MpcSettings, MpcStats};
#[cfg(feature = "std")]
pub use hover_model::{HoverModel, HoverModelError, hover_model};
#[cfg(feature = "std")]
pub use mppi::{Mppi, MppiError, MppiSettings, MppiStats};
pub use solver::{HORIZON, HoverSolver, Solve, SolverDesign};
