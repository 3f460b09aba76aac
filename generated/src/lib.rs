//! Quadrotor and rigid-body flight dynamics, generated from a symbolic
//! derivation (`codegen/`, CasADi) of the model specified in `docs/model.md`:
//! the state derivative `f` and the Jacobians `A = df/dx`, `B = df/du` as
//! flat, allocation-free `f64` functions.
//!
//! - [`quadrotor`], [`rigid_body`], [`blocks`]: generated, one module per
//!   IR file (`generated/ir/*.json`). Each holds the functions over
//!   fixed-size arrays (matrices flat, column-major, like nalgebra's storage;
//!   only structural non-zeros computed; no allocation, panic or `unsafe`),
//!   and the typed layer the IR's metadata implies: a module per vector with
//!   index constants, labels and units ([`state`], [`rotor`], [`wrench`]),
//!   the parameter structs ([`QuadrotorParams`], [`RigidBodyParams`], with
//!   `Default` = the derivation's default airframe) and shape constants.
//! - [`Quadrotor`], [`RigidBody`]: validated parameters plus the generated
//!   functions; what controllers hold. `dynamics_batch` evaluates many
//!   states at once (sampling controllers), [`BATCH_LANES`] at a time
//!   through the generated `dynamics_lanes`, bit for bit `dynamics` of each.
//! - Hand-written: parameter validation (the physical rules), derived
//!   constants ([`QuadrotorParams::hover_rotor_speed`]), the model types.
//!
//! `#![no_std]` with `default-features = false, features = ["libm"]`.
//! nalgebra is re-exported ([`nalgebra`]) so users need not match its version.

#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub use nalgebra;

pub mod display;
pub mod error;
pub mod math;
pub mod model;
pub mod params;

pub use display::{Num, NumList};
pub use error::{BatchLengthError, InputError, ParamError};
pub use model::{BATCH_LANES, DynamicsModel, Quadrotor, RigidBody, SINGULAR_COS_THETA, Trim};
pub use params::ParameterSet;

// One module per `generated/ir/*.json`, written by build.rs.
include!(concat!(env!("OUT_DIR"), "/models.rs"));

pub use quadrotor::{QuadrotorParams, state};
pub use rigid_body::{RigidBodyParams, wrench};

/// The quadrotor input `u = [n1, n2, n3, n4]`: rotor speeds in rev/s, each
/// `>= 0`; [`quadrotor::rotor`] with the name `COUNT` for its length.
pub mod rotor {
    pub use crate::quadrotor::rotor::*;
    /// Number of rotors (`LEN`).
    pub const COUNT: usize = LEN;
}
