//! Independent reference for the dronegen workspace tests.
//!
//! The [`oracle`]: a hand-written model of the equations of `docs/model.md`
//! (frames, rotor forces, the `rigid_body` and `quadrotor` models), written
//! straight from the formulas and independent of the generated code and of
//! CasADi, generic over its [`Scalar`] so that the same model gives values
//! (`f64`) and exact derivatives ([`Dual`] numbers, [`forward_ad`]). Plus the
//! small tools the integration tests and benchmarks need: a deterministic
//! random number generator, samplers for valid states and parameter sets,
//! finite differences, the term scale of an IR function's entries
//! ([`scale`]) that every comparison is relative to, comparisons whose
//! failure names the reference file, the function and the entry
//! ([`compare`]), and counts and structure read from the IR ([`ir`]).
//!
//! Conventions are those of `docs/model.md`: SI units, NED earth frame, body axes
//! x forward / y right / z down, Z-Y-X Euler angles, rotor speeds in rev/s,
//! state `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`.
#![warn(missing_docs)]

pub mod compare;
pub mod dual;
pub mod finite_difference;
pub mod forward_ad;
pub mod ir;
pub mod oracle;
pub mod rng;
pub mod sampling;
pub mod scalar;
pub mod scale;

pub use dual::Dual;
pub use rng::SplitMix64;
pub use scalar::Scalar;
