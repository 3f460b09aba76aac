//! Independent reference for the dronegen workspace tests.
//!
//! A hand-written nalgebra implementation of the equations of `MODEL.md`
//! (frames, rotor forces, the `rigid_body` and `quadrotor` models), written
//! straight from the formulas and independent of the generated code and of
//! CasADi, plus the small tools the integration tests need: a deterministic
//! random number generator, samplers for valid states and parameter sets,
//! central finite differences and error measures.
//!
//! Conventions are those of `MODEL.md`: SI units, NED earth frame, body axes
//! x forward / y right / z down, Z-Y-X Euler angles, rotor speeds in rev/s,
//! state `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`.
#![warn(missing_docs)]

pub mod compare;
pub mod finite_difference;
pub mod frames;
pub mod models;
pub mod params;
pub mod rng;
pub mod rotors;
pub mod sampling;

pub use params::{Airframe, MassProperties};
pub use rng::SplitMix64;
