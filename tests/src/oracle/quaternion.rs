//! The quaternion attitude of `docs/model.md`, "Quaternion variant
//! `quadrotor_quat`", and the `quadrotor_quat` model on the quadrotor's
//! forces, moments and momentum balance.
//!
//! `q = [q_w, q_x, q_y, q_z]`, scalar first, Hamilton product, rotating body
//! vectors into the earth frame: `[0, v^E] = q (x) [0, v^b] (x) q*`. Written
//! with quaternion products, where the derivation writes the rotation matrix
//! out; the conversion from Euler angles is the product of three elementary
//! rotations, not the half-angle formulas.
//!
//! State `x = [p_n, p_e, p_d, q_w, q_x, q_y, q_z, u, v, w, p, q, r]`.

use nalgebra::{SMatrix, SVector};

use super::params::Airframe;
use super::rigid_body::momentum_balance;
use super::rotors::{drag_force, rotor_angular_momentum, rotor_forces_moments};
use super::vector::{Vec3, add, cross, scale};
use crate::dual::Dual;
use crate::forward_ad::linearize;
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// A quaternion `[w, x, y, z]`.
pub type Quat<S> = [S; 4];

/// The Hamilton product `a (x) b = [a_w b_w - a_v . b_v, a_w b_v + b_w a_v + a_v x b_v]`.
#[must_use]
pub fn product<S: Scalar>(a: &Quat<S>, b: &Quat<S>) -> Quat<S> {
    let (a_v, b_v) = ([a[1], a[2], a[3]], [b[1], b[2], b[3]]);
    let dot = a_v[0] * b_v[0] + a_v[1] * b_v[1] + a_v[2] * b_v[2];
    let vector = add(
        &add(&scale(&b_v, a[0]), &scale(&a_v, b[0])),
        &cross(&a_v, &b_v),
    );
    [a[0] * b[0] - dot, vector[0], vector[1], vector[2]]
}

/// The conjugate `q* = [q_w, -q_x, -q_y, -q_z]`.
#[must_use]
pub fn conjugate<S: Scalar>(q: &Quat<S>) -> Quat<S> {
    [q[0], -q[1], -q[2], -q[3]]
}

/// `|q|^2`.
#[must_use]
pub fn norm_squared<S: Scalar>(q: &Quat<S>) -> S {
    q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
}

/// `R_b^E(q) * v`: the vector part of `q (x) [0, v] (x) q*`, plus `(1 - |q|^2) v`.
///
/// The extra term is zero on the unit sphere; `docs/model.md` writes the diagonal
/// of `R_b^E(q)` as `1 - 2*(...)`, which is the sandwich product plus
/// `(1 - |q|^2) I`, so with it the Jacobian's quaternion columns are those of
/// the specified matrix.
#[must_use]
pub fn body_to_earth<S: Scalar>(q: &Quat<S>, v: &Vec3<S>) -> Vec3<S> {
    let zero = S::from_f64(0.0);
    let rotated = product(&product(q, &[zero, v[0], v[1], v[2]]), &conjugate(q));
    let stretch = -norm_squared(q) + 1.0;
    add(&[rotated[1], rotated[2], rotated[3]], &scale(v, stretch))
}

/// `R_E^b(q) * v = R_b^E(q)^T * v`: the rotation by the conjugate.
#[must_use]
pub fn earth_to_body<S: Scalar>(q: &Quat<S>, v: &Vec3<S>) -> Vec3<S> {
    body_to_earth(&conjugate(q), v)
}

/// The kinematics `q_dot = 0.5 * q (x) [0, omega]`, `omega` the body rates.
#[must_use]
pub fn rates<S: Scalar>(q: &Quat<S>, omega: &Vec3<S>) -> Quat<S> {
    let zero = S::from_f64(0.0);
    product(q, &[zero, omega[0], omega[1], omega[2]]).map(|c| c * 0.5)
}

/// The quaternion of an (active) rotation by `angle` about the unit `axis`:
/// `[cos(angle/2), sin(angle/2) * axis]`.
#[must_use]
pub fn about_axis<S: Scalar>(axis: [f64; 3], angle: S) -> Quat<S> {
    let (c, s) = ((angle * 0.5).cos(), (angle * 0.5).sin());
    [c, s * axis[0], s * axis[1], s * axis[2]]
}

