//! The model types' discrete-time step: one RK4 step `x_next = step(x, u, dt)`
//! with its Jacobians `F = d x_next / dx` and `G = d x_next / du`
//! (docs/model.md "Discrete step"), the methods `step` and
//! `step_and_jacobians` of every model type ([`crate::Model`]), and the check
//! of a step length.
//!
//! The step is composed at run time from the generated
//! `dynamics_and_jacobians_into` by the chain rule through the four stages,
//! over the structural non-zeros of `A` ([`crate::discrete`]; the stage
//! rows are printed per model by the build step). The same step derived in
//! CasADi (the stages composed symbolically and differentiated, one straight
//! line of about 9500 operations) is the benchmarks' anchor
//! (`crates/bench/casadi/quadrotor_step.c`); the two agree to 1e-12
//! (`crates/bench/tests/anchors_agree.rs`), and `docs/performance.md` ("The
//! discrete step") has their times.

use super::scalar::{Real, wide};
use crate::error::InputError;

/// Checks a step length: finite and positive.
pub fn check_step_length(dt: Real) -> Result<(), InputError> {
    if !dt.is_finite() {
        Err(InputError::StepLengthNotFinite { dt: wide(dt) })
    } else if dt <= 0.0 {
        Err(InputError::StepLengthNotPositive { dt: wide(dt) })
    } else {
        Ok(())
    }
}
