//! Quadrotor and rigid-body flight dynamics, generated from a symbolic
//! derivation (`codegen/`, CasADi) of MODEL.md: the state derivative `f` and
//! the Jacobians `A = df/dx`, `B = df/du` as flat, allocation-free `f64`
//! functions.
//!
//! - [`quadrotor`], [`rigid_body`], [`blocks`]: the generated functions over
//!   fixed-size arrays (matrices flat, column-major, like nalgebra's storage).
//!   They compute only structural non-zeros, never allocate, panic or use
//!   `unsafe`.
//! - [`Quadrotor`], [`RigidBody`]: validated parameters plus the generated
//!   functions; what controllers hold. [`QuadrotorParams`] and
//!   [`RigidBodyParams`] name the parameters; `Default` is MODEL.md's airframe.
//! - [`state`], [`rotor`], [`wrench`]: index constants and labels.
//!
//! `#![no_std]` with `default-features = false, features = ["libm"]`.

#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod display;
pub mod error;
pub mod labels;
pub mod math;
pub mod model;
pub mod params;

pub use display::{Num, NumList};
pub use error::{InputError, ParamError};
pub use labels::{rotor, state, wrench};
pub use model::{DynamicsModel, Quadrotor, RigidBody, SINGULAR_COS_THETA, Trim};
pub use params::{ParameterSet, QuadrotorParams, RigidBodyParams};

/// Includes one generated module; lint allowances stay inside it.
macro_rules! generated_module {
    ($(#[$doc:meta])* $name:ident, $file:literal) => {
        $(#[$doc])*
        #[allow(clippy::all, clippy::pedantic, unused, non_snake_case, missing_docs)]
        #[rustfmt::skip]
        pub mod $name {
            include!(concat!(env!("OUT_DIR"), "/", $file));
        }
    };
}

generated_module! {
    /// Generated from `generated/ir/quadrotor.json`: the quadrotor's `f`, `A`, `B`.
    ///
    /// `x` is the state (see [`crate::state`]), `u = [n1, n2, n3, n4]` in rev/s,
    /// `params` the 17 values of [`crate::QuadrotorParams`] in MODEL.md order.
    quadrotor, "quadrotor.rs"
}

generated_module! {
    /// Generated from `generated/ir/rigid_body.json`: the rigid body's `f`, `A`, `B`.
    ///
    /// `x` is the state (see [`crate::state`]), `u = [X, Y, Z, L, M, N]`, `params`
    /// the 6 values of [`crate::RigidBodyParams`].
    rigid_body, "rigid_body.rs"
}

generated_module! {
    /// Generated from `generated/ir/blocks.json`: MODEL.md's building blocks
    /// (rotations, gravity, NED velocity, drag, rotor forces, angular momentum).
    blocks, "blocks.rs"
}
