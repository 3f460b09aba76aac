//! Single precision: [`sin_cos_f32`] and its lane-wise forms, for targets
//! whose FPU has `f32` only (Cortex-M4F), where every `f64` operation is a
//! soft-float library call. Every operation of the fast path is an `f32`
//! multiplication or addition or a bit operation on `u32`; nothing is
//! widened to `f64`.
//!
//! The same four steps as the `f64` functions (crate docs), sized for 24
//! bits, for `|x| <= FAST_PATH_BOUND_F32` (`2^12 = 4096`):
//!
//! 1. **Quadrant** of `a = |x|`: `k` = `a * 2/pi` rounded to the nearest
//!    integer by adding and subtracting `1.5 * 2^23`, `k mod 4` in the low
//!    bits of the sum; `k <= 2609 < 2^12`. In `f32` the product's rounding
//!    can round `k` the other way near a half-integer: `|r| <= 0.78576`.
//! 2. **Cody-Waite reduction** `r = a - k pi/2` with `pi/2 = C1 + C2 + C3 +
//!    C4` to `2^-68.7`: `C1`, `C2` of 12 significant bits, `C3` of 11, so
//!    that `k C1`, `k C2`, `k C3` are exact, and `C4` a full `f32`. `a - k C1`
//!    is exact (`a`, above 0.78 when `k != 0`, and `k C1` are multiples of
//!    `2^-24`, and the difference is below 1); `t2 = (a - k C1) - k C2` and `hi = t2 - k C3` are rounded
//!    and their errors `e2`, `e3` recovered exactly by Fast2Sum (where the
//!    larger-magnitude condition fails, the difference is small enough to be
//!    exact: what `C3`'s one bit less buys); `nlo = k C4 - (e2 + e3)` and
//!    `r = hi - nlo`. The closest an `f32` in range comes to a multiple of
//!    pi/2 is `2^-27.8` (at `x = 161 pi/2`; every `k` scanned by
//!    `tools/gen_constants_f32.py`), and the reduction error stays below
//!    `2^-30.2` relative to `r` everywhere. A three-part split (`C3` a full
//!    `f32`, `pi/2` to about `2^-55`, and `k C3` rounded) would leave about
//!    `2^-19` relative there: tens of ulp of `cos x`.
//! 3. **Polynomials** on `|r| <= 0.7858`: `sin r = r - r z NS(z)` and
//!    `cos r = 1 - z/2 + z^2 K(z)`, `z = r^2`, `NS` and `K` of degree 2
//!    (degree 7 and 8 in `r`), near-minimax for the relative error (Remez,
//!    coefficients rounded to `f32` one at a time, the rest refitted):
//!    `2^-27.9` for `sin`, `2^-33.0` for `cos`. Horner's scheme: on the
//!    in-order, single-issue FPU this is for, fewer operations beat shorter
//!    dependency chains. `nlo` enters to first order, `1 - z/2` with its
//!    rounding error recovered, as in `f64`.
//! 4. **Quadrant fix-up** by bit operations, and `sin`'s sign from `x`.
//!
//! The reduction works on `|x|` because `C1` is `pi/2` rounded *up* (which
//! leaves a remainder of `2^-17.8` instead of up to `2^-12`), so `C2`, `C3`,
//! `C4` are negative, and with `k = +0` subtracting their `-0.0` products
//! would turn `x = -0.0` into `+0.0`. On `|x|` there is no `-0.0` to keep;
//! the sign goes back in step 4, which also makes `sin` exactly odd and
//! `cos` exactly even.
//!
//! For `|x| <= 0.785` steps 1, 2 and 4 are the identity (`k = +0`,
//! `hi = |x|`, `nlo = ±0`) and are skipped, the same bits. Beyond the bound,
//! and for NaN and infinities: [`libm::sincosf`], within an ulp for every `f32`
//! but computed in `f64` internally (musl's kernels): on an `f32`-only
//! FPU, soft-float, and only there.
//!
//! The constants and bounds come from `tools/gen_constants_f32.py`
//! (`tools/gen_constants_f32.out`).

use core::f32::consts::FRAC_2_PI;

/// Largest `|x|` computed by the `f32` fast path (`2^12`); beyond it, and
/// for NaN and infinities, [`sin_cos_f32`] calls `libm::sincosf`. Up to here
/// `k < 2^12`, so `k C1`, `k C2`, `k C3` of the reduction are exact, and
/// `pi/2` to `2^-68.7` leaves `r` accurate to `2^-30.2` relative even at
/// the `f32` closest to a multiple of pi/2.
pub const FAST_PATH_BOUND_F32: f32 = 4096.0;

