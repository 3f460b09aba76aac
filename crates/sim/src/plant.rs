//! The models the simulator integrates: [`Quadrotor`] (Euler angles, 12
//! states) and [`QuadrotorQuat`] (unit quaternion, 13 states).

use crate::integrate::{rk4_step, rk4_step_quaternion};
use drone_dynamics::{InputError, Quadrotor, QuadrotorQuat, quadrotor_quat, rotor, state};

/// A model with `N` states and rotor-speed input that the simulator can step.
pub trait Plant<const N: usize> {
    /// Checks a state and an input with the model's checked API (finite
    /// values, the attitude rule, no negative rotor speed).
    fn check(&self, x: &[f64; N], u: &[f64; rotor::COUNT]) -> Result<(), InputError>;
    /// One integration step of `dt` with `u` held.
    fn step(&self, x: &[f64; N], u: &[f64; rotor::COUNT], dt: f64) -> Result<[f64; N], InputError>;
}

impl Plant<{ state::LEN }> for Quadrotor {
    fn check(&self, x: &[f64; state::LEN], u: &[f64; rotor::COUNT]) -> Result<(), InputError> {
        Quadrotor::check(x, u)
    }

    /// [`rk4_step`]: every stage checked.
    fn step(
        &self,
        x: &[f64; state::LEN],
        u: &[f64; rotor::COUNT],
        dt: f64,
    ) -> Result<[f64; state::LEN], InputError> {
        rk4_step(self, x, u, dt)
    }
}

impl Plant<{ quadrotor_quat::state::LEN }> for QuadrotorQuat {
    fn check(
        &self,
        x: &[f64; quadrotor_quat::state::LEN],
        u: &[f64; rotor::COUNT],
    ) -> Result<(), InputError> {
        QuadrotorQuat::check(x, u)
    }

    /// [`rk4_step_quaternion`]: the quaternion renormalised after the step.
    fn step(
        &self,
        x: &[f64; quadrotor_quat::state::LEN],
        u: &[f64; rotor::COUNT],
        dt: f64,
    ) -> Result<[f64; quadrotor_quat::state::LEN], InputError> {
        rk4_step_quaternion(self, x, u, dt)
    }
}
