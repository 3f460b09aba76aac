//! One classical Runge-Kutta (RK4) step of an oracle model (docs/model.md
//! "Discrete step"), written from the formula, generic over the [`Scalar`]:
//! on [`Dual`](crate::Dual) numbers it gives the step's exact Jacobians
//! `F = d x_next / dx` and `G = d x_next / du` by forward-mode AD
//! ([`super::quadrotor::step_linearization`],
//! [`super::rigid_body::step_linearization`]).

use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// `x_next = x + (k1 + 2 k2 + 2 k3 + k4) dt/6` with `k1 = f(x)`,
/// `k2 = f(x + k1 dt/2)`, `k3 = f(x + k2 dt/2)`, `k4 = f(x + k3 dt)`: the
/// input is held inside `f`, `dt` in seconds.
#[must_use]
pub fn rk4_step<S: Scalar, const N: usize>(
    f: impl Fn(&[S; N]) -> [S; N],
    x: &[S; N],
    dt: f64,
) -> [S; N] {
    let along = |k: &[S; N], h: f64| -> [S; N] { core::array::from_fn(|i| x[i] + k[i] * h) };
    let k1 = f(x);
    let k2 = f(&along(&k1, dt / 2.0));
    let k3 = f(&along(&k2, dt / 2.0));
    let k4 = f(&along(&k3, dt));
    core::array::from_fn(|i| x[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (dt / 6.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_a_cubic() {
        // x_dot = 3 t^2 as the autonomous system (t, y): RK4 integrates cubics exactly.
        let f = |z: &[f64; 2]| [1.0, 3.0 * z[0] * z[0]];
        let next = rk4_step(f, &[1.0, 1.0], 0.5);
        assert!((next[0] - 1.5).abs() < 1e-15);
        assert!((next[1] - 1.5_f64.powi(3)).abs() < 1e-14, "{next:?}");
    }
}
