//! The equations of motion of `MODEL.md`: the `rigid_body` model (force and
//! moment input) and the `quadrotor` model (rotor-speed input).
//!
//! State `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`; `x_dot` in
//! the same order.

use crate::frames::{euler_rate_matrix_inverse, gravity_body, rotation_body_to_earth};
use crate::params::{Airframe, MassProperties};
use crate::rotors::{drag_force, rotor_angular_momentum, rotor_forces_moments};
use nalgebra::{SVector, Vector3, Vector4, Vector6};

/// A 12-entry state or state derivative.
pub type State = SVector<f64, 12>;

/// The four blocks of a state: position `pE` (NED, m), Euler angles
/// `Theta = [phi, theta, psi]` (rad), body velocity `V^b` (m/s) and body rates
/// `omega = [p, q, r]` (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateBlocks {
    /// Position in NED (m).
    pub position: Vector3<f64>,
    /// Euler angles `[phi, theta, psi]` (rad).
    pub euler: Vector3<f64>,
    /// Body velocity `[u, v, w]` (m/s).
    pub velocity: Vector3<f64>,
    /// Body rates `[p, q, r]` (rad/s).
    pub rates: Vector3<f64>,
}

impl StateBlocks {
    /// Split a state vector into its blocks.
    pub fn from_state(x: &State) -> Self {
        Self {
            position: x.fixed_rows::<3>(0).into_owned(),
            euler: x.fixed_rows::<3>(3).into_owned(),
            velocity: x.fixed_rows::<3>(6).into_owned(),
            rates: x.fixed_rows::<3>(9).into_owned(),
        }
    }

    /// Stack the blocks into a state vector.
    pub fn to_state(&self) -> State {
        let mut x = State::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.position);
        x.fixed_rows_mut::<3>(3).copy_from(&self.euler);
        x.fixed_rows_mut::<3>(6).copy_from(&self.velocity);
        x.fixed_rows_mut::<3>(9).copy_from(&self.rates);
        x
    }
}

/// The shared rigid-body equations, given the external force `F` (without
/// gravity) and the moment `[L, M, N]` in body axes and the angular momentum
/// `h_r` carried by spinning parts (zero for the `rigid_body` model):
///
/// ```text
/// pE_dot    = R_b^E * V^b
/// Theta_dot = H(Theta)^-1 * omega
/// V_dot     = (F + F_g^b)/m - omega x V^b
/// omega_dot = J^-1 * ([L, M, N] - omega x (J*omega + h_r))
/// ```
///
/// Panics if `J` is singular (the tests only draw positive definite `J`).
pub fn rigid_body_equations(
    x: &State,
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
    rotor_momentum: &Vector3<f64>,
    body: &MassProperties,
) -> State {
    let s = StateBlocks::from_state(x);
    let j = body.inertia();
    let j_inv = j.try_inverse().expect("inertia matrix must be invertible");
    let gravity = gravity_body(&s.euler, body.m, body.g);
    let omega = s.rates;
    StateBlocks {
        position: rotation_body_to_earth(&s.euler) * s.velocity,
        euler: euler_rate_matrix_inverse(&s.euler) * omega,
        velocity: (force + gravity) / body.m - omega.cross(&s.velocity),
        rates: j_inv * (moment - omega.cross(&(j * omega + rotor_momentum))),
    }
    .to_state()
}

/// `x_dot` of the `rigid_body` model, input `u = [X, Y, Z, L, M, N]` (N, N m).
pub fn rigid_body_xdot(x: &State, u: &Vector6<f64>, body: &MassProperties) -> State {
    let force = Vector3::new(u[0], u[1], u[2]);
    let moment = Vector3::new(u[3], u[4], u[5]);
    rigid_body_equations(x, &force, &moment, &Vector3::zeros(), body)
}

/// `x_dot` of the `quadrotor` model, input `u = [n1, n2, n3, n4]` (rev/s):
/// rotor thrust `F_T` and drag `F_A` as the external force, the rotor moments
/// `[L, M, N]`, and the rotor momentum `h_r` in the gyroscopic term.
pub fn quadrotor_xdot(x: &State, n: &Vector4<f64>, p: &Airframe) -> State {
    let velocity = Vector3::new(x[6], x[7], x[8]);
    let (thrust, moment) = rotor_forces_moments(n, &velocity, p);
    let drag = drag_force(&velocity, n, p);
    let h_r = rotor_angular_momentum(n, p);
    rigid_body_equations(x, &(thrust + drag), &moment, &h_r, &p.body)
}

/// [`rigid_body_xdot`] on the flat arrays the generated functions take:
/// `x` (12), `u = [X, Y, Z, L, M, N]`, `params = [m, g, Jx, Jy, Jz, Jxz]`.
pub fn rigid_body_dynamics(x: &[f64; 12], u: &[f64; 6], params: &[f64; 6]) -> [f64; 12] {
    let body = MassProperties::from_array(params);
    rigid_body_xdot(&State::from(*x), &Vector6::from(*u), &body).into()
}

/// [`quadrotor_xdot`] on the flat arrays the generated functions take:
/// `x` (12), `u = [n1, n2, n3, n4]`, `params` (17, `MODEL.md` order).
pub fn quadrotor_dynamics(x: &[f64; 12], u: &[f64; 4], params: &[f64; 17]) -> [f64; 12] {
    let p = Airframe::from_array(params);
    quadrotor_xdot(&State::from(*x), &Vector4::from(*u), &p).into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_round_trip() {
        let x = State::from_fn(|i, _| i as f64);
        assert_eq!(StateBlocks::from_state(&x).to_state(), x);
    }

    #[test]
    fn hover_is_equilibrium() {
        let p = Airframe::model_md_default();
        let n = Vector4::repeat(p.hover_rotor_speed());
        let mut x = State::zeros();
        x[2] = -10.0;
        x[5] = 0.8;
        assert!(quadrotor_xdot(&x, &n, &p).abs().max() < 1e-12);
    }

    #[test]
    fn free_fall() {
        let body = Airframe::model_md_default().body;
        let xdot = rigid_body_xdot(&State::zeros(), &Vector6::zeros(), &body);
        let mut expected = State::zeros();
        expected[8] = body.g;
        assert_eq!(xdot, expected);
    }

    #[test]
    fn seed_erratum_2_roll_axis() {
        // MODEL.md errata 2: p_dot = (Jz*L + Jxz*N)/G at omega = 0,
        // with G = Jx*Jz - Jxz^2.
        let body = MassProperties::from_array(&[1.0, 9.81, 0.02, 0.03, 0.05, 0.004]);
        let u = Vector6::new(0.0, 0.0, 0.0, 0.7, 0.2, -0.3);
        let xdot = rigid_body_xdot(&State::zeros(), &u, &body);
        let g = body.jx * body.jz - body.jxz * body.jxz;
        let p_dot = (body.jz * u[3] + body.jxz * u[5]) / g;
        assert!((xdot[9] - p_dot).abs() < 1e-12 * p_dot.abs());
        assert!((xdot[10] - u[4] / body.jy).abs() < 1e-12);
    }
}
