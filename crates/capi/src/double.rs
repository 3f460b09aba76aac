//! The calls in double precision: the generic bodies of the per-model
//! functions over [`drone_dynamics::Model`].

use crate::status::Failure;
pub use drone_dynamics::{Array, Model, ParameterSet};

/// The scalar of this precision.
pub type Real = f64;

#[path = "calls.rs"]
mod calls;
pub use calls::*;

/// The model `W` from the parameter values `values` (in `W`'s parameter
/// order), validated.
///
/// # Errors
///
/// The first parameter rule broken.
pub fn build<W: drone_dynamics::Model>(values: &[f64]) -> Result<W, Failure> {
    W::new(crate::status::params_from::<W::Params>(W::NAME, values)?)
        .map_err(|e| Failure::invalid_parameter(W::NAME, &e))
}