/// Up to this `|x|` (just under pi/4: `|x| * 2/pi <= 0.49975` after
/// rounding, so `k` is 0) the reduction is the identity and is skipped.
const SMALL_BOUND: f32 = 0.785;

/// `1.5 * 2^23`: `(y + ROUND) - ROUND` is `y` rounded to the nearest integer
/// (ties to even) for `0 <= y < 2^22`, and the low bits of `y + ROUND` are
/// that integer's.
const ROUND: f32 = 12_582_912.0;

// pi/2 = C1 + C2 + C3 + C4 (to 2^-68.7): C1 and C2 have 12 significant bits,
// C3 11, C4 is a full f32. C1 is pi/2 rounded up, so C2, C3, C4 are negative.
const C1: f32 = 1.570_800_8;
const C2: f32 = -4.453_584_6e-6;
const C3: f32 = -8.703_864_3e-10;
const C4: f32 = -1.651_399_6e-13;

// sin r = r - r z (NS0 + NS1 z + NS2 z^2), z = r^2, |r| <= 0.7858
// (NSi = -Si, tools/gen_constants_f32.py's sin coefficients negated).
const NS0: f32 = 0.166_666_55;
const NS1: f32 = -0.008_332_188;
const NS2: f32 = 0.000_195_180_95;

// cos r = 1 - z/2 + z^2 (K0 + K1 z + K2 z^2).
const K0: f32 = 0.041_666_646;
const K1: f32 = -0.001_388_731;
const K2: f32 = 2.443_232_7e-5;

/// `f32::abs` by masking the sign bit (`f32::abs` is not in Rust 1.85's
/// `core`).
#[inline(always)]
fn magnitude(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & !(1 << 31))
}

/// The fast path for any `x`: correct for `|x| <= FAST_PATH_BOUND_F32`,
/// some value (no panic) otherwise. Straight-line code, so that a loop over
/// lanes vectorises.
#[inline(always)]
fn fast(x: f32) -> (f32, f32) {
    let a = magnitude(x);
    // 1. quadrant
    let shifted = a * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let q = shifted.to_bits(); // low two bits: k mod 4

    // 2. r = a - k pi/2 = hi - nlo
    let t1 = a - k * C1; // exact
    let p2 = k * C2; // exact
    let t2 = t1 - p2;
    let e2 = (t1 - t2) - p2; // t1 - p2 = t2 + e2, exactly (Fast2Sum)
    let p3 = k * C3; // exact
    let hi = t2 - p3;
    let e3 = (t2 - hi) - p3; // t2 - p3 = hi + e3, exactly
    let nlo = k * C4 - (e2 + e3);

    // 3. polynomials
    let (sin_r, cos_r) = polynomials(hi, nlo);

    // 4. quadrant fix-up as in f64 (sin and cos exchanged for odd k, signs
    //    by k mod 4), and sin x = sign(x) sin |x|.
    let swap = 0u32.wrapping_sub(q & 1);
    let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
    let exchanged = (sb ^ cb) & swap;
    let sign = x.to_bits() & (1 << 31);
    let sin_bits = (sb ^ exchanged) ^ ((q & 2) << 30) ^ sign;
    let cos_bits = (cb ^ exchanged) ^ ((q.wrapping_add(1) & 2) << 30);
    (f32::from_bits(sin_bits), f32::from_bits(cos_bits))
}

/// The parts of step 3 that do not involve `nlo`, for `|hi| <= 0.7858`.
struct Series {
    /// `1 - z/2`, `z = hi^2`.
    w: f32,
    /// `z/2`.
    hz: f32,
    /// `hi z NS(z)`: `hi - sin hi`.
    sin_tail: f32,
    /// `z^2 K(z)`: `cos hi - (1 - z/2)`.
    cos_tail: f32,
}

/// [`Series`] of `hi`, by Horner's scheme.
#[inline(always)]
fn series(hi: f32) -> Series {
    let z = hi * hi;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let ps = NS0 + z * (NS1 + z * NS2);
    let pc = K0 + z * (K1 + z * K2);
    Series {
        w,
        hz,
        sin_tail: (hi * z) * ps,
        cos_tail: (z * z) * pc,
    }
}

