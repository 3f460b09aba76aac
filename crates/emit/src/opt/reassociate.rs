//! Reassociation of products: a per-call value scaled by several per-model
//! factors is scaled once, by their product, which hoisting prepares.
//! `(k * s) * Kc` becomes `s * (k * Kc)`, `c * (p * x)` with `c`, `p` per
//! model becomes `x * (c * p)`, `-(a * x)` becomes `x * (-a)`.
//!
//! A *scaled* value is a per-call product (`*` or unary `-`) with exactly
//! one per-call factor: below it, through `*` and `-`, one per-call leaf
//! `x` and per-model leaves (parameters, values of parameters only,
//! constants) `p1, ..., pk`. Every scaled value becomes `x * P` with
//! `P = ±p1 * ... * pk`, the `p`s in a canonical order (by the shape of
//! the expression each computes, [`shapes`]), whether or not the products
//! in between are shared: the form depends on the expression alone, not
//! on what else the function computes, so two functions computing the
//! same product (`dynamics` and `dynamics_and_jacobians`) compute it the
//! same way. It never costs a multiplication: one per call for the value,
//! none for the products in between that nothing else reads; with `k >= 2`
//! factors, or a negation, it saves them.
//!
//! Products of two or more per-call factors are left as they are: how to
//! group those (and which per-model factor to put with which) depends on
//! what is shared, so that two functions would compute the same product
//! with different roundings, visible where they cancel.
//!
//! This changes rounding, within the product budget of [`super::accuracy`]
//! (as long as no partial product overflows or underflows).

use super::builder::rebuild;
use super::cleanup::simplify;
use super::ids::{Id, NodeMap};
use super::program::{Node, Program};

/// The most per-model factors gathered into one product: a scaled value
/// deeper than that keeps its lower part as its per-call factor.
pub const MAX_FACTORS: usize = 8;

/// The leaves of a scaled value: its per-call factor, its per-model
/// factors (old ids, in canonical order) and the sign.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Scaled {
    varying: Id,
    fixed: Vec<Id>,
    negative: bool,
}

/// How many per-call leaves each node has below it through per-call `*`
/// and `-` (0 for a value of parameters only, 2 meaning two or more).
fn per_call_leaves(program: &Program) -> NodeMap<u8> {
    let fixed = program.parameter_only();
    let mut counts: NodeMap<u8> = NodeMap::with_capacity(program.nodes().len());
    for (id, node) in program.nodes().iter_enumerated() {
        let of = |id: Id| counts[id];
        let count = if fixed[id] {
            0
        } else {
            match *node {
                Node::Mul(a, b) => (of(a) + of(b)).min(2),
                Node::Neg(a) => of(a),
                _ => 1,
            }
        };
        counts.push(count);
    }
    counts
}

/// The leaves of the scaled value `id`, if it is one and rewriting it saves
/// work or gives it its canonical form.
fn scaled(program: &Program, leaves: &NodeMap<u8>, shape: &NodeMap<u64>, id: Id) -> Option<Scaled> {
    let is_scaled_product =
        |id: Id| leaves[id] == 1 && matches!(program.nodes()[id], Node::Mul(..) | Node::Neg(_));
    if !is_scaled_product(id) {
        return None;
    }
    // Down the chain of scaled products to the per-call factor (a loop: the
    // chain may be long).
    let mut out = Scaled {
        varying: id,
        fixed: Vec::new(),
        negative: false,
    };
    let mut at = id;
    while is_scaled_product(at) && out.fixed.len() < MAX_FACTORS {
        match program.nodes()[at] {
            Node::Mul(a, b) => {
                let (factor, rest) = if leaves[a] == 0 { (a, b) } else { (b, a) };
                out.fixed.push(factor);
                at = rest;
            }
            Node::Neg(a) => {
                out.negative = !out.negative;
                at = a;
            }
            _ => break,
        }
    }
    out.varying = at;
    out.fixed.sort_by_key(|&factor| (shape[factor], factor));
    // `x * p` as it is; `x * p1 * p2`, `-(x * p)`: one multiplication, and
    // the canonical order.
    let rewrite = out.fixed.len() >= 2 || (out.negative && !out.fixed.is_empty());
    rewrite.then_some(out)
}

