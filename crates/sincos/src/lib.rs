//! Sine and cosine of one angle, together, fast: for the attitude angles of
//! the generated quadrotor dynamics, on `std` and `no_std` builds alike.
//!
//! ```
//! let (s, c) = dronegen_sincos::sin_cos(0.25);
//! assert!((s - 0.25_f64.sin()).abs() <= f64::EPSILON * s);
//! assert!((c - 0.25_f64.cos()).abs() <= f64::EPSILON * c);
//!
//! // Many angles at once, branch-free (vectorisable) but for the rare lanes
//! // beyond FAST_PATH_BOUND; bit for bit what `sin_cos` gives.
//! let angles = [0.1, -2.0, 3.0, 1.0e300];
//! let (s, c) = dronegen_sincos::sin_cos_lanes(&angles);
//! assert_eq!(s[1].to_bits(), dronegen_sincos::sin(-2.0).to_bits());
//! assert_eq!(c[3].to_bits(), dronegen_sincos::cos(1.0e300).to_bits());
//! ```
//!
//! # Contract
//!
//! - Every finite `x`: within 2 ulp of `std`'s `f64::sin` / `f64::cos`.
//!   Measured (`tests/accuracy.rs`, 10 million points against glibc 2.36's
//!   `sin`/`cos`; the crate README has the table): max **1 ulp** for `sin`
//!   and **1 ulp** for `cos`, and 1 ulp from correctly rounded references at
//!   150 hard and random points. (There glibc itself is 8 ulp off, for
//!   `cos(6381956970095103 * 2^797)`; this crate is correctly rounded.)
//! - `x` NaN or infinite: NaN, both.
//! - Tiny `x` (`|x| < 2^-27`, subnormals included): `sin` returns `x` itself,
//!   so `sin(-0.0)` is `-0.0`; `cos` returns `1.0`: the correctly rounded
//!   values.
//! - The same results, bit for bit, with or without target features (`fma`,
//!   `avx2`, `avx512f`), in debug and release, on `std` and `no_std`: the code
//!   is plain `f64` multiplications and additions, which Rust never contracts
//!   into FMAs (on targets with IEEE double arithmetic, so not x87).
//!   [`sin_cos_lanes`] equals [`sin_cos`] lane by lane, and [`sin`] / [`cos`]
//!   are [`sin_cos`]'s halves, bit for bit. `tests/reproducible.rs` pins a
//!   checksum of 300 000 results.
//!
//! # Algorithm
//!
//! For `|x| <= FAST_PATH_BOUND` (`2^17 = 131 072`; attitude angles are
//! within a few times pi):
//!
//! 1. **Quadrant.** `k` = `x * 2/pi` rounded to the nearest integer, by adding
//!    and subtracting `1.5 * 2^52` (which leaves `k mod 4` in the low bits of
//!    the sum); `|k| < 2^17`.
//! 2. **Cody-Waite reduction** `r = x - k pi/2` with `pi/2` split into three
//!    parts: `C1` and `C2` of 35 significant bits each (at most `53 - 17`
//!    and `52 - 17`), so that `k C1` and `k C2` are exact, and `C3`, a full
//!    double: `pi/2` to 130 bits. `x - k C1` is exact; `hi = (x - k C1) -
//!    k C2` is rounded and its error recovered exactly by Fast2Sum (valid
//!    even when `|x - k C1| < |k C2|`, because then the difference is exact:
//!    that is what `C2`'s one bit less buys); `lo` is that error minus
//!    `k C3`, and `r = hi + lo`. The closest a double in range comes to a
//!    multiple of pi/2 is `2^-60.5` (at `x = 29 pi/2`; every `k` scanned by
//!    `tools/gen_constants.py`), and the reduction error stays below `2^-60`
//!    relative to `r` everywhere. Beyond `2^17` the products would stop
//!    being exact or the 130 bits would not suffice: the fallback takes
//!    over.
//! 3. **Polynomials** on `|r| <= 0.7854` (`pi/4` plus room for `k` rounded
//!    the other way at a half-integer): `sin r = r - r z NS(z)` and
//!    `cos r = 1 - z/2 + z^2 K(z)`, `z = r^2`, with `NS`, `K` of degree 5,
//!    near-minimax for the relative error (Remez, coefficients rounded to
//!    `f64` one at a time, the rest refitted after each): `2^-57.9` for
//!    `sin`, `2^-63.9` for `cos`. Estrin's scheme, the low and high halves
//!    scaled separately (shorter dependency chains); `lo` enters as
//!    `lo cos(hi)` and `-lo sin(hi)` to first order, and `1 - z/2` is
//!    summed with its rounding error recovered.
//! 4. **Quadrant fix-up** by bit operations: `sin` and `cos` swapped for odd
//!    `k`, signs flipped by `k mod 4`.
//!
//! For `|x| <= 0.785` (just under pi/4, where `k` is 0 whatever the
//! rounding of step 1) steps 1, 2 and 4 are the identity (`hi = x`,
//! `lo = +0`, quadrant 0, exactly): the functions skip them, the same bits
//! with half the operations and about 28 fewer cycles of latency. Roll and
//! pitch are there in flight, which is where the generated dynamics spend
//! their sines and cosines (what it saves them: `docs/performance.md`).
//!
//! Beyond the bound, and for NaN and infinities: [`libm::sincos`] (musl's
//! Payne-Hanek reduction, good for every double).
//!
//! The constants come from `tools/gen_constants.py` (mpmath); rerunning it
//! prints them and the error bounds above (`tools/gen_constants.out`).
//!
//! # Single precision
//!
//! [`sin_cos_f32`], [`sin_cos_lanes_f32`] and [`sin_cos_lanes_inlined_f32`]
//! are the same algorithm in `f32` arithmetic only, for FPUs without `f64`
//! (Cortex-M4F): a four-part Cody-Waite reduction for `|x| <=`
//! [`FAST_PATH_BOUND_F32`] (`2^12`), degree-7 and degree-8 polynomials,
//! [`libm::sincosf`] beyond. Measured against correctly rounded values over
//! every `f32` up to the bound: max **1 ulp** for `sin` and for `cos`
//! ([`sin_cos_f32`] has the numbers).
//!
//! ```
//! let (s, c) = dronegen_sincos::sin_cos_f32(0.25);
//! assert!((s - 0.25_f32.sin()).abs() <= f32::EPSILON * s);
//! let (s4, c4) = dronegen_sincos::sin_cos_lanes_f32(&[0.25_f32, -2.0, 3.0, 1.0e30]);
//! assert_eq!((s4[0], c4[0]), (s, c));
//! ```