/// Step 3: `(sin r, cos r)` for `r = hi - nlo`, `|r| <= 0.7858`, to first
/// order in `nlo`: `sin r = hi - (hi z NS(z) + nlo cos hi)`,
/// `cos r = 1 - z/2 + z^2 K(z) + nlo sin hi`.
#[inline(always)]
fn polynomials(hi: f32, nlo: f32) -> (f32, f32) {
    let Series {
        w,
        hz,
        sin_tail,
        cos_tail,
    } = series(hi);
    let sin_r = hi - (sin_tail + nlo * w);
    let cos_r = w + ((((1.0 - w) - hz) + hi * nlo) + cos_tail);
    (sin_r, cos_r)
}

/// `|x| <= SMALL_BOUND`: [`fast`] without the reduction and the fix-up,
/// which are the identity there: the same bits. [`polynomials`] of `x`
/// with `nlo = ±0` written out (`fast` computes on `|x|` and puts the sign
/// back; here `sin` is odd and `cos` even operation by operation, since
/// rounding to nearest is symmetric):
/// - `sin`: `nlo * w` is `±0`, which leaves a non-zero `sin_tail` as it is;
///   the `+ 0.0` turns a `-0` `sin_tail` into `+0`, so that
///   `sin(-0.0) = -0.0 - +0 = -0.0`;
/// - `cos`: `hi * nlo` is `±0`, and `A + ±0` is `A` for `A != 0`; for
///   `A = ±0` the next additions lose the zero's sign: the term goes.
#[inline(always)]
fn small(x: f32) -> (f32, f32) {
    let Series {
        w,
        hz,
        sin_tail,
        cos_tail,
    } = series(x);
    let sin_x = x - (sin_tail + 0.0);
    let cos_x = w + (((1.0 - w) - hz) + cos_tail);
    (sin_x, cos_x)
}

/// Whether [`small`] computes `x` (`|x| <= SMALL_BOUND`; false for NaN).
#[inline(always)]
fn is_small(x: f32) -> bool {
    magnitude(x) <= SMALL_BOUND
}

/// Whether `x` needs the fallback: `|x| > FAST_PATH_BOUND_F32`, infinite or
/// NaN.
#[inline(always)]
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "one comparison that is true for NaN is the point"
)]
fn needs_fallback(x: f32) -> bool {
    !(magnitude(x) <= FAST_PATH_BOUND_F32)
}

#[cold]
#[inline(never)]
fn fallback(x: f32) -> (f32, f32) {
    libm::sincosf(x)
}

/// `(sin x, cos x)` in single precision, every operation in `f32` for
/// `|x| <= FAST_PATH_BOUND_F32`.
///
/// Error against the correctly rounded values, measured by
/// `tests/accuracy_f32.rs` (the references are `f64` `sin`/`cos` of the
/// argument rounded to `f32`: correctly rounded but where the truth is
/// within about `2^-28` ulp of a midpoint, 3 of the 4.7 billion here):
/// - every `f32` in `[-pi, pi]` (exhaustive, 2 157 060 024 of them): at
///   most **1 ulp** for `sin` and for `cos` (0.776 and 0.800 ulp as real
///   numbers); not correctly rounded at 0.14 % and 0.12 % of them;
/// - every `f32` with `pi < |x| <= 4096` (exhaustive, 174 973 002): at
///   most **1 ulp** for `sin` and for `cos` (0.799 and 0.803);
/// - beyond the bound (`libm::sincosf`): at most 1 ulp (0.501) at the
///   10^6 points tested.
///
/// Exact: `sin(±0.0) = ±0.0`; `sin(x) = x` and `cos(x) = 1` for
/// `|x| < 2^-12`; `sin(-x) = -sin(x)` and `cos(-x) = cos(x)` bit for bit;
/// NaN for NaN and `±inf`. The same bits on every target with IEEE `f32`
/// arithmetic: plain multiplications and additions, never contracted.
///
/// ```
/// use dronegen_sincos::sin_cos_f32;
/// assert_eq!(sin_cos_f32(0.0), (0.0, 1.0));
/// assert!(sin_cos_f32(-0.0).0.is_sign_negative());
/// let (s, c) = sin_cos_f32(0.5);
/// assert!((s - 0.5_f32.sin()).abs() <= f32::EPSILON * s);
/// assert!((c - 0.5_f32.cos()).abs() <= f32::EPSILON * c);
/// let (s, c) = sin_cos_f32(f32::INFINITY);
/// assert!(s.is_nan() && c.is_nan());
/// ```
#[inline]
#[must_use]
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    if is_small(x) {
        small(x)
    } else if needs_fallback(x) {
        fallback(x)
    } else {
        fast(x)
    }
}