/// A hash of the expression each node computes, the same for the same
/// expression in any program (operands of `+` and `*` in either order):
/// what orders the per-model factors of a product (and breaks a tie between
/// common factors, [`super::common_factors`]).
pub(crate) fn shapes(program: &Program) -> NodeMap<u64> {
    let mut shapes: NodeMap<u64> = NodeMap::with_capacity(program.nodes().len());
    for node in program.nodes() {
        let of = |id: Id| shapes[id];
        let (tag, parts): (u64, Vec<u64>) = match *node {
            Node::Input { input, index } => (1, vec![input as u64, index as u64]),
            Node::Const(bits) => (2, vec![bits]),
            Node::Add(a, b) => (3, vec![of(a).min(of(b)), of(a).max(of(b))]),
            Node::Sub(a, b) => (4, vec![of(a), of(b)]),
            Node::Mul(a, b) => (5, vec![of(a).min(of(b)), of(a).max(of(b))]),
            Node::Div(a, b) => (6, vec![of(a), of(b)]),
            Node::Neg(a) => (7, vec![of(a)]),
            Node::Recip(a) => (8, vec![of(a)]),
            Node::Sin(a) => (9, vec![of(a)]),
            Node::Cos(a) => (10, vec![of(a)]),
            Node::Sign(a) => (11, vec![of(a)]),
            Node::Call1(op, a) => (12, vec![hash_name(op.name()), of(a)]),
            Node::Call2(op, a, b) => (13, vec![hash_name(op.name()), of(a), of(b)]),
        };
        shapes.push(mix(tag, &parts));
    }
    shapes
}

/// The structural hash ([`crate::hash`]) over the tag and the parts'
/// little-endian bytes.
fn mix(tag: u64, parts: &[u64]) -> u64 {
    std::iter::once(tag)
        .chain(parts.iter().copied())
        .fold(crate::hash::OFFSET, |state, word| {
            crate::hash::fnv(state, &word.to_le_bytes())
        })
}

fn hash_name(name: &str) -> u64 {
    mix(0, &name.bytes().map(u64::from).collect::<Vec<_>>())
}

