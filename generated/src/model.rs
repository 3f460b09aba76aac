//! What the model types (generated from the IR, build.rs) share: the checks
//! of their states and inputs, the batch loop, the tolerances, and the
//! hover trim of the seed quadrotor.
//!
//! Controllers hold a model value and call its methods with `x` and `u` only.
//! `new` is the one place where parameter-only work happens, so moving more of
//! it there (hoisting) changes no caller.

use super::scalar::{Real, wide};
use super::{Quadrotor, math, rotor, state};
use crate::error::InputError;

// By path, so that the file is found when this module is compiled as
// `f32::model` too.
#[path = "model/batch.rs"]
mod batch;
pub use batch::BATCH_LANES;
pub(crate) use batch::{batch, batch_columns, step_batch};

/// Below this `|cos(theta)|` the checked APIs report gimbal lock: `1e-9`
/// in `f64`; `1e-6` in `f32`, where the nearest value to pi/2 has a cosine
/// of `-4.4e-8`.
pub const SINGULAR_COS_THETA: Real = super::scalar::SINGULAR_COS_THETA;

/// Largest `| |q| - 1 |` the checked APIs of [`super::QuadrotorQuat`] accept for the
/// attitude quaternion `q = x[3..7]`.
///
/// The model's rotation `R_b^E(q)` is written for `|q| = 1`; off the unit
/// sphere it is off by `(|q|^2 - 1) (R - I)`, so this bound keeps gravity in
/// body axes and the position rate within about `4e-6` (relative) of their
/// values at `q / |q|`: far below what any parameter is known to. An integrator that renormalises
/// after each step stays within a few `1e-16`; the stages inside a step drift by
/// `(h |omega|)^2 / 8` and are evaluated unchecked. A quaternion typed by hand
/// needs about 7 significant digits (or normalising first). `1e-6` in `f64`;
/// `1e-5` in `f32`, whose unit roundoff is `6e-8`: a quaternion normalised
/// in `f32` is within a few of those, a typed one within its 7 digits.
pub const QUATERNION_NORM_TOLERANCE: Real = super::scalar::QUATERNION_NORM_TOLERANCE;

/// Checks the entries of a state for finite values.
fn check_finite_state(x: &[Real], labels: &[&'static str]) -> Result<(), InputError> {
    // One branch-free pass first (the common case); the entry is named on
    // the slow path only.
    if x.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    for (index, (&value, &label)) in x.iter().zip(labels).enumerate() {
        if !value.is_finite() {
            return Err(InputError::StateNotFinite {
                index,
                label,
                value: wide(value),
            });
        }
    }
    Ok(())
}

/// Checks an Euler-angle state (pitch at `x[theta]`) for finite values and
/// a defined Euler kinematics.
pub(crate) fn check_euler_state(
    x: &[Real],
    labels: &[&'static str],
    theta: usize,
) -> Result<(), InputError> {
    check_finite_state(x, labels)?;
    let theta = x[theta];
    // Below |theta| = 1.57 (pi/2 - 7.96e-4) the cosine is at least 7.96e-4,
    // far above SINGULAR_COS_THETA in either precision: no cosine to take.
    if math::fabs(theta) > 1.57 && math::fabs(math::cos(theta)) < SINGULAR_COS_THETA {
        return Err(InputError::SingularAttitude { theta: wide(theta) });
    }
    Ok(())
}

/// Checks a quaternion state (`[q_w, q_x, q_y, q_z]` at `entries`) for
/// finite values and a unit quaternion (within [`QUATERNION_NORM_TOLERANCE`]).
pub(crate) fn check_quaternion_state(
    x: &[Real],
    labels: &[&'static str],
    entries: [usize; 4],
) -> Result<(), InputError> {
    check_finite_state(x, labels)?;
    let norm = math::sqrt(entries.iter().map(|&i| x[i] * x[i]).sum());
    // The entries are finite, so the norm is a number (infinite on overflow).
    if math::fabs(norm - 1.0) > QUATERNION_NORM_TOLERANCE {
        return Err(InputError::QuaternionNotUnit { norm: wide(norm) });
    }
    Ok(())
}

/// Checks an input vector for finite values.
pub(crate) fn check_finite_input(u: &[Real], labels: &[&'static str]) -> Result<(), InputError> {
    if u.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    for (index, (&value, &label)) in u.iter().zip(labels).enumerate() {
        if !value.is_finite() {
            return Err(InputError::InputNotFinite {
                index,
                label,
                value: wide(value),
            });
        }
    }
    Ok(())
}

/// Rotor speeds must not be negative; `labels` name them in the error.
pub(crate) fn check_speeds(u: &[Real], labels: &[&'static str]) -> Result<(), InputError> {
    for (index, (&value, &label)) in u.iter().zip(labels).enumerate() {
        if value < 0.0 {
            return Err(InputError::NegativeRotorSpeed {
                index,
                label,
                value: wide(value),
            });
        }
    }
    Ok(())
}

/// A trimmed flight condition of a multirotor with `NU` rotors: the
/// Euler-angle state and the input with (up to `residual`) zero velocity and
/// rate derivatives.
///
/// [`Quadrotor::hover_trim`] gives the quadrotor's hover in closed form;
/// `dronegen_control`'s hover trim of any rotor table and its Newton trims
/// (steady climb, descent, level flight) return the same type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim<const NU: usize = { rotor::COUNT }> {
    /// Trim state, Euler angles ([`crate::state`]); the position is the origin.
    pub x: [Real; state::LEN],
    /// Trim input: rotor speeds, rev/s.
    pub u: [Real; NU],
    /// Newton iterations used (0 for the closed form).
    pub iterations: usize,
    /// Largest absolute velocity or rate derivative left at `(x, u)`
    /// (`x_dot[u..=r]`), m/s^2 or rad/s^2.
    pub residual: Real,
}

impl Quadrotor {
    /// The closed-form hover trim of docs/model.md: level, at rest at the origin,
    /// heading 0, every rotor at `n_h = sqrt(m g / (4 rho D^4 CT0))` (at rest
    /// the inflow is zero, so only `CT0` matters). The parameters were
    /// validated by [`Quadrotor::new`], so `n_h` is finite and positive.
    /// `residual` is measured on the generated dynamics at that point.
    #[must_use]
    pub fn hover_trim(&self) -> Trim {
        let x = [0.0; state::LEN];
        let u = [self.params().hover_rotor_speed(); rotor::COUNT];
        let xdot = self.dynamics(&x, &u);
        let residual = xdot[state::U..]
            .iter()
            .fold(0.0, |worst: Real, v| worst.max(math::fabs(*v)));
        Trim {
            x,
            u,
            iterations: 0,
            residual,
        }
    }
}
