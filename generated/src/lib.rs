//! Quadrotor and rigid-body flight dynamics, generated from a symbolic
//! derivation (`codegen/`, CasADi) of the model specified in `docs/model.md`:
//! the state derivative `f` and the Jacobians `A = df/dx`, `B = df/du` as
//! flat, allocation-free `f64` functions.
//!
//! - [`quadrotor`], [`quadrotor_quat`], [`rigid_body`], [`blocks`]: generated, one module per
//!   IR file (`generated/ir/*.json`). Each holds the functions over
//!   fixed-size arrays (matrices flat, column-major, like nalgebra's storage;
//!   only structural non-zeros computed; no allocation, panic or `unsafe`):
//!   per function `F`, `prepare_F` (the parameter-only work), `F_prepared`
//!   (the rest), `F_into` forms that write only the structural non-zeros,
//!   and `F_lanes` (several calls at once). Beside them, the typed layer the
//!   IR's metadata implies: a module per vector with its length, index
//!   constants, `LABELS`, `UNITS`, `DOCS`, the declared `CONSTRAINTS` and
//!   sampling ranges `SAMPLES` ([`state`], [`rotor`], [`wrench`]), the
//!   parameter structs ([`QuadrotorParams`], [`RigidBodyParams`]: named
//!   fields, `Default` = the derivation's default airframe, `NAMES`,
//!   `to_array`/`from_array`, `get`/`set`, `check_entries`) and shape
//!   constants per output (`JACOBIANS_A_LEN`, `DYNAMICS_OPS`, ...).
//! - [`Quadrotor`], [`QuadrotorQuat`], [`RigidBody`]: validated parameters
//!   plus the generated functions; what controllers hold. [`QuadrotorQuat`]
//!   takes the quadrotor's parameters ([`QuadrotorParams`]); its state has a
//!   unit quaternion in place of the Euler angles, indexed by
//!   [`quadrotor_quat::state`], and [`euler_to_quaternion`],
//!   [`quaternion_to_euler`] convert between the two attitudes. Each model
//!   type has a discrete-time RK4 step with its exact Jacobians
//!   `F = d x_next / dx`, `G = d x_next / du`
//!   ([`Quadrotor::step_and_jacobians`], the [`Model`] trait),
//!   composed from the generated functions by the chain rule ([`discrete`]),
//!   and `dynamics_batch`, which evaluates many states at once,
//!   [`BATCH_LANES`] at a time through the generated `dynamics_lanes`, bit
//!   for bit `dynamics` of each.
//! - One model interface, generated from each IR file's `kind`
//!   (build.rs, `build/registry.rs`): every model type implements
//!   [`Model`] (sizes, labels, units, the attitude, every function, the
//!   checked forms, `type Single`, its `f32` twin), a rotor-speed model
//!   [`Rotorcraft`] too (rotor table, allocation, its Euler and quaternion
//!   twins), and code on nalgebra matrices uses [`Multirotor`] (nothing to
//!   implement). A caller with a name has [`AnyModel`] (one variant per
//!   model, over slices, lengths checked once), [`MODELS`] and
//!   [`visit_model_type`]; code generic over the precision (the Python
//!   package, the C library, the CLI) has [`SliceModel`], which `AnyModel`
//!   and `f32::AnyModel` implement.
//! - Hand-written: the rules that relate several parameters
//!   ([`QuadrotorParams::validate`]; each parameter's own constraint is
//!   declared in the derivation and checked by the generated
//!   `check_entries`), derived constants
//!   ([`QuadrotorParams::hover_rotor_speed`]), the model types, the errors.
//!
//! ```
//! use drone_dynamics::{ParamError, Quadrotor, QuadrotorParams, state};
//!
//! let model = Quadrotor::new(QuadrotorParams::default())?; // validates, prepares once
//! let trim = model.hover_trim();
//! let (f, a, _b) = model.dynamics_and_jacobians(&trim.x, &trim.u);
//! assert!(f.iter().all(|v| v.abs() < 1e-12));
//! // flat column-major: a[row + state::LEN * col] = d f[row] / d x[col]
//! assert!(a[state::U + state::LEN * state::THETA] < 0.0); // pitching nose up slows u
//!
//! let mut heavy = QuadrotorParams::default();
//! heavy.set("m", -1.0)?;
//! assert!(matches!(heavy.validate(), Err(ParamError::NotPositive { name: "m", .. })));
//! # Ok::<(), ParamError>(())
//! ```
//!
//! `#![no_std]` with `default-features = false, features = ["libm"]`.
//! nalgebra is re-exported ([`nalgebra`]) so users need not match its version.

