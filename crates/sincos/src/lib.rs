//! Sine and cosine of one angle, together, fast: for the attitude angles of
//! the generated quadrotor dynamics, on `std` and `no_std` builds alike.
//!
//! ```
//! let (s, c) = dronegen_sincos::sin_cos(0.25);
//! assert!((s - 0.25_f64.sin()).abs() <= f64::EPSILON * s);
//! assert!((c - 0.25_f64.cos()).abs() <= f64::EPSILON * c);
//!
//! // Many angles at once, branch-free (vectorisable) except for the rare
//! // lanes beyond FAST_PATH_BOUND; bit for bit the same as `sin_cos`.
//! let angles = [0.1, -2.0, 3.0, 1.0e300];
//! let (s, c) = dronegen_sincos::sin_cos_lanes(&angles);
//! assert_eq!(s[1].to_bits(), dronegen_sincos::sin(-2.0).to_bits());
//! assert_eq!(c[3].to_bits(), dronegen_sincos::cos(1.0e300).to_bits());
//! ```
//!
//! # Contract
//!
//! - Every finite `x`: within 2 ulp of `std`'s `f64::sin` / `f64::cos`.
//!   Measured (tests/accuracy.rs, 5.3 million points against glibc 2.41's
//!   `sin`/`cos`, see the crate README): max **1 ulp** for `sin`, **1 ulp**
//!   for `cos`.
//! - `x` NaN or infinite: NaN, both.
//! - `|x| < 2^-27`: `sin` returns `x` itself (so `sin(-0.0)` is `-0.0`), `cos`
//!   returns `1.0` (both are the correctly rounded values there).
//! - The same results, bit for bit, with or without target features
//!   (`fma`, `avx2`, ...), on `std` and `no_std`: the code is plain `f64`
//!   multiplications and additions, which Rust never contracts into FMAs, on
//!   any target with IEEE double arithmetic (not x87 extended precision).
//!   [`sin_cos_lanes`] equals [`sin_cos`] lane by lane, and [`sin`] / [`cos`]
//!   are [`sin_cos`]'s halves, bit for bit.
//!
//! # Algorithm
//!
//! For `|x| <= FAST_PATH_BOUND` (`2^21 = 2 097 152`; attitude angles are
//! within a few times pi):
//!
//! 1. **Quadrant.** `k` = `x * 2/pi` rounded to the nearest integer (adding
//!    and subtracting `1.5 * 2^52`, which also leaves `k mod 4` in the low
//!    bits of the sum), so `|k| < 2^21`.
//! 2. **Cody-Waite reduction** `r = x - k * pi/2`, with `pi/2` split into three
//!    parts `C1 + C2 + C3` of 32 significant bits each, so that every `k * Ci`
//!    is exact, plus a tail `C3T` (a full double: `pi/2` to about 149 bits).
//!    `x - k C1` is exact; `- k C2` and `- k C3` are error-free sums (Knuth's
//!    TwoSum) whose rounding errors are carried, with `- k C3T`, in a low
//!    word: `r = hi + lo` as a double-double. The closest any double in range
//!    comes to a multiple of pi/2 is `2^-60.5` (at `x = 29 pi/2`, found by
//!    scanning every `k`, `tools/gen_constants.py`); the reduction error
//!    there is below `2^-80` relative to `r`. Larger `|x|` would need more
//!    bits of `pi/2` than this split's products keep exact; the fallback
//!    takes them.
//! 3. **Polynomials** on `|r| <= 0.7854` (`pi/4` plus room for `k` rounded
//!    the other way at a half-integer): `sin r = r + r z S(z)` and
//!    `cos r = 1 - z/2 + z^2 K(z)`, `z = r^2`, with `S`, `K` of degree 5,
//!    near-minimax for relative error (Remez, coefficients rounded to `f64`
//!    one at a time and the rest refitted): `2^-57.9` for `sin`, `2^-63.9`
//!    for `cos`. Evaluated by Estrin's scheme; `lo` enters as
//!    `lo * cos(hi)` and `-lo * sin(hi)` to first order, and `1 - z/2` is
//!    summed with its rounding error recovered.
//! 4. **Quadrant fix-up** by bit operations: swap `sin`/`cos` for odd `k`,
//!    flip signs by `k mod 4`.
//!
//! Beyond the bound, and for NaN and infinities, [`libm::sincos`] (musl's
//! Payne-Hanek reduction, correct for every double).
//!
//! The constants come from `tools/gen_constants.py` (mpmath); rerunning it
//! prints them and the error bounds above.

#![no_std]
#![forbid(unsafe_code)]

use core::f64::consts::FRAC_2_PI;

/// Largest `|x|` computed by the fast path; beyond it (and for NaN and
/// infinities) the functions call `libm`. `2^21`: there `|k| < 2^21` and
/// every `k * C1`, `k * C2`, `k * C3` of the reduction is exact.
pub const FAST_PATH_BOUND: f64 = 2_097_152.0;

