//! What a controller needs beyond the generated `f`, `A` and `B` of
//! [`drone_dynamics`]:
//!
//! - [`trim`]: the hover trim of any rotor table (least-norm squared speeds
//!   of the generated allocation matrix) and a Newton trim for steady climb,
//!   descent and level flight on the generated dynamics (both return
//!   [`Trim`]), for every [`drone_dynamics::Multirotor`];
//! - [`mixer`]: total thrust and body moments to rotor speeds;
//! - [`discretize`]: zero-order-hold discretization (matrix exponential);
//! - [`riccati`]: discrete LQR from the discrete algebraic Riccati equation;
//! - [`hover`]: a hover LQR controller built from all of the above, for any
//!   rotor count.
#![warn(missing_docs)]

pub mod discretize;
pub mod hover;
pub mod mixer;
pub mod riccati;
pub mod trim;

pub use discretize::{DiscretizeError, discretize_zoh, expm};
pub use hover::{
    ControllerError, HoverLqr, HoverReference, LqrWeights, hover_deviation, wrap_angle,
};
pub use mixer::{Mixer, MixerError};
pub use riccati::{DareOptions, Lqr, RiccatiError, dare_residual, dlqr};
pub use trim::{SteadyFlight, Trim, TrimError, TrimOptions, climb_trim, hover_trim, steady_trim};
