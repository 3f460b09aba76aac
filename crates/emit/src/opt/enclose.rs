//! The accuracy budget of the optimizer ([`super::accuracy`]) as a
//! computable bound: for a program and inputs, an [`Enclosure`] of every
//! output that contains whatever any admissible optimization of the program
//! computes there. Test machinery: compiled for the crate's tests and with
//! the `verify` feature, not in a build step that only emits.
//!
//! Admissible: exact rewrites anywhere (clean-up, hoisting: same bits, a NaN
//! possibly another NaN), and at the four kinds of sites of
//! [`super::accuracy`] a local change of rounding within the site's
//! [`Budget`].
//!
//! Downstream of a site, the deviation propagates by interval arithmetic on
//! the reference program: for `+ - * /` and `sqrt` (correctly rounded, so
//! monotone) the interval of the results at the interval's corners computed
//! in `f64` is itself sound; monotone library functions (`exp`, `log`,
//! `atan`, ...) are widened by 2 ulp (one for the reference's evaluation at
//! a corner, one for the optimized evaluation inside); `sin` and `cos` use
//! their Lipschitz constant 1; discontinuous functions (`floor`, `sign`,
//! ...) just map intervals. Where an interval rule would be unsound or
//! useless (a divisor interval holding zero, `pow` of a possibly
//! non-positive base, `atan2` across its cut, `0 * inf` possible) the
//! enclosure is "anything". A node none of whose inputs is perturbed and
//! which is no site is [`Enclosure::Exact`]: the optimized program must
//! compute its bits exactly.
//!
//! So the rule for NaN and infinity: where the reference is NaN (or the
//! enclosure otherwise admits NaN, `nan`), the optimized value may be NaN;
//! where it is not, the optimized value must not be NaN; an infinite
//! reference value is an interval endpoint like any other. The one way two
//! exact programs can differ is the sign of a NaN, which Rust leaves
//! unspecified: `copysign(a, NaN)` is `±|a|` (an enclosure says so).

use crate::ir::Op;

use super::accuracy::{Budget, UNIT_ROUNDOFF};
use super::eval::{apply, sign};
use super::program::{Node, Program};

/// Above this sum of operand magnitudes (`2^1000`), a regrouped sum or its
/// products with a shared factor might overflow: the bound says nothing.
const SUM_SCALE_MAX: f64 = 1.071_508_607_186_267_3e301;

/// The magnitudes every partial product of a reassociated product must
/// stay within: `[2^-1020, 2^1020]`, normal numbers with room for the
/// rounding of the products.
const PARTIAL_PRODUCTS: (f64, f64) = (8.900_295_434_028_806e-308, 1.123_558_209_288_947_4e307);

/// The relative widening of a library function evaluated on an interval:
/// 2 ulp, that is at most `4u`.
const LIBRARY_WIDENING: f64 = 4.0;

/// Absolute slack for results in the subnormal range: a few `2^-1074`.
const ABSOLUTE_SLACK: f64 = 4.0 * 5e-324;

/// The smallest and largest divisor magnitudes whose reciprocal is a normal
/// number with room to spare.
const DIVISOR_RANGE: (f64, f64) = (4.450_147_717_014_403e-308, 2.247_116_418_577_895e307);

/// The values an optimized program may compute for one reference value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Enclosure {
    /// Exactly these bits (for a NaN: some NaN).
    Exact(f64),
    /// A number in `[lo, hi]` (none when `lo > hi`; zeros of both signs when
    /// it holds zero), or a NaN when `nan`.
    Range {
        /// The least number.
        lo: f64,
        /// The greatest number.
        hi: f64,
        /// Whether a NaN is admissible.
        nan: bool,
    },
}

impl Enclosure {
    /// Anything, NaN included.
    pub const ANYTHING: Enclosure = Enclosure::Range {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        nan: true,
    };

    /// Whether `value` is admissible.
    #[must_use]
    pub fn contains(&self, value: f64) -> bool {
        match *self {
            Enclosure::Exact(exact) => {
                exact.to_bits() == value.to_bits() || (exact.is_nan() && value.is_nan())
            }
            Enclosure::Range { lo, hi, nan } => {
                if value.is_nan() {
                    nan
                } else {
                    lo <= value && value <= hi
                }
            }
        }
    }

