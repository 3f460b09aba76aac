//! The sites of a change of rounding whose rules are more than interval
//! arithmetic: a sum that may be regrouped ([`sum_site`]) and a division
//! that may be computed with a reciprocal ([`division_site`]).

use super::Enclosure;
use super::range::{ABSOLUTE_SLACK, Range, next_down, next_up};
use crate::opt::accuracy::UNIT_ROUNDOFF;
use crate::opt::program::Node;

/// Above this sum of operand magnitudes (`2^1000`), a regrouped sum or its
/// products with a shared factor might overflow: the bound says nothing.
const SUM_SCALE_MAX: f64 = 1.071_508_607_186_267_3e301;

/// The smallest and largest divisor magnitudes whose reciprocal is a normal
/// number with room to spare.
const DIVISOR_RANGE: (f64, f64) = (4.450_147_717_014_403e-308, 2.247_116_418_577_895e307);

/// A sum whose terms may be summed in another order and share factors:
/// the interval sum, widened by `units` of `u` times the sum of the
/// operands' magnitudes; anything where those could overflow.
pub(super) fn sum_site(node: &Node, a: Range, b: Range, units: f64) -> Enclosure {
    let b = if matches!(node, Node::Sub(..)) {
        b.neg()
    } else {
        b
    };
    let magnitude = |r: Range| {
        if r.is_empty() {
            0.0
        } else {
            r.lo.abs().max(r.hi.abs())
        }
    };
    let scale = magnitude(a) + magnitude(b);
    if !matches!(
        scale.partial_cmp(&SUM_SCALE_MAX),
        Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
    ) {
        return Enclosure::ANYTHING;
    }
    if a.is_empty() || b.is_empty() {
        return Range::NAN_ONLY.into();
    }
    let slack = units * UNIT_ROUNDOFF * scale + ABSOLUTE_SLACK;
    let r = a.add(b);
    Range {
        lo: next_down(r.lo - slack),
        hi: next_up(r.hi + slack),
        nan: r.nan,
    }
    .into()
}

/// A division that may be computed as `a * (1 / d)`.
pub(super) fn division_site(a: Enclosure, d: Enclosure, budget: f64) -> Enclosure {
    let (ra, rd) = (a.range(), d.range());
    if let (Enclosure::Exact(x), Enclosure::Exact(y)) = (a, d) {
        // `x * (1 / y)` is `x / y` bit for bit when `1 / y` is exact.
        if y == 0.0 || y.is_infinite() || y.is_nan() || x.is_nan() {
            return Enclosure::Exact(x / y);
        }
    }
    let (small, large) = DIVISOR_RANGE;
    let magnitude_ok = |v: f64| small <= v.abs() && v.abs() <= large;
    let one_sign = (rd.lo > 0.0 || rd.hi < 0.0) && magnitude_ok(rd.lo) && magnitude_ok(rd.hi);
    if rd.nan || !one_sign {
        return Enclosure::ANYTHING;
    }
    if ra.is_empty() {
        return Range::NAN_ONLY.into();
    }
    let quotient = ra.div(rd);
    quotient.widen(budget).into()
}
