//! Closed-loop simulation of the generated quadrotor dynamics.
//!
//! - [`Plant`]: the models flown, [`drone_dynamics::Quadrotor`] (Euler
//!   angles, 12 states, [`rk4_step`]) and [`drone_dynamics::QuadrotorQuat`]
//!   (unit quaternion, 13 states, [`rk4_step`]: RK4, then the
//!   quaternion divided by its norm, `| |q| - 1 | <=` [`QUATERNION_NORM_BOUND`]);
//! - [`Controller`]: state in, rotor speeds out, called once per controller
//!   period and held in between; implemented by the hover LQR of
//!   [`dronegen_control`] for both layouts, and by a user's own controller;
//! - [`simulate`]: any plant with any controller;
//! - [`Scenario`]: `hover-recovery`, `step` and `flip` (quaternion model
//!   only, [`flip`]), run by [`run_scenario`] (Euler model),
//!   [`run_scenario_quaternion`] (quaternion model) with the built-in
//!   controllers, or [`run_scenario_with`] with one's own;
//! - [`write_csv`] and [`plot_svg`]: the record as CSV and as a three-panel SVG.
#![warn(missing_docs)]

pub mod controller;
pub mod csv;
pub mod flip;
pub mod integrate;
pub mod plant;
pub mod plot;
pub mod run;
pub mod scenario;
pub mod state;

pub use controller::Controller;
pub use csv::{csv_header, write_csv};
pub use flip::{FlipManeuver, FlipSchedule};
pub use integrate::{QUATERNION_NORM_BOUND, rk4_step};
pub use plant::Plant;
pub use plot::{plot_svg, plot_svg_compare};
pub use run::{
    MAX_SAMPLES, MAX_STEPS, Progress, Sample, SimConfig, SimError, Trajectory, run_scenario,
    run_scenario_quaternion, run_scenario_with, simulate,
};
pub use scenario::{Scenario, UnknownScenario};
pub use state::{FlightState, flip_pitch, unwrapped_pitch};
