//! The hand-written quadrotor `x_dot = f(x, u)` of docs/model.md for the
//! benchmarks: the workspace's independent oracle
//! ([`dronegen_tests::oracle::quadrotor`]), generic over the number type,
//! on the generated crate's parameter struct.
//!
//! Written from the equations, not from `codegen/`, so that its derivatives
//! check the derivation's Jacobians independently. Parameters stay `f64`:
//! AD differentiates with respect to `x` and `u` only.

use drone_dynamics::QuadrotorParams;
use dronegen_tests::Scalar;
use dronegen_tests::oracle::{Airframe, quadrotor};

/// `x_dot = f(x, u)` of docs/model.md's model `quadrotor`.
///
/// `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`,
/// `u = [n1, n2, n3, n4]` in rev/s; `x_dot` in state order.
#[must_use]
pub fn dynamics<T: Scalar>(x: &[T; 12], n: &[T; 4], params: &QuadrotorParams) -> [T; 12] {
    quadrotor::dynamics(x, n, &Airframe::from(params))
}
