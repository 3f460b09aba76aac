//! The hover LQR controller: `u = u_trim - K (x - x_ref)`.
//!
//! `K` is the discrete LQR gain of the generated `A`, `B` at the hover trim
//! ([`crate::hover_trim`]: level, heading 0, the least-norm squared speeds), discretized with a zero-order hold at the controller
//! rate. The reference is a hover point: a position and a heading. Position and
//! heading enter as deviations: the heading error is wrapped to `[-pi, pi)`, and
//! the position error is expressed in the reference heading's frame
//! (`R_z(psi_ref) (p - p_ref)`), which is exactly how the linearization at
//! heading `psi_ref` differs from the one at heading 0. So one gain serves every
//! hover point.
//!
//! Saturation: the model has no reversed rotors, so each commanded speed is
//! clamped to `>= 0` ([`HoverLqr::control`]); there is no upper limit (the model
//! has none). The unclamped law is [`HoverLqr::command`]. The clamp is not
//! anticipated by the design: a command that saturates for long (large
//! deviations) loses the LQR's guarantees.

use crate::discretize::{DiscretizeError, discretize_zoh};
use crate::riccati::{DareOptions, Lqr, RiccatiError, dlqr};
use crate::trim::{Trim, TrimError, hover_trim};
use core::f64::consts::PI;
use drone_dynamics::{InputError, Multirotor, Num, blocks, state};
use nalgebra::{SMatrix, SVector};

/// Diagonal LQR weights of a vehicle with `NU` rotors: `Q = diag(state)`,
/// `R = diag(input)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights<const NU: usize = 4> {
    /// State weights, in the order of [`drone_dynamics::state`], SI units^-2.
    pub state: [f64; state::LEN],
    /// Rotor speed weights, (rev/s)^-2.
    pub input: [f64; NU],
}

impl<const NU: usize> LqrWeights<NU> {
    /// Bryson's rule: each weight is one over the square of the largest
    /// acceptable deviation.
    #[must_use]
    pub fn bryson(max_state: [f64; state::LEN], max_input: [f64; NU]) -> Self {
        Self {
            state: max_state.map(|d| 1.0 / (d * d)),
            input: max_input.map(|d| 1.0 / (d * d)),
        }
    }
}

impl<const NU: usize> Default for LqrWeights<NU> {
    /// Bryson's rule with: horizontal position 1 m, height 0.5 m, roll and
    /// pitch 0.35 rad (20 deg), heading 0.5 rad, velocity 1 m/s, body rates
    /// 3 rad/s, every rotor speed 10 rev/s.
    ///
    /// Taking the 1 m step of the `step` scenario as the acceptable position
    /// deviation keeps that step gentle (default airframe: peak rotor speed
    /// about 1.2 `n_h`, tilt about 12 deg, settled within 5 cm in about 4 s);
    /// the attitude and rate limits recover a 20 deg tilt in about 2.5 s without
    /// driving a rotor near zero.
    fn default() -> Self {
        Self::bryson(
            [1.0, 1.0, 0.5, 0.35, 0.35, 0.5, 1.0, 1.0, 1.0, 3.0, 3.0, 3.0],
            [10.0; NU],
        )
    }
}

/// A hover point: position (NED, m) and heading (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HoverReference {
    /// `[p_n, p_e, p_d]`, m.
    pub position: [f64; 3],
    /// Heading `psi`, rad.
    pub yaw: f64,
}