#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
// The precision-generic modules (written over `Real`) are compiled twice on
// purpose: here in `f64` and in `f32::` (src/f32.rs) in `f32`.
#![cfg_attr(feature = "f32", allow(clippy::duplicate_mod))]
#![warn(missing_docs)]

pub use nalgebra;

/// The scalar type of the root API and what depends on it; `f32::scalar`
/// is its single-precision twin. The modules compiled for both precisions
/// (`discrete`, `math`, `model`, `multirotor`, `params`, `step`) are
/// written over `Real` and reach the generated modules by `super::`.
mod scalar {
    /// The type every value of the root API has.
    pub type Real = f64;
    /// See [`crate::SINGULAR_COS_THETA`].
    pub const SINGULAR_COS_THETA: Real = 1e-9;
    /// See [`crate::QUATERNION_NORM_TOLERANCE`].
    pub const QUATERNION_NORM_TOLERANCE: Real = 1e-6;
    /// See [`crate::BATCH_LANES`].
    pub const BATCH_LANES: usize = 16;
    pub use dronegen_sincos::{sin_cos, sin_cos_lanes, sin_cos_lanes_inlined};
    /// A value as `f64`, for the errors (which carry `f64`).
    #[inline]
    pub const fn wide(x: Real) -> f64 {
        x
    }
    /// A model whose single-precision twin is a `Rotorcraft` too: the
    /// supertrait of [`crate::Rotorcraft`], so that generic code over a
    /// rotor-speed model reaches its twin's rotor-speed API.
    #[cfg(feature = "f32")]
    pub trait SingleRotorcraft: crate::Model<Single: crate::f32::Rotorcraft> {}
    #[cfg(feature = "f32")]
    impl<M: crate::Model<Single: crate::f32::Rotorcraft>> SingleRotorcraft for M {}
    /// Without the feature `f32`: any model.
    #[cfg(not(feature = "f32"))]
    pub trait SingleRotorcraft: crate::Model {}
    #[cfg(not(feature = "f32"))]
    impl<M: crate::Model> SingleRotorcraft for M {}
}

pub mod any;
mod by_name;
pub mod discrete;
pub mod display;
pub mod entries;
pub mod error;
pub mod interface;
pub mod kind;
pub mod math;
pub mod model;
pub mod multirotor;
pub mod params;
pub mod slices;
pub mod step;

pub use display::{Num, NumList};
pub use entries::{Constraint, Sample};
pub use error::{
    BatchError, BatchLengthError, CallError, InputError, LengthError, ModelError, ParamError,
};
pub use kind::{Attitude, Coordinate, ModelInfo, ModelType, RotorGeometry};
pub use slices::SliceModel;

// One module per `generated/ir/*.json`, written by build.rs.
include!(concat!(env!("OUT_DIR"), "/models.rs"));

/// What every precision has beside its generated modules (here and in
/// `f32`): the model types, their traits and registry (`$types`, the file
/// build.rs writes from the IR's kinds), the seed's vectors and
/// conversions, and `rotor`.
macro_rules! model_exports {
    ($types:literal) => {
        pub use interface::{Array, Model, ModelVisitor, Multirotor, Rotorcraft, TypeVisitor};
        pub use model::{BATCH_LANES, QUATERNION_NORM_TOLERANCE, SINGULAR_COS_THETA, Trim};
        pub use multirotor::RotorPositions;
        pub use params::ParameterSet;
        pub use step::check_step_length;

        /// The model types, their `Model` (and `Rotorcraft`) impls, the
        /// parameter sets' impls and the registry (`MODELS`, `AnyModel`,
        /// `visit_model_type`), generated from the IR folder.
        mod types {
            use super::interface::{Model, ModelVisitor, Rotorcraft, TypeVisitor};
            use super::scalar::Real;
            use super::*;
            use crate::error::{BatchLengthError, InputError, ParamError};
            use nalgebra::{SMatrix, SVector};
            include!(concat!(env!("OUT_DIR"), "/", $types));
        }
        pub use quadrotor::state;
        pub use quadrotor_quat::{euler_to_quaternion, quaternion_to_euler};
        pub use rigid_body::wrench;
        pub use types::*;

        /// The quadrotor input `u = [n1, n2, n3, n4]`: rotor speeds in rev/s,
        /// each `>= 0`; [`quadrotor::rotor`] with the name `COUNT` for its
        /// length.
        pub mod rotor {
            pub use super::quadrotor::rotor::*;
            /// Number of rotors (`LEN`).
            pub const COUNT: usize = LEN;
        }
    };
}

model_exports!("model_types.rs");

#[cfg(feature = "f32")]
pub mod f32;
