//! `sin_cos_f32` against correctly rounded values: `f64` `sin`/`cos` of the
//! `f32` argument (std, glibc on Linux; within an `f64` ulp of the truth),
//! rounded to `f32`. That is the correctly rounded `f32` except where the
//! truth lies within about `2^-28` ulp of a midpoint between two `f32`s: a
//! few points in a billion, and there the real-valued error beside it tells.
//! Each test prints its largest error, in ulp as a count of `f32`s and as a
//! real number (`cargo test -p dronegen-sincos --release --test accuracy_f32
//! -- --nocapture`); the crate README lists them. `every_f32_up_to_the_bound`
//! (ignored, 5 minutes on 2 shared cores) checks all 2.3 billion `f32`s of
//! the fast path.

mod common;

use common::{Rng, f32_ulp_at, reference_f32, ulps_f32};
use dronegen_sincos::{FAST_PATH_BOUND_F32, sin_cos_f32};
use std::f32::consts::PI;

/// On `[-pi, pi]`, and up to the bound.
const MAX_ULP: u64 = 1;

struct Worst {
    set: &'static str,
    points: usize,
    /// Points where sin, cos are not the correctly rounded values.
    differ: (usize, usize),
    /// Largest error: f32s between result and reference, the real-valued
    /// error in ulp, and where.
    sin: (u64, f64, f32),
    cos: (u64, f64, f32),
}

impl Worst {
    fn new(set: &'static str) -> Self {
        Self {
            set,
            points: 0,
            differ: (0, 0),
            sin: (0, 0.0, 0.0),
            cos: (0, 0.0, 0.0),
        }
    }

    fn check(&mut self, x: f32, max_ulp: u64) {
        let (s, c) = sin_cos_f32(x);
        let (rs, rc) = reference_f32(x);
        let (ds, dc) = (ulps_f32(s, rs as f32), ulps_f32(c, rc as f32));
        assert!(
            ds <= max_ulp && dc <= max_ulp,
            "{}: x = {x:e} ({:#010x}): sin {s:e} vs {rs:e} ({ds} ulp), cos {c:e} vs {rc:e} ({dc} ulp)",
            self.set,
            x.to_bits(),
        );
        let real = |ours: f32, truth: f64| {
            if truth.is_nan() {
                0.0
            } else {
                (f64::from(ours) - truth).abs() / f32_ulp_at(truth)
            }
        };
        let (es, ec) = (real(s, rs), real(c, rc));
        self.differ.0 += usize::from(ds > 0);
        self.differ.1 += usize::from(dc > 0);
        if (ds, es) > (self.sin.0, self.sin.1) {
            self.sin = (ds, es, x);
        }
        if (dc, ec) > (self.cos.0, self.cos.1) {
            self.cos = (dc, ec, x);
        }
        self.points += 1;
    }

    fn report(&self) {
        let pct = |n: usize| 100.0 * n as f64 / self.points as f64;
        println!(
            "{:<34} {:>10} points   sin: max {} ulp ({:.3}, x = {:e}), not correctly rounded at {:.2}%   cos: max {} ulp ({:.3}, x = {:e}), {:.2}%",
            self.set,
            self.points,
            self.sin.0,
            self.sin.1,
            self.sin.2,
            pct(self.differ.0),
            self.cos.0,
            self.cos.1,
            self.cos.2,
            pct(self.differ.1),
        );
    }
}

