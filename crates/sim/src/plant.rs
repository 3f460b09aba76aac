//! The models the simulator integrates: every [`Multirotor`], its attitude
//! (Euler angles or a unit quaternion) the model type's, stepped by
//! [`rk4_step`].

use crate::integrate::rk4_step;
#[cfg(doc)]
use drone_dynamics::Model;
use drone_dynamics::{InputError, Multirotor};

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

/// Every rotor-speed model: the attitude (and with it whether the step
/// renormalises a quaternion) is the model type's, [`Model::ATTITUDE`].
impl<M: Multirotor<N, NU>, const N: usize, const NU: usize> Plant<N, NU> for M {
    const ROTOR_LABELS: [&'static str; NU] = M::ROTOR_LABELS;

    fn check(&self, x: &[f64; N], u: &[f64; NU]) -> Result<(), InputError> {
        M::check(x, u)
    }

    /// [`rk4_step`]: the generated step, checked (the quaternion renormalised).
    fn step(&self, x: &[f64; N], u: &[f64; NU], dt: f64) -> Result<[f64; N], InputError> {
        rk4_step(self, x, u, dt)
    }
}