#![no_std]
#![forbid(unsafe_code)]

use core::f64::consts::FRAC_2_PI;

/// Largest `|x|` computed by the fast path (`2^17`); beyond it, and for NaN
/// and infinities, the functions call `libm`. Up to here `|k| < 2^17`, so
/// `k C1` and `k C2` of the reduction are exact and `pi/2` to 130 bits
/// leaves `r` accurate to `2^-60` relative even at the doubles closest to a
/// multiple of pi/2.
pub const FAST_PATH_BOUND: f64 = 131_072.0;

/// Up to this `|x|` (just under pi/4: `|x * 2/pi| <= 0.49975`, so the
/// quadrant `k` is 0 whatever the rounding) the reduction is the identity
/// and the functions skip it.
const SMALL_BOUND: f64 = 0.785;

/// `1.5 * 2^52`: `(y + ROUND) - ROUND` is `y` rounded to the nearest integer
/// (ties to even) for `|y| < 2^51`, and the low bits of `y + ROUND` are that
/// integer's two's complement.
const ROUND: f64 = 6_755_399_441_055_744.0;

// pi/2 = C1 + C2 + C3 (to 2^-130): C1 and C2 have 35 significant bits, C3 is
// a full double.
const C1: f64 = 1.570_796_326_792_333_3;
const C2: f64 = 2.563_344_151_583_955_8e-12;
const C3: f64 = 1.056_299_906_698_742_8e-23;

// sin r = r - r z (NS0 + NS1 z + ... + NS5 z^5), z = r^2, |r| <= 0.7854
// (NSi = -Si, tools/gen_constants.py's sin coefficients negated).
const NS0: f64 = 0.166_666_666_666_666_3;
const NS1: f64 = -0.008_333_333_333_321_84;
const NS2: f64 = 0.000_198_412_698_293_585_28;
const NS3: f64 = -2.755_731_353_851_423_4e-6;
const NS4: f64 = 2.505_073_438_925_754_3e-8;
const NS5: f64 = -1.589_543_328_934_518_7e-10;

