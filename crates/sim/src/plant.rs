//! The models the simulator integrates: every [`Multirotor`], with Euler
//! angles (12 states, [`rk4_step`]) or a unit quaternion (13 states,
//! [`rk4_step_quaternion`]).

use crate::integrate::{rk4_step, rk4_step_quaternion};
use drone_dynamics::{InputError, Multirotor, quadrotor_quat, state};

/// A model with `N` states and `NU` rotor speeds as input that the simulator
/// can step.
pub trait Plant<const N: usize, const NU: usize = 4> {
    /// The rotor labels `n1, ..., nN` (the CSV's and the plot's names).
    const ROTOR_LABELS: [&'static str; NU];
    /// Checks a state and an input with the model's checked API (finite
    /// values, the attitude rule, no negative rotor speed).
    fn check(&self, x: &[f64; N], u: &[f64; NU]) -> Result<(), InputError>;
    /// One integration step of `dt` with `u` held.
    fn step(&self, x: &[f64; N], u: &[f64; NU], dt: f64) -> Result<[f64; N], InputError>;
}

impl<M: Multirotor<{ state::LEN }, NU>, const NU: usize> Plant<{ state::LEN }, NU> for M {
    const ROTOR_LABELS: [&'static str; NU] = M::ROTOR_LABELS;

    fn check(&self, x: &[f64; state::LEN], u: &[f64; NU]) -> Result<(), InputError> {
        M::check(x, u)
    }

    /// [`rk4_step`]: every stage checked.
    fn step(
        &self,
        x: &[f64; state::LEN],
        u: &[f64; NU],
        dt: f64,
    ) -> Result<[f64; state::LEN], InputError> {
        rk4_step(self, x, u, dt)
    }
}

impl<M: Multirotor<{ quadrotor_quat::state::LEN }, NU>, const NU: usize>
    Plant<{ quadrotor_quat::state::LEN }, NU> for M
{
    const ROTOR_LABELS: [&'static str; NU] = M::ROTOR_LABELS;

    fn check(
        &self,
        x: &[f64; quadrotor_quat::state::LEN],
        u: &[f64; NU],
    ) -> Result<(), InputError> {
        M::check(x, u)
    }

    /// [`rk4_step_quaternion`]: the quaternion renormalised after the step.
    fn step(
        &self,
        x: &[f64; quadrotor_quat::state::LEN],
        u: &[f64; NU],
        dt: f64,
    ) -> Result<[f64; quadrotor_quat::state::LEN], InputError> {
        rk4_step_quaternion(self, x, u, dt)
    }
}