/// Why a hover controller could not be designed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// The controller rate is zero, negative or not finite.
    #[error("controller rate must be positive and finite, got {} Hz", Num(*.rate))]
    InvalidRate {
        /// The rate, Hz.
        rate: f64,
    },
    /// A weight is negative (state), not positive (input) or not finite.
    #[error(
        "LQR weight for {label} must be {requirement} and finite, got {}",
        Num(*.value)
    )]
    InvalidWeight {
        /// State or input label.
        label: &'static str,
        /// `"non-negative"` or `"positive"`.
        requirement: &'static str,
        /// The weight.
        value: f64,
    },
    /// The model rejected the trim point.
    #[error("hover controller: linearization at the trim failed: {0}")]
    Linearization(#[from] InputError),
    /// The airframe has no level hover with its rotors alike.
    #[error("hover controller: {0}")]
    Hover(#[from] TrimError),
    /// The ZOH discretization failed.
    #[error("hover controller: {0}")]
    Discretize(#[from] DiscretizeError),
    /// The Riccati equation has no acceptable solution.
    #[error("hover controller: {0}")]
    Riccati(#[from] RiccatiError),
}

/// Discrete LQR hover controller of a vehicle with `NU` rotors, see the
/// module documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoverLqr<const NU: usize = 4> {
    trim: Trim<NU>,
    rate: f64,
    a: SMatrix<f64, 12, 12>,
    b: SMatrix<f64, 12, NU>,
    lqr: Lqr<12, NU>,
}

/// Wraps an angle to `[-pi, pi)`.
#[must_use]
pub fn wrap_angle(angle: f64) -> f64 {
    (angle + PI).rem_euclid(2.0 * PI) - PI
}

/// The deviation `dx` of the Euler-angle state `x` from the hover point
/// `reference`, for a linearization at the level trim state `trim_x` (heading
/// 0, origin): position error in the reference heading's frame, wrapped
/// heading error, the rest as is. Every hover controller designed at that
/// trim acts on it ([`HoverLqr::deviation`], the MPC of `dronegen-mpc`).
#[must_use]
pub fn hover_deviation(trim_x: &[f64; 12], x: &[f64; 12], reference: &HoverReference) -> [f64; 12] {
    let mut dx: [f64; 12] = core::array::from_fn(|i| x[i] - trim_x[i]);
    let en = x[state::P_N] - reference.position[0];
    let ee = x[state::P_E] - reference.position[1];
    // R_z(psi_ref) is R_E^b at zero roll and pitch; its horizontal 2x2
    // block (column-major) turns the north/east error into the heading frame
    let r = blocks::rotation_earth_to_body(&[0.0, 0.0, reference.yaw]);
    dx[state::P_N] = r[0] * en + r[3] * ee;
    dx[state::P_E] = r[1] * en + r[4] * ee;
    dx[state::P_D] = x[state::P_D] - reference.position[2];
    dx[state::PSI] = wrap_angle(x[state::PSI] - reference.yaw);
    dx
}

impl<const NU: usize> HoverLqr<NU> {
    /// Designs the controller for the Euler-angle model `model` at `rate` Hz
    /// with the given weights, at its hover trim ([`hover_trim`]).
    pub fn new<M: Multirotor<{ state::LEN }, NU>>(
        model: &M,
        weights: &LqrWeights<NU>,
        rate: f64,
    ) -> Result<Self, ControllerError> {
        if !(rate.is_finite() && rate > 0.0) {
            return Err(ControllerError::InvalidRate { rate });
        }
        for (label, value) in state::LABELS.iter().zip(weights.state) {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControllerError::InvalidWeight {
                    label,
                    requirement: "non-negative",
                    value,
                });
            }
        }
        for (label, value) in M::ROTOR_LABELS.iter().zip(weights.input) {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControllerError::InvalidWeight {
                    label,
                    requirement: "positive",
                    value,
                });
            }
        }
        let trim = hover_trim(model)?;
        M::check(&trim.x, &trim.u)?;
        let (_, a, b) = model.linearize(&trim.x, &trim.u);
        let (ad, bd) = discretize_zoh(&a, &b, 1.0 / rate)?;
        let q = SMatrix::<f64, 12, 12>::from_diagonal(&SVector::from(weights.state));
        let r = SMatrix::<f64, NU, NU>::from_diagonal(&SVector::from(weights.input));
        let lqr = dlqr(&ad, &bd, &q, &r, &DareOptions::default())?;
        Ok(Self {
            trim,
            rate,
            a,
            b,
            lqr,
        })
    }

    /// The hover trim the controller regulates about (heading 0, origin).
    #[must_use]
    pub fn trim(&self) -> &Trim<NU> {
        &self.trim
    }

    /// Controller rate, Hz.
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Sample time `1 / rate`, s.
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        1.0 / self.rate
    }

    /// The continuous linearization `(A, B)` at the trim.
    #[must_use]
    pub fn linearization(&self) -> (&SMatrix<f64, 12, 12>, &SMatrix<f64, 12, NU>) {
        (&self.a, &self.b)
    }

    /// The LQR design: gain `K`, Riccati solution and its checks.
    #[must_use]
    pub fn lqr(&self) -> &Lqr<12, NU> {
        &self.lqr
    }

    /// The gain `K` (`NU` x 12) of `u = u_trim - K dx`.
    #[must_use]
    pub fn gain(&self) -> &SMatrix<f64, NU, 12> {
        &self.lqr.gain
    }

    /// The deviation `dx` from the hover point `reference` that the gain acts on
    /// ([`hover_deviation`] from this controller's trim).
    #[must_use]
    pub fn deviation(&self, x: &[f64; 12], reference: &HoverReference) -> [f64; 12] {
        hover_deviation(&self.trim.x, x, reference)
    }

    /// The unclamped control law `u_trim - K dx`, rev/s (may be negative).
    #[must_use]
    pub fn command(&self, x: &[f64; 12], reference: &HoverReference) -> [f64; NU] {
        let dx = SVector::<f64, 12>::from(self.deviation(x, reference));
        let du = self.lqr.gain * dx;
        core::array::from_fn(|i| self.trim.u[i] - du[i])
    }

    /// The control law with each rotor speed clamped to `>= 0`, rev/s. A NaN
    /// command (NaN or overflowing state) stays NaN, for the model's checks to
    /// reject, rather than becoming a stopped rotor (`NaN.max(0.0)` is `0`).
    #[must_use]
    pub fn control(&self, x: &[f64; 12], reference: &HoverReference) -> [f64; NU] {
        self.command(x, reference)
            .map(|n| if n.is_nan() { n } else { n.max(0.0) })
    }
}