/// [`sin_cos_f32`] of every lane: `(sines, cosines)`, each lane bit for bit
/// what [`sin_cos_f32`] returns for it.
///
/// The structure of [`sin_cos_lanes`](crate::sin_cos_lanes) with four lanes
/// (one SSE register of `f32`) in place of two: no branches within a group
/// of four, a group within `±0.785` taking the short path; when some lane is
/// beyond [`FAST_PATH_BOUND_F32`] (or NaN, or infinite), the whole call goes
/// lane by lane through [`sin_cos_f32`].
///
/// ```
/// let x = [0.5_f32, 1.5, -3.0, f32::NAN];
/// let (s, c) = dronegen_sincos::sin_cos_lanes_f32(&x);
/// for i in 0..3 {
///     assert_eq!((s[i], c[i]), dronegen_sincos::sin_cos_f32(x[i]));
/// }
/// assert!(s[3].is_nan() && c[3].is_nan());
/// ```
#[inline]
#[must_use]
pub fn sin_cos_lanes_f32<const N: usize>(x: &[f32; N]) -> ([f32; N], [f32; N]) {
    lanes_body!(x, 4)
}

/// [`sin_cos_lanes_f32`], always inlined into its caller: the same bits.
/// For a large caller, where the call's boundary costs more than it saves
/// (see [`sin_cos_lanes_inlined`](crate::sin_cos_lanes_inlined)).
///
/// ```
/// let x = [0.5_f32, -0.2, 2.5];
/// assert_eq!(
///     dronegen_sincos::sin_cos_lanes_inlined_f32(&x),
///     dronegen_sincos::sin_cos_lanes_f32(&x)
/// );
/// ```
#[inline(always)]
#[must_use]
pub fn sin_cos_lanes_inlined_f32<const N: usize>(x: &[f32; N]) -> ([f32; N], [f32; N]) {
    lanes_body!(x, 4)
}

/// [`sin_cos_f32`] of each lane, for a call with a lane that needs the
/// fallback.
#[cold]
#[inline(never)]
fn lane_by_lane<const N: usize>(x: &[f32; N]) -> ([f32; N], [f32; N]) {
    let mut sines = [0.0; N];
    let mut cosines = [0.0; N];
    for ((&xi, s), c) in x.iter().zip(&mut sines).zip(&mut cosines) {
        (*s, *c) = sin_cos_f32(xi);
    }
    (sines, cosines)
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::{FAST_PATH_BOUND_F32, SMALL_BOUND, fast, is_small, small};
    use std::vec::Vec;

    /// The short path is the full one's bits wherever it is taken: a million
    /// points across the small range, its bound and its neighbours, signed
    /// zeros, subnormals and tiny values.
    #[test]
    fn the_short_path_is_the_full_path_bit_for_bit() {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut points: Vec<f32> = (0..1_000_000)
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                // The top 24 bits as a fraction in [0, 1), then [-B, B].
                #[allow(clippy::cast_precision_loss)]
                let unit = (state >> 40) as f32 / (1u32 << 24) as f32;
                (2.0 * unit - 1.0) * SMALL_BOUND
            })
            .collect();
        let mut edge = SMALL_BOUND;
        for _ in 0..64 {
            points.extend([edge, -edge]);
            edge = f32::from_bits(edge.to_bits() - 1);
        }
        points.extend([
            0.0, -0.0, 1e-45, -1e-45, 1e-40, -1e-40, 1e-9, -1e-9, 2e-4, -2e-4,
        ]);
        for &x in &points {
            assert!(is_small(x), "{x:e}");
            let (a, b) = (small(x), fast(x));
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits()),
                "x = {x:e}"
            );
        }
        let past = f32::from_bits(SMALL_BOUND.to_bits() + 1);
        for x in [
            past,
            -past,
            1.0,
            f32::NAN,
            f32::INFINITY,
            FAST_PATH_BOUND_F32,
        ] {
            assert!(!is_small(x), "{x:e}");
        }
    }
}
