//! The motor mixer: total thrust and body moments to rotor speeds, for any
//! number of rotors `N`.
//!
//! At zero axial inflow (`V_a = 0`, hover) the rotor model of docs/model.md is
//! `T_i = k n_i^2` and `Q_i = kq n_i^2` with `k = rho D^4 CT0` and
//! `kq = rho D^5 CQ0`. Collecting `[T, L, M, N]` over the rotors gives a
//! linear map of the squared speeds, the allocation matrix `G` (4 x `N`):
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
//! or thrust model reaches the mixer. The mixer computes the pseudo-inverse
//! `G+ = G^T (G G^T)^-1` once (`G^-1` for four rotors): `G+ w` is the
//! squared-speed vector of least norm that produces the wrench `w`. A
//! command is feasible when every squared speed it needs is non-negative
//! ([`Mixer::rotor_speeds`] refuses the others, naming the rotor).
//!
//! With rotor speeds limited to `[0, n_max]`, [`Mixer::saturated`] gives up
//! what the limits leave no room for, in a fixed priority:
//!
//! 1. roll and pitch `[L, M]`: kept whole if some collective thrust makes
//!    room for them within the limits, else scaled down (same direction) to
//!    the largest fraction that fits;
//! 2. thrust `T`: the collective moves away from the command only as far as
//!    room for roll and pitch needs (and into `[0, T_max]`);
//! 3. yaw `N`: the largest fraction of it that still fits, added last (yaw
//!    takes no part in making room for roll and pitch).
//!
//! Roll and pitch keep the vehicle upright, which thrust and yaw need; yaw
//! on a multirotor is the weakest axis (a difference of reaction torques),
//! and is the first to give way, as in PX4's mixers.

use drone_dynamics::{Num, NumList, QuadrotorParams, blocks, rotor};
use nalgebra::{Matrix4, SMatrix, SVector, Vector4};

/// Why a mixer could not be built or a command not be mixed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MixerError {
    /// The quadrotor's allocation matrix is singular: with `CQ0 = 0` the
    /// rotors make no yaw moment, so yaw cannot be commanded.
    #[error(
        "mixer: allocation matrix is singular (k = {k:e} N/(rev/s)^2, kq = {kq:e} N m/(rev/s)^2); a yaw moment needs CQ0 > 0"
    )]
    Singular {
        /// Thrust coefficient `rho D^4 CT0`.
        k: f64,
        /// Torque coefficient `rho D^5 CQ0`.
        kq: f64,
    },
    /// An allocation matrix whose rows are not independent (or not finite):
    /// some combination of `[T, L, M, N]` cannot be commanded.
    #[error(
        "mixer: the allocation matrix of {rotors} rotors does not span [T, L, M, N] (rank below 4, or an entry not finite)"
    )]
    RankDeficient {
        /// Number of rotors.
        rotors: usize,
    },
    /// The speed limit of [`Mixer::saturated`] is not a positive number.
    #[error("mixer: rotor speed limit n_max = {} rev/s must be positive and finite", Num(*.n_max))]
    BadLimit {
        /// The limit given, rev/s.
        n_max: f64,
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
        /// Rotor label, `"n1"`, `"n2"`, ...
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
        /// Rotor label, `"n1"`, `"n2"`, ...
        label: &'static str,
        /// The squared speed the command needs, (rev/s)^2.
        squared_speed: f64,
        /// Commanded total thrust, N.
        thrust: f64,
        /// Commanded body moments `[L, M, N]`, N m.
        moments: [f64; 3],
    },
}

/// Maps `[T, L, M, N]` to the speeds of `N` rotors and back, static rotor
/// model (`V_a = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixer<const N: usize = 4> {
    allocation: SMatrix<f64, 4, N>,
    inverse: SMatrix<f64, N, 4>,
    labels: [&'static str; N],
}

/// The rotor speeds [`Mixer::saturated`] chose, and what of the command they
/// produce.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturated<const N: usize> {
    /// Rotor speeds, rev/s, each within `[0, n_max]`.
    pub speeds: [f64; N],
    /// The thrust they produce, N.
    pub thrust: f64,
    /// The fraction of the commanded roll and pitch moments kept, in `[0, 1]`.
    pub roll_pitch: f64,
    /// The fraction of the commanded yaw moment kept, in `[0, 1]`.
    pub yaw: f64,
}

const COMMAND_NAMES: [&str; 4] = ["T", "L", "M", "N"];

impl Mixer<4> {
    /// The quadrotor's mixer: the allocation matrix of `params` (assumed
    /// validated, e.g. those of a [`drone_dynamics::Quadrotor`]) from the
    /// generated [`blocks::allocation_matrix`].
    pub fn new(params: &QuadrotorParams) -> Result<Self, MixerError> {
        // both sides are column-major
        let allocation = Matrix4::from_column_slice(&blocks::allocation_matrix(&params.to_array()));
        Self::from_allocation(allocation, rotor::LABELS).map_err(|_| MixerError::Singular {
            k: params.thrust_constant(),
            kq: params.torque_constant(),
        })
    }
}