// cos r = 1 - z/2 + z^2 (K0 + K1 z + ... + K5 z^5).
const K0: f64 = 0.041_666_666_666_666_595;
const K1: f64 = -0.001_388_888_888_887_334_2;
const K2: f64 = 2.480_158_728_900_208e-5;
const K3: f64 = -2.755_731_421_703_886e-7;
const K4: f64 = 2.087_570_539_602_921e-9;
const K5: f64 = -1.135_874_923_993_678_7e-11;

/// The fast path for any `x`: correct for `|x| <= FAST_PATH_BOUND`, some
/// value (no panic) otherwise. Straight-line code, so that a loop over lanes
/// vectorises.
#[inline(always)]
fn fast(x: f64) -> (f64, f64) {
    // 1. quadrant
    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let q = shifted.to_bits(); // low two bits: k mod 4

    // 2. r = x - k pi/2 = hi + lo, kept as nlo = -lo
    let t1 = x - k * C1; // exact
    let p2 = k * C2; // exact
    let hi = t1 - p2;
    let nlo = k * C3 - ((t1 - hi) - p2); // (t1 - hi) - p2: exact (Fast2Sum)

    // 3. polynomials
    let (sin_r, cos_r) = polynomials(hi, nlo);

    // 4. quadrant fix-up: sin x = (sin r, cos r, -sin r, -cos r)[k mod 4],
    //    cos x = (cos r, -sin r, -cos r, sin r)[k mod 4]; the swap for odd
    //    k as `a ^ ((a ^ b) & swap)`, one operation fewer per value than
    //    `(a & !swap) | (b & swap)`, the same bits.
    let swap = 0u64.wrapping_sub(q & 1);
    let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
    let exchanged = (sb ^ cb) & swap;
    let sin_bits = (sb ^ exchanged) ^ ((q & 2) << 62);
    let cos_bits = (cb ^ exchanged) ^ ((q.wrapping_add(1) & 2) << 62);
    (f64::from_bits(sin_bits), f64::from_bits(cos_bits))
}

/// The parts of step 3 that do not involve `nlo`, for `|hi| <= 0.7854`.
struct Series {
    /// `1 - z/2`, `z = hi^2`.
    w: f64,
    /// `z/2`.
    hz: f64,
    /// `hi z NS0 + hi z NS1 z`: the low part of `sin hi - hi`, negated.
    sin_lo: f64,
    /// The rest of it, `hi z^3 (NS2 + ... + NS5 z^3)`.
    sin_hi: f64,
    /// `z^2 K(z)`: `cos hi - (1 - z/2)`.
    cos_tail: f64,
}

/// [`Series`] of `hi`, by Estrin's scheme.
#[inline(always)]
fn series(hi: f64) -> Series {
    let z = hi * hi;
    let z2 = z * z;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let z4 = z2 * z2;
    let hz3 = hi * z;
    let hz5 = hz3 * z2;
    let ps_lo = NS0 + z * NS1;
    let ps_hi = (NS2 + z * NS3) + z2 * (NS4 + z * NS5);
    let pc_lo = K0 + z * K1;
    let pc_hi = (K2 + z * K3) + z2 * (K4 + z * K5);
    Series {
        w,
        hz,
        sin_lo: hz3 * ps_lo,
        sin_hi: hz5 * ps_hi,
        cos_tail: z2 * pc_lo + z4 * pc_hi,
    }
}

/// Step 3 of the crate docs: `(sin r, cos r)` for `r = hi - nlo`,
/// `|r| <= 0.7854`, to first order in `nlo`.
#[inline(always)]
fn polynomials(hi: f64, nlo: f64) -> (f64, f64) {
    // 3. polynomials: sin r = hi - (hi z NS(z) + nlo cos hi),
    //    cos r = 1 - z/2 + z^2 K(z) + nlo sin hi, to first order in nlo.
    //    Written so that x = -0.0 gives -0.0: hi is -0.0, nlo and the
    //    correction +0.0, and -0.0 - +0.0 = -0.0.
    let Series {
        w,
        hz,
        sin_lo,
        sin_hi,
        cos_tail,
    } = series(hi);
    let sin_r = hi - ((sin_lo + nlo * w) + sin_hi);
    let cos_r = w + ((((1.0 - w) - hz) + hi * nlo) + cos_tail);
    (sin_r, cos_r)
}