/// `program` with every scaled value `x * p1 * ... * pk` as `x * P` (see
/// the module doc).
#[must_use]
pub fn reassociate_products(program: &Program) -> Program {
    let leaves = per_call_leaves(program);
    let shape = shapes(program);
    rebuild(
        "reassociate_products",
        program,
        |b, old, node, new_of| match scaled(program, &leaves, &shape, old) {
            Some(plan) => {
                let new = |id: Id| new_of[id];
                let mut factor: Option<Id> = None;
                for &f in &plan.fixed {
                    let f = new(f);
                    factor = Some(match factor {
                        None => f,
                        Some(p) => simplify(b, Node::Mul(p, f)),
                    });
                }
                match factor {
                    Some(mut p) => {
                        if plan.negative {
                            p = simplify(b, Node::Neg(p));
                        }
                        simplify(b, Node::Mul(new(plan.varying), p))
                    }
                    None => simplify(b, node),
                }
            }
            None => simplify(b, node),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::accuracy::{Budget, PRODUCT_BUDGET};
    use crate::opt::enclose::enclose;
    use crate::opt::eval::eval;
    use crate::opt::hoist::split;
    use crate::opt::program::InputKind;
    use crate::opt::sexpr::Notation;
    use crate::opt::{Counts, cleanup};

    /// Per-call inputs `x y z`, parameters `p q r`.
    fn notation() -> Notation {
        Notation::new("(x y z) (param p q r)")
    }

    fn program(text: &str) -> Program {
        notation().program(text)
    }

    const PRODUCTS: Budget = Budget {
        product: PRODUCT_BUDGET,
        ..Budget::EXACT
    };

    /// Reassociated and cleaned, after checking the values against the
    /// bound at a few points.
    fn reassociated(p: &Program) -> Program {
        let q = cleanup(&reassociate_products(p));
        for (xs, ps) in [
            ([0.3, -1.7, 2.5], [1.1, 9.81, -0.02]),
            ([1e10, 3e-7, -4.0], [6e-5, 0.254, 1.225]),
        ] {
            let inputs: [&[f64]; 2] = [&xs, &ps];
            let got = eval(&q, &inputs);
            for (value, bound) in got[0].iter().zip(&enclose(p, &inputs, &PRODUCTS)[0]) {
                assert!(bound.contains(*value), "{value:e} outside {bound:?}");
            }
        }
        q
    }

    /// Reassociated, cleaned, checked and split: the per-call and prepare
    /// counts.
    fn counts(p: &Program) -> (Counts, Counts) {
        let parts = split(&reassociated(p));
        (Counts::of(&parts.per_call), Counts::of(&parts.prepare))
    }

    /// Reassociated, cleaned, checked and split: the per-call part, which
    /// reads the prepared values as `k0`, `k1`, ..., and the prepare part,
    /// which computes them from the parameters.
    fn parts(p: &Program) -> (String, String) {
        let parts = split(&reassociated(p));
        let per_call = Notation::new("(x y z) (param p q r) (param k0 k1 k2)");
        let prepare = Notation::new("(param p q r)");
        (
            per_call.print(&parts.per_call),
            prepare.print(&parts.prepare),
        )
    }

    #[test]
    fn per_model_factors_are_multiplied_once_per_model() {
        // (k * s) * c -> s * (k * c)
        let before = program("(* (* p x) q)");
        let (per_call, prepare) = counts(&before);
        assert_eq!(per_call.to_string(), "total 1: mul 1");
        assert_eq!(prepare.to_string(), "total 1: mul 1");
        assert_eq!(parts(&before), ("(* x k0)".into(), "(* p q)".into()));
        // c * (p * x) * 2 -> x * (2 c p), the constant folded into it.
        let before = program("(* (* p (* q x)) 2)");
        let (per_call, _) = counts(&before);
        assert_eq!(per_call.to_string(), "total 1: mul 1");
        assert_eq!(parts(&before), ("(* x k0)".into(), "(* p (* q 2))".into()));
    }

    #[test]
    fn negations_go_into_the_per_model_product() {
        // -(a * x) -> x * (-a)
        let before = program("(neg (* p x))");
        let (per_call, prepare) = counts(&before);
        assert_eq!(per_call.to_string(), "total 1: mul 1");
        assert_eq!(prepare.to_string(), "total 1: neg 1");
        assert_eq!(parts(&before), ("(* x k0)".into(), "(neg p)".into()));
        // -(x * y): nothing per model, the negation stays.
        let before = program("(neg (* x y))");
        let (per_call, _) = counts(&before);
        assert_eq!(per_call.to_string(), "total 2: mul 1, neg 1");
        assert_eq!(parts(&before).0, "(neg (* x y))");
    }

    #[test]
    fn the_form_does_not_depend_on_what_is_shared() {
        // (x * p) * q with x * p also an output, and alone: the same
        // x * (p * q) either way, so the same bits.
        let alone = program("(* (* x p) q)");
        let shared = program("(out (* (* x p) q) (* x p))");
        let (a, b) = (reassociate_products(&alone), reassociate_products(&shared));
        let inputs: [&[f64]; 2] = [&[0.3, 0.0, 0.0], &[1.1, 9.81, 0.0]];
        assert_eq!(
            eval(&a, &inputs)[0][0].to_bits(),
            eval(&b, &inputs)[0][0].to_bits()
        );
        // The per-model factors in the order of their shapes, not of their
        // ids: q * (p * x) and p * (q * x) are the same node.
        let swapped = program("(* (* x q) p)");
        let c = reassociate_products(&swapped);
        assert_eq!(a.nodes(), c.nodes());
    }

    #[test]
    fn products_of_several_per_call_factors_are_left_alone() {
        // x * y * p: two per-call factors; (x * p) used twice stays shared.
        for text in ["(* (* x y) p)", "(out (* x p) (* (* x p) y))"] {
            let p = program(text);
            assert_eq!(reassociate_products(&p), cleanup(&p), "{text}");
        }
    }

    #[test]
    fn long_chains_are_walked_without_recursion() {
        // x * p0 * p1 * p0 * p1 ... (100 000 factors): no stack overflow,
        // the values within the bound, fewer multiplications. Built by
        // hand: a loop, not text.
        let mut nodes = NodeMap::new();
        let x = nodes.push(Node::Input { input: 0, index: 0 });
        let p = [0, 1].map(|index| nodes.push(Node::Input { input: 1, index }));
        let mut last = nodes.push(Node::Mul(x, p[0]));
        for k in 0..100_000 {
            last = nodes.push(Node::Mul(last, p[k % 2]));
        }
        let inputs = vec![InputKind::PerCall(3), InputKind::Parameter(3)];
        let p = Program::new(nodes, vec![vec![last]], inputs).expect("a valid chain");
        let q = cleanup(&reassociate_products(&p));
        assert!(Counts::of(&split(&q).per_call).total < Counts::of(&p).total / 4);
        let inputs: [&[f64]; 2] = [&[0.7, 0.0, 0.0], &[1.000_001, 0.999_999, 0.0]];
        let bound = enclose(&p, &inputs, &PRODUCTS)[0][0];
        assert!(bound.contains(eval(&q, &inputs)[0][0]), "{bound:?}");
    }
}
