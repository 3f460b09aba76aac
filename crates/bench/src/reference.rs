//! A hand-written quadrotor `x_dot = f(x, u)` from MODEL.md, generic over the
//! number type, for the forward-mode AD anchor.
//!
//! Written from the equations on that page, not from `codegen/`, so that its
//! derivatives check the derivation's Jacobians independently. Parameters stay
//! `f64`: AD differentiates with respect to `x` and `u` only.

use std::f64::consts::PI;

use drone_dynamics::QuadrotorParams;

use crate::dual::Scalar;

/// `x_dot = f(x, u)` of MODEL.md's model `quadrotor`.
///
/// `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`,
/// `u = [n1, n2, n3, n4]` in rev/s; `x_dot` in state order.
#[must_use]
pub fn dynamics<T: Scalar>(x: &[T; 12], n: &[T; 4], params: &QuadrotorParams) -> [T; 12] {
    let QuadrotorParams {
        m,
        g,
        jx,
        jy,
        jz,
        jxz,
        jp,
        l,
        d,
        rho,
        ct0,
        ct1,
        ct2,
        cq0,
        cq1,
        cq2,
        kc,
    } = *params;
    let [_p_n, _p_e, _p_d, phi, theta, psi, u, v, w, p, q, r] = *x;
    let (s_phi, c_phi) = (phi.sin(), phi.cos());
    let (s_th, c_th) = (theta.sin(), theta.cos());
    let (s_psi, c_psi) = (psi.sin(), psi.cos());

    // pE_dot = R_b^E V^b, with R_E^b = R_x(phi) R_y(theta) R_z(psi) and R_b^E its transpose.
    let p_n_dot = u * (c_th * c_psi)
        + v * (s_phi * s_th * c_psi - c_phi * s_psi)
        + w * (c_phi * s_th * c_psi + s_phi * s_psi);
    let p_e_dot = u * (c_th * s_psi)
        + v * (s_phi * s_th * s_psi + c_phi * c_psi)
        + w * (c_phi * s_th * s_psi - s_phi * c_psi);
    let p_d_dot = -(u * s_th) + v * (s_phi * c_th) + w * (c_phi * c_th);

    // Theta_dot = H(Theta)^-1 omega.
    let q_s_r_c = q * s_phi + r * c_phi;
    let phi_dot = p + q_s_r_c * theta.tan();
    let theta_dot = q * c_phi - r * s_phi;
    let psi_dot = q_s_r_c / c_th;

    // Rotor thrust and torque with the inflow V_a = -w along the thrust axis -z_b.
    let advance = -w / d; // V_a / D
    let (d4, d5) = (d * d * d * d, d * d * d * d * d);
    let thrust =
        |n_i: T| (n_i * n_i * ct0 + n_i * advance * ct1 + advance * advance * ct2) * (rho * d4);
    let torque =
        |n_i: T| (n_i * n_i * cq0 + n_i * advance * cq1 + advance * advance * cq2) * (rho * d5);
    let [n1, n2, n3, n4] = *n;
    let [t1, t2, t3, t4] = [thrust(n1), thrust(n2), thrust(n3), thrust(n4)];
    let [q1, q2, q3, q4] = [torque(n1), torque(n2), torque(n3), torque(n4)];

    // Forces in body axes: rotors, gravity, lumped drag.
    let speeds_squared = n1 * n1 + n2 * n2 + n3 * n3 + n4 * n4;
    let drag = speeds_squared * (-rho * ct0 * d4 * kc);
    let force_x = -(s_th * (m * g)) + drag * u;
    let force_y = c_th * s_phi * (m * g) + drag * v;
    let force_z = -(t1 + t2 + t3 + t4) + c_th * c_phi * (m * g) + drag * w;

    // V_dot = F/m - omega x V.
    let u_dot = force_x / m - (q * w - r * v);
    let v_dot = force_y / m - (r * u - p * w);
    let w_dot = force_z / m - (p * v - q * u);

    // Moments of the rotors on the square of side l, and the rotors' momentum h_r along z_b.
    let half = l / 2.0;
    let moment_l = (-t1 - t2 + t3 + t4) * half;
    let moment_m = (t1 - t2 - t3 + t4) * half;
    let moment_n = -q1 + q2 - q3 + q4;
    let h_r = (n1 - n2 + n3 - n4) * (jp * 2.0 * PI);

    // omega_dot = J^-1 ([L, M, N] - omega x (J omega + h_r)).
    let h_x = p * jx - r * jxz;
    let h_y = q * jy;
    let h_z = r * jz - p * jxz + h_r;
    let tau_x = moment_l - (q * h_z - r * h_y);
    let tau_y = moment_m - (r * h_x - p * h_z);
    let tau_z = moment_n - (p * h_y - q * h_x);
    let det = jx * jz - jxz * jxz;
    let p_dot = (tau_x * jz + tau_z * jxz) / det;
    let q_dot = tau_y / jy;
    let r_dot = (tau_x * jxz + tau_z * jx) / det;

    [
        p_n_dot, p_e_dot, p_d_dot, phi_dot, theta_dot, psi_dot, u_dot, v_dot, w_dot, p_dot, q_dot,
        r_dot,
    ]
}
