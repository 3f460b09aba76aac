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
//!
//! This file holds [`Enclosure`] and [`enclose`], the walk over the program
//! that picks each node's rule. The interval type and its arithmetic are in
//! `range`, the library functions on intervals in `functions`, the sites of
//! a change of rounding in `sites`, the bounds on the partial products of a
//! reassociated product in `growth`.

mod functions;
mod growth;
mod range;
mod sites;
#[cfg(test)]
mod tests;

use crate::ir::Op;

use super::accuracy::Budget;
use super::eval::{apply, sign};
use super::ids::{Id, NodeMap};
use super::program::{Node, Program};
use functions::{binary_range, tan_range, unary_range};
use growth::Growth;
use range::Range;
use sites::{division_site, sum_site};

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
    let mut enclosures: NodeMap<Enclosure> = NodeMap::with_capacity(program.nodes().len());
    let mut growths: NodeMap<Growth> = NodeMap::with_capacity(program.nodes().len());
    for node in program.nodes() {
        // Operands are earlier nodes (`Program::check`).
        let at = |id: Id| enclosures[id];
        let growth = Growth::of(node, &at, |id| growths[id]);
        let enclosure = match *node {
            Node::Input { input, index } => Enclosure::Exact(
                inputs
                    .get(input)
                    .and_then(|values| values.get(index))
                    .copied()
                    .unwrap_or_else(|| panic!("enclose: input {input} entry {index} is not given")),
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
        .outputs()
        .iter()
        .map(|entries| entries.iter().map(|&id| enclosures[id]).collect())
        .collect()
}

fn node_enclosure(node: &Node, at: &impl Fn(Id) -> Enclosure, budget: &Budget) -> Enclosure {
    let exact = |id: Id| match at(id) {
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
    let r = |id: Id| at(id).range();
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
