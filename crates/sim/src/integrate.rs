//! The fixed-step integrator.

use drone_dynamics::{InputError, Quadrotor};

/// One classical Runge-Kutta (RK4) step of `dx/dt = f(x, u)` over `dt` with the
/// input `u` held constant (zero-order hold), on the generated quadrotor `f`.
///
/// Every stage goes through [`Quadrotor::checked_dynamics`], so a state that
/// has become non-finite, reached gimbal lock (`cos(theta) = 0`) or an input
/// with a negative rotor speed is an error, not a NaN that spreads.
pub fn rk4_step(
    quad: &Quadrotor,
    x: &[f64; 12],
    u: &[f64; 4],
    dt: f64,
) -> Result<[f64; 12], InputError> {
    let add = |x: &[f64; 12], k: &[f64; 12], h: f64| -> [f64; 12] {
        core::array::from_fn(|i| x[i] + h * k[i])
    };
    let k1 = quad.checked_dynamics(x, u)?;
    let k2 = quad.checked_dynamics(&add(x, &k1, dt / 2.0), u)?;
    let k3 = quad.checked_dynamics(&add(x, &k2, dt / 2.0), u)?;
    let k4 = quad.checked_dynamics(&add(x, &k3, dt), u)?;
    let next =
        core::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    Quadrotor::check(&next, u)?;
    Ok(next)
}
