//! The rigid-body equations of motion (`docs/model.md`, seed eq. 20-23) and the
//! `rigid_body` model: force and moment input.
//!
//! State `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`; `x_dot` in
//! the same order.

use nalgebra::{SMatrix, SVector};

use super::discrete::rk4_step;
use super::frames::{Attitude, euler_rate_matrix_inverse, gravity_body, velocity_ned};
use super::params::MassProperties;
use super::vector::{Vec3, add, cross, inverse, mat_vec, sub, zero};
use crate::dual::Dual;
use crate::forward_ad::linearize;
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// The equations shared by both models, given the external force `F`
/// (without gravity) and the moment `[L, M, N]` in body axes and the angular
/// momentum `h_r` carried by spinning parts (zero for the `rigid_body` model):
///
/// ```text
/// pE_dot    = R_b^E * V^b
/// Theta_dot = H(Theta)^-1 * omega
/// V_dot     = (F + F_g^b)/m - omega x V^b,   F_g^b = R_E^b * [0, 0, m*g]
/// omega_dot = J^-1 * ([L, M, N] - omega x (J*omega + h_r))
/// ```
///
/// # Panics
/// If `J` is singular (the tests only draw positive definite `J`).
#[must_use]
pub fn equations_of_motion<S: Scalar>(
    x: &[S; 12],
    force: &Vec3<S>,
    moment: &Vec3<S>,
    rotor_momentum: &Vec3<S>,
    body: &MassProperties,
) -> [S; 12] {
    let [_, _, _, phi, theta, psi, u, v, w, p, q, r] = *x;
    let (euler, velocity, omega) = ([phi, theta, psi], [u, v, w], [p, q, r]);

    let attitude = Attitude::new(&euler);
    let position_dot = velocity_ned(&attitude, &velocity);
    let euler_dot = mat_vec(&euler_rate_matrix_inverse(&euler), &omega);
    let gravity = gravity_body(&attitude, body.m, body.g);
    let (velocity_dot, rates_dot) = momentum_balance(
        &velocity,
        &omega,
        &add(force, &gravity),
        moment,
        rotor_momentum,
        body,
    );

    let blocks = [position_dot, euler_dot, velocity_dot, rates_dot];
    core::array::from_fn(|k| blocks[k / 3][k % 3])
}

/// The momentum balance in body axes, whatever the attitude representation,
/// given the total external force `F` (gravity included):
/// `V_dot = F/m - omega x V^b`, `omega_dot = J^-1 * ([L, M, N] - omega x (J*omega + h_r))`.
///
/// # Panics
/// If `J` is singular (the tests only draw positive definite `J`).
#[must_use]
pub fn momentum_balance<S: Scalar>(
    velocity: &Vec3<S>,
    omega: &Vec3<S>,
    force: &Vec3<S>,
    moment: &Vec3<S>,
    rotor_momentum: &Vec3<S>,
    body: &MassProperties,
) -> (Vec3<S>, Vec3<S>) {
    let j = body.inertia();
    let j_inv = inverse(&j).expect("inertia matrix must be invertible");
    let velocity_dot = sub(&force.map(|f| f / body.m), &cross(omega, velocity));
    let momentum = add(&mat_vec(&j, omega), rotor_momentum);
    let rates_dot = mat_vec(&j_inv, &sub(moment, &cross(omega, &momentum)));
    (velocity_dot, rates_dot)
}

/// `x_dot` of the `rigid_body` model, input `u = [X, Y, Z, L, M, N]` (N, N m).
#[must_use]
pub fn dynamics<S: Scalar>(x: &[S; 12], u: &[S; 6], body: &MassProperties) -> [S; 12] {
    let [fx, fy, fz, l, m, n] = *u;
    equations_of_motion(x, &[fx, fy, fz], &[l, m, n], &zero(), body)
}

/// Dual variables of [`linearization`]: 12 states, then 6 inputs.
pub const VARIABLES: usize = 12 + 6;

/// `(x_dot, A, B)` of [`dynamics`] by forward-mode AD.
#[must_use]
pub fn linearization(
    x: &[f64; 12],
    u: &[f64; 6],
    body: &MassProperties,
) -> (SVector<f64, 12>, SMatrix<f64, 12, 12>, SMatrix<f64, 12, 6>) {
    linearize(
        |x: &[Dual<VARIABLES>; 12], u: &[Dual<VARIABLES>; 6]| dynamics(x, u, body),
        x,
        u,
    )
}

/// `(x_next, F, G)` of one RK4 step of [`dynamics`] of length `dt` (s), the
/// input held, by forward-mode AD through the step ([`rk4_step`]).
#[must_use]
pub fn step_linearization(
    x: &[f64; 12],
    u: &[f64; 6],
    body: &MassProperties,
    dt: f64,
) -> (SVector<f64, 12>, SMatrix<f64, 12, 12>, SMatrix<f64, 12, 6>) {
    linearize(
        |x: &[Dual<VARIABLES>; 12], u: &[Dual<VARIABLES>; 6]| {
            rk4_step(|z| dynamics(z, u, body), x, dt)
        },
        x,
        u,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use drone_dynamics::RigidBodyParams;

    #[test]
    fn free_fall() {
        let body = MassProperties::from(&RigidBodyParams::default());
        let xdot = dynamics(&[0.0; 12], &[0.0; 6], &body);
        let mut expected = [0.0; 12];
        expected[8] = body.g;
        assert_eq!(xdot, expected);
    }

    #[test]
    fn seed_erratum_2_roll_axis() {
        // docs/model.md errata 2: p_dot = (Jz*L + Jxz*N)/G at omega = 0,
        // with G = Jx*Jz - Jxz^2.
        let body = MassProperties {
            m: 1.0,
            g: 9.81,
            jx: 0.02,
            jy: 0.03,
            jz: 0.05,
            jxz: 0.004,
        };
        let u = [0.0, 0.0, 0.0, 0.7, 0.2, -0.3];
        let xdot = dynamics(&[0.0; 12], &u, &body);
        let g = body.jx * body.jz - body.jxz * body.jxz;
        let p_dot = (body.jz * u[3] + body.jxz * u[5]) / g;
        assert!((xdot[9] - p_dot).abs() < 1e-12 * p_dot.abs());
        assert!((xdot[10] - u[4] / body.jy).abs() < 1e-12);
    }

    #[test]
    fn linearization_has_the_structural_entries() {
        // d(u_dot)/dX = 1/m, d(p_n_dot)/du = 1 at level attitude.
        let body = MassProperties::from(&RigidBodyParams::default());
        let (_, a, b) = linearization(&[0.0; 12], &[0.0; 6], &body);
        assert_eq!(b[(6, 0)], 1.0 / body.m);
        assert_eq!(a[(0, 6)], 1.0);
        assert_eq!(a[(6, 4)], -body.g);
    }
}