/// `n + 1` evenly spaced points from `lo` to `hi`.
fn grid(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f32> {
    (0..=n).map(move |i| (lo + (hi - lo) * i as f64 / n as f64) as f32)
}

/// The `f32` nearest `m pi/4`: in `f64` within `2^-50` relative, so only
/// an `f32` midpoint closer than that could be missed, and the callers
/// check the neighbours as well.
fn nearest_multiple_of_quarter_pi(m: i64) -> f32 {
    (m as f64 * std::f64::consts::FRAC_PI_4) as f32
}

fn neighbours(x: f32, n: u32) -> impl Iterator<Item = f32> {
    let mut y = x;
    for _ in 0..n {
        y = y.next_down();
    }
    (0..=2 * n).scan(y, |y, _| {
        let here = *y;
        *y = y.next_up();
        Some(here)
    })
}

#[test]
fn attitude_range_dense() {
    let mut w = Worst::new("[-pi, pi]: grid of 10^6 + 1");
    for x in grid(-std::f64::consts::PI, std::f64::consts::PI, 1_000_000) {
        w.check(x, MAX_ULP);
    }
    w.report();
    let mut w = Worst::new("[-pi, pi]: log-uniform 1e-30..pi");
    let mut rng = Rng::new(20);
    for _ in 0..1_000_000 {
        w.check(
            rng.log_uniform_signed(1e-30, std::f64::consts::PI) as f32,
            MAX_ULP,
        );
    }
    w.report();
}

#[test]
fn up_to_the_bound() {
    let b = f64::from(FAST_PATH_BOUND_F32);
    let mut w = Worst::new("[-4096, 4096]: uniform");
    let mut rng = Rng::new(21);
    for _ in 0..1_000_000 {
        w.check(rng.uniform(-b, b) as f32, MAX_ULP);
    }
    w.report();
    let mut w = Worst::new("log-uniform 1..4096, +-");
    for _ in 0..1_000_000 {
        w.check(rng.log_uniform_signed(1.0, b) as f32, MAX_ULP);
    }
    w.report();
}

/// The `f32`s nearest `k pi/2` and 8 neighbours either side, every `k` of
/// the fast path: the reduction's worst cancellation (`x = 161 pi/2` comes
/// within `2^-27.8` of the multiple).
#[test]
fn multiples_of_half_pi_and_neighbours() {
    let mut w = Worst::new("k pi/2 and 8 neighbours, |x| <= 2^12");
    for k in -2608..=2608 {
        for x in neighbours(nearest_multiple_of_quarter_pi(2 * k), 8) {
            if x.abs() <= FAST_PATH_BOUND_F32 {
                w.check(x, MAX_ULP);
            }
        }
    }
    w.report();
}

/// Odd multiples of pi/4 and 8 neighbours either side, where `k` switches
/// quadrant and `|r|` is largest.
#[test]
fn quadrant_boundaries_and_neighbours() {
    let mut w = Worst::new("(2k + 1) pi/4 and 8 neighbours");
    for k in -2608..2608 {
        for x in neighbours(nearest_multiple_of_quarter_pi(2 * k + 1), 8) {
            w.check(x, MAX_ULP);
        }
    }
    w.report();
}

/// Either side of the bound, where the fast path hands over to
/// `libm::sincosf`, and beyond it to `f32::MAX`.
#[test]
fn around_the_bound_and_beyond() {
    let mut w = Worst::new("50 000 f32s either side of +-4096");
    for sign in [1.0, -1.0] {
        for x in neighbours(sign * FAST_PATH_BOUND_F32, 50_000) {
            w.check(x, MAX_ULP);
        }
    }
    w.report();
    let mut w = Worst::new("beyond: log-uniform 4096..MAX, +-");
    let mut rng = Rng::new(22);
    for _ in 0..1_000_000 {
        let x = rng.log_uniform_signed(4096.0, f64::from(f32::MAX)) as f32;
        if x.is_finite() {
            w.check(x, MAX_ULP);
        }
    }
    for e in 12..128 {
        let p = 2f32.powi(e);
        for x in [p, p.next_up(), p.next_down(), -p] {
            w.check(x, MAX_ULP);
        }
    }
    w.check(f32::MAX, MAX_ULP);
    w.check(-f32::MAX, MAX_ULP);
    w.report();
}

/// Below `2^-12`, `sin x = x` and `cos x = 1` are the correctly rounded
/// values (`x^2/6` and `x^2/2` are below half an ulp), and what the
/// functions return; subnormals included.
#[test]
fn tiny_and_subnormal_arguments_are_exact() {
    let mut rng = Rng::new(23);
    let tiny = 2f32.powi(-12);
    let mut xs: Vec<f32> = (0..1_000_000)
        .map(|_| {
            let bits = rng.next_u64() as u32;
            // exponent field below that of 2^-12, either sign
            let exponent = (bits >> 23 & 0xff) % (127 - 12);
            f32::from_bits(bits & 0x807f_ffff | exponent << 23)
        })
        .collect();
    xs.extend(neighbours(tiny.next_down(), 1000).filter(|x| *x < tiny));
    xs.extend([
        0.0,
        -0.0,
        1e-45,
        -1e-45,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
    ]);
    let mut w = Worst::new("|x| < 2^-12, subnormals");
    for &x in &xs {
        assert!(x.abs() < tiny);
        let (s, c) = sin_cos_f32(x);
        assert_eq!(s.to_bits(), x.to_bits(), "sin({x:e})");
        assert_eq!(c.to_bits(), 1f32.to_bits(), "cos({x:e})");
        w.check(x, 0);
    }
    w.report();
}

#[test]
fn zeros_and_non_finite_arguments() {
    let (s, c) = sin_cos_f32(0.0);
    assert_eq!((s.to_bits(), c.to_bits()), (0, 1f32.to_bits()));
    let (s, c) = sin_cos_f32(-0.0);
    assert_eq!(
        (s.to_bits(), c.to_bits()),
        ((-0f32).to_bits(), 1f32.to_bits())
    );
    for x in [f32::NAN, -f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let (s, c) = sin_cos_f32(x);
        assert!(s.is_nan() && c.is_nan(), "sin_cos_f32({x}) = ({s}, {c})");
    }
}

/// `sin` is odd and `cos` even, bit for bit, in the fast path and beyond.
#[test]
fn sin_is_odd_and_cos_even() {
    let mut rng = Rng::new(24);
    for i in 0..1_000_000 {
        let x = if i % 4 == 0 {
            rng.log_uniform_signed(1e-40, f64::from(f32::MAX)) as f32
        } else {
            rng.uniform(0.0, 2.0 * f64::from(FAST_PATH_BOUND_F32)) as f32
        };
        let ((s, c), (ns, nc)) = (sin_cos_f32(x), sin_cos_f32(-x));
        assert_eq!(
            ((-s).to_bits(), c.to_bits()),
            (ns.to_bits(), nc.to_bits()),
            "x = {x:e}"
        );
    }
}

/// `sin^2 + cos^2 = 1` to within what 1 ulp in each allows:
/// `2 |s| ulp(s) + 2 |c| ulp(c) <= 2^-22 (s^2 + c^2)`, and the results stay
/// in `[-1, 1]`.
#[test]
fn pythagoras_and_the_unit_interval() {
    let mut rng = Rng::new(25);
    let mut worst: f64 = 0.0;
    for i in 0..1_000_000 {
        let x = if i % 2 == 0 {
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI) as f32
        } else {
            rng.log_uniform_signed(1e-3, 1e6) as f32
        };
        let (s, c) = sin_cos_f32(x);
        assert!(
            (-1.0..=1.0).contains(&s) && (-1.0..=1.0).contains(&c),
            "x = {x:e}"
        );
        let (s, c) = (f64::from(s), f64::from(c));
        let defect = (s * s + c * c - 1.0).abs();
        assert!(
            defect <= 2f64.powi(-22),
            "x = {x:e}: s^2 + c^2 - 1 = {defect:e}"
        );
        worst = worst.max(defect);
    }
    println!("|sin^2 + cos^2 - 1| <= 2^{:.2}", worst.log2());
    assert_eq!(sin_cos_f32(PI / 2.0).0, 1.0);
}

