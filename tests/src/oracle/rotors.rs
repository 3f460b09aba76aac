//! Rotor thrust and torque, rotor forces and moments, drag and rotor angular
//! momentum of the `quadrotor` model (`docs/model.md`, "Model `quadrotor`").

use core::f64::consts::PI;

use super::params::Airframe;
use super::vector::{Vec3, add, mat_vec, scale};
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// Spin direction `s_i` of each rotor: rotor i spins about `s_i * z_b`.
pub const SPIN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Rotor hub positions in units of `l/2` (body x, y): 1 front-right,
/// 2 rear-right, 3 rear-left, 4 front-left.
pub const LAYOUT: [[f64; 2]; 4] = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]];

/// Position of rotor `i` (zero-based) in body axes (m).
#[must_use]
pub fn rotor_position(i: usize, p: &Airframe) -> Vec3<f64> {
    let h = p.l / 2.0;
    [LAYOUT[i][0] * h, LAYOUT[i][1] * h, 0.0]
}

/// A coefficient polynomial `c0 + c1*J + c2*J^2` in the advance ratio
/// `J = V_a/(n D)`, multiplied out by `n^2` so that it is smooth at `n = 0`:
/// `c0*n^2 + c1*n*(V_a/D) + c2*(V_a/D)^2`.
fn coefficient_times_n_squared<S: Scalar>(c: &[f64; 3], n: S, va_over_d: S) -> S {
    n * n * c[0] + n * va_over_d * c[1] + va_over_d * va_over_d * c[2]
}

/// Thrust `T_i` (N) and torque `Q_i` (N m) of each rotor:
/// `T_i = rho*D^4*(CT0*n_i^2 + CT1*n_i*V_a/D + CT2*(V_a/D)^2)`,
/// `Q_i = rho*D^5*(CQ0*n_i^2 + CQ1*n_i*V_a/D + CQ2*(V_a/D)^2)`, with the
/// axial inflow `V_a = -w` (airspeed along the thrust axis `-z_b`).
#[must_use]
pub fn rotor_thrust_torque<S: Scalar>(
    n: &[S; 4],
    velocity_body: &Vec3<S>,
    p: &Airframe,
) -> ([S; 4], [S; 4]) {
    let va_over_d = -velocity_body[2] / p.d;
    let thrust =
        n.map(|ni| coefficient_times_n_squared(&p.ct, ni, va_over_d) * (p.rho * p.d.powi(4)));
    let torque =
        n.map(|ni| coefficient_times_n_squared(&p.cq, ni, va_over_d) * (p.rho * p.d.powi(5)));
    (thrust, torque)
}

/// Total rotor force `F_T` (N) and moment `[L, M, N]` (N m) on the airframe,
/// body axes. Each rotor pushes along `-z_b` with `T_i` at its hub
/// `r_i = [x_i, y_i, 0]`, so it adds `r_i x [0, 0, -T_i] = [-y_i T_i, x_i T_i, 0]`
/// to the moment; its drag torque reacts on the airframe as `-s_i*Q_i` about `z_b`.
#[must_use]
pub fn rotor_forces_moments<S: Scalar>(
    n: &[S; 4],
    velocity_body: &Vec3<S>,
    p: &Airframe,
) -> (Vec3<S>, Vec3<S>) {
    let (thrust, torque) = rotor_thrust_torque(n, velocity_body, p);
    let o = S::from_f64(0.0);
    let (mut total_thrust, mut moment) = (o, [o; 3]);
    for i in 0..4 {
        let [x_i, y_i, _] = rotor_position(i, p);
        total_thrust = total_thrust + thrust[i];
        moment[0] = moment[0] - thrust[i] * y_i;
        moment[1] = moment[1] + thrust[i] * x_i;
        moment[2] = moment[2] - torque[i] * SPIN[i];
    }
    ([o, o, -total_thrust], moment)
}

/// Drag `F_A = -rho*CT0*D^4*(n1^2 + n2^2 + n3^2 + n4^2)*Kc*V^b` (N), seed eq. 18.
#[must_use]
pub fn drag_force<S: Scalar>(velocity_body: &Vec3<S>, n: &[S; 4], p: &Airframe) -> Vec3<S> {
    let speeds_squared = n[0] * n[0] + n[1] * n[1] + n[2] * n[2] + n[3] * n[3];
    let factor = speeds_squared * (-p.rho * p.ct[0] * p.d.powi(4) * p.kc);
    scale(velocity_body, factor)
}

/// Rotor angular momentum `h_r = sum_i Jp * 2*pi*n_i * s_i * z_b` (kg m^2/s).
#[must_use]
pub fn rotor_angular_momentum<S: Scalar>(n: &[S; 4], p: &Airframe) -> Vec3<S> {
    let o = S::from_f64(0.0);
    let spin_sum = (0..4).fold(o, |sum, i| sum + n[i] * SPIN[i]);
    [o, o, spin_sum * (p.jp * 2.0 * PI)]
}

/// Total angular momentum `H_total = J*omega + h_r` (kg m^2/s), a vector.
#[must_use]
pub fn angular_momentum<S: Scalar>(rates: &Vec3<S>, n: &[S; 4], p: &Airframe) -> Vec3<S> {
    add(
        &mat_vec(&p.body.inertia(), rates),
        &rotor_angular_momentum(n, p),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use drone_dynamics::QuadrotorParams;

    fn default_airframe() -> Airframe {
        Airframe::from(&QuadrotorParams::default())
    }

    #[test]
    fn moments_match_model_md_sums() {
        // docs/model.md writes the sums out: L = (l/2)(-T1-T2+T3+T4),
        // M = (l/2)(T1-T2-T3+T4), N = -Q1+Q2-Q3+Q4.
        let mut p = default_airframe();
        p.ct = [0.11, -0.05, 0.02];
        p.cq = [0.007, 0.001, -0.003];
        let n = [60.0, 70.0, 80.0, 90.0];
        let v = [1.0, -2.0, 3.0];
        let (t, q) = rotor_thrust_torque(&n, &v, &p);
        let (f, mom) = rotor_forces_moments(&n, &v, &p);
        let h = p.l / 2.0;
        let expected_f = [0.0, 0.0, -(t[0] + t[1] + t[2] + t[3])];
        let expected_m = [
            h * (-t[0] - t[1] + t[2] + t[3]),
            h * (t[0] - t[1] - t[2] + t[3]),
            -q[0] + q[1] - q[2] + q[3],
        ];
        for i in 0..3 {
            assert!((f[i] - expected_f[i]).abs() < 1e-12, "{f:?}");
            assert!((mom[i] - expected_m[i]).abs() < 1e-12, "{mom:?}");
        }
    }

    #[test]
    fn static_thrust() {
        let p = default_airframe();
        let (t, q) = rotor_thrust_torque(&[50.0; 4], &[0.0; 3], &p);
        let t0 = p.rho * p.d.powi(4) * p.ct[0] * 2500.0;
        let q0 = p.rho * p.d.powi(5) * p.cq[0] * 2500.0;
        assert!((t[0] - t0).abs() < 1e-12 && (q[3] - q0).abs() < 1e-12);
    }
}
