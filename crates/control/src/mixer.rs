//! The motor mixer: total thrust and body moments to rotor speeds.
//!
//! At zero axial inflow (`V_a = 0`, hover) the rotor model of docs/model.md is
//! `T_i = k n_i^2` and `Q_i = kq n_i^2` with `k = rho D^4 CT0` and
//! `kq = rho D^5 CQ0`. Collecting `[T, L, M, N]` over the four rotors gives a
//! linear map of the squared speeds, the allocation matrix `G`:
//!
//! ```text
//! T = sum k n_i^2          L = sum -y_i k n_i^2
//! M = sum  x_i k n_i^2     N = sum -s_i kq n_i^2
//! ```
//!
//! with the rotor positions `(x_i, y_i)` and spins `s_i`. `G` is not written
//! here: it comes from the derivation, as the Jacobian of its rotor wrench with
//! respect to the squared speeds at zero inflow
//! ([`drone_dynamics::blocks::allocation_matrix`]), so a change of rotor layout
//! or thrust model reaches the mixer. The mixer inverts `G` once; a command is
//! feasible when every squared speed it needs is non-negative.

use drone_dynamics::{Num, NumList, QuadrotorParams, blocks, rotor};
use nalgebra::{Matrix4, Vector4};

/// Why a mixer could not be built or a command not be mixed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MixerError {
    /// The allocation matrix is singular: with `CQ0 = 0` the rotors make no
    /// yaw moment, so yaw cannot be commanded.
    #[error(
        "mixer: allocation matrix is singular (k = {k:e} N/(rev/s)^2, kq = {kq:e} N m/(rev/s)^2); a yaw moment needs CQ0 > 0"
    )]
    Singular {
        /// Thrust coefficient `rho D^4 CT0`.
        k: f64,
        /// Torque coefficient `rho D^5 CQ0`.
        kq: f64,
    },
    /// A component of the command is NaN or infinite.
    #[error("mixer: command {name} is not finite ({})", Num(*.value))]
    NotFinite {
        /// `"T"`, `"L"`, `"M"` or `"N"`.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// The squared speeds of a finite command overflow (the command is far
    /// beyond any airframe).
    #[error(
        "mixer: command T = {} N, [L, M, N] = {} N m is out of range: rotor {label} would need n^2 = {} (rev/s)^2",
        Num(*.thrust),
        NumList(.moments),
        Num(*.squared_speed)
    )]
    OutOfRange {
        /// Zero-based rotor index.
        index: usize,
        /// Rotor label, `"n1"` .. `"n4"`.
        label: &'static str,
        /// The non-finite squared speed, (rev/s)^2.
        squared_speed: f64,
        /// Commanded total thrust, N.
        thrust: f64,
        /// Commanded body moments `[L, M, N]`, N m.
        moments: [f64; 3],
    },
    /// The command needs a negative squared speed on a rotor: no rotor speeds
    /// produce it.
    #[error(
        "mixer: infeasible command T = {} N, [L, M, N] = {} N m: rotor {label} would need n^2 = {} (rev/s)^2 < 0",
        Num(*.thrust),
        NumList(.moments),
        Num(*.squared_speed)
    )]
    Infeasible {
        /// Zero-based rotor index.
        index: usize,
        /// Rotor label, `"n1"` .. `"n4"`.
        label: &'static str,
        /// The squared speed the command needs, (rev/s)^2.
        squared_speed: f64,
        /// Commanded total thrust, N.
        thrust: f64,
        /// Commanded body moments `[L, M, N]`, N m.
        moments: [f64; 3],
    },
}

/// Maps `[T, L, M, N]` to rotor speeds and back, static rotor model (`V_a = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixer {
    allocation: Matrix4<f64>,
    inverse: Matrix4<f64>,
}

const COMMAND_NAMES: [&str; 4] = ["T", "L", "M", "N"];

impl Mixer {
    /// Builds the allocation matrix of `params` (assumed validated, e.g.
    /// those of a [`drone_dynamics::Quadrotor`]) with the generated
    /// [`blocks::allocation_matrix`].
    pub fn new(params: &QuadrotorParams) -> Result<Self, MixerError> {
        // both sides are column-major
        let allocation = Matrix4::from_column_slice(&blocks::allocation_matrix(&params.to_array()));
        let inverse = allocation
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or_else(|| MixerError::Singular {
                k: params.thrust_constant(),
                kq: params.torque_constant(),
            })?;
        Ok(Self {
            allocation,
            inverse,
        })
    }

    /// The allocation matrix `G`: `[T, L, M, N] = G [n1^2, n2^2, n3^2, n4^2]`.
    #[must_use]
    pub fn allocation(&self) -> &Matrix4<f64> {
        &self.allocation
    }

    /// Thrust (N) and moments `[L, M, N]` (N m) of the rotor speeds `n` (rev/s).
    #[must_use]
    pub fn wrench(&self, n: &[f64; 4]) -> (f64, [f64; 3]) {
        let w = self.allocation * Vector4::from_fn(|i, _| n[i] * n[i]);
        (w[0], [w[1], w[2], w[3]])
    }

    /// The squared rotor speeds `G^-1 [T, L, M, N]`, (rev/s)^2, not checked for sign.
    #[must_use]
    pub fn squared_speeds(&self, thrust: f64, moments: [f64; 3]) -> [f64; 4] {
        let s = self.inverse * Vector4::new(thrust, moments[0], moments[1], moments[2]);
        [s[0], s[1], s[2], s[3]]
    }

    /// Rotor speeds (rev/s) producing thrust `thrust` (N) and moments
    /// `moments = [L, M, N]` (N m); an error names the first rotor that would
    /// need a negative squared speed.
    pub fn rotor_speeds(&self, thrust: f64, moments: [f64; 3]) -> Result<[f64; 4], MixerError> {
        let command = [thrust, moments[0], moments[1], moments[2]];
        for (name, value) in COMMAND_NAMES.iter().zip(command) {
            if !value.is_finite() {
                return Err(MixerError::NotFinite { name, value });
            }
        }
        let squared = self.squared_speeds(thrust, moments);
        // an overflow (inf, or inf - inf = NaN) passes no sign test below
        if let Some(index) = squared.iter().position(|s| !s.is_finite()) {
            return Err(MixerError::OutOfRange {
                index,
                label: rotor::LABELS[index],
                squared_speed: squared[index],
                thrust,
                moments,
            });
        }
        // a command on the boundary (one rotor stopped) may come out a rounding
        // error below zero
        let scale = squared.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
        let mut speeds = [0.0; 4];
        for (i, s) in squared.into_iter().enumerate() {
            if s < -1e-12 * scale {
                return Err(MixerError::Infeasible {
                    index: i,
                    label: rotor::LABELS[i],
                    squared_speed: s,
                    thrust,
                    moments,
                });
            }
            speeds[i] = s.max(0.0).sqrt();
        }
        Ok(speeds)
    }
}
