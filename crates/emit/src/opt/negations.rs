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
use super::program::{Id, Node, Program};

/// `program` with negated products of a per-model factor rewritten.
#[must_use]
pub fn negations_into_factors(program: &Program) -> Program {
    let fixed = program.parameter_only();
    let is_fixed = |id: Id| fixed[id];
    let uses = program.use_counts();
    let mut read_by_output = vec![false; program.nodes.len()];
    for &id in program.outputs.iter().flatten() {
        read_by_output[id] = true;
    }
    // Which factor of a negated product to negate, per negation.
    let factor = |old: Id| -> Option<(Id, Id)> {
        let Node::Neg(product) = program.nodes[old] else {
            return None;
        };
        let Node::Mul(a, c) = program.nodes[product] else {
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
    let rewritten = rebuild(program, |b, old, node, new_of| match factor(old) {
        Some((negated, other)) => {
            // Both are operands of the product below `old`: built already.
            let minus = simplify(b, Node::Neg(new_of[negated]));
            simplify(b, Node::Mul(minus, new_of[other]))
        }
        None => simplify(b, node),
    });
    debug_assert_eq!(rewritten.check(), Ok(()));
    rewritten
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::eval::eval;
    use crate::opt::program::InputKind;

    const X: Node = Node::Input { input: 0, index: 0 };
    const P: Node = Node::Input { input: 1, index: 0 };

    fn program(nodes: Vec<Node>, outputs: Vec<Id>) -> Program {
        Program {
            nodes,
            outputs: vec![outputs],
            inputs: vec![InputKind::PerCall(1), InputKind::Parameter(1)],
        }
    }

    #[test]
    fn a_negated_product_negates_its_parameter_factor() {
        let p = program(vec![X, P, Node::Mul(0, 1), Node::Neg(2)], vec![3]);
        let q = negations_into_factors(&p);
        assert_eq!(q.nodes, [X, P, Node::Neg(1), Node::Mul(0, 2)]);
        for (x, m) in [(0.0, 1.0), (-0.0, 3.0), (2.5, -0.0), (1e308, 10.0)] {
            let inputs: [&[f64]; 2] = [&[x], &[m]];
            assert_eq!(
                eval(&q, &inputs)[0][0].to_bits(),
                eval(&p, &inputs)[0][0].to_bits()
            );
        }
        // A constant factor folds.
        let p = program(
            vec![X, Node::constant(3.0), Node::Mul(0, 1), Node::Neg(2)],
            vec![3],
        );
        assert_eq!(
            negations_into_factors(&p).nodes,
            [X, Node::constant(-3.0), Node::Mul(0, 1)]
        );
    }

    #[test]
    fn a_shared_or_per_call_product_keeps_its_negation() {
        let shared = program(vec![X, P, Node::Mul(0, 1), Node::Neg(2)], vec![3, 2]);
        assert_eq!(negations_into_factors(&shared).nodes, shared.nodes);
        let per_call = program(vec![X, Node::Mul(0, 0), Node::Neg(1)], vec![2]);
        assert_eq!(negations_into_factors(&per_call).nodes, per_call.nodes);
    }
}
