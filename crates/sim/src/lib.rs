//! Closed-loop simulation of the generated quadrotor dynamics.
//!
//! - [`rk4_step`]: one fixed RK4 step over the generated `f`
//!   ([`drone_dynamics::Quadrotor::checked_dynamics`]);
//! - [`simulate`]: the hover LQR of [`dronegen_control`] in the loop, its
//!   output held between controller updates (zero-order hold);
//! - [`Scenario`]: `hover-recovery` and `step`, run by [`run_scenario`];
//! - [`write_csv`] and [`plot_svg`]: the record as CSV and as a three-panel SVG.
#![warn(missing_docs)]

pub mod csv;
pub mod integrate;
pub mod plot;
pub mod run;
pub mod scenario;

pub use csv::{csv_header, write_csv};
pub use integrate::rk4_step;
pub use plot::plot_svg;
pub use run::{
    MAX_SAMPLES, MAX_STEPS, Progress, Sample, SimConfig, SimError, Trajectory, run_scenario,
    simulate,
};
pub use scenario::{Scenario, UnknownScenario};
