//! The flight condition every benchmark and agreement test evaluates at: not
//! hover, so that no term of `f`, `A` or `B` is trivially zero.

use drone_dynamics::{Quadrotor, QuadrotorParams, state};

/// Banked, pitched nose-down and yawed; moving forward, sideways and
/// sinking; rolling, pitching and yawing: `phi = 0.35` (about 20 deg),
/// `theta = -0.17` (-10 deg), `psi = 2.35` (135 deg) rad,
/// `V^b = [4.0, -1.2, 0.6]` m/s, `omega = [0.8, -0.5, 0.3]` rad/s, 25 m up.
pub const STATE: [f64; state::LEN] = [
    12.0, -4.0, -25.0, 0.35, -0.17, 2.35, 4.0, -1.2, 0.6, 0.8, -0.5, 0.3,
];

/// Unequal rotor speeds around the default airframe's hover speed (about 72.4 rev/s).
pub const ROTOR_SPEEDS: [f64; 4] = [78.0, 70.5, 74.2, 68.9];

/// The default airframe with advance-ratio dependent propeller coefficients
/// and a small product of inertia, so that every parameter term is live.
#[must_use]
pub fn params() -> QuadrotorParams {
    QuadrotorParams {
        jxz: 2.0e-4,
        ct1: -0.04,
        ct2: -0.02,
        cq1: -0.002,
        cq2: -0.001,
        ..QuadrotorParams::default()
    }
}

/// Model, state and inputs of a benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// The validated model of [`params`].
    pub model: Quadrotor,
    /// [`STATE`].
    pub x: [f64; state::LEN],
    /// [`ROTOR_SPEEDS`].
    pub u: [f64; 4],
}

impl OperatingPoint {
    /// The benchmark's operating point.
    ///
    /// # Panics
    /// Never: [`params`] are valid (a unit test checks it).
    #[must_use]
    pub fn new() -> Self {
        let model = Quadrotor::new(params()).expect("the benchmark airframe is valid");
        Self {
            model,
            x: STATE,
            u: ROTOR_SPEEDS,
        }
    }

    /// The parameter array the raw generated functions take.
    #[must_use]
    pub fn param_array(&self) -> [f64; QuadrotorParams::LEN] {
        self.model.params().to_array()
    }
}

impl Default for OperatingPoint {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_valid_and_far_from_hover() {
        let point = OperatingPoint::new();
        assert!(Quadrotor::check(&point.x, &point.u).is_ok());
        let xdot = point.model.dynamics(&point.x, &point.u);
        assert!(
            xdot.iter().all(|v| v.is_finite() && v.abs() > 1e-3),
            "{xdot:?}"
        );
    }
}
