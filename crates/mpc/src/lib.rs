//! Model predictive control on the generated drone model, through TinyMPC
//! ([`tinympc_rs`]: ADMM on a linear model, `f32`, `no_std`).
//!
//! - [`hover_model()`]: the prediction model, the exact Jacobians of one RK4
//!   step of the generated single-precision model (`drone_dynamics::f32`)
//!   at the hover trim;
//! - [`HoverMpc`]: the hover controller, a [`dronegen_sim::Controller`] for
//!   the Euler-angle model of any rotor table, with the hover LQR's costs
//!   and the rotor speeds boxed in `[0, n_max]`;
//! - [`Mppi`]: sampling-based MPC (MPPI) on the generated model's batch
//!   RK4 step, for the Euler-angle model of any rotor table, the rotor
//!   speeds in the same box.
//!
//! docs/mpc.md has the design and the measured behaviour.
#![warn(missing_docs)]

pub mod controller;
pub mod hover_model;
pub mod mppi;

pub use controller::{HORIZON, HoverMpc, MpcError, MpcSettings, MpcStats};
pub use hover_model::{HoverModel, HoverModelError, hover_model};
pub use mppi::{Mppi, MppiError, MppiSettings, MppiStats};
