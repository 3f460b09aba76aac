//! The interval type of the bound, [`Range`]: numbers in `[lo, hi]` and
//! maybe NaN, with the interval arithmetic of `+ - * /`, monotone and
//! Lipschitz functions, and the widening by a number of units of roundoff;
//! and the steps to the neighbouring `f64`s that round its ends outwards.

use super::Enclosure;
use crate::opt::accuracy::UNIT_ROUNDOFF;

/// The relative widening of a library function evaluated on an interval:
/// 2 ulp, that is at most `4u`.
pub(super) const LIBRARY_WIDENING: f64 = 4.0;

/// Absolute slack for results in the subnormal range: a few `2^-1074`.
pub(super) const ABSOLUTE_SLACK: f64 = 4.0 * 5e-324;

/// Numbers in `[lo, hi]` (none if `lo > hi`), and NaN if `nan`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Range {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) nan: bool,
}

impl From<Range> for Enclosure {
    fn from(r: Range) -> Enclosure {
        Enclosure::Range {
            lo: r.lo,
            hi: r.hi,
            nan: r.nan,
        }
    }
}

impl Range {
    pub(super) const ANYTHING: Range = Range {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        nan: true,
    };

    pub(super) const NAN_ONLY: Range = Range {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
        nan: true,
    };

    pub(super) fn point(v: f64) -> Range {
        Enclosure::Exact(v).range()
    }

    pub(super) fn is_empty(&self) -> bool {
        self.lo
            .partial_cmp(&self.hi)
            .is_none_or(|order| order.is_gt())
    }

    pub(super) fn has_zero(&self) -> bool {
        self.lo <= 0.0 && 0.0 <= self.hi
    }

    pub(super) fn has_infinity(&self) -> bool {
        !self.is_empty() && (self.lo == f64::NEG_INFINITY || self.hi == f64::INFINITY)
    }

    pub(super) fn neg(self) -> Range {
        Range {
            lo: -self.hi,
            hi: -self.lo,
            nan: self.nan,
        }
    }

    pub(super) fn hull(self, other: Range) -> Range {
        if self.is_empty() {
            return Range {
                nan: self.nan || other.nan,
                ..other
            };
        }
        if other.is_empty() {
            return Range {
                nan: self.nan || other.nan,
                ..self
            };
        }
        Range {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
            nan: self.nan || other.nan,
        }
    }

    pub(super) fn abs(self) -> Range {
        if self.is_empty() {
            self
        } else if self.lo >= 0.0 {
            Range {
                lo: self.lo.abs(),
                ..self
            }
        } else if self.hi <= 0.0 {
            self.neg()
        } else {
            Range {
                lo: 0.0,
                hi: self.hi.max(-self.lo),
                nan: self.nan,
            }
        }
    }

    /// `fl` of a monotone correctly rounded operation at the corners: the
    /// least and greatest, or anything if a corner is NaN.
    pub(super) fn corners(self, other: Range, f: impl Fn(f64, f64) -> f64) -> Range {
        if self.is_empty() || other.is_empty() {
            return Range::NAN_ONLY;
        }
        let values = [
            f(self.lo, other.lo),
            f(self.lo, other.hi),
            f(self.hi, other.lo),
            f(self.hi, other.hi),
        ];
        if values.iter().any(|v| v.is_nan()) {
            return Range::ANYTHING;
        }
        Range {
            lo: values.iter().copied().fold(f64::INFINITY, f64::min),
            hi: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            nan: self.nan || other.nan,
        }
    }

    pub(super) fn add(self, other: Range) -> Range {
        let opposite_infinities = (self.hi == f64::INFINITY && other.lo == f64::NEG_INFINITY)
            || (self.lo == f64::NEG_INFINITY && other.hi == f64::INFINITY);
        if opposite_infinities && !self.is_empty() && !other.is_empty() {
            return Range::ANYTHING;
        }
        if self.is_empty() || other.is_empty() {
            return Range::NAN_ONLY;
        }
        Range {
            lo: self.lo + other.lo,
            hi: self.hi + other.hi,
            nan: self.nan || other.nan,
        }
    }

    pub(super) fn mul(self, other: Range) -> Range {
        let zero_times_infinity =
            (self.has_zero() && other.has_infinity()) || (self.has_infinity() && other.has_zero());
        if zero_times_infinity {
            return Range::ANYTHING;
        }
        self.corners(other, |a, b| a * b)
    }

    pub(super) fn div(self, other: Range) -> Range {
        if other.has_zero() || (self.has_infinity() && other.has_infinity()) {
            return Range::ANYTHING;
        }
        self.corners(other, |a, b| a / b)
    }

    /// `f` non-decreasing: `[f(lo), f(hi)]`, widened by `widening` units
    /// of `u` when `f` is a library function.
    pub(super) fn monotone(self, f: impl Fn(f64) -> f64, widening: f64) -> Range {
        if self.is_empty() {
            return Range::NAN_ONLY;
        }
        let (lo, hi) = (f(self.lo), f(self.hi));
        if lo.is_nan() || hi.is_nan() {
            return Range::ANYTHING;
        }
        let range = Range {
            lo,
            hi,
            nan: self.nan,
        };
        if widening > 0.0 {
            range.widen(widening)
        } else {
            range
        }
    }

    /// A function with Lipschitz constant 1 and values in `[-1, 1]`
    /// (`sin`, `cos`).
    pub(super) fn lipschitz(self, f: impl Fn(f64) -> f64) -> Range {
        if self.is_empty() {
            return Range::NAN_ONLY;
        }
        if !(self.lo.is_finite() && self.hi.is_finite()) {
            return Range {
                lo: -1.0,
                hi: 1.0,
                nan: true,
            };
        }
        let width = next_up(self.hi - self.lo);
        let centre = f(self.lo);
        let slack =
            2.0 * LIBRARY_WIDENING * UNIT_ROUNDOFF * (centre.abs() + width) + ABSOLUTE_SLACK;
        Range {
            lo: next_down(centre - width - slack).max(-1.0),
            hi: next_up(centre + width + slack).min(1.0),
            nan: self.nan,
        }
    }

    /// Widened by `units` of `u` relatively, plus the absolute slack,
    /// rounded outwards.
    pub(super) fn widen(self, units: f64) -> Range {
        if self.is_empty() {
            return self;
        }
        let k = units * UNIT_ROUNDOFF;
        // An infinite end stays; a value that rounded to infinity may have
        // been the largest finite number before the change of rounding.
        let lo = match self.lo {
            f64::INFINITY => f64::MAX,
            f64::NEG_INFINITY => f64::NEG_INFINITY,
            lo => next_down(lo - k * lo.abs() - ABSOLUTE_SLACK),
        };
        let hi = match self.hi {
            f64::NEG_INFINITY => -f64::MAX,
            f64::INFINITY => f64::INFINITY,
            hi => next_up(hi + k * hi.abs() + ABSOLUTE_SLACK),
        };
        Range {
            lo,
            hi,
            nan: self.nan,
        }
    }
}

/// The next `f64` towards `+inf` (`f64::next_up`, newer than the MSRV).
pub(super) fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let bits = x.to_bits();
    f64::from_bits(if x > 0.0 { bits + 1 } else { bits - 1 })
}

/// The next `f64` towards `-inf`.
pub(super) fn next_down(x: f64) -> f64 {
    -next_up(-x)
}