/// `|x| <= SMALL_BOUND`: [`fast`] without the reduction and the fix-up,
/// which are the identity there (`k = +0`, so `hi = x`, `nlo = +0` and the
/// quadrant is 0, exactly, `x = -0.0` included): the same bits, about half
/// the operations and 28 fewer cycles of latency. Roll and pitch in flight
/// are there.
///
/// [`polynomials`] with `nlo = +0` written out, three operations fewer and
/// the same bits (the compiler may not fold `* 0.0` itself: it is not an
/// identity for NaN, infinities or the sign of zero):
/// - `sin`: `nlo * w` is `+0` (`w` is in `[0.69, 1]`); the `+ 0.0` stays,
///   because it turns a `-0` correction into `+0`, which keeps
///   `sin(-0.0) = -0.0`;
/// - `cos`: `hi * nlo` is `±0`, and `A + ±0` is `A` for `A != 0`; for
///   `A = ±0` it is a zero whose sign the next additions lose (`0 + P` is
///   `P`, `w + ±0` is `w`): the term goes.
#[inline(always)]
fn small(x: f64) -> (f64, f64) {
    let Series {
        w,
        hz,
        sin_lo,
        sin_hi,
        cos_tail,
    } = series(x);
    let sin_x = x - ((sin_lo + 0.0) + sin_hi);
    let cos_x = w + (((1.0 - w) - hz) + cos_tail);
    (sin_x, cos_x)
}

/// Whether [`small`] computes `x` (`|x| <= SMALL_BOUND`; false for NaN).
#[inline(always)]
fn is_small(x: f64) -> bool {
    f64::from_bits(x.to_bits() & !(1 << 63)) <= SMALL_BOUND
}

/// Whether `x` needs the fallback: `|x| > FAST_PATH_BOUND`, infinite or NaN.
/// (`|x|` by masking the sign bit, which needs nothing newer than Rust 1.85's
/// `core`.)
#[inline(always)]
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "one comparison that is true for NaN is the point"
)]
fn needs_fallback(x: f64) -> bool {
    let magnitude = f64::from_bits(x.to_bits() & !(1 << 63));
    // One comparison: false for NaN, so NaN needs the fallback too.
    !(magnitude <= FAST_PATH_BOUND)
}

#[cold]
#[inline(never)]
fn fallback(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `(sin x, cos x)`, within 2 ulp of `std`'s (see the crate docs).
///
/// ```
/// use dronegen_sincos::sin_cos;
/// assert_eq!(sin_cos(0.0), (0.0, 1.0));
/// assert!(sin_cos(-0.0).0.is_sign_negative());
/// let (s, c) = sin_cos(f64::INFINITY);
/// assert!(s.is_nan() && c.is_nan());
/// ```
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if is_small(x) {
        small(x)
    } else if needs_fallback(x) {
        fallback(x)
    } else {
        fast(x)
    }
}

/// `sin x`: the first half of [`sin_cos`], bit for bit.
#[inline]
#[must_use]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// `cos x`: the second half of [`sin_cos`], bit for bit.
#[inline]
#[must_use]
pub fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

/// The body of [`sin_cos_lanes`] and [`sin_cos_lanes_inlined`], one text
/// for both: a function both called would not do, because rustc inlines
/// such a small wrapper into every caller, and the always-inlined body with
/// it (the generated `dynamics`, which is faster with the call, would lose
/// it: `docs/performance.md`).
///
/// `single.rs` expands it too, for the `f32` forms: `macro_rules!` resolves
/// `needs_fallback`, `lane_by_lane`, `is_small`, `small` and `fast` where it
/// is expanded, so each module's expansion calls that module's functions.
macro_rules! lanes_body {
    ($x:ident, $width:literal) => {{
        // Branch-free over the lanes; a lane past the fast path's bound (or
        // NaN, or infinite) sends the whole call to the cold per-lane path,
        // which keeps the hot loop free of fallback bookkeeping (faster than
        // a per-pair fallback branch: `docs/performance.md`).
        if $x.iter().fold(false, |any, &xi| any | needs_fallback(xi)) {
            return lane_by_lane($x);
        }
        let mut sines = [0.0; N];
        let mut cosines = [0.0; N];
        // `$width` lanes (one SSE2 register: two `f64`, four `f32`) at a
        // time: all small (roll and pitch, next to each other in a state)
        // take the short path, which is the same bits; otherwise all the
        // full one.
        let chunks = $x
            .chunks($width)
            .zip(sines.chunks_mut($width))
            .zip(cosines.chunks_mut($width));
        for ((xs, ss), cs) in chunks {
            let short = xs.iter().all(|&xi| is_small(xi));
            for ((&xi, s), c) in xs.iter().zip(ss).zip(cs) {
                (*s, *c) = if short { small(xi) } else { fast(xi) };
            }
        }
        (sines, cosines)
    }};
}

