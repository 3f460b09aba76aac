//! [`Growth`]: bounds on the magnitudes of the partial products below a
//! product node, which say whether a reassociated product may overflow or
//! underflow.

use super::Enclosure;
use super::functions::tan_range;
use crate::ir::Op;
use crate::opt::ids::Id;
use crate::opt::program::Node;

/// The magnitudes every partial product of a reassociated product must
/// stay within: `[2^-1020, 2^1020]`, normal numbers with room for the
/// rounding of the products.
const PARTIAL_PRODUCTS: (f64, f64) = (8.900_295_434_028_806e-308, 1.123_558_209_288_947_4e307);

/// Bounds on the partial products below a product node: any product of
/// some of its factors (the values below it through multiplications,
/// negations, divisions as products with the reciprocal, tangents as
/// `sin * (1 / cos)`) has a magnitude in `[down, up]`, or is an exact zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Growth {
    down: f64,
    up: f64,
    /// Whether the node is a product (a multiplication, division or
    /// tangent): one the reassociation may regroup.
    pub(super) product: bool,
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
    pub(super) fn of(
        node: &Node,
        at: &impl Fn(Id) -> Enclosure,
        grow: impl Fn(Id) -> Growth,
    ) -> Growth {
        let factor = |id: Id| {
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
    pub(super) fn is_bounded(&self) -> bool {
        let (small, large) = PARTIAL_PRODUCTS;
        self.down >= small && self.up <= large
    }
}
