//! Batch evaluation for sampling-based controllers (MPPI rolls out
//! thousands of trajectories per control step): `dynamics` over slices of
//! states and inputs, into a slice of state derivatives.
//!
//! Chunks of [`BATCH_LANES`] states go through the generated
//! `dynamics_lanes` (the per-call code in a loop over the states of the
//! chunk, which the compiler vectorises across them); the last, shorter
//! chunk goes through `dynamics`, one state at a time. Every state's result
//! is, bit for bit, what the model's `dynamics` returns for it: the same operations on the same
//! values, and the sines and cosines of the angles from `sin_cos_lanes_inlined`,
//! which is `sin_cos` lane by lane.

use super::super::discrete::rk4_step_lanes;
use super::super::math::Columns;
use super::super::scalar::Real;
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

/// The batch loop of every model type's `dynamics_batch`: `out[k] =
/// single(x[k], u[k])`, in chunks of [`BATCH_LANES`] through `lanes` (the
/// generated `dynamics_lanes`), the last, shorter chunk through `single`.
///
/// # Errors
///
/// [`BatchLengthError`] when `x`, `u` and `out` differ in length; then
/// `out` is left as it was.
#[inline]
pub(crate) fn batch<const NX: usize, const NU: usize>(
    x: &[[Real; NX]],
    u: &[[Real; NU]],
    out: &mut [[Real; NX]],
    mut lanes: impl FnMut(
        &[[Real; NX]; BATCH_LANES],
        &[[Real; NU]; BATCH_LANES],
        &mut [[Real; NX]; BATCH_LANES],
    ),
    single: impl Fn(&[Real; NX], &[Real; NU]) -> [Real; NX],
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
            (Ok(x), Ok(u), Ok(out)) => lanes(x, u, out),
            // The last chunk, shorter than `BATCH_LANES`.
            _ => {
                for ((x, u), out) in x.iter().zip(u).zip(out.iter_mut()) {
                    *out = single(x, u);
                }
            }
        }
    }
    Ok(())
}

/// The batch loop of every model type's `step_batch`: `out[k]` the RK4
/// step of length `dt` from `x[k]` with `u[k]` held, in chunks of
/// [`BATCH_LANES`] through `lanes` (the generated `dynamics_lanes`) once per
/// stage, the last, shorter chunk through `single` (the per-call step).
/// Bit for bit the per-call step of each state.
///
/// # Errors
///
/// [`BatchLengthError`] when `x`, `u` and `out` differ in length; then
/// `out` is left as it was.
#[inline]
pub(crate) fn step_batch<const NX: usize, const NU: usize>(
    x: &[[Real; NX]],
    u: &[[Real; NU]],
    dt: Real,
    out: &mut [[Real; NX]],
    lanes: impl Fn(
        &[[Real; NX]; BATCH_LANES],
        &[[Real; NU]; BATCH_LANES],
        &mut [[Real; NX]; BATCH_LANES],
    ),
    single: impl Fn(&[Real; NX], &[Real; NU]) -> [Real; NX],
) -> Result<(), BatchLengthError> {
    let (mut k, mut point) = ([[0.0; NX]; BATCH_LANES], [[0.0; NX]; BATCH_LANES]);
    batch(
        x,
        u,
        out,
        |x, u, out| rk4_step_lanes(|x, k| lanes(x, u, k), x, dt, out, &mut k, &mut point),
        single,
    )
}

/// The batch loop of every model type's `dynamics_batch_columns`: `out[c]`
/// is `lanes(x[c], u[c])` (the generated `dynamics_lanes` over entry-major
/// chunks of [`BATCH_LANES`] states).
///
/// # Errors
///
/// [`BatchLengthError`], counting states, when `x`, `u` and `out` differ in
/// length; then `out` is left as it was.
#[inline]
pub(crate) fn batch_columns<const NX: usize, const NU: usize>(
    x: &[Columns<NX, BATCH_LANES>],
    u: &[Columns<NU, BATCH_LANES>],
    out: &mut [Columns<NX, BATCH_LANES>],
    lanes: impl Fn(&Columns<NX, BATCH_LANES>, &Columns<NU, BATCH_LANES>, &mut Columns<NX, BATCH_LANES>),
) -> Result<(), BatchLengthError> {
    check_lengths(
        x.len() * BATCH_LANES,
        u.len() * BATCH_LANES,
        out.len() * BATCH_LANES,
    )?;
    for ((x, u), out) in x.iter().zip(u).zip(out) {
        lanes(x, u, out);
    }
    Ok(())
}
