//! The calls in single precision (the `_f32` functions): the generic
//! bodies over [`drone_dynamics::f32::Model`], the model of the same name
//! in `f32`.

use crate::status::Failure;
pub use drone_dynamics::f32::{Array, Model, ParameterSet};

/// The scalar of this precision.
pub type Real = f32;

#[path = "calls.rs"]
mod calls;
pub use calls::*;

/// The single-precision twin of the model `W` from the parameter values
/// `values` (`f64`, in `W`'s parameter order): validated in `f64`, each
/// rounded once to `f32`, validated again, as `drone_dynamics::f32::AnyModel`
/// builds it.
///
/// # Errors
///
/// The first parameter rule broken, in either precision.
pub fn build<W: drone_dynamics::Model>(values: &[f64]) -> Result<W::Single, Failure> {
    let wide = super::double::build::<W>(values)?;
    let narrow = drone_dynamics::f32::rounded_params(wide.params())
        .map_err(|e| Failure::invalid_parameter(W::NAME, &e))?;
    <W::Single as Model>::new(narrow).map_err(|e| Failure::invalid_parameter(W::NAME, &e))
}