    /// Whether this is an [`Enclosure::Exact`].
    #[must_use]
    pub fn is_exact(&self) -> bool {
        matches!(self, Enclosure::Exact(_))
    }

    fn range(self) -> Range {
        match self {
            Enclosure::Exact(v) if v.is_nan() => Range::NAN_ONLY,
            Enclosure::Exact(v) => Range {
                lo: v,
                hi: v,
                nan: false,
            },
            Enclosure::Range { lo, hi, nan } => Range { lo, hi, nan },
        }
    }
}

/// The enclosures of every output of `program` at `inputs`, for
/// optimizations within `budget`.
#[must_use]
pub fn enclose(program: &Program, inputs: &[&[f64]], budget: &Budget) -> Vec<Vec<Enclosure>> {
    let mut enclosures: Vec<Enclosure> = Vec::with_capacity(program.nodes.len());
    let mut growths: Vec<Growth> = Vec::with_capacity(program.nodes.len());
    for node in &program.nodes {
        let at = |id: usize| {
            enclosures
                .get(id)
                .copied()
                .unwrap_or(Enclosure::Exact(f64::NAN))
        };
        let growth = Growth::of(node, &at, |id| growths[id]);
        let enclosure = match *node {
            Node::Input { input, index } => Enclosure::Exact(
                inputs
                    .get(input)
                    .and_then(|values| values.get(index))
                    .copied()
                    .unwrap_or(f64::NAN),
            ),
            _ if budget.product > 0.0 && growth.product && !growth.is_bounded() => {
                Enclosure::ANYTHING
            }
            _ => node_enclosure(node, &at, budget),
        };
        enclosures.push(enclosure);
        growths.push(growth);
    }
    program
        .outputs
        .iter()
        .map(|entries| {
            entries
                .iter()
                .map(|&id| {
                    enclosures
                        .get(id)
                        .copied()
                        .unwrap_or(Enclosure::Exact(f64::NAN))
                })
                .collect()
        })
        .collect()
}

fn node_enclosure(node: &Node, at: &impl Fn(usize) -> Enclosure, budget: &Budget) -> Enclosure {
    let exact = |id: usize| match at(id) {
        Enclosure::Exact(v) => Some(v),
        Enclosure::Range { .. } => None,
    };
    let all_exact = node.operands().into_iter().all(|id| exact(id).is_some());
    let value = || apply(node, |id| exact(id).unwrap_or(f64::NAN));
    let product = budget.product > 0.0;
    match *node {
        Node::Add(a, b) | Node::Sub(a, b) if budget.sum > 0.0 => {
            return sum_site(node, at(a).range(), at(b).range(), budget.sum);
        }
        Node::Mul(a, b) if product => {
            if let (Some(x), Some(y)) = (exact(a), exact(b)) {
                // A product with an exact zero is that zero in any order.
                if x == 0.0 || y == 0.0 {
                    return Enclosure::Exact(x * y);
                }
            }
            return at(a)
                .range()
                .mul(at(b).range())
                .widen(budget.product)
                .into();
        }
        Node::Div(a, d) if product => {
            return division_site(at(a), at(d), budget.division + budget.product);
        }
        Node::Call1(Op::Tan, a) if product && budget.tangent > 0.0 => {
            return tan_range(at(a).range(), budget.tangent + budget.product).into();
        }
        Node::Div(a, d) if budget.division > 0.0 => {
            return division_site(at(a), at(d), budget.division);
        }
        Node::Call1(Op::Tan, a) if budget.tangent > 0.0 => {
            return tan_range(at(a).range(), budget.tangent).into();
        }
        Node::Call2(Op::Copysign, a, b) => {
            if let (Some(a), Some(b)) = (exact(a), exact(b)) {
                if !b.is_nan() {
                    return Enclosure::Exact(a.copysign(b));
                }
            }
        }
        _ => {
            if all_exact {
                return Enclosure::Exact(value());
            }
        }
    }
    let r = |id: usize| at(id).range();
    match *node {
        Node::Input { .. } => Enclosure::Exact(f64::NAN),
        Node::Const(bits) => Enclosure::Exact(f64::from_bits(bits)),
        Node::Add(a, b) => r(a).add(r(b)).into(),
        Node::Sub(a, b) => r(a).add(r(b).neg()).into(),
        Node::Mul(a, b) => r(a).mul(r(b)).into(),
        Node::Div(a, b) => r(a).div(r(b)).into(),
        Node::Neg(a) => r(a).neg().into(),
        Node::Recip(a) => Range::point(1.0).div(r(a)).into(),
        Node::Sin(a) => r(a).lipschitz(f64::sin).into(),
        Node::Cos(a) => r(a).lipschitz(f64::cos).into(),
        Node::Sign(a) => r(a).monotone(sign, 0.0).into(),
        Node::Call1(op, a) => unary_range(op, r(a)).into(),
        Node::Call2(op, a, b) => binary_range(op, r(a), r(b)).into(),
    }
}

