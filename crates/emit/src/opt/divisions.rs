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
    let mut divisions = vec![0usize; program.nodes.len()];
    let mut has_reciprocal = vec![false; program.nodes.len()];
    for (node, _) in program.nodes.iter().zip(&live).filter(|(_, live)| **live) {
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
    let rewritten = rebuild(program, |b, old, node, _| {
        let Node::Div(a, d) = node else {
            return simplify(b, node);
        };
        let Node::Div(_, old_d) = program.nodes[old] else {
            return simplify(b, node);
        };
        let uses = divisions[old_d] + usize::from(has_reciprocal[old_d]);
        // A constant divisor is known: keep the division where its
        // reciprocal is not a normal number (the product could be far off).
        let reciprocal_ok = match program.nodes[old_d] {
            Node::Const(bits) => (1.0 / f64::from_bits(bits)).is_normal(),
            _ => true,
        };
        if reciprocal_ok && (uses >= 2 || fixed[old_d]) {
            let reciprocal = simplify(b, Node::Recip(d));
            simplify(b, Node::Mul(a, reciprocal))
        } else {
            simplify(b, node)
        }
    });
    debug_assert_eq!(rewritten.check(), Ok(()));
    rewritten
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::program::InputKind;

    const X: Node = Node::Input { input: 0, index: 0 };
    const Y: Node = Node::Input { input: 0, index: 1 };
    const P: Node = Node::Input { input: 1, index: 0 };

    fn program(nodes: Vec<Node>, outputs: Vec<usize>) -> Program {
        Program {
            nodes,
            outputs: vec![outputs],
            inputs: vec![InputKind::PerCall(2), InputKind::Parameter(1)],
        }
    }

    #[test]
    fn a_shared_divisor_gets_one_reciprocal() {
        let p = program(
            vec![X, Y, Node::Div(0, 1), Node::Div(1, 1), Node::Sin(0)],
            vec![2, 3],
        );
        assert_eq!(
            reciprocals(&p).nodes,
            [X, Y, Node::Recip(1), Node::Mul(0, 2), Node::Mul(1, 2)]
        );
    }

    #[test]
    fn a_divisor_whose_reciprocal_exists_uses_it() {
        let p = program(vec![X, Y, Node::Recip(1), Node::Div(0, 1)], vec![2, 3]);
        assert_eq!(
            reciprocals(&p).nodes,
            [X, Y, Node::Recip(1), Node::Mul(0, 2)]
        );
    }

    #[test]
    fn a_single_per_call_divisor_stays_a_division() {
        let p = program(vec![X, Y, Node::Div(0, 1)], vec![2]);
        assert_eq!(reciprocals(&p).nodes, p.nodes);
        // A dead second division does not count.
        let p = program(vec![X, Y, Node::Div(0, 1), Node::Div(1, 1)], vec![2]);
        assert_eq!(reciprocals(&p).nodes, [X, Y, Node::Div(0, 1)]);
    }

    #[test]
    fn parameter_and_constant_divisors_become_reciprocals() {
        let p = program(vec![X, P, Node::Div(0, 1)], vec![2]);
        assert_eq!(
            reciprocals(&p).nodes,
            [X, P, Node::Recip(1), Node::Mul(0, 2)]
        );
        let p = program(vec![X, Node::constant(3.0), Node::Div(0, 1)], vec![2]);
        assert_eq!(
            reciprocals(&p).nodes,
            [X, Node::constant(1.0 / 3.0), Node::Mul(0, 1)]
        );
        // Unless the reciprocal of the constant is not a normal number.
        for k in [1e-310, 0.0, f64::INFINITY, 1e308, f64::NAN] {
            let p = program(vec![X, Node::constant(k), Node::Div(0, 1)], vec![2]);
            assert_eq!(reciprocals(&p).nodes, p.nodes, "x / {k}");
        }
    }
}
