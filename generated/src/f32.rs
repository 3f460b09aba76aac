//! The whole API in single precision, for flight controllers whose FPU
//! has only `f32` (Cortex-M4F/M7): the same generated functions from
//! the same IR, printed in `f32` by the emitter (every literal the IR's
//! value rounded once), and the same model types, parameter structs,
//! RK4 step and batch methods, compiled from the same source as the
//! `f64` ones at the crate root. No `f64` operation runs on this path:
//! the sines and cosines are `dronegen-sincos`'s `f32` pair, the other
//! functions `f32`'s own (or `libm`'s `sinf`, ...). Only the errors
//! carry `f64` (widened exactly).
//!
//! A parameter struct converts from the `f64` one's array:
//! `f32::QuadrotorParams::from_f64(&params.to_array())`, each value
//! rounded once. How far the results are from the `f64` ones, per
//! function and model, is in `docs/f32.md`.

/// The single-precision twin of the crate's root `scalar`.
mod scalar {
    /// The type every value of this API has.
    pub type Real = f32;
    /// See [`super::SINGULAR_COS_THETA`].
    pub const SINGULAR_COS_THETA: Real = 1e-6;
    /// See [`super::QUATERNION_NORM_TOLERANCE`].
    pub const QUATERNION_NORM_TOLERANCE: Real = 1e-5;
    /// See [`super::BATCH_LANES`]: twice the `f64` lanes, as a register
    /// holds twice as many.
    pub const BATCH_LANES: usize = 32;
    pub use dronegen_sincos::{
        sin_cos_f32 as sin_cos, sin_cos_lanes_f32 as sin_cos_lanes,
        sin_cos_lanes_inlined_f32 as sin_cos_lanes_inlined,
    };
    /// A value as `f64`, for the errors (which carry `f64`), exactly.
    #[inline]
    pub fn wide(x: Real) -> f64 {
        f64::from(x)
    }
    /// Here any model: the twin of a single-precision model is itself.
    pub trait SingleRotorcraft: super::Model {}
    impl<M: super::Model> SingleRotorcraft for M {}
}

#[path = "any.rs"]
pub mod any;
#[path = "discrete.rs"]
pub mod discrete;
#[path = "interface.rs"]
pub mod interface;
#[path = "math.rs"]
pub mod math;
#[path = "model.rs"]
pub mod model;
#[path = "multirotor.rs"]
pub mod multirotor;
#[path = "params.rs"]
pub mod params;
#[path = "step.rs"]
pub mod step;

// One module per `generated/ir/*.json` in `f32`, written by build.rs.
include!(concat!(env!("OUT_DIR"), "/models_f32.rs"));

model_exports!("model_types_f32.rs");

/// The errors are the crate root's (they carry `f64`, widened exactly).
pub use crate::error::{BatchError, CallError};

/// The `f32` model of the `f64` model `W`, built from named `f64`
/// parameters: validated in `f64`, rounded once to `f32` by name, and
/// validated again (a set valid in `f64` can fail in `f32`).
///
/// # Errors
///
/// What [`crate::AnyModel::new`] refuses, or the rounded set's first broken rule.
pub(crate) fn build_single<'a, W: crate::Model>(
    params: &[(&'a str, f64)],
) -> Result<W::Single, crate::ModelError<'a>> {
    let wide = crate::by_name::build::<W>(params)?;
    let narrow = rounded_params(wide.params()).map_err(crate::ModelError::Params)?;
    <W::Single as Model>::new(narrow).map_err(crate::ModelError::Params)
}

/// The parameters `wide` (an `f64` parameter set) rounded once to the `f32`
/// set `S` of the same names (`S::default()` for a name `wide` does not
/// have). Not validated: `S`'s model's `new` does that.
///
/// # Errors
///
/// [`crate::ParamError::UnknownName`] for a name of `wide` that `S` does
/// not have.
#[allow(clippy::cast_possible_truncation)] // the rounding is the point
pub fn rounded_params<W: crate::ParameterSet, S: ParameterSet>(
    wide: &W,
) -> Result<S, crate::ParamError> {
    let mut narrow = S::default();
    for &name in W::NAMES {
        let value = wide.get(name).unwrap_or(f64::NAN);
        narrow.set(name, value as f32)?;
    }
    Ok(narrow)
}