/// Bounds on the partial products below a product node: any product of
/// some of its factors (the values below it through multiplications,
/// negations, divisions as products with the reciprocal, tangents as
/// `sin * (1 / cos)`) has a magnitude in `[down, up]`, or is an exact zero.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Growth {
    down: f64,
    up: f64,
    /// Whether the node is a product (a multiplication, division or
    /// tangent): one the reassociation may regroup.
    product: bool,
}

impl Growth {
    /// No bound.
    const UNBOUNDED: Growth = Growth {
        down: 0.0,
        up: f64::INFINITY,
        product: false,
    };

    /// A value used as one factor: `min(1, |v|)` and `max(1, |v|)` over its
    /// enclosure; an exact zero is 1 (it makes any product an exact zero, or
    /// NaN with an infinity, which `up` then excludes).
    fn of_factor(e: Enclosure) -> Growth {
        let r = e.range();
        if r.is_empty() || (r.lo == 0.0 && r.hi == 0.0) {
            return Growth {
                down: 1.0,
                up: 1.0,
                product: false,
            };
        }
        let large = r.lo.abs().max(r.hi.abs());
        let small = if r.has_zero() {
            0.0
        } else {
            r.lo.abs().min(r.hi.abs())
        };
        Growth {
            down: small.min(1.0),
            up: large.max(1.0),
            product: false,
        }
    }

    fn times(self, other: Growth) -> Growth {
        Growth {
            down: self.down * other.down,
            up: self.up * other.up,
            product: true,
        }
    }

    /// The bounds of `node`: of its factors for a product, of itself as
    /// one factor otherwise.
    fn of(node: &Node, at: &impl Fn(usize) -> Enclosure, grow: impl Fn(usize) -> Growth) -> Growth {
        let factor = |id: usize| {
            let g = grow(id);
            if g.product {
                g
            } else {
                Growth::of_factor(at(id))
            }
        };
        match *node {
            Node::Mul(a, b) => factor(a).times(factor(b)),
            // The reassociation looks through negations.
            Node::Neg(a) => grow(a),
            Node::Div(a, d) => {
                // a * (1 / d), with 1 / d bounded by the magnitudes of d.
                let r = at(d).range();
                let reciprocal = if r.is_empty() || r.has_zero() {
                    Growth::UNBOUNDED
                } else {
                    let large = r.lo.abs().max(r.hi.abs());
                    let small = r.lo.abs().min(r.hi.abs());
                    Growth {
                        down: (1.0 / large).min(1.0),
                        up: (1.0 / small).max(1.0),
                        product: false,
                    }
                };
                factor(a).times(reciprocal)
            }
            Node::Call1(Op::Tan, a) => {
                // sin(a) * (1 / cos(a)): |sin| >= |tan| / (1 + |tan|) and
                // 1 / |cos| <= 1 + |tan|, over the tangents of the argument.
                let t = tan_range(at(a).range(), 0.0);
                if t.is_empty() || t.nan || !(t.lo.is_finite() && t.hi.is_finite()) {
                    return Growth {
                        product: true,
                        ..Growth::UNBOUNDED
                    };
                }
                let large = t.lo.abs().max(t.hi.abs());
                let small = if t.has_zero() {
                    0.0
                } else {
                    t.lo.abs().min(t.hi.abs())
                };
                let exact_zero = t.lo == 0.0 && t.hi == 0.0;
                Growth {
                    down: if exact_zero {
                        1.0
                    } else {
                        (small / (1.0 + large)).min(1.0)
                    },
                    up: 1.0 + large,
                    product: true,
                }
            }
            _ => Growth::UNBOUNDED,
        }
    }

