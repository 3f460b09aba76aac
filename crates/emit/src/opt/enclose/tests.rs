//! Tests of the bound: exactness without sites, each kind of site, the
//! interval rules and the float steps.

use super::functions::{binary_range, unary_range};
use super::range::{Range, next_down, next_up};
use super::{Enclosure, enclose};
use crate::ir::Op;
use crate::opt::accuracy::{
    Budget, DIVISION_BUDGET, PRODUCT_BUDGET, TANGENT_BUDGET, UNIT_ROUNDOFF,
};
use crate::opt::eval::{binary, unary};
use crate::opt::sexpr::Notation;

/// The enclosure of the expression `text` of `x` and `y` at `(x, y)`.
fn one(text: &str, x: f64, y: f64, budget: &Budget) -> Enclosure {
    let p = Notation::new("(x y)").program(text);
    enclose(&p, &[&[x, y]], budget)[0][0]
}

/// Divisions and tangents, products and sums in the reference's order.
const SITES: Budget = Budget {
    division: DIVISION_BUDGET,
    tangent: TANGENT_BUDGET,
    product: 0.0,
    sum: 0.0,
};

const FULL: Budget = Budget {
    product: PRODUCT_BUDGET,
    ..SITES
};

#[test]
fn without_sites_everything_is_exact() {
    let e = one("(sin (/ x y))", 0.3, 0.7, &Budget::EXACT);
    assert_eq!(e, Enclosure::Exact((0.3_f64 / 0.7).sin()));
    assert!(e.contains((0.3_f64 / 0.7).sin()));
    assert!(!e.contains(next_up((0.3_f64 / 0.7).sin())));
    assert!(Enclosure::Exact(-0.0).contains(-0.0));
    assert!(!Enclosure::Exact(-0.0).contains(0.0));
    assert!(Enclosure::Exact(f64::NAN).contains(-f64::NAN));
}

#[test]
fn a_division_site_admits_the_reciprocal_product_and_little_more() {
    let (x, y) = (0.3, 0.7);
    let e = one("(/ x y)", x, y, &SITES);
    assert!(e.contains(x / y));
    assert!(e.contains(x * (1.0 / y)));
    let Enclosure::Range { lo, hi, nan } = e else {
        panic!("{e:?}")
    };
    assert!(!nan);
    assert!(hi - lo < 10.0 * UNIT_ROUNDOFF * (x / y), "{lo} {hi}");
    // Downstream, through a subtraction with cancellation: still sound.
    let e = one("(- (* (/ x y) y) x)", x, y, &SITES);
    assert!(e.contains(x / y * y - x));
    assert!(e.contains(x * (1.0 / y) * y - x));
    // Subnormal divisors: anything.
    let e = one("(/ x y)", 1e-310, 1e-310, &SITES);
    assert_eq!(e, Enclosure::ANYTHING);
    // Exact zero: exact.
    let e = one("(/ x y)", 1.0, -0.0, &SITES);
    assert_eq!(e, Enclosure::Exact(f64::NEG_INFINITY));
}

/// Found by the property tests: widening an infinite end gave NaN.
#[test]
fn infinite_ends_stay_infinite() {
    let e = one("(/ x y)", f64::INFINITY, 2.0, &SITES);
    assert!(e.contains(f64::INFINITY) && !e.contains(f64::NAN), "{e:?}");
    let e = one("(hypot (/ x x) y)", 2.5, f64::INFINITY, &SITES);
    assert!(e.contains(f64::INFINITY), "{e:?}");
    let e = one("(/ x y)", f64::MAX, 0.5, &SITES);
    assert!(e.contains(f64::INFINITY) && e.contains(f64::MAX), "{e:?}");
}

#[test]
fn a_tangent_site_admits_the_sine_cosine_quotient() {
    for x in [
        0.3,
        -1.2,
        1.57,
        3.0,
        1e-300,
        100.0,
        1e-9 - std::f64::consts::FRAC_PI_2,
    ] {
        let e = one("(tan x)", x, 0.0, &FULL);
        assert!(e.contains(x.tan()), "{x}");
        assert!(e.contains(x.sin() / x.cos()), "{x}");
        assert!(e.contains(x.sin() * (1.0 / x.cos())), "{x}");
    }
}

