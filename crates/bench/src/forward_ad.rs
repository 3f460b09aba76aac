//! `A` and `B` by forward-mode AD: one evaluation of the hand-written
//! [`reference::dynamics`] on [`Dual`] numbers seeded with the 12 states and
//! the 4 rotor speeds.

use drone_dynamics::QuadrotorParams;

use crate::dual::Dual;
use crate::reference;

/// Seeded variables: 12 states, then 4 inputs.
pub const VARIABLES: usize = 12 + 4;

/// `(x_dot, A, B)`, `A` and `B` dense column-major (`A[row + 12 * col]`).
#[must_use]
pub fn dynamics_and_jacobians(
    x: &[f64; 12],
    u: &[f64; 4],
    params: &QuadrotorParams,
) -> ([f64; 12], [f64; 144], [f64; 48]) {
    let xd: [Dual<VARIABLES>; 12] = std::array::from_fn(|i| Dual::variable(x[i], i));
    let ud: [Dual<VARIABLES>; 4] = std::array::from_fn(|j| Dual::variable(u[j], 12 + j));
    let f = reference::dynamics(&xd, &ud, params);
    let mut a = [0.0; 144];
    let mut b = [0.0; 48];
    for (row, entry) in f.iter().enumerate() {
        for col in 0..12 {
            a[row + 12 * col] = entry.grad[col];
        }
        for col in 0..4 {
            b[row + 12 * col] = entry.grad[12 + col];
        }
    }
    (f.map(|entry| entry.value), a, b)
}

/// `(A, B)`, dense column-major.
#[must_use]
pub fn jacobians(x: &[f64; 12], u: &[f64; 4], params: &QuadrotorParams) -> ([f64; 144], [f64; 48]) {
    let (_, a, b) = dynamics_and_jacobians(x, u, params);
    (a, b)
}
