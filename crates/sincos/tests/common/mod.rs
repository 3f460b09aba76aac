//! Shared by the integration tests: a seeded generator and ulp distances.

#![allow(dead_code)] // each test binary uses a different part

pub mod reference;

use std::f64::consts::FRAC_PI_2;

/// SplitMix64: a fixed seed gives the same points on every run.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// `10^e` with `e` uniform in [log10(lo), log10(hi)), random sign.
    pub fn log_uniform_signed(&mut self, lo: f64, hi: f64) -> f64 {
        let m = 10f64.powf(self.uniform(lo.log10(), hi.log10()));
        if self.next_u64() & 1 == 0 { m } else { -m }
    }
}

/// The double nearest `k pi/2` for `|k| < 2^21` (up to a 2^-30 ulp tie band):
/// `pi/2 = HI + MID + LO` with `k HI` and `k MID` exact, one rounding at the end.
pub fn nearest_multiple_of_half_pi(k: i64) -> f64 {
    assert!(k.unsigned_abs() < 1 << 21);
    let hi = f64::from_bits(FRAC_PI_2.to_bits() & !((1u64 << 21) - 1)); // 32 bits
    let mid = FRAC_PI_2 - hi; // the other 21 bits of FRAC_PI_2, exact
    let lo = 6.123_233_995_736_766e-17; // pi/2 - FRAC_PI_2
    let k = k as f64;
    k * hi + (k * mid + k * lo)
}

/// Position of `x` on the line of doubles (-0.0 and +0.0 both at 0).
fn ordinal(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    if b < 0 { i64::MIN - b } else { b }
}

/// Number of doubles between `a` and `b` (0 when equal, also for NaN == NaN;
/// `u64::MAX` when exactly one is NaN).
pub fn ulps(a: f64, b: f64) -> u64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0,
        (false, false) => ordinal(a).abs_diff(ordinal(b)),
        _ => u64::MAX,
    }
}

/// Position of `x` on the line of `f32`s (-0.0 and +0.0 both at 0).
fn ordinal_f32(x: f32) -> i64 {
    let b = i64::from(x.to_bits() as i32);
    if b < 0 { i64::from(i32::MIN) - b } else { b }
}

/// Number of `f32`s between `a` and `b` (0 when equal, also for NaN == NaN;
/// `u64::MAX` when exactly one is NaN).
pub fn ulps_f32(a: f32, b: f32) -> u64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0,
        (false, false) => ordinal_f32(a).abs_diff(ordinal_f32(b)),
        _ => u64::MAX,
    }
}

/// The spacing of the `f32`s at `v` (`v`'s binade, subnormals' below
/// `2^-126`), for an error in ulp as a real number.
pub fn f32_ulp_at(v: f64) -> f64 {
    let exponent = ((v.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    2f64.powi(exponent.max(-126) - 23)
}

/// `(sin x, cos x)` of an `f32` by std's `f64` functions: within an `f64`
/// ulp of the truth, so, rounded to `f32`, correctly rounded unless the truth
/// is within about `2^-28` `f32` ulp of a midpoint between two `f32`s.
pub fn reference_f32(x: f32) -> (f64, f64) {
    let x = f64::from(x);
    (x.sin(), x.cos())
}
