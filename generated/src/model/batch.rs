//! Batch evaluation for sampling-based controllers (MPPI rolls out
//! thousands of trajectories per control step): `dynamics` over slices of
//! states and inputs, into a slice of state derivatives.
//!
//! Chunks of [`BATCH_LANES`] states go through the generated
//! `dynamics_lanes` (the per-call code in a loop over the states of the
//! chunk, which the compiler vectorises across them); the last, shorter
//! chunk goes through `dynamics`, one state at a time. Every state's result
//! is, bit for bit, what [`Quadrotor::dynamics`] (or
//! [`RigidBody::dynamics`]) returns for it: the same operations on the same
//! values, and the sines and cosines of the angles from `sin_cos_lanes_inlined`,
//! which is `sin_cos` lane by lane.

use super::super::scalar::Real;
use super::super::{quadrotor, rigid_body, state};
use super::{Quadrotor, RigidBody};
use crate::error::BatchLengthError;

/// States per chunk of the batch methods: in `f64` 16, measured fastest on
/// x86-64, baseline (SSE2) and `x86-64-v3` (AVX2) alike: 4 and 8 leave more
/// overhead per state, 32 and 64 are no faster (`docs/performance.md`,
/// "Batch evaluation", has the numbers); in `f32` twice that, as a register
/// holds twice the lanes.
pub const BATCH_LANES: usize = super::super::scalar::BATCH_LANES;

/// `Ok` when a batch call has one input and one output per state.
fn check_lengths(states: usize, inputs: usize, outputs: usize) -> Result<(), BatchLengthError> {
    if states == inputs && states == outputs {
        Ok(())
    } else {
        Err(BatchLengthError {
            states,
            inputs,
            outputs,
        })
    }
}

/// The batch methods of a model type.
macro_rules! batch_methods {
    ($name:ident, $module:ident, input = $input:ident) => {
        impl $name {
            /// [`Self::dynamics`] of every state: `out[k] = f(x[k], u[k])`, bit
            /// for bit what `self.dynamics(&x[k], &u[k])` returns, computed
            /// [`BATCH_LANES`] states at a time (vectorised across them).
            /// Unchecked, like [`Self::dynamics`]: see [`Self::check`].
            ///
            /// # Errors
            ///
            /// [`BatchLengthError`] when `x`, `u` and `out` differ in length;
            /// then `out` is left as it was.
            pub fn dynamics_batch(
                &self,
                x: &[[Real; state::LEN]],
                u: &[[Real; { $module::$input::LEN }]],
                out: &mut [[Real; state::LEN]],
            ) -> Result<(), BatchLengthError> {
                check_lengths(x.len(), u.len(), out.len())?;
                let chunks = x
                    .chunks(BATCH_LANES)
                    .zip(u.chunks(BATCH_LANES))
                    .zip(out.chunks_mut(BATCH_LANES));
                for ((x, u), out) in chunks {
                    match (
                        <&[_; BATCH_LANES]>::try_from(x),
                        <&[_; BATCH_LANES]>::try_from(u),
                        <&mut [_; BATCH_LANES]>::try_from(&mut *out),
                    ) {
                        (Ok(x), Ok(u), Ok(out)) => {
                            $module::dynamics_lanes(x, u, &self.dynamics, out);
                        }
                        // The last chunk, shorter than `BATCH_LANES`.
                        _ => {
                            for ((x, u), out) in x.iter().zip(u).zip(out.iter_mut()) {
                                *out = self.dynamics(x, u);
                            }
                        }
                    }
                }
                Ok(())
            }
        }
    };
}

batch_methods!(Quadrotor, quadrotor, input = rotor);
batch_methods!(RigidBody, rigid_body, input = wrench);
