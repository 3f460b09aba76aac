//! Divisions: `a / d` becomes `a * (1 / d)` when the reciprocal `1 / d` is
//! computed once for several uses (`d` divides more than once, or `1 / d`
//! is needed anyway) or once per model (`d` depends only on parameters and
//! constants: hoisting moves `1 / d` into the prepare step; a constant `d`
//! folds to a constant reciprocal, unless that reciprocal is not a normal
//! number, when the division stays).
//!
//! This changes rounding: `fl(a * fl(1 / d))` instead of `fl(a / d)`,
//! within the division budget of [`super::accuracy`] as long as `1 / d` is
//! a normal number; downstream of a division by a subnormal or huge divisor
//! the budget says nothing.

use super::builder::rebuild;
use super::cleanup::simplify;
use super::program::{Node, Program};

/// Rewrites the divisions of `program` whose divisor is shared or fixed per
/// model as products with one reciprocal per divisor.
#[must_use]
pub fn reciprocals(program: &Program) -> Program {
    let live = program.live();
    let fixed = program.parameter_only();
    // Per divisor: live divisions by it, and whether its reciprocal exists.
    let mut divisions = program.map(|_| 0usize);
    let mut has_reciprocal = program.map(|_| false);
    for (_, node) in program
        .nodes()
        .iter_enumerated()
        .filter(|&(id, _)| live[id])
    {
        match *node {
            Node::Div(_, d) => {
                divisions[d] += 1;
            }
            Node::Recip(d) => {
                has_reciprocal[d] = true;
            }
            _ => {}
        }
    }
    rebuild("reciprocals", program, |b, old, node, _| {
        let Node::Div(a, d) = node else {
            return simplify(b, node);
        };
        let Node::Div(_, old_d) = program.nodes()[old] else {
            return simplify(b, node);
        };
        let uses = divisions[old_d] + usize::from(has_reciprocal[old_d]);
        // A constant divisor is known: keep the division where its
        // reciprocal is not a normal number (the product could be far off).
        let reciprocal_ok = match program.nodes()[old_d] {
            Node::Const(bits) => (1.0 / f64::from_bits(bits)).is_normal(),
            _ => true,
        };
        if reciprocal_ok && (uses >= 2 || fixed[old_d]) {
            let reciprocal = simplify(b, Node::Recip(d));
            simplify(b, Node::Mul(a, reciprocal))
        } else {
            simplify(b, node)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::builder::prune;
    use crate::opt::sexpr::Notation;

    /// The per-call inputs `x`, `y`, the parameter `p`.
    fn notation() -> Notation {
        Notation::new("(x y) (param p)")
    }

    /// The reciprocals of `text` give the nodes of `want`, in its order
    /// (dead values and unread inputs dropped).
    #[track_caller]
    fn assert_reciprocals(text: &str, want: &str) {
        let n = notation();
        let rewritten = reciprocals(&n.program(text));
        let want = prune(n.program(want));
        assert_eq!(n.print(&rewritten), n.print(&want), "{text}");
        assert_eq!(rewritten.nodes(), want.nodes(), "{text}");
    }

    #[test]
    fn a_shared_divisor_gets_one_reciprocal() {
        assert_reciprocals(
            "(out (/ x y) (/ y y)) (let (sin x))",
            "(out (* x (recip y)) (* y (recip y)))",
        );
    }

    #[test]
    fn a_divisor_whose_reciprocal_exists_uses_it() {
        assert_reciprocals("(out (recip y) (/ x y))", "(out (recip y) (* x (recip y)))");
    }

    #[test]
    fn a_single_per_call_divisor_stays_a_division() {
        assert_reciprocals("(/ x y)", "(/ x y)");
        // A dead second division does not count.
        assert_reciprocals("(/ x y) (let (/ y y))", "(/ x y)");
    }

    #[test]
    fn parameter_and_constant_divisors_become_reciprocals() {
        assert_reciprocals("(/ x p)", "(* x (recip p))");
        assert_reciprocals("(/ x 3)", &format!("(* x {:?})", 1.0 / 3.0));
        // Unless the reciprocal of the constant is not a normal number.
        for k in [1e-310, 0.0, f64::INFINITY, 1e308, f64::NAN] {
            let text = format!("(/ x {k:?})");
            assert_reciprocals(&text, &text);
        }
    }
}
