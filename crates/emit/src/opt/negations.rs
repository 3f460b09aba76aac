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
    let is_fixed = |id: Id| fixed.get(id).copied().unwrap_or(false);
    let uses = program.use_counts();
    let mut read_by_output = vec![false; program.nodes.len()];
    for &id in program.outputs.iter().flatten() {
        if let Some(flag) = read_by_output.get_mut(id) {
            *flag = true;
        }
    }
    // Which factor of a negated product to negate, per negation.
    let factor = |old: Id| -> Option<(Id, Id)> {
        let Some(&Node::Neg(product)) = program.nodes.get(old) else {
            return None;
        };
        let Some(&Node::Mul(a, c)) = program.nodes.get(product) else {
            return None;
        };
        let single_use =
            uses.get(product) == Some(&1) && !read_by_output.get(product).copied().unwrap_or(true);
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
            let new = |id: Id| new_of.get(id).copied();
            match (new(negated), new(other)) {
                (Some(negated), Some(other)) => {
                    let minus = simplify(b, Node::Neg(negated));
                    simplify(b, Node::Mul(minus, other))
                }
                _ => simplify(b, node),
            }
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
