//! The controller in the loop: state in, rotor speeds out.
//!
//! [`simulate`](crate::simulate) calls [`Controller::command`] once per
//! controller period and holds the result until the next call (zero-order
//! hold), the way a flight controller drives its motors. [`HoverLqr`]
//! implements it for both state layouts; a user's controller implements it
//! for the layout it reads and runs in the same scenarios, with the same CSV
//! and plot ([`run_scenario_with`](crate::run_scenario_with)).
//!
//! ```
//! use drone_dynamics::{Quadrotor, QuadrotorParams, state};
//! use dronegen_control::HoverReference;
//! use dronegen_sim::{Controller, Scenario, SimConfig, plot_svg, run_scenario_with, write_csv};
//!
//! /// Altitude hold: the four rotors alike, PD on the height error.
//! struct AltitudePd {
//!     hover_speed: f64, // rev/s
//! }
//!
//! impl Controller<12> for AltitudePd {
//!     fn command(&mut self, _t: f64, x: &[f64; 12], reference: &HoverReference) -> [f64; 4] {
//!         let too_low = x[state::P_D] - reference.position[2]; // m (NED: down is +)
//!         let climb_rate = -x[state::W]; // m/s, level
//!         let thrust = 1.0 + 1.5 * too_low - 1.0 * climb_rate; // in hover thrusts
//!         [self.hover_speed * thrust.max(0.0).sqrt(); 4]
//!     }
//! }
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let quad = Quadrotor::new(QuadrotorParams::default())?;
//! let mut pd = AltitudePd { hover_speed: quad.params().hover_rotor_speed() };
//! let run = run_scenario_with(&quad, &mut pd, Scenario::Step, &SimConfig::default(), &mut |_| {})?;
//! let last = run.last().unwrap();
//! assert!((last.x[state::P_D] + 1.0).abs() < 0.01); // 1 m up, as the step asks
//! # let dir = std::env::temp_dir();
//! # let (csv, svg) = (dir.join("dronegen-pd.csv"), dir.join("dronegen-pd.svg"));
//! # let (csv, svg) = (csv.to_str().unwrap(), svg.to_str().unwrap());
//! write_csv(&run, std::fs::File::create(csv)?)?;
//! plot_svg(&run, svg)?;
//! # Ok(())
//! # }
//! ```

use crate::state::FlightState;
use dronegen_control::{HoverLqr, HoverReference};

/// A feedback law for a model with `N` states (12: [`drone_dynamics::state`],
/// 13: [`drone_dynamics::quadrotor_quat::state`]) and `NU` rotors.
pub trait Controller<const N: usize, const NU: usize = 4> {
    /// The rotor speeds `[n1, ..., nN]` (rev/s) to hold from time `t` (s)
    /// until the next call, given the state `x` and the hover point the
    /// scenario asks for. The model refuses a negative or non-finite speed
    /// (the run stops with [`SimError::Command`](crate::SimError::Command)).
    fn command(&mut self, t: f64, x: &[f64; N], reference: &HoverReference) -> [f64; NU];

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
impl<const N: usize, const NU: usize> Controller<N, NU> for HoverLqr<NU>
where
    [f64; N]: FlightState,
{
    fn command(&mut self, _t: f64, x: &[f64; N], reference: &HoverReference) -> [f64; NU] {
        self.control(&x.to_euler_state(), reference)
    }

    fn design_rate(&self) -> Option<f64> {
        Some(self.rate())
    }
}
