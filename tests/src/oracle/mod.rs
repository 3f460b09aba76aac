//! The independent oracle: a hand-written model of `docs/model.md` in Rust.
//!
//! Written straight from the equations of that page, sharing no code with
//! the derivation (`codegen/`, CasADi), the IR or the generated crate, so
//! that where they agree with it, they agree with the specification. Every
//! function is generic over its [`Scalar`](crate::Scalar): on `f64` it gives
//! values, on [`Dual`](crate::Dual) numbers their exact derivatives
//! ([`quadrotor::linearization`], [`rigid_body::linearization`]), which the
//! tests and the forward-AD benchmark use.
//!
//! Parameters ([`Airframe`], [`MassProperties`]) are named physical
//! quantities, filled by field name from the generated crate's parameter
//! structs: the parameter table is the derivation's, the physics is the
//! oracle's.
//!
//! - [`vector`]: `[S; 3]` vectors and 3x3 matrices;
//! - [`frames`]: rotations, Euler-rate kinematics, gravity, NED velocity;
//! - [`rotors`]: thrust and torque, rotor forces and moments, drag, angular momentum;
//! - [`rigid_body`]: the equations of motion and the `rigid_body` model;
//! - [`quadrotor`]: the `quadrotor` model;
//! - [`quaternion`]: the quaternion attitude and the `quadrotor_quat` model;
//! - [`multirotor`]: any multirotor of a rotor table (`codegen/airframes/`),
//!   Euler or quaternion attitude.
//! - [`discrete`]: one RK4 step of either model, whose Jacobians `F`, `G`
//!   come from the same forward-mode AD.
//!
//! If the derivation changes on purpose, this module changes with it (and
//! so does the Python tests' own reference, `codegen/tests/reference.py`).

pub mod discrete;
pub mod frames;
pub mod multirotor;
pub mod params;
pub mod quadrotor;
pub mod quaternion;
pub mod rigid_body;
pub mod rotors;
pub mod vector;

pub use params::{Airframe, MassProperties};

/// Where the oracle lives, for failure messages.
pub const SOURCE: &str = "tests/src/oracle/";