/// Every `f32` of the fast path, `|x| <= 2^12` (the positive ones against
/// the reference, their negatives as their mirror images, bit for bit).
/// 5 minutes in release on 2 shared cores; `cargo test -p dronegen-sincos --release --test
/// accuracy_f32 -- --ignored --nocapture`.
#[test]
#[ignore = "exhaustive: 1.2 billion references, 5 minutes in release"]
fn every_f32_up_to_the_bound() {
    let mut attitude = Worst::new("every f32 in [-pi, pi]");
    let mut rest = Worst::new("every f32 in pi < |x| <= 2^12");
    // References within 2^-28 ulp of a midpoint, where rounding the f64
    // reference may not give the correctly rounded f32.
    let mut near_midpoint = 0usize;
    for bits in 0..=FAST_PATH_BOUND_F32.to_bits() {
        let x = f32::from_bits(bits);
        let w = if x <= PI { &mut attitude } else { &mut rest };
        w.check(x, MAX_ULP);
        let (s, c) = sin_cos_f32(x);
        let (ns, nc) = sin_cos_f32(-x);
        assert_eq!(
            ((-s).to_bits(), c.to_bits()),
            (ns.to_bits(), nc.to_bits()),
            "x = {x:e}"
        );
        let (rs, rc) = reference_f32(x);
        for r in [rs, rc] {
            let u = f32_ulp_at(r);
            let frac = (r.abs() / u).fract();
            near_midpoint += usize::from((frac - 0.5).abs() < 2f64.powi(-28));
        }
    }
    // the negative half, as mirrored above
    attitude.points *= 2;
    attitude.differ = (2 * attitude.differ.0, 2 * attitude.differ.1);
    rest.points *= 2;
    rest.differ = (2 * rest.differ.0, 2 * rest.differ.1);
    attitude.report();
    rest.report();
    println!("references within 2^-28 ulp of a midpoint: {near_midpoint}");
}
