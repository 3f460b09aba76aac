//! `A` and `B` by forward-mode AD: one evaluation of the hand-written
//! [`reference::dynamics`](crate::reference::dynamics) (the oracle) on
//! [`Dual`](crate::Dual) numbers seeded with the 12 states and the 4 rotor
//! speeds ([`dronegen_tests::oracle::quadrotor::linearization`]); and the
//! RK4 step's `F` and `G` the same way, through the oracle's own step
//! ([`dronegen_tests::oracle::quadrotor::step_linearization`]).

use drone_dynamics::QuadrotorParams;
use dronegen_tests::oracle::{Airframe, quadrotor};

/// Seeded variables: 12 states, then 4 inputs.
pub const VARIABLES: usize = quadrotor::VARIABLES;

/// `(x_dot, A, B)`, `A` and `B` dense column-major (`A[row + 12 * col]`).
#[must_use]
pub fn dynamics_and_jacobians(
    x: &[f64; 12],
    u: &[f64; 4],
    params: &QuadrotorParams,
) -> ([f64; 12], [f64; 144], [f64; 48]) {
    let (xdot, a, b) = quadrotor::linearization(x, u, &Airframe::from(params));
    let (mut a_flat, mut b_flat) = ([0.0; 144], [0.0; 48]);
    a_flat.copy_from_slice(a.as_slice());
    b_flat.copy_from_slice(b.as_slice());
    (xdot.into(), a_flat, b_flat)
}

/// `(A, B)`, dense column-major.
#[must_use]
pub fn jacobians(x: &[f64; 12], u: &[f64; 4], params: &QuadrotorParams) -> ([f64; 144], [f64; 48]) {
    let (_, a, b) = dynamics_and_jacobians(x, u, params);
    (a, b)
}

/// `(x_next, F, G)` of one RK4 step of length `dt`, by forward AD through the
/// oracle's step: four evaluations of the hand-written `f` on 16-wide duals.
/// `F` and `G` dense column-major (`F[row + 12 * col]`).
#[must_use]
pub fn step_and_jacobians(
    x: &[f64; 12],
    u: &[f64; 4],
    params: &QuadrotorParams,
    dt: f64,
) -> ([f64; 12], [f64; 144], [f64; 48]) {
    let (x_next, f, g) = quadrotor::step_linearization(x, u, &Airframe::from(params), dt);
    let (mut f_flat, mut g_flat) = ([0.0; 144], [0.0; 48]);
    f_flat.copy_from_slice(f.as_slice());
    g_flat.copy_from_slice(g.as_slice());
    (x_next.into(), f_flat, g_flat)
}