/// The quaternion of the Z-Y-X Euler angles `[phi, theta, psi]`: body vectors
/// reach the earth frame by rolling, then pitching, then yawing,
/// `q = q_z(psi) (x) q_y(theta) (x) q_x(phi)`.
#[must_use]
pub fn from_euler<S: Scalar>(euler: &Vec3<S>) -> Quat<S> {
    let [phi, theta, psi] = *euler;
    product(
        &product(
            &about_axis([0.0, 0.0, 1.0], psi),
            &about_axis([0.0, 1.0, 0.0], theta),
        ),
        &about_axis([1.0, 0.0, 0.0], phi),
    )
}

/// `x_dot` of the `quadrotor_quat` model: the quadrotor's rotor wrench, drag
/// and rotor momentum, gravity `R_E^b(q) * [0, 0, m g]`, position rate
/// `R_b^E(q) * V^b` and the quaternion kinematics.
#[must_use]
pub fn dynamics<S: Scalar>(x: &[S; 13], n: &[S; 4], p: &Airframe) -> [S; 13] {
    let q = [x[3], x[4], x[5], x[6]];
    let velocity = [x[7], x[8], x[9]];
    let omega = [x[10], x[11], x[12]];
    let zero = S::from_f64(0.0);
    let (thrust, moment) = rotor_forces_moments(n, &velocity, p);
    let gravity = earth_to_body(&q, &[zero, zero, S::from_f64(p.body.m * p.body.g)]);
    let force = add(&add(&thrust, &drag_force(&velocity, n, p)), &gravity);
    let (velocity_dot, rates_dot) = momentum_balance(
        &velocity,
        &omega,
        &force,
        &moment,
        &rotor_angular_momentum(n, p),
        &p.body,
    );
    let position_dot = body_to_earth(&q, &velocity);
    let q_dot = rates(&q, &omega);
    let mut xdot = [zero; 13];
    xdot[0..3].copy_from_slice(&position_dot);
    xdot[3..7].copy_from_slice(&q_dot);
    xdot[7..10].copy_from_slice(&velocity_dot);
    xdot[10..13].copy_from_slice(&rates_dot);
    xdot
}

/// Dual variables of [`linearization`]: 13 states, then 4 rotor speeds.
pub const VARIABLES: usize = 13 + 4;

/// `(x_dot, A, B)` of [`dynamics`] by forward-mode AD.
#[must_use]
pub fn linearization(
    x: &[f64; 13],
    n: &[f64; 4],
    p: &Airframe,
) -> (SVector<f64, 13>, SMatrix<f64, 13, 13>, SMatrix<f64, 13, 4>) {
    linearize(
        |x: &[Dual<VARIABLES>; 13], n: &[Dual<VARIABLES>; 4]| dynamics(x, n, p),
        x,
        n,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::frames::Attitude;
    use drone_dynamics::QuadrotorParams;

    #[test]
    fn rotation_agrees_with_the_euler_rotation() {
        let euler = [0.4, -1.1, 2.5];
        let q = from_euler(&euler);
        assert!((norm_squared(&q) - 1.0).abs() < 1e-15);
        let attitude = Attitude::new(&euler);
        let v = [0.3, -2.0, 1.5];
        let (a, b) = (body_to_earth(&q, &v), attitude.body_to_earth(&v));
        let (c, d) = (earth_to_body(&q, &v), attitude.earth_to_body(&v));
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-14 && (c[k] - d[k]).abs() < 1e-14);
        }
    }

    #[test]
    fn hover_is_equilibrium_at_any_heading() {
        let p = Airframe::from(&QuadrotorParams::default());
        let n = [p.hover_rotor_speed(); 4];
        let q = from_euler(&[0.0, 0.0, 2.0]);
        let x = [
            1.0, 2.0, -3.0, q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        assert!(dynamics(&x, &n, &p).iter().all(|v| v.abs() < 1e-12));
    }
}
