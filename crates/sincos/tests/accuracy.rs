//! `sin_cos` against std's `f64::sin` / `f64::cos` (glibc's on Linux) at
//! 11.6 million points, every one within 2 ulp, and against correctly
//! rounded values (mpmath) at 150 hard and random points. Each test prints its
//! largest error in ulp (`cargo test -p dronegen-sincos --release --
//! --nocapture`); the crate README lists them.

mod common;

use common::{Rng, nearest_multiple_of_half_pi, ulps};
use dronegen_sincos::{FAST_PATH_BOUND, cos, sin, sin_cos};
use std::f64::consts::PI;

/// The contract.
const MAX_ULP: u64 = 2;

struct Worst {
    set: &'static str,
    points: usize,
    /// Points where sin, cos differ from std at all.
    differ: (usize, usize),
    sin: (u64, f64),
    cos: (u64, f64),
}

impl Worst {
    fn new(set: &'static str) -> Self {
        Self {
            set,
            points: 0,
            differ: (0, 0),
            sin: (0, 0.0),
            cos: (0, 0.0),
        }
    }

    fn check(&mut self, x: f64) {
        let (s, c) = sin_cos(x);
        let (ds, dc) = (ulps(s, x.sin()), ulps(c, x.cos()));
        assert!(
            ds <= MAX_ULP && dc <= MAX_ULP,
            "{}: x = {x:e} ({:#018x}): sin {s:e} vs std {:e} ({ds} ulp), cos {c:e} vs std {:e} ({dc} ulp)",
            self.set,
            x.to_bits(),
            x.sin(),
            x.cos(),
        );
        self.differ.0 += usize::from(ds > 0);
        self.differ.1 += usize::from(dc > 0);
        if ds > self.sin.0 {
            self.sin = (ds, x);
        }
        if dc > self.cos.0 {
            self.cos = (dc, x);
        }
        self.points += 1;
    }

    fn report(self) {
        let pct = |n: usize| 100.0 * n as f64 / self.points as f64;
        println!(
            "{:<36} {:>9} points   sin: max {} ulp (x = {:e}), differs at {:.2}%   cos: max {} ulp (x = {:e}), differs at {:.2}%",
            self.set,
            self.points,
            self.sin.0,
            self.sin.1,
            pct(self.differ.0),
            self.cos.0,
            self.cos.1,
            pct(self.differ.1),
        );
    }
}

#[test]
fn uniform_within_four_pi() {
    let mut w = Worst::new("uniform [-4pi, 4pi]");
    let mut rng = Rng::new(1);
    for _ in 0..1_000_000 {
        w.check(rng.uniform(-4.0 * PI, 4.0 * PI));
    }
    w.report();
}

#[test]
fn log_uniform_magnitudes_both_signs() {
    let mut w = Worst::new("log-uniform 1e-300..1e6, +-");
    let mut rng = Rng::new(2);
    for _ in 0..1_000_000 {
        w.check(rng.log_uniform_signed(1e-300, 1e6));
    }
    w.report();
}

/// The doubles nearest `k pi/2` and their neighbours, `|k| <= 10^6`: the
/// reduction's worst cancellation (`x = 29 pi/2` comes within `2^-60.5` of
/// the multiple).
#[test]
fn multiples_of_half_pi_and_neighbours() {
    let mut w = Worst::new("k pi/2 and neighbours, |k| <= 1e6");
    for k in -1_000_000..=1_000_000 {
        let x = nearest_multiple_of_half_pi(k);
        w.check(x);
        w.check(x.next_up());
        w.check(x.next_down());
    }
    w.report();
}

/// Odd multiples of pi/4, where `k` switches quadrant and `|r|` is largest.
#[test]
fn quadrant_boundaries_and_neighbours() {
    let mut w = Worst::new("(k + 1/2) pi/2 and neighbours");
    for k in -83_000..83_000 {
        // nearest (2k + 1) pi/4 (halving is exact), all below FAST_PATH_BOUND
        let x = 0.5 * nearest_multiple_of_half_pi(2 * k + 1);
        let mut y = x;
        for _ in 0..3 {
            y = y.next_down();
        }
        for _ in 0..7 {
            w.check(y);
            y = y.next_up();
        }
    }
    w.report();
}

