//! The simulator's step: the generated crate's RK4 (`Model::step`, the
//! input held over the step), checked before and after, with the attitude
//! quaternion renormalised for a quaternion model. The MPC predicts with the
//! same step the simulator flies.

use drone_dynamics::{Attitude, InputError, Model};

/// Largest `| |q| - 1 |` of the attitude quaternion after a step of
/// [`rk4_step`] on a quaternion model, as measured with an `f64` norm: the
/// rounding of the norm and of the four divisions by it, a few ulp of 1.
pub const QUATERNION_NORM_BOUND: f64 = 4.0 * f64::EPSILON;

/// One classical Runge-Kutta (RK4) step of `dx/dt = f(x, u)` over `dt` with
/// the input `u` held constant (zero-order hold): the model's generated
/// `step`, with `x` and the result through the model's check, so that a
/// state that has become non-finite, reached gimbal lock (`cos(theta) = 0`)
/// or an input with a negative rotor speed is an error, not a NaN that
/// spreads.
///
/// For a quaternion model the quaternion is divided by its norm after the
/// step (renormalised), so that `| |q| - 1 | <= QUATERNION_NORM_BOUND`. The
/// kinematics keep `|q|` in exact arithmetic, RK4 does not: without the
/// division the norm drifts by the method's error every step, unbounded over
/// a long run, until the checked API
/// ([`drone_dynamics::QUATERNION_NORM_TOLERANCE`], `1e-6`) refuses the state;
/// with it, the norm stays at rounding level. The four stages are evaluated
/// unchecked: inside a step the quaternion leaves the unit sphere by about
/// `(dt |omega|)^2 / 8`, more than that tolerance at flip rates.
///
/// # Errors
///
/// What the model's check refuses of `x`, `u` or the result.
pub fn rk4_step<M: Model>(
    model: &M,
    x: &M::State,
    u: &M::Input,
    dt: f64,
) -> Result<M::State, InputError> {
    M::check(x, u)?;
    let mut next = model.step(x, u, dt);
    if M::ATTITUDE == Attitude::Quaternion {
        let values = next.as_mut();
        // a non-finite or zero norm leaves a non-finite state for the check below
        let norm = M::ATTITUDE_ENTRIES
            .iter()
            .map(|&i| values[i] * values[i])
            .sum::<f64>()
            .sqrt();
        for &i in M::ATTITUDE_ENTRIES {
            values[i] /= norm;
        }
    }
    M::check(&next, u)?;
    Ok(next)
}
