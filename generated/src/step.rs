//! The model types' discrete-time step: one RK4 step `x_next = step(x, u, dt)`
//! with its Jacobians `F = d x_next / dx` and `G = d x_next / du`
//! (docs/model.md "Discrete step"), the methods `step` and
//! `step_and_jacobians` of every model type ([`crate::Model`]), and the check
//! of a step length.
//!
//! The step is composed at run time from the generated `dynamics_and_jacobians`
//! by the chain rule through the four stages ([`crate::discrete`]). The
//! derivation also exports the same step derived in CasADi
//! (`quadrotor::step`, `quadrotor::step_and_jacobians`); both are exact to
//! rounding (they agree to 1e-12 per column, `tests/tests/suite/step.rs`), and the
//! composition is about twice as fast (`crates/bench`, groups `step` and
//! `step_x`; docs/performance.md): the derived function is one straight line
//! of about 9500 scalar operations, larger than the instruction cache, where
//! the composition runs the small fused `dynamics_and_jacobians` four times
//! and the chain rule as dense column operations the compiler vectorizes.
//! So the composition is what the methods call.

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