#[test]
fn huge_arguments() {
    let mut w = Worst::new("huge 1e10..f64::MAX, +-");
    let mut rng = Rng::new(3);
    for _ in 0..300_000 {
        w.check(rng.log_uniform_signed(1e10, f64::MAX));
    }
    for e in 30..1024 {
        let p = 2f64.powi(e);
        for x in [p, p.next_up(), p.next_down(), -p] {
            w.check(x);
        }
    }
    // Beside the double closest to a multiple of pi/2 of all (Kahan-McDonald;
    // Muller): at that double itself std (glibc 2.36) is 8 ulp from the true
    // cos, so `correctly_rounded_references` checks it against the truth.
    let worst = 6_381_956_970_095_103.0 * 2f64.powi(797);
    for x in [worst.next_up(), worst.next_down(), f64::MAX, -f64::MAX] {
        w.check(x);
    }
    w.report();
}

/// Hard and random points against correctly rounded values (mpmath,
/// `tools/reference_values.py`): within 1 ulp of the truth. std's distance
/// to the truth is printed beside ours.
#[test]
fn correctly_rounded_references() {
    let (mut ours, mut std_err) = ((0, 0), (0, 0));
    for &(x, s, c) in common::reference::REFERENCE {
        let (x, s, c) = (f64::from_bits(x), f64::from_bits(s), f64::from_bits(c));
        let (our_s, our_c) = sin_cos(x);
        let (ds, dc) = (ulps(our_s, s), ulps(our_c, c));
        assert!(
            ds <= 1 && dc <= 1,
            "x = {x:e}: sin {our_s:e} vs {s:e}, cos {our_c:e} vs {c:e}"
        );
        ours = (ours.0.max(ds), ours.1.max(dc));
        std_err = (
            std_err.0.max(ulps(x.sin(), s)),
            std_err.1.max(ulps(x.cos(), c)),
        );
    }
    println!(
        "{:<36} {:>9} points   max sin {} ulp, cos {} ulp from the correctly rounded (std: {}, {})",
        "correctly rounded references",
        common::reference::REFERENCE.len(),
        ours.0,
        ours.1,
        std_err.0,
        std_err.1
    );
}

/// Either side of `FAST_PATH_BOUND`, where the fast path hands over.
#[test]
fn around_the_fast_path_bound() {
    let mut w = Worst::new("around FAST_PATH_BOUND");
    for sign in [1.0, -1.0] {
        let mut x = sign * FAST_PATH_BOUND;
        for _ in 0..50_000 {
            x = x.next_down();
        }
        for _ in 0..100_000 {
            w.check(x);
            x = x.next_up();
        }
    }
    let mut rng = Rng::new(4);
    for _ in 0..100_000 {
        w.check(rng.log_uniform_signed(1e6, 1e10));
    }
    w.report();
}

#[test]
fn tiny_and_subnormal_arguments() {
    let mut w = Worst::new("subnormal, tiny, around 2^-27");
    let mut rng = Rng::new(5);
    for _ in 0..200_000 {
        let bits = rng.next_u64() & ((1 << 52) - 1) | (rng.next_u64() & (1 << 63));
        w.check(f64::from_bits(bits));
    }
    let edges = [f64::MIN_POSITIVE, 2f64.powi(-27), 2f64.powi(-26), 1e-8];
    for edge in edges {
        let mut x = edge;
        for _ in 0..1000 {
            x = x.next_down();
        }
        for _ in 0..2000 {
            w.check(x);
            w.check(-x);
            x = x.next_up();
        }
    }
    w.report();
}

#[test]
fn zeros_and_tiny_arguments_are_exact() {
    for x in [0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-200, 7.4e-9, -7.4e-9] {
        let (s, c) = sin_cos(x);
        assert_eq!(s.to_bits(), x.to_bits(), "sin({x:e})");
        assert_eq!(c.to_bits(), 1f64.to_bits(), "cos({x:e})");
    }
    assert!(sin(-0.0).is_sign_negative());
    assert!(sin(0.0).is_sign_positive());
}

#[test]
fn non_finite_arguments_give_nan() {
    for x in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "sin_cos({x}) = ({s}, {c})");
        assert!(sin(x).is_nan() && cos(x).is_nan());
    }
}

#[test]
fn results_stay_within_unit_interval() {
    let mut rng = Rng::new(6);
    for _ in 0..200_000 {
        let (s, c) = sin_cos(rng.uniform(-10.0, 10.0));
        assert!((-1.0..=1.0).contains(&s) && (-1.0..=1.0).contains(&c));
    }
}
