//! Frames and rotations of `docs/model.md`, "Frames and rotations": elementary
//! frame rotations, the earth-to-body rotation, Euler-rate kinematics,
//! gravity in body axes and the NED velocity.
//!
//! Euler angles are passed as `Theta = [phi, theta, psi]` (rad).

use super::vector::{Mat3, Vec3, transpose};
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// `(0, 1)` as `S`.
fn zero_one<S: Scalar>() -> (S, S) {
    (S::from_f64(0.0), S::from_f64(1.0))
}

/// `R_x(phi) * v`, given `(sin, cos)` of `phi`:
/// `R_x = [[1, 0, 0], [0, c, s], [0, -s, c]]`.
fn rotate_x<S: Scalar>((s, c): (S, S), v: &Vec3<S>) -> Vec3<S> {
    [v[0], c * v[1] + s * v[2], c * v[2] - s * v[1]]
}

/// `R_y(theta) * v`, given `(sin, cos)` of `theta`:
/// `R_y = [[c, 0, -s], [0, 1, 0], [s, 0, c]]`.
fn rotate_y<S: Scalar>((s, c): (S, S), v: &Vec3<S>) -> Vec3<S> {
    [c * v[0] - s * v[2], v[1], s * v[0] + c * v[2]]
}

/// `R_z(psi) * v`, given `(sin, cos)` of `psi`:
/// `R_z = [[c, s, 0], [-s, c, 0], [0, 0, 1]]`.
fn rotate_z<S: Scalar>((s, c): (S, S), v: &Vec3<S>) -> Vec3<S> {
    [c * v[0] + s * v[1], c * v[1] - s * v[0], v[2]]
}

/// The attitude `Theta = [phi, theta, psi]` as the sines and cosines of its
/// angles, and the rotations between earth and body axes it defines.
#[derive(Clone, Copy, Debug)]
pub struct Attitude<S> {
    /// `(sin, cos)` of `phi`, `theta`, `psi`.
    sin_cos: [(S, S); 3],
}

impl<S: Scalar> Attitude<S> {
    /// The attitude of the Euler angles `[phi, theta, psi]` (rad).
    #[must_use]
    pub fn new(euler: &Vec3<S>) -> Self {
        Self {
            sin_cos: euler.map(|angle| (angle.sin(), angle.cos())),
        }
    }

    /// `R_E^b * v` with `R_E^b = R_x(phi) * R_y(theta) * R_z(psi)`.
    #[must_use]
    pub fn earth_to_body(&self, v: &Vec3<S>) -> Vec3<S> {
        let [phi, theta, psi] = self.sin_cos;
        rotate_x(phi, &rotate_y(theta, &rotate_z(psi, v)))
    }

    /// `R_b^E * v` with `R_b^E = (R_E^b)^T = R_z(psi)^T * R_y(theta)^T * R_x(phi)^T`;
    /// an elementary rotation's transpose is the rotation by minus its angle.
    #[must_use]
    pub fn body_to_earth(&self, v: &Vec3<S>) -> Vec3<S> {
        let [phi, theta, psi] = self.sin_cos.map(|(s, c)| (-s, c));
        rotate_z(psi, &rotate_y(theta, &rotate_x(phi, v)))
    }
}

/// The matrix of a linear map of three-vectors: column `j` is `map(e_j)`.
fn matrix_of<S: Scalar>(map: impl Fn(&Vec3<S>) -> Vec3<S>) -> Mat3<S> {
    let (o, i) = zero_one();
    let columns = [[i, o, o], [o, i, o], [o, o, i]].map(|e| map(&e));
    transpose(&columns)
}

/// Earth-to-body rotation `R_E^b = R_x(phi) * R_y(theta) * R_z(psi)`.
#[must_use]
pub fn rotation_earth_to_body<S: Scalar>(euler: &Vec3<S>) -> Mat3<S> {
    let attitude = Attitude::new(euler);
    matrix_of(|v| attitude.earth_to_body(v))
}

/// Body-to-earth rotation `R_b^E = (R_E^b)^T`.
#[must_use]
pub fn rotation_body_to_earth<S: Scalar>(euler: &Vec3<S>) -> Mat3<S> {
    let attitude = Attitude::new(euler);
    matrix_of(|v| attitude.body_to_earth(v))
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

/// `H(Theta)^-1`, read off the `Theta_dot` formula of `docs/model.md`:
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
pub fn gravity_body<S: Scalar>(attitude: &Attitude<S>, m: f64, g: f64) -> Vec3<S> {
    let (o, weight) = (S::from_f64(0.0), S::from_f64(m * g));
    attitude.earth_to_body(&[o, o, weight])
}

/// NED velocity `V^E = R_b^E * V^b` (m/s).
#[must_use]
pub fn velocity_ned<S: Scalar>(attitude: &Attitude<S>, velocity_body: &Vec3<S>) -> Vec3<S> {
    attitude.body_to_earth(velocity_body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::vector::{determinant, inverse, mat_mul};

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
    fn rotation_is_the_product_of_elementary_rotations() {
        // docs/model.md's matrices, multiplied as nalgebra would.
        let (phi, theta, psi) = (0.3_f64, -0.7_f64, 2.1_f64);
        let (sx, cx) = phi.sin_cos();
        let (sy, cy) = theta.sin_cos();
        let (sz, cz) = psi.sin_cos();
        let r_x = [[1.0, 0.0, 0.0], [0.0, cx, sx], [0.0, -sx, cx]];
        let r_y = [[cy, 0.0, -sy], [0.0, 1.0, 0.0], [sy, 0.0, cy]];
        let r_z = [[cz, sz, 0.0], [-sz, cz, 0.0], [0.0, 0.0, 1.0]];
        let product = mat_mul(&mat_mul(&r_x, &r_y), &r_z);
        let e = [phi, theta, psi];
        assert!(close(&rotation_earth_to_body(&e), &product, 1e-15));
        assert!(close(
            &rotation_body_to_earth(&e),
            &transpose(&product),
            1e-15
        ));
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
        // docs/model.md: F_g^b = m*g*[-s_th, c_th*s_phi, c_th*c_phi].
        let (phi, theta, psi) = (0.4_f64, -0.3_f64, 1.7_f64);
        let fg = gravity_body(&Attitude::new(&[phi, theta, psi]), 2.0, 9.81);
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
        let yawed = Attitude::new(&[0.0, 0.0, core::f64::consts::FRAC_PI_2]);
        let v = velocity_ned(&yawed, &[1.0, 0.0, 0.0]);
        assert!(
            v[0].abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15 && v[2] == 0.0,
            "{v:?}"
        );
    }
}