/// [`sin_cos`] of every lane: `(sines, cosines)`, each lane bit for bit what
/// [`sin_cos`] returns for it.
///
/// Two lanes at a time, without branches within a pair, so that the
/// compiler vectorises it: a pair whose lanes are both within `±0.785`
/// (roll and pitch in flight) skips the range reduction and the quadrant
/// fix-up, which are the identity there (the same bits, about half the
/// operations); when some lane is beyond [`FAST_PATH_BOUND`] (or NaN, or
/// infinite), the whole call goes lane by lane through [`sin_cos`].
///
/// ```
/// let x = [0.5, 1.5, -3.0, f64::NAN];
/// let (s, c) = dronegen_sincos::sin_cos_lanes(&x);
/// for i in 0..3 {
///     assert_eq!((s[i], c[i]), dronegen_sincos::sin_cos(x[i]));
/// }
/// assert!(s[3].is_nan() && c[3].is_nan());
/// ```
#[inline]
#[must_use]
pub fn sin_cos_lanes<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    lanes_body!(x, 2)
}

/// [`sin_cos_lanes`], always inlined into its caller: the same bits.
///
/// For a large caller, where the call's boundary costs more than it saves:
/// every SSE register is caller-saved in the x86-64 calling conventions, so
/// a caller keeps none of its values in registers across the call, and the
/// compiler cannot schedule the caller's work across it.
/// The generated Jacobian and lane-wise functions use it
/// (`docs/performance.md` has the numbers); the generated `dynamics` keeps
/// the call, which measured faster there.
///
/// ```
/// let x = [0.5, -0.2, 2.5];
/// assert_eq!(
///     dronegen_sincos::sin_cos_lanes_inlined(&x),
///     dronegen_sincos::sin_cos_lanes(&x)
/// );
/// ```
#[inline(always)]
#[must_use]
pub fn sin_cos_lanes_inlined<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    lanes_body!(x, 2)
}

/// [`sin_cos`] of each lane, for a call with a lane that needs the fallback.
#[cold]
#[inline(never)]
fn lane_by_lane<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let mut sines = [0.0; N];
    let mut cosines = [0.0; N];
    for ((&xi, s), c) in x.iter().zip(&mut sines).zip(&mut cosines) {
        (*s, *c) = sin_cos(xi);
    }
    (sines, cosines)
}

// After `lanes_body!`, which it expands.
mod single;
pub use single::{FAST_PATH_BOUND_F32, sin_cos_f32, sin_cos_lanes_f32, sin_cos_lanes_inlined_f32};

#[cfg(test)]
mod tests {
    extern crate std;
    use super::{FAST_PATH_BOUND, SMALL_BOUND, fast, is_small, small};
    use std::vec::Vec;

    /// The short path is the full one's bits wherever it is taken: a million
    /// points across the small range, its bound and its neighbours, signed
    /// zeros, subnormals and tiny values.
    #[test]
    fn the_short_path_is_the_full_path_bit_for_bit() {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut points: Vec<f64> = (0..1_000_000)
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                // The top 53 bits as a fraction in [0, 1), then [-B, B].
                #[allow(clippy::cast_precision_loss)]
                let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
                (2.0 * unit - 1.0) * SMALL_BOUND
            })
            .collect();
        let mut edge = SMALL_BOUND;
        for _ in 0..64 {
            points.extend([edge, -edge]);
            edge = f64::from_bits(edge.to_bits() - 1);
        }
        points.extend([
            0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e-9, -1e-9, 2e-8,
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
        // Just past the bound, and NaN, take the full path.
        let past = f64::from_bits(SMALL_BOUND.to_bits() + 1);
        for x in [past, -past, 1.0, f64::NAN, f64::INFINITY, FAST_PATH_BOUND] {
            assert!(!is_small(x), "{x:e}");
        }
    }
}
