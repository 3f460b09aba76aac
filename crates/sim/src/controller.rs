//! The controller in the loop: state in, rotor speeds out.
//!
//! [`simulate`](crate::simulate) calls [`Controller::command`] once per
//! controller period and holds the result until the next call (zero-order
//! hold), the way a flight controller drives its motors. [`HoverLqr`]
//! implements it for both state layouts; a user's controller implements it
//! for the layout it reads and runs in the same scenarios, with the same CSV
//! and plot ([`run_scenario_with`](crate::run_scenario_with)).

use crate::state::FlightState;
use drone_dynamics::rotor;
use dronegen_control::{HoverLqr, HoverReference};

/// A feedback law for a model with `N` states (12: [`drone_dynamics::state`],
/// 13: [`drone_dynamics::quadrotor_quat::state`]).
pub trait Controller<const N: usize> {
    /// The rotor speeds `[n1, n2, n3, n4]` (rev/s) to hold from time `t` (s)
    /// until the next call, given the state `x` and the hover point the
    /// scenario asks for. The model refuses a negative or non-finite speed
    /// (the run stops with [`SimError::Command`](crate::SimError::Command)).
    fn command(&mut self, t: f64, x: &[f64; N], reference: &HoverReference) -> [f64; rotor::COUNT];

    /// The rate the controller was designed for, Hz: the run calls it at
    /// that rate. `None` (the default): at
    /// [`SimConfig::controller_rate`](crate::SimConfig::controller_rate).
    fn design_rate(&self) -> Option<f64> {
        None
    }
}

/// The hover LQR on either layout: the quaternion state is converted to
/// Euler angles ([`FlightState::to_euler_state`]) for the gain, which was
/// designed on the Euler model's linearization. The command is
/// [`HoverLqr::control`] (clamped at zero). Call it as
/// `Controller::command(&mut lqr, ...)`: `lqr.command(x, reference)` is the
/// inherent, unclamped [`HoverLqr::command`].
impl<const N: usize> Controller<N> for HoverLqr
where
    [f64; N]: FlightState,
{
    fn command(
        &mut self,
        _t: f64,
        x: &[f64; N],
        reference: &HoverReference,
    ) -> [f64; rotor::COUNT] {
        self.control(&x.to_euler_state(), reference)
    }

    fn design_rate(&self) -> Option<f64> {
        Some(self.rate())
    }
}
