//! Frames and rotations of `MODEL.md`: elementary frame rotations, the
//! earth-to-body rotation, Euler-rate kinematics, gravity in body axes and the
//! NED velocity.
//!
//! Euler angles are passed as `Theta = [phi, theta, psi]` (rad).

use nalgebra::{Matrix3, Vector3};

/// Frame rotation about x by `phi`:
/// `R_x = [[1, 0, 0], [0, c, s], [0, -s, c]]`.
#[rustfmt::skip]
pub fn rot_x(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(
        1.0, 0.0, 0.0,
        0.0, c, s,
        0.0, -s, c,
    )
}

/// Frame rotation about y by `theta`:
/// `R_y = [[c, 0, -s], [0, 1, 0], [s, 0, c]]`.
#[rustfmt::skip]
pub fn rot_y(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(
        c, 0.0, -s,
        0.0, 1.0, 0.0,
        s, 0.0, c,
    )
}

/// Frame rotation about z by `psi`:
/// `R_z = [[c, s, 0], [-s, c, 0], [0, 0, 1]]`.
#[rustfmt::skip]
pub fn rot_z(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(
        c, s, 0.0,
        -s, c, 0.0,
        0.0, 0.0, 1.0,
    )
}

/// Earth-to-body rotation `R_E^b = R_x(phi) * R_y(theta) * R_z(psi)`.
pub fn rotation_earth_to_body(euler: &Vector3<f64>) -> Matrix3<f64> {
    rot_x(euler[0]) * rot_y(euler[1]) * rot_z(euler[2])
}

/// Body-to-earth rotation `R_b^E = (R_E^b)^T`.
pub fn rotation_body_to_earth(euler: &Vector3<f64>) -> Matrix3<f64> {
    rotation_earth_to_body(euler).transpose()
}

/// Euler-rate matrix `H(Theta)` with `omega = H * Theta_dot`:
/// `[[1, 0, -s_th], [0, c_phi, s_phi*c_th], [0, -s_phi, c_phi*c_th]]`.
#[rustfmt::skip]
pub fn euler_rate_matrix(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sphi, cphi) = euler[0].sin_cos();
    let (sth, cth) = euler[1].sin_cos();
    Matrix3::new(
        1.0, 0.0, -sth,
        0.0, cphi, sphi * cth,
        0.0, -sphi, cphi * cth,
    )
}

/// `H(Theta)^-1`, read off the `Theta_dot` formula of `MODEL.md`:
/// `[[1, s_phi*tan_th, c_phi*tan_th], [0, c_phi, -s_phi], [0, s_phi/c_th, c_phi/c_th]]`.
/// Singular (infinite) at `cos(theta) = 0`.
#[rustfmt::skip]
pub fn euler_rate_matrix_inverse(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (sphi, cphi) = euler[0].sin_cos();
    let cth = euler[1].cos();
    let tth = euler[1].tan();
    Matrix3::new(
        1.0, sphi * tth, cphi * tth,
        0.0, cphi, -sphi,
        0.0, sphi / cth, cphi / cth,
    )
}

/// Gravity in body axes, `F_g^b = R_E^b * [0, 0, m*g]` (N): down is +z in NED.
pub fn gravity_body(euler: &Vector3<f64>, m: f64, g: f64) -> Vector3<f64> {
    rotation_earth_to_body(euler) * Vector3::new(0.0, 0.0, m * g)
}

/// NED velocity `V^E = R_b^E * V^b` (m/s).
pub fn velocity_ned(euler: &Vector3<f64>, velocity_body: &Vector3<f64>) -> Vector3<f64> {
    rotation_body_to_earth(euler) * velocity_body
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) -> bool {
        (a - b).abs().max() <= tol
    }

    #[test]
    fn rotation_is_orthonormal() {
        let e = Vector3::new(0.3, -0.7, 2.1);
        let r = rotation_earth_to_body(&e);
        assert!(close(&(r * r.transpose()), &Matrix3::identity(), 1e-15));
        assert!((r.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn inverse_kinematics_matrix_inverts_h() {
        let e = Vector3::new(-1.1, 0.9, 0.4);
        let h = euler_rate_matrix(&e);
        let by_nalgebra = h.try_inverse().expect("H invertible away from gimbal lock");
        assert!(close(&euler_rate_matrix_inverse(&e), &by_nalgebra, 1e-14));
        assert!((h.determinant() - e[1].cos()).abs() < 1e-15);
    }

    #[test]
    fn gravity_closed_form() {
        // MODEL.md: F_g^b = m*g*[-s_th, c_th*s_phi, c_th*c_phi].
        let (phi, theta, psi) = (0.4_f64, -0.3_f64, 1.7_f64);
        let fg = gravity_body(&Vector3::new(phi, theta, psi), 2.0, 9.81);
        let w = 2.0 * 9.81;
        let expected = Vector3::new(
            -w * theta.sin(),
            w * theta.cos() * phi.sin(),
            w * theta.cos() * phi.cos(),
        );
        assert!((fg - expected).abs().max() < 1e-14);
    }

    #[test]
    fn yaw_only_velocity() {
        // Yawed 90 deg right (psi = +pi/2): body x points east.
        let v = velocity_ned(
            &Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2),
            &Vector3::new(1.0, 0.0, 0.0),
        );
        assert!((v - Vector3::new(0.0, 1.0, 0.0)).abs().max() < 1e-15);
    }
}
