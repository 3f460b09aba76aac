//! The library functions on intervals: the tangent ([`tan_range`]), the
//! other functions of one operand ([`unary_range`]) and those of two
//! ([`binary_range`]).

use super::range::{LIBRARY_WIDENING, Range};
use crate::ir::Op;

pub(super) fn tan_range(x: Range, budget: f64) -> Range {
    if x.is_empty() {
        return Range::NAN_ONLY;
    }
    if !(x.lo.is_finite() && x.hi.is_finite()) {
        return Range::ANYTHING;
    }
    let (c_lo, c_hi) = (x.lo.cos(), x.hi.cos());
    let no_pole = x.hi - x.lo < 1.0 && ((c_lo > 0.0 && c_hi > 0.0) || (c_lo < 0.0 && c_hi < 0.0));
    if !no_pole {
        return Range::ANYTHING;
    }
    let (t_lo, t_hi) = (x.lo.tan(), x.hi.tan());
    Range {
        lo: t_lo.min(t_hi),
        hi: t_lo.max(t_hi),
        nan: x.nan,
    }
    .widen(budget)
}

/// A monotone function, its domain, whether it increases, its widening.
type Monotone = (fn(f64) -> f64, (f64, f64), bool, f64);

pub(super) fn unary_range(op: Op, x: Range) -> Range {
    let all = (f64::NEG_INFINITY, f64::INFINITY);
    let (f, domain, increasing, widening): Monotone = match op {
        Op::Sqrt => (f64::sqrt, (0.0, f64::INFINITY), true, 0.0),
        Op::Exp => (f64::exp, all, true, LIBRARY_WIDENING),
        Op::Log => (f64::ln, (0.0, f64::INFINITY), true, LIBRARY_WIDENING),
        Op::Asin => (f64::asin, (-1.0, 1.0), true, LIBRARY_WIDENING),
        Op::Acos => (f64::acos, (-1.0, 1.0), false, LIBRARY_WIDENING),
        Op::Atan => (f64::atan, all, true, LIBRARY_WIDENING),
        Op::Sinh => (f64::sinh, all, true, LIBRARY_WIDENING),
        Op::Tanh => (f64::tanh, all, true, LIBRARY_WIDENING),
        Op::Floor => (f64::floor, all, true, 0.0),
        Op::Ceil => (f64::ceil, all, true, 0.0),
        Op::Cosh => return x.abs().monotone(f64::cosh, LIBRARY_WIDENING),
        Op::Fabs => return x.abs(),
        Op::Sin => return x.lipschitz(f64::sin),
        Op::Cos => return x.lipschitz(f64::cos),
        Op::Tan => return tan_range(x, LIBRARY_WIDENING),
        _ => return Range::ANYTHING,
    };
    let outside = x.lo < domain.0 || x.hi > domain.1;
    let inside = Range {
        lo: x.lo.max(domain.0),
        hi: x.hi.min(domain.1),
        nan: x.nan || outside,
    };
    if increasing {
        inside.monotone(f, widening)
    } else {
        inside.neg().monotone(|v| f(-v), widening)
    }
}

pub(super) fn binary_range(op: Op, a: Range, b: Range) -> Range {
    match op {
        Op::Pow => {
            let finite =
                a.lo.is_finite() && a.hi.is_finite() && b.lo.is_finite() && b.hi.is_finite();
            if a.nan || b.nan || a.is_empty() || b.is_empty() || !finite || a.lo <= 0.0 {
                return Range::ANYTHING;
            }
            // exp(b * ln a): bilinear in (ln a, b), so extreme at corners.
            a.corners(b, f64::powf).widen(LIBRARY_WIDENING)
        }
        Op::Atan2 => {
            let finite =
                a.lo.is_finite() && a.hi.is_finite() && b.lo.is_finite() && b.hi.is_finite();
            // A box off the origin and off the cut (x < 0, y = 0): the
            // angle is extreme at corners.
            let off_cut = b.lo > 0.0 || a.lo > 0.0 || a.hi < 0.0;
            if a.is_empty() || b.is_empty() || !finite || !off_cut {
                return Range::ANYTHING;
            }
            let mut range = a.corners(b, f64::atan2).widen(LIBRARY_WIDENING);
            range.nan = a.nan || b.nan;
            range
        }
        Op::Fmin | Op::Fmax => {
            let pick = if op == Op::Fmin { f64::min } else { f64::max };
            let mut range = if a.is_empty() || b.is_empty() {
                Range::NAN_ONLY
            } else {
                Range {
                    lo: pick(a.lo, b.lo),
                    hi: pick(a.hi, b.hi),
                    nan: false,
                }
            };
            // With one operand NaN, the result is the other.
            if a.nan {
                range = range.hull(Range { nan: false, ..b });
            }
            if b.nan {
                range = range.hull(Range { nan: false, ..a });
            }
            range.nan = a.nan && b.nan;
            range
        }
        Op::Copysign => {
            let magnitude = a.abs();
            if !b.nan && b.lo > 0.0 {
                magnitude
            } else if !b.nan && b.hi < 0.0 {
                magnitude.neg()
            } else {
                magnitude.hull(magnitude.neg())
            }
        }
        Op::Hypot => {
            if a.nan || b.nan || a.is_empty() || b.is_empty() {
                return Range::ANYTHING;
            }
            let (a, b) = (a.abs(), b.abs());
            Range {
                lo: a.lo.hypot(b.lo),
                hi: a.hi.hypot(b.hi),
                nan: false,
            }
            .widen(LIBRARY_WIDENING)
        }
        _ => Range::ANYTHING,
    }
}
