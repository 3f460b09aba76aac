//! Building a model from its name and named parameters, for
//! [`crate::AnyModel::new`] (and `crate::f32::AnyModel::new`).

use crate::error::ModelError;
use crate::{Model, ParameterSet};

/// The model `M` with its default parameters and each of `params` set over
/// them, validated.
///
/// # Errors
///
/// [`ModelError::UnknownParameter`] for a name `M` does not have, else
/// [`ModelError::Params`] for the first rule broken.
pub(crate) fn build<'a, M: Model>(params: &[(&'a str, f64)]) -> Result<M, ModelError<'a>> {
    let mut set = M::Params::default();
    for &(name, value) in params {
        set.set(name, value)
            .map_err(|_| ModelError::UnknownParameter {
                model: M::NAME,
                name,
                known: <M::Params as ParameterSet>::NAMES,
            })?;
    }
    M::new(set).map_err(ModelError::Params)
}