/// `1.5 * 2^52`: `(y + ROUND) - ROUND` is `y` rounded to the nearest integer
/// (ties to even) for `|y| < 2^51`, and the low bits of `y + ROUND` are that
/// integer's two's complement.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// Below this `|x|`, `sin x` rounds to `x` and `cos x` to `1`.
const TINY: f64 = 1.0 / 134_217_728.0; // 2^-27

// pi/2 = C1 + C2 + C3 + C3T; C1, C2, C3 have 32 significant bits each.
const C1: f64 = 1.570_796_326_734_125_6;
const C2: f64 = 6.077_100_506_303_966e-11;
const C3: f64 = 2.022_266_248_711_166_5e-21;
const C3T: f64 = 8.478_427_660_368_9e-32;

// sin r = r + r z (S0 + S1 z + ... + S5 z^5), z = r^2, |r| <= 0.7854.
const S0: f64 = -0.166_666_666_666_666_3;
const S1: f64 = 0.008_333_333_333_321_84;
const S2: f64 = -0.000_198_412_698_293_585_28;
const S3: f64 = 2.755_731_353_851_423_4e-6;
const S4: f64 = -2.505_073_438_925_754_3e-8;
const S5: f64 = 1.589_543_328_934_518_7e-10;

// cos r = 1 - z/2 + z^2 (K0 + K1 z + ... + K5 z^5).
const K0: f64 = 0.041_666_666_666_666_595;
const K1: f64 = -0.001_388_888_888_887_334_2;
const K2: f64 = 2.480_158_728_900_208e-5;
const K3: f64 = -2.755_731_421_703_886e-7;
const K4: f64 = 2.087_570_539_602_921e-9;
const K5: f64 = -1.135_874_923_993_678_7e-11;

/// `a + b = s + e` exactly (Knuth's TwoSum, no precondition).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// The fast path for any `x`: correct for `|x| <= FAST_PATH_BOUND`, some
/// value (no panic) otherwise. Straight-line code, so that a loop over lanes
/// vectorises.
#[inline(always)]
fn fast(x: f64) -> (f64, f64) {
    // 1. quadrant
    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let q = shifted.to_bits(); // low two bits: k mod 4

    // 2. r = x - k pi/2 = hi + lo
    let t1 = x - k * C1;
    let (s2, e2) = two_sum(t1, -(k * C2));
    let (s3, e3) = two_sum(s2, -(k * C3));
    let tail = (e2 + e3) - k * C3T;
    let hi = s3 + tail;
    let lo = tail - (hi - s3);

    // 3. polynomials
    let z = hi * hi;
    let z2 = z * z;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let ps = (S0 + z * S1) + z2 * ((S2 + z * S3) + z2 * (S4 + z * S5));
    let pc = (K0 + z * K1) + z2 * ((K2 + z * K3) + z2 * (K4 + z * K5));
    let sin_r = hi + (hi * z * ps + lo * w);
    let cos_r = w + (((1.0 - w) - hz) + (z2 * pc - hi * lo));

    // 4. quadrant fix-up: sin x = (sin r, cos r, -sin r, -cos r)[k mod 4],
    //    cos x = (cos r, -sin r, -cos r, sin r)[k mod 4]
    let swap = 0u64.wrapping_sub(q & 1);
    let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
    let sin_bits = ((sb & !swap) | (cb & swap)) ^ ((q & 2) << 62);
    let cos_bits = ((cb & !swap) | (sb & swap)) ^ ((q.wrapping_add(1) & 2) << 62);
    let (sin_x, cos_x) = (f64::from_bits(sin_bits), f64::from_bits(cos_bits));

    let tiny = x.abs() < TINY;
    (if tiny { x } else { sin_x }, if tiny { 1.0 } else { cos_x })
}

/// Whether `x` needs the fallback: `|x| > FAST_PATH_BOUND`, infinite or NaN.
#[inline(always)]
fn needs_fallback(x: f64) -> bool {
    x.is_nan() | (x.abs() > FAST_PATH_BOUND)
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
    if needs_fallback(x) {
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

/// [`sin_cos`] of every lane: `(sines, cosines)`, each lane bit for bit what
/// [`sin_cos`] returns for it.
///
/// The fast path runs on every lane without branches, so that the compiler
/// vectorises the loop; only when some lane is beyond
/// [`FAST_PATH_BOUND`] (or NaN, or infinite) does a second pass redo those
/// lanes with the fallback.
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
    let mut sines = [0.0; N];
    let mut cosines = [0.0; N];
    let mut any_fallback = false;
    for ((&xi, s), c) in x.iter().zip(&mut sines).zip(&mut cosines) {
        (*s, *c) = fast(xi);
        any_fallback |= needs_fallback(xi);
    }
    if any_fallback {
        for ((&xi, s), c) in x.iter().zip(&mut sines).zip(&mut cosines) {
            if needs_fallback(xi) {
                (*s, *c) = fallback(xi);
            }
        }
    }
    (sines, cosines)
}