    /// Whether every partial product is a normal number (or an exact zero).
    fn is_bounded(&self) -> bool {
        let (small, large) = PARTIAL_PRODUCTS;
        self.down >= small && self.up <= large
    }
}

/// A sum whose terms may be summed in another order and share factors:
/// the interval sum, widened by `units` of `u` times the sum of the
/// operands' magnitudes; anything where those could overflow.
fn sum_site(node: &Node, a: Range, b: Range, units: f64) -> Enclosure {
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
fn division_site(a: Enclosure, d: Enclosure, budget: f64) -> Enclosure {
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

fn tan_range(x: Range, budget: f64) -> Range {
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

fn unary_range(op: Op, x: Range) -> Range {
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

fn binary_range(op: Op, a: Range, b: Range) -> Range {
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

/// Numbers in `[lo, hi]` (none if `lo > hi`), and NaN if `nan`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Range {
    lo: f64,
    hi: f64,
    nan: bool,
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
    const ANYTHING: Range = Range {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        nan: true,
    };

    const NAN_ONLY: Range = Range {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
        nan: true,
    };

    fn point(v: f64) -> Range {
        Enclosure::Exact(v).range()
    }

    fn is_empty(&self) -> bool {
        self.lo
            .partial_cmp(&self.hi)
            .is_none_or(|order| order.is_gt())
    }

    fn has_zero(&self) -> bool {
        self.lo <= 0.0 && 0.0 <= self.hi
    }

    fn has_infinity(&self) -> bool {
        !self.is_empty() && (self.lo == f64::NEG_INFINITY || self.hi == f64::INFINITY)
    }

    fn neg(self) -> Range {
        Range {
            lo: -self.hi,
            hi: -self.lo,
            nan: self.nan,
        }
    }

    fn hull(self, other: Range) -> Range {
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

    fn abs(self) -> Range {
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
    fn corners(self, other: Range, f: impl Fn(f64, f64) -> f64) -> Range {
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

    fn add(self, other: Range) -> Range {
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

    fn mul(self, other: Range) -> Range {
        let zero_times_infinity =
            (self.has_zero() && other.has_infinity()) || (self.has_infinity() && other.has_zero());
        if zero_times_infinity {
            return Range::ANYTHING;
        }
        self.corners(other, |a, b| a * b)
    }

    fn div(self, other: Range) -> Range {
        if other.has_zero() || (self.has_infinity() && other.has_infinity()) {
            return Range::ANYTHING;
        }
        self.corners(other, |a, b| a / b)
    }

    /// `f` non-decreasing: `[f(lo), f(hi)]`, widened by `widening` units
    /// of `u` when `f` is a library function.
    fn monotone(self, f: impl Fn(f64) -> f64, widening: f64) -> Range {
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
    fn lipschitz(self, f: impl Fn(f64) -> f64) -> Range {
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
    fn widen(self, units: f64) -> Range {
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
fn next_up(x: f64) -> f64 {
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
fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::accuracy::{DIVISION_BUDGET, PRODUCT_BUDGET, TANGENT_BUDGET};
    use crate::opt::eval::{binary, unary};
    use crate::opt::program::InputKind;

    const X: Node = Node::Input { input: 0, index: 0 };
    const Y: Node = Node::Input { input: 0, index: 1 };

    fn one(nodes: Vec<Node>, x: f64, y: f64, budget: &Budget) -> Enclosure {
        let out = nodes.len() - 1;
        let p = Program {
            nodes,
            outputs: vec![vec![out]],
            inputs: vec![InputKind::PerCall(2)],
        };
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
        let e = one(
            vec![X, Y, Node::Div(0, 1), Node::Sin(2)],
            0.3,
            0.7,
            &Budget::EXACT,
        );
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
        let e = one(vec![X, Y, Node::Div(0, 1)], x, y, &SITES);
        assert!(e.contains(x / y));
        assert!(e.contains(x * (1.0 / y)));
        let Enclosure::Range { lo, hi, nan } = e else {
            panic!("{e:?}")
        };
        assert!(!nan);
        assert!(hi - lo < 10.0 * UNIT_ROUNDOFF * (x / y), "{lo} {hi}");
        // Downstream, through a subtraction with cancellation: still sound.
        let e = one(
            vec![X, Y, Node::Div(0, 1), Node::Mul(2, 1), Node::Sub(3, 0)],
            x,
            y,
            &SITES,
        );
        assert!(e.contains(x / y * y - x));
        assert!(e.contains(x * (1.0 / y) * y - x));
        // Subnormal divisors: anything.
        let e = one(vec![X, Y, Node::Div(0, 1)], 1e-310, 1e-310, &SITES);
        assert_eq!(e, Enclosure::ANYTHING);
        // Exact zero: exact.
        let e = one(vec![X, Y, Node::Div(0, 1)], 1.0, -0.0, &SITES);
        assert_eq!(e, Enclosure::Exact(f64::NEG_INFINITY));
    }

    /// Found by the property tests: widening an infinite end gave NaN.
    #[test]
    fn infinite_ends_stay_infinite() {
        let e = one(vec![X, Y, Node::Div(0, 1)], f64::INFINITY, 2.0, &SITES);
        assert!(e.contains(f64::INFINITY) && !e.contains(f64::NAN), "{e:?}");
        let e = one(
            vec![X, Y, Node::Div(0, 0), Node::Call2(Op::Hypot, 2, 1)],
            2.5,
            f64::INFINITY,
            &SITES,
        );
        assert!(e.contains(f64::INFINITY), "{e:?}");
        let e = one(vec![X, Y, Node::Div(0, 1)], f64::MAX, 0.5, &SITES);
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
            let e = one(vec![X, Node::Call1(Op::Tan, 0)], x, 0.0, &FULL);
            assert!(e.contains(x.tan()), "{x}");
            assert!(e.contains(x.sin() / x.cos()), "{x}");
            assert!(e.contains(x.sin() * (1.0 / x.cos())), "{x}");
        }
    }

    #[test]
    fn a_product_site_admits_any_order_of_its_factors() {
        const P: Node = Node::Input { input: 1, index: 0 };
        const Q: Node = Node::Input { input: 1, index: 1 };
        let three = |nodes: Vec<Node>, x: f64, p: f64, q: f64| {
            let out = nodes.len() - 1;
            let program = Program {
                nodes,
                outputs: vec![vec![out]],
                inputs: vec![InputKind::PerCall(1), InputKind::Parameter(2)],
            };
            enclose(&program, &[&[x], &[p, q]], &FULL)[0][0]
        };
        // (x * p) * q, reassociated as x * (p * q) and (x * q) * p.
        let chain = vec![X, P, Q, Node::Mul(0, 1), Node::Mul(3, 2)];
        let mut worst = 0.0_f64;
        for (x, p, q) in [(0.3, 1.1, 7.0), (-2.5, 1e-3, 3.3), (1e200, 1e-250, 1e100)] {
            let e = three(chain.clone(), x, p, q);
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
        assert_eq!(
            three(chain.clone(), 1e300, 1e-300, 1e300),
            Enclosure::ANYTHING
        );
        assert_eq!(
            three(chain.clone(), 1e-300, 1e300, 1e-300),
            Enclosure::ANYTHING
        );
        assert_eq!(three(chain.clone(), 1e-310, 1.0, 1.0), Enclosure::ANYTHING);
        // An exact zero factor: an exact zero, whatever the order.
        assert_eq!(three(chain, -0.0, 2.0, 3.0), Enclosure::Exact(-0.0));
        // Without the budget, the product is exact.
        let p = Program {
            nodes: vec![X, Y, Node::Mul(0, 1)],
            outputs: vec![vec![2]],
            inputs: vec![InputKind::PerCall(2)],
        };
        assert!(enclose(&p, &[&[0.3, 0.7]], &SITES)[0][0].is_exact());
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
        let p = one(
            vec![X, Y, Node::Sub(1, 1), Node::Call2(Op::Copysign, 0, 2)],
            2.0,
            f64::INFINITY,
            &Budget::EXACT,
        );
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
}
