//! Rotor thrust and torque, rotor forces and moments, drag and rotor angular
//! momentum of the `quadrotor` model (`MODEL.md`, "Model `quadrotor`").

use crate::params::Airframe;
use core::f64::consts::PI;
use nalgebra::{Vector3, Vector4};

/// Spin direction `s_i` of each rotor: rotor i spins about `s_i * z_b`.
pub const SPIN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Rotor hub positions in units of `l/2` (body x, y): 1 front-right,
/// 2 rear-right, 3 rear-left, 4 front-left.
pub const LAYOUT: [[f64; 2]; 4] = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]];

/// Position of rotor `i` (zero-based) in body axes (m).
pub fn rotor_position(i: usize, p: &Airframe) -> Vector3<f64> {
    let h = p.l / 2.0;
    Vector3::new(LAYOUT[i][0] * h, LAYOUT[i][1] * h, 0.0)
}

/// Evaluate a coefficient polynomial `c0 + c1*J + c2*J^2` in the form that
/// is multiplied out by `n^2` (smooth at `n = 0`): returns
/// `c0*n^2 + c1*n*(V_a/D) + c2*(V_a/D)^2`.
fn coefficient_times_n_squared(c: &[f64; 3], n: f64, va_over_d: f64) -> f64 {
    c[0] * n * n + c[1] * n * va_over_d + c[2] * va_over_d * va_over_d
}

/// Thrust `T_i` (N) and torque `Q_i` (N m) of each rotor:
/// `T_i = rho*D^4*(CT0*n_i^2 + CT1*n_i*V_a/D + CT2*(V_a/D)^2)`,
/// `Q_i = rho*D^5*(CQ0*n_i^2 + CQ1*n_i*V_a/D + CQ2*(V_a/D)^2)`, with the
/// axial inflow `V_a = -w` (airspeed along the thrust axis `-z_b`).
pub fn rotor_thrust_torque(
    n: &Vector4<f64>,
    velocity_body: &Vector3<f64>,
    p: &Airframe,
) -> (Vector4<f64>, Vector4<f64>) {
    let va = -velocity_body[2];
    let j = va / p.d;
    let thrust = n.map(|ni| p.rho * p.d.powi(4) * coefficient_times_n_squared(&p.ct, ni, j));
    let torque = n.map(|ni| p.rho * p.d.powi(5) * coefficient_times_n_squared(&p.cq, ni, j));
    (thrust, torque)
}

/// Total rotor force `F_T` (N) and moment `[L, M, N]` (N m) on the airframe,
/// body axes. Each rotor pushes along `-z_b` with `T_i` at its hub, so it adds
/// `r_i x [0, 0, -T_i]` to the moment; its drag torque reacts on the airframe
/// as `-s_i*Q_i` about `z_b`.
pub fn rotor_forces_moments(
    n: &Vector4<f64>,
    velocity_body: &Vector3<f64>,
    p: &Airframe,
) -> (Vector3<f64>, Vector3<f64>) {
    let (thrust, torque) = rotor_thrust_torque(n, velocity_body, p);
    let mut force = Vector3::zeros();
    let mut moment = Vector3::zeros();
    for i in 0..4 {
        let f_i = Vector3::new(0.0, 0.0, -thrust[i]);
        force += f_i;
        moment += rotor_position(i, p).cross(&f_i);
        moment += Vector3::new(0.0, 0.0, -SPIN[i] * torque[i]);
    }
    (force, moment)
}

/// Drag `F_A = -rho*CT0*D^4*(n1^2 + n2^2 + n3^2 + n4^2)*Kc*V^b` (N), seed eq. 18.
pub fn drag_force(velocity_body: &Vector3<f64>, n: &Vector4<f64>, p: &Airframe) -> Vector3<f64> {
    -p.rho * p.ct[0] * p.d.powi(4) * n.norm_squared() * p.kc * velocity_body
}

/// Rotor angular momentum `h_r = sum_i Jp * 2*pi*n_i * s_i * z_b` (kg m^2/s).
pub fn rotor_angular_momentum(n: &Vector4<f64>, p: &Airframe) -> Vector3<f64> {
    let mut h = Vector3::zeros();
    for i in 0..4 {
        h += Vector3::new(0.0, 0.0, p.jp * 2.0 * PI * n[i] * SPIN[i]);
    }
    h
}

/// Total angular momentum `H_total = J*omega + h_r` (kg m^2/s), a vector.
pub fn angular_momentum(rates: &Vector3<f64>, n: &Vector4<f64>, p: &Airframe) -> Vector3<f64> {
    p.body.inertia() * rates + rotor_angular_momentum(n, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_match_model_md_sums() {
        // MODEL.md writes the sums out: L = (l/2)(-T1-T2+T3+T4),
        // M = (l/2)(T1-T2-T3+T4), N = -Q1+Q2-Q3+Q4.
        let mut p = Airframe::model_md_default();
        p.ct = [0.11, -0.05, 0.02];
        p.cq = [0.007, 0.001, -0.003];
        let n = Vector4::new(60.0, 70.0, 80.0, 90.0);
        let v = Vector3::new(1.0, -2.0, 3.0);
        let (t, q) = rotor_thrust_torque(&n, &v, &p);
        let (f, mom) = rotor_forces_moments(&n, &v, &p);
        let h = p.l / 2.0;
        let expected_f = Vector3::new(0.0, 0.0, -(t[0] + t[1] + t[2] + t[3]));
        let expected_m = Vector3::new(
            h * (-t[0] - t[1] + t[2] + t[3]),
            h * (t[0] - t[1] - t[2] + t[3]),
            -q[0] + q[1] - q[2] + q[3],
        );
        assert!((f - expected_f).abs().max() < 1e-12);
        assert!((mom - expected_m).abs().max() < 1e-12);
    }

    #[test]
    fn static_thrust() {
        let p = Airframe::model_md_default();
        let n = Vector4::repeat(50.0);
        let (t, q) = rotor_thrust_torque(&n, &Vector3::zeros(), &p);
        let t0 = 1.225 * 0.254_f64.powi(4) * 0.11 * 2500.0;
        let q0 = 1.225 * 0.254_f64.powi(5) * 0.0072 * 2500.0;
        assert!((t[0] - t0).abs() < 1e-12 && (q[3] - q0).abs() < 1e-12);
    }
}