impl<const N: usize> Mixer<N> {
    /// The mixer of the allocation matrix `allocation` (`[T, L, M, N] = G
    /// [n_1^2, ..., n_N^2]`, e.g. a model's generated `allocation_matrix`),
    /// its rotors named `labels` in errors.
    pub fn from_allocation(
        allocation: SMatrix<f64, 4, N>,
        labels: [&'static str; N],
    ) -> Result<Self, MixerError> {
        let rank_deficient = MixerError::RankDeficient { rotors: N };
        if !allocation.iter().all(|v| v.is_finite()) {
            return Err(rank_deficient);
        }
        // Rows equilibrated first (thrust, roll, pitch and yaw rows differ by
        // orders of magnitude), so that the Gram matrix `E G (E G)^T` is as
        // well conditioned as the layout: `G+ = (E G)+ E`.
        let norms: [f64; 4] = core::array::from_fn(|r| allocation.row(r).norm());
        if norms.contains(&0.0) {
            return Err(rank_deficient);
        }
        let scaled = SMatrix::<f64, 4, N>::from_fn(|r, c| allocation[(r, c)] / norms[r]);
        let inverse = (scaled * scaled.transpose())
            .try_inverse()
            .map(|g| scaled.transpose() * g)
            .map(|inv| SMatrix::<f64, N, 4>::from_fn(|r, c| inv[(r, c)] / norms[c]))
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or(rank_deficient.clone())?;
        // A Gram matrix that inverts in floating point may still be
        // numerically singular: the pseudo-inverse must reproduce the identity.
        let identity = scaled * SMatrix::<f64, N, 4>::from_fn(|r, c| inverse[(r, c)] * norms[c]);
        if (identity - Matrix4::identity()).amax() > 1e-9 {
            return Err(rank_deficient);
        }
        Ok(Self {
            allocation,
            inverse,
            labels,
        })
    }

    /// The mixer of a model's full allocation matrix `G6` (`[X, Y, Z, L, M,
    /// N] = G6 [n_1^2, ...]`, the generated `allocation_matrix`) when every
    /// thrust axis is vertical (rows `X` and `Y` zero): rows `[-Z, L, M, N]`
    /// are the `[T, L, M, N]` it maps. `None` for a table with tilted axes,
    /// whose horizontal forces this mixer does not command.
    #[must_use]
    pub fn from_wrench_allocation(
        allocation: &SMatrix<f64, 6, N>,
        labels: [&'static str; N],
    ) -> Option<Result<Self, MixerError>> {
        if allocation.rows(0, 2).iter().any(|&v| v != 0.0) {
            return None;
        }
        let rows = SMatrix::<f64, 4, N>::from_fn(|r, c| {
            if r == 0 {
                -allocation[(2, c)]
            } else {
                allocation[(r + 2, c)]
            }
        });
        Some(Self::from_allocation(rows, labels))
    }

    /// The allocation matrix `G`: `[T, L, M, N] = G [n_1^2, ..., n_N^2]`.
    #[must_use]
    pub fn allocation(&self) -> &SMatrix<f64, 4, N> {
        &self.allocation
    }

    /// The pseudo-inverse `G+` (the inverse for four rotors).
    #[must_use]
    pub fn inverse(&self) -> &SMatrix<f64, N, 4> {
        &self.inverse
    }

    /// Thrust (N) and moments `[L, M, N]` (N m) of the rotor speeds `n` (rev/s).
    #[must_use]
    pub fn wrench(&self, n: &[f64; N]) -> (f64, [f64; 3]) {
        let w = self.allocation * SVector::<f64, N>::from_fn(|i, _| n[i] * n[i]);
        (w[0], [w[1], w[2], w[3]])
    }

    /// The squared rotor speeds `G+ [T, L, M, N]`, (rev/s)^2, the least-norm
    /// ones producing the command, not checked for sign.
    #[must_use]
    pub fn squared_speeds(&self, thrust: f64, moments: [f64; 3]) -> [f64; N] {
        let s = self.inverse * Vector4::new(thrust, moments[0], moments[1], moments[2]);
        s.into()
    }

    /// Checks every component of the command for a finite value.
    fn check_command(thrust: f64, moments: [f64; 3]) -> Result<(), MixerError> {
        let command = [thrust, moments[0], moments[1], moments[2]];
        for (name, value) in COMMAND_NAMES.iter().zip(command) {
            if !value.is_finite() {
                return Err(MixerError::NotFinite { name, value });
            }
        }
        Ok(())
    }

    /// Rotor speeds (rev/s) producing thrust `thrust` (N) and moments
    /// `moments = [L, M, N]` (N m), the least-norm squared speeds; an error
    /// names the first rotor that would need a negative squared speed.
    pub fn rotor_speeds(&self, thrust: f64, moments: [f64; 3]) -> Result<[f64; N], MixerError> {
        Self::check_command(thrust, moments)?;
        let squared = self.squared_speeds(thrust, moments);
        // an overflow (inf, or inf - inf = NaN) passes no sign test below
        if let Some(index) = squared.iter().position(|s| !s.is_finite()) {
            return Err(MixerError::OutOfRange {
                index,
                label: self.labels[index],
                squared_speed: squared[index],
                thrust,
                moments,
            });
        }
        // a command on the boundary (one rotor stopped) may come out a rounding
        // error below zero
        let scale = squared.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
        let mut speeds = [0.0; N];
        for (i, s) in squared.into_iter().enumerate() {
            if s < -1e-12 * scale {
                return Err(MixerError::Infeasible {
                    index: i,
                    label: self.labels[i],
                    squared_speed: s,
                    thrust,
                    moments,
                });
            }
            speeds[i] = s.max(0.0).sqrt();
        }
        Ok(speeds)
    }

    /// Rotor speeds within `[0, n_max]` (rev/s) closest to the command in
    /// the priority of the module documentation: roll and pitch, then
    /// thrust, then yaw. A feasible command comes back whole (the speeds of
    /// [`Self::rotor_speeds`], `roll_pitch = yaw = 1`).
    pub fn saturated(
        &self,
        thrust: f64,
        moments: [f64; 3],
        n_max: f64,
    ) -> Result<Saturated<N>, MixerError> {
        Self::check_command(thrust, moments)?;
        if !(n_max.is_finite() && n_max > 0.0) {
            return Err(MixerError::BadLimit { n_max });
        }
        let top = n_max * n_max;
        let column = |k: usize| -> [f64; N] { self.inverse.column(k).into_owned().into() };
        let collective = column(0);
        let roll_pitch: [f64; N] = core::array::from_fn(|i| {
            moments[0] * self.inverse[(i, 1)] + moments[1] * self.inverse[(i, 2)]
        });
        let yaw: [f64; N] = core::array::from_fn(|i| moments[2] * self.inverse[(i, 3)]);
        let whole: [f64; N] =
            core::array::from_fn(|i| thrust * collective[i] + roll_pitch[i] + yaw[i]);
        if whole.iter().all(|s| (0.0..=top).contains(s)) {
            return Ok(Saturated {
                speeds: whole.map(f64::sqrt),
                thrust,
                roll_pitch: 1.0,
                yaw: 1.0,
            });
        }
        // Roll and pitch: the largest fraction beta that some thrust makes
        // room for (bisection: room for beta implies room for less).
        let room = |beta: f64| -> Option<(f64, f64)> {
            let base: [f64; N] = core::array::from_fn(|i| beta * roll_pitch[i]);
            thrust_interval(&base, &collective, top)
        };
        let beta = if room(1.0).is_some() {
            1.0
        } else {
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if room(mid).is_some() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };
        // Thrust: the command, moved into the room roll and pitch leave.
        let (t_lo, t_hi) =
            room(beta).expect("mixer: zero roll and pitch leave room for some thrust");
        let t = thrust.clamp(t_lo, t_hi);
        let base: [f64; N] = core::array::from_fn(|i| t * collective[i] + beta * roll_pitch[i]);
        // Yaw: the largest fraction that fits on top.
        let mut gamma: f64 = 1.0;
        for i in 0..N {
            if yaw[i] > 0.0 {
                gamma = gamma.min((top - base[i]) / yaw[i]);
            } else if yaw[i] < 0.0 {
                gamma = gamma.min(-base[i] / yaw[i]);
            }
        }
        let gamma = gamma.max(0.0);
        let speeds = core::array::from_fn(|i| (base[i] + gamma * yaw[i]).clamp(0.0, top).sqrt());
        Ok(Saturated {
            speeds,
            thrust: t,
            roll_pitch: beta,
            yaw: gamma,
        })
    }
}

/// The thrusts `T` for which `base + T * collective` lies within `[0, top]`
/// in every entry, as `(lowest, highest)`; `None` when there is none. The
/// collective column of a multirotor's `G+` is positive in every entry (each
/// rotor lifts).
fn thrust_interval<const N: usize>(
    base: &[f64; N],
    collective: &[f64; N],
    top: f64,
) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..N {
        let c = collective[i];
        if c > 0.0 {
            lo = lo.max(-base[i] / c);
            hi = hi.min((top - base[i]) / c);
        } else if c < 0.0 {
            lo = lo.max((top - base[i]) / c);
            hi = hi.min(-base[i] / c);
        } else if !(0.0..=top).contains(&base[i]) {
            return None;
        }
    }
    // Within a rounding error of empty counts as a single point.
    let slack = 1e-12 * (lo.abs().max(hi.abs()));
    (lo <= hi + slack).then_some((lo, hi.max(lo)))
}