#[test]
fn a_product_site_admits_any_order_of_its_factors() {
    // (x * p) * q, reassociated as x * (p * q) and (x * q) * p.
    let chain = Notation::new("(x) (param p q)").program("(* (* x p) q)");
    let three = |x: f64, p: f64, q: f64| enclose(&chain, &[&[x], &[p, q]], &FULL)[0][0];
    let mut worst = 0.0_f64;
    for (x, p, q) in [(0.3, 1.1, 7.0), (-2.5, 1e-3, 3.3), (1e200, 1e-250, 1e100)] {
        let e = three(x, p, q);
        for value in [(x * p) * q, x * (p * q), (x * q) * p] {
            assert!(e.contains(value), "{value:e} outside {e:?}");
        }
        let Enclosure::Range { lo, hi, nan: false } = e else {
            panic!("{e:?}")
        };
        worst = worst.max((hi - lo) / ((x * p) * q).abs());
    }
    // Narrow: 3u each way per multiplication, and a step outwards at
    // each end of each.
    assert!(worst < 24.0 * UNIT_ROUNDOFF, "{worst:e}");
    // A partial product could overflow (x * q = inf) or underflow:
    // anything.
    assert_eq!(three(1e300, 1e-300, 1e300), Enclosure::ANYTHING);
    assert_eq!(three(1e-300, 1e300, 1e-300), Enclosure::ANYTHING);
    assert_eq!(three(1e-310, 1.0, 1.0), Enclosure::ANYTHING);
    // An exact zero factor: an exact zero, whatever the order.
    assert_eq!(three(-0.0, 2.0, 3.0), Enclosure::Exact(-0.0));
    // Without the budget, the product is exact.
    assert!(one("(* x y)", 0.3, 0.7, &SITES).is_exact());
}

#[test]
fn ranges_propagate_through_every_rule() {
    let wide = Range {
        lo: 0.5,
        hi: 2.0,
        nan: false,
    };
    for op in [
        Op::Sqrt,
        Op::Exp,
        Op::Log,
        Op::Atan,
        Op::Sinh,
        Op::Tanh,
        Op::Cosh,
        Op::Floor,
        Op::Ceil,
        Op::Fabs,
        Op::Tan,
    ] {
        let r = unary_range(op, wide);
        for x in [0.5, 0.75, 1.0, 1.5, 2.0] {
            let v = unary(op, x);
            assert!(r.lo <= v && v <= r.hi, "{op} {x}: {v} not in {r:?}");
        }
    }
    let unit = Range {
        lo: -0.5,
        hi: 0.25,
        nan: false,
    };
    for op in [Op::Asin, Op::Acos] {
        let r = unary_range(op, unit);
        for x in [-0.5, 0.0, 0.25] {
            let v = unary(op, x);
            assert!(r.lo <= v && v <= r.hi, "{op} {x}: {v} not in {r:?}");
        }
    }
    for op in [
        Op::Pow,
        Op::Atan2,
        Op::Fmin,
        Op::Fmax,
        Op::Copysign,
        Op::Hypot,
    ] {
        let r = binary_range(op, wide, unit.neg());
        for (a, b) in [(0.5, -0.25), (2.0, 0.5), (1.0, 0.0), (1.5, 0.1)] {
            let v = binary(op, a, b);
            assert!(r.lo <= v && v <= r.hi, "{op} {a} {b}: {v} not in {r:?}");
        }
    }
    let r = unit.lipschitz(f64::sin);
    assert!(r.lo <= (-0.5f64).sin() && 0.25f64.sin() <= r.hi);
    assert_eq!(wide.div(unit), Range::ANYTHING);
    assert_eq!(
        Range::point(f64::INFINITY).mul(Range::point(0.0)),
        Range::ANYTHING
    );
}

#[test]
fn copysign_of_a_nan_may_have_either_sign() {
    let p = one("(copysign x (- y y))", 2.0, f64::INFINITY, &Budget::EXACT);
    assert!(p.contains(2.0) && p.contains(-2.0));
}

#[test]
fn next_float_steps() {
    assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
    assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
    assert_eq!(next_up(-0.0), f64::from_bits(1));
    assert_eq!(next_down(0.0), -f64::from_bits(1));
    assert_eq!(next_up(f64::MAX), f64::INFINITY);
    assert_eq!(next_down(f64::NEG_INFINITY), f64::NEG_INFINITY);
}
