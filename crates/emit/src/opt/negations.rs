//! Negations into factors fixed per model: `-(a * b)` becomes `(-a) * b`
//! when `a` is a constant (folded: `a * -k`) or depends only on parameters
//! (hoisting then prepares `-a`), so that no negation is left per call for
//! it. Exact: rounding to nearest is symmetric, so `-(a * b)` and
//! `(-a) * b` are the same bits, signed zeros included.
//!
//! Only when the product has no other use: otherwise the product stays and
//! the rewrite would trade a negation for a second multiplication.

use super::builder::rebuild;
use super::cleanup::simplify;
use super::ids::Id;
use super::program::{Node, Program};

/// `program` with negated products of a per-model factor rewritten.
#[must_use]
pub fn negations_into_factors(program: &Program) -> Program {
    let fixed = program.parameter_only();
    let is_fixed = |id: Id| fixed[id];
    let uses = program.use_counts();
    let mut read_by_output = program.map(|_| false);
    for &id in program.outputs().iter().flatten() {
        read_by_output[id] = true;
    }
    // Which factor of a negated product to negate, per negation.
    let factor = |old: Id| -> Option<(Id, Id)> {
        let Node::Neg(product) = program.nodes()[old] else {
            return None;
        };
        let Node::Mul(a, c) = program.nodes()[product] else {
            return None;
        };
        let single_use = uses[product] == 1 && !read_by_output[product];
        if !single_use || is_fixed(product) {
            return None;
        }
        if is_fixed(a) {
            Some((a, c))
        } else if is_fixed(c) {
            Some((c, a))
        } else {
            None
        }
    };
    rebuild(
        "negations_into_factors",
        program,
        |b, old, node, new_of| match factor(old) {
            Some((negated, other)) => {
                // Both are operands of the product below `old`: built already.
                let minus = simplify(b, Node::Neg(new_of[negated]));
                simplify(b, Node::Mul(minus, new_of[other]))
            }
            None => simplify(b, node),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::builder::prune;
    use crate::opt::eval::eval;
    use crate::opt::sexpr::Notation;

    /// The per-call input `x`, the parameter `p`.
    fn notation() -> Notation {
        Notation::new("(x) (param p)")
    }

    /// Moving the negations of `text` gives the nodes of `want`, in its
    /// order (an unread `x` or `p` dropped).
    #[track_caller]
    fn assert_moves(text: &str, want: &str) {
        let n = notation();
        let moved = negations_into_factors(&n.program(text));
        let want = prune(n.program(want));
        assert_eq!(n.print(&moved), n.print(&want), "{text}");
        assert_eq!(moved.nodes(), want.nodes(), "{text}");
    }

    #[test]
    fn a_negated_product_negates_its_parameter_factor() {
        assert_moves("(neg (* x p))", "(* x (neg p))");
        let p = notation().program("(neg (* x p))");
        let q = negations_into_factors(&p);
        for (x, m) in [(0.0, 1.0), (-0.0, 3.0), (2.5, -0.0), (1e308, 10.0)] {
            let inputs: [&[f64]; 2] = [&[x], &[m]];
            assert_eq!(
                eval(&q, &inputs)[0][0].to_bits(),
                eval(&p, &inputs)[0][0].to_bits()
            );
        }
        // A constant factor folds.
        assert_moves("(neg (* x 3))", "(* x -3)");
    }

    #[test]
    fn a_shared_or_per_call_product_keeps_its_negation() {
        assert_moves("(out (neg (* x p)) (* x p))", "(out (neg (* x p)) (* x p))");
        assert_moves("(neg (* x x))", "(neg (* x x))");
    }
}
