//! The `quadrotor` model: four rotors, rotor-speed input `u = [n1, n2, n3, n4]`
//! (rev/s), on the rigid-body equations.

use nalgebra::{SMatrix, SVector};

use super::discrete::rk4_step;
use super::params::Airframe;
use super::rigid_body::equations_of_motion;
use super::rotors::{drag_force, rotor_angular_momentum, rotor_forces_moments};
use super::vector::add;
use crate::dual::Dual;
use crate::forward_ad::linearize;
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// `x_dot` of the `quadrotor` model: rotor thrust `F_T` and drag `F_A` as the
/// external force, the rotor moments `[L, M, N]`, and the rotor momentum
/// `h_r` in the gyroscopic term.
#[must_use]
pub fn dynamics<S: Scalar>(x: &[S; 12], n: &[S; 4], p: &Airframe) -> [S; 12] {
    let velocity = [x[6], x[7], x[8]];
    let (thrust, moment) = rotor_forces_moments(n, &velocity, p);
    let drag = drag_force(&velocity, n, p);
    let h_r = rotor_angular_momentum(n, p);
    equations_of_motion(x, &add(&thrust, &drag), &moment, &h_r, &p.body)
}

/// Dual variables of [`linearization`]: 12 states, then 4 rotor speeds.
pub const VARIABLES: usize = 12 + 4;

/// `(x_dot, A, B)` of [`dynamics`] by forward-mode AD.
#[must_use]
pub fn linearization(
    x: &[f64; 12],
    n: &[f64; 4],
    p: &Airframe,
) -> (SVector<f64, 12>, SMatrix<f64, 12, 12>, SMatrix<f64, 12, 4>) {
    linearize(
        |x: &[Dual<VARIABLES>; 12], n: &[Dual<VARIABLES>; 4]| dynamics(x, n, p),
        x,
        n,
    )
}

/// `(x_next, F, G)` of one RK4 step of [`dynamics`] of length `dt` (s), the
/// input held, by forward-mode AD through the step ([`rk4_step`]).
#[must_use]
pub fn step_linearization(
    x: &[f64; 12],
    n: &[f64; 4],
    p: &Airframe,
    dt: f64,
) -> (SVector<f64, 12>, SMatrix<f64, 12, 12>, SMatrix<f64, 12, 4>) {
    linearize(
        |x: &[Dual<VARIABLES>; 12], n: &[Dual<VARIABLES>; 4]| {
            rk4_step(|z| dynamics(z, n, p), x, dt)
        },
        x,
        n,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use drone_dynamics::QuadrotorParams;

    #[test]
    fn hover_is_equilibrium() {
        let p = Airframe::from(&QuadrotorParams::default());
        let n = [p.hover_rotor_speed(); 4];
        let mut x = [0.0; 12];
        x[2] = -10.0;
        x[5] = 0.8;
        let xdot = dynamics(&x, &n, &p);
        assert!(xdot.iter().all(|v| v.abs() < 1e-12), "{xdot:?}");
    }

    #[test]
    fn linearization_values_are_the_dynamics() {
        let p = Airframe::from(&QuadrotorParams::default());
        let x = [
            1.0, 2.0, -3.0, 0.1, -0.2, 0.3, 1.0, 0.5, -0.4, 0.2, 0.1, -0.3,
        ];
        let n = [70.0, 71.0, 72.0, 73.0];
        let (xdot, _, b) = linearization(&x, &n, &p);
        assert_eq!(xdot, SVector::from(dynamics(&x, &n, &p)));
        assert!(b.row(8).iter().all(|v| *v < 0.0), "more thrust, more climb");
    }
}
