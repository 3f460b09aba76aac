//! Frames and rotations of `MODEL.md`, "Frames and rotations": elementary
//! frame rotations, the earth-to-body rotation, Euler-rate kinematics,
//! gravity in body axes and the NED velocity.
//!
//! Euler angles are passed as `Theta = [phi, theta, psi]` (rad).

use super::vector::{Mat3, Vec3, mat_mul, mat_vec, transpose};
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// `(0, 1)` as `S`.
fn zero_one<S: Scalar>() -> (S, S) {
    (S::from_f64(0.0), S::from_f64(1.0))
}

/// Frame rotation about x by `phi`: `R_x = [[1, 0, 0], [0, c, s], [0, -s, c]]`.
#[must_use]
pub fn rot_x<S: Scalar>(phi: S) -> Mat3<S> {
    let (s, c) = (phi.sin(), phi.cos());
    let (o, i) = zero_one();
    [[i, o, o], [o, c, s], [o, -s, c]]
}

/// Frame rotation about y by `theta`: `R_y = [[c, 0, -s], [0, 1, 0], [s, 0, c]]`.
#[must_use]
pub fn rot_y<S: Scalar>(theta: S) -> Mat3<S> {
    let (s, c) = (theta.sin(), theta.cos());
    let (o, i) = zero_one();
    [[c, o, -s], [o, i, o], [s, o, c]]
}

/// Frame rotation about z by `psi`: `R_z = [[c, s, 0], [-s, c, 0], [0, 0, 1]]`.
#[must_use]
pub fn rot_z<S: Scalar>(psi: S) -> Mat3<S> {
    let (s, c) = (psi.sin(), psi.cos());
    let (o, i) = zero_one();
    [[c, s, o], [-s, c, o], [o, o, i]]
}

/// Earth-to-body rotation `R_E^b = R_x(phi) * R_y(theta) * R_z(psi)`.
#[must_use]
pub fn rotation_earth_to_body<S: Scalar>(euler: &Vec3<S>) -> Mat3<S> {
    mat_mul(
        &mat_mul(&rot_x(euler[0]), &rot_y(euler[1])),
        &rot_z(euler[2]),
    )
}

/// Body-to-earth rotation `R_b^E = (R_E^b)^T`.
#[must_use]
pub fn rotation_body_to_earth<S: Scalar>(euler: &Vec3<S>) -> Mat3<S> {
    transpose(&rotation_earth_to_body(euler))
}

/// Euler-rate matrix `H(Theta)` with `omega = H * Theta_dot`:
/// `[[1, 0, -s_th], [0, c_phi, s_phi*c_th], [0, -s_phi, c_phi*c_th]]`.
#[must_use]
pub fn euler_rate_matrix<S: Scalar>(euler: &Vec3<S>) -> Mat3<S> {
    let (sphi, cphi) = (euler[0].sin(), euler[0].cos());
    let (sth, cth) = (euler[1].sin(), euler[1].cos());
    let (o, i) = zero_one();
    [[i, o, -sth], [o, cphi, sphi * cth], [o, -sphi, cphi * cth]]
}

/// `H(Theta)^-1`, read off the `Theta_dot` formula of `MODEL.md`:
/// `[[1, s_phi*tan_th, c_phi*tan_th], [0, c_phi, -s_phi], [0, s_phi/c_th, c_phi/c_th]]`.
/// Singular (infinite) at `cos(theta) = 0`.
#[must_use]
pub fn euler_rate_matrix_inverse<S: Scalar>(euler: &Vec3<S>) -> Mat3<S> {
    let (sphi, cphi) = (euler[0].sin(), euler[0].cos());
    let (cth, tth) = (euler[1].cos(), euler[1].tan());
    let (o, i) = zero_one();
    [
        [i, sphi * tth, cphi * tth],
        [o, cphi, -sphi],
        [o, sphi / cth, cphi / cth],
    ]
}

/// Gravity in body axes, `F_g^b = R_E^b * [0, 0, m*g]` (N): down is +z in NED.
#[must_use]
pub fn gravity_body<S: Scalar>(euler: &Vec3<S>, m: f64, g: f64) -> Vec3<S> {
    // The last column of R_E^b times the weight.
    rotation_earth_to_body(euler).map(|row| row[2] * (m * g))
}

/// NED velocity `V^E = R_b^E * V^b` (m/s).
#[must_use]
pub fn velocity_ned<S: Scalar>(euler: &Vec3<S>, velocity_body: &Vec3<S>) -> Vec3<S> {
    mat_vec(&rotation_body_to_earth(euler), velocity_body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::vector::{determinant, inverse};

    fn close(a: &Mat3<f64>, b: &Mat3<f64>, tol: f64) -> bool {
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| (x - y).abs() <= tol)
    }

    const IDENTITY: Mat3<f64> = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    #[test]
    fn rotation_is_orthonormal() {
        let r = rotation_earth_to_body(&[0.3, -0.7, 2.1]);
        assert!(close(&mat_mul(&r, &transpose(&r)), &IDENTITY, 1e-15));
        assert!((determinant(&r) - 1.0).abs() < 1e-15, "a proper rotation");
    }

    #[test]
    fn inverse_kinematics_matrix_inverts_h() {
        let e = [-1.1, 0.9, 0.4];
        let h = euler_rate_matrix(&e);
        let by_adjugate = inverse(&h).expect("H invertible off gimbal lock");
        assert!(close(&euler_rate_matrix_inverse(&e), &by_adjugate, 1e-14));
        assert!(
            (determinant(&h) - e[1].cos()).abs() < 1e-15,
            "det H = cos(theta)"
        );
    }

    #[test]
    fn gravity_closed_form() {
        // MODEL.md: F_g^b = m*g*[-s_th, c_th*s_phi, c_th*c_phi].
        let (phi, theta, psi) = (0.4_f64, -0.3_f64, 1.7_f64);
        let fg = gravity_body(&[phi, theta, psi], 2.0, 9.81);
        let w = 2.0 * 9.81;
        let expected = [
            -w * theta.sin(),
            w * theta.cos() * phi.sin(),
            w * theta.cos() * phi.cos(),
        ];
        for (a, e) in fg.iter().zip(expected) {
            assert!((a - e).abs() < 1e-14, "{fg:?} vs {expected:?}");
        }
    }

    #[test]
    fn yaw_only_velocity() {
        // Yawed 90 deg right (psi = +pi/2): body x points east.
        let v = velocity_ned(&[0.0, 0.0, core::f64::consts::FRAC_PI_2], &[1.0, 0.0, 0.0]);
        assert!(
            v[0].abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15 && v[2] == 0.0,
            "{v:?}"
        );
    }
}
