//! Reassociation of products: the factors fixed per model of a product
//! tree are multiplied together, once per model, instead of one by one per
//! call. `(k * sum) * Kc` becomes `sum * (k * Kc)`, `c * (p * x)` with `c`,
//! `p` per model becomes `x * (c * p)`, and `-(a * x)` with `a` per model
//! becomes `x * (-a)`; hoisting then prepares `k * Kc`, `c * p`, `-a`.
//!
//! A product tree is a per-call `*` or `-` node with the `*` and `-` nodes
//! below it that nothing else reads (and, where it costs no multiplication,
//! a shared product of one per-call factor and per-model ones, so that
//! `u * (n1 * c1)` and `v * (n1 * c1)` both see `n1`). Its leaves are the
//! per-call factors and the per-model ones (parameters, prepared values,
//! constants). A tree is rewritten only when that saves work: with `f`
//! per-model leaves, `f - 1` multiplications go (and the negations). The
//! per-call leaves keep their order, but the one the most rewritten trees
//! share with the same per-model product is multiplied by it first, so
//! that `n1 * (c1 * c2)` is computed once for `u * n1 * c1 * c2` and
//! `v * n1 * c1 * c2`.
//!
//! This changes rounding: a product of `n` factors is rounded `n - 1` times
//! whatever the order, each time by at most `u = 2^-53` relative, so the
//! reassociated product is within `(n - 1) u + O(u^2)` of the exact
//! product, like the reference, and within `2 (n - 1) u` of the reference:
//! [`super::PRODUCT_BUDGET`] per multiplication of the reference covers it,
//! as long as no partial product overflows or underflows, which the bound
//! ([`super::enclose`]) checks by the magnitudes of the factors. Trees have
//! at most [`MAX_FACTORS`] leaves, so that the magnitudes bound every
//! partial product.

use std::collections::BTreeMap;

use super::builder::rebuild;
use super::cleanup::simplify;
use super::program::{Id, Node, Program};

/// The most leaves a rewritten product tree has.
pub const MAX_FACTORS: usize = 8;

/// The leaves of a product tree: a sign, the per-model leaves, the
/// per-call leaves (old ids, in the tree's left-to-right order), and the
/// per-call product nodes the rewrite replaces (the top and the single-use
/// ones below it).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
struct Tree {
    negative: bool,
    fixed: Vec<Id>,
    varying: Vec<Id>,
    replaced: Vec<Id>,
}

impl Tree {
    fn len(&self) -> usize {
        self.fixed.len() + self.varying.len()
    }

    /// Per-call multiplications and negations after the rewrite: the
    /// per-call leaves multiplied together, then by one per-model product
    /// (or negated, without one).
    fn cost(&self) -> usize {
        self.varying.len().saturating_sub(1) + usize::from(!self.fixed.is_empty() || self.negative)
    }
}

/// What the pass knows of the program it rewrites.
struct Facts {
    fixed: Vec<bool>,
    /// Uses by live nodes, plus one per output entry.
    uses: Vec<usize>,
}

impl Facts {
    fn of(program: &Program) -> Facts {
        let mut uses = program.use_counts();
        for &id in program.outputs.iter().flatten() {
            if let Some(count) = uses.get_mut(id) {
                *count += 1;
            }
        }
        Facts {
            fixed: program.parameter_only(),
            uses,
        }
    }

    fn is_fixed(&self, id: Id) -> bool {
        self.fixed.get(id).copied().unwrap_or(false)
    }

    fn single_use(&self, id: Id) -> bool {
        self.uses.get(id) == Some(&1)
    }
}

/// How deep below its top a tree is followed (which bounds the recursion
/// on any program): deeper nodes are leaves.
const MAX_DEPTH: usize = 2 * MAX_FACTORS;

/// The tree at `id`: below the top, through single-use per-call products,
/// and, with `shared`, through shared ones with one per-call leaf.
fn tree(program: &Program, facts: &Facts, id: Id, shared: bool) -> Tree {
    let mut out = Tree::default();
    collect(program, facts, id, 0, shared, &mut out);
    out
}

fn collect(program: &Program, facts: &Facts, id: Id, depth: usize, shared: bool, out: &mut Tree) {
    let node = program.nodes.get(id);
    if facts.is_fixed(id) {
        out.fixed.push(id);
        return;
    }
    let own = depth == 0 || facts.single_use(id);
    // Past MAX_FACTORS leaves the tree is not rewritten: no need to look on.
    let descend = is_product(node)
        && depth < MAX_DEPTH
        && out.len() <= MAX_FACTORS
        && (own || (shared && scaled(program, facts, id)));
    if descend && own {
        out.replaced.push(id);
    }
    match node {
        Some(&Node::Mul(a, b)) if descend => {
            collect(program, facts, a, depth + 1, shared, out);
            collect(program, facts, b, depth + 1, shared, out);
        }
        Some(&Node::Neg(a)) if descend => {
            out.negative = !out.negative;
            collect(program, facts, a, depth + 1, shared, out);
        }
        _ => out.varying.push(id),
    }
}

/// Whether `node` is a per-call product node (`*` or `-`).
fn is_product(node: Option<&Node>) -> bool {
    matches!(node, Some(Node::Mul(..) | Node::Neg(_)))
}

/// Whether the product tree at `id` (not followed through shared nodes)
/// has exactly one per-call leaf and some per-model ones.
fn scaled(program: &Program, facts: &Facts, id: Id) -> bool {
    let own = tree(program, facts, id, false);
    own.varying.len() == 1 && !own.fixed.is_empty()
}

/// The rewrite of the tree at `id`, if it costs no more than the tree
/// does, and whether it saves work by itself (otherwise it pays only if
/// another tree shares its first product).
fn plan(program: &Program, facts: &Facts, id: Id) -> Option<(Tree, bool)> {
    if facts.is_fixed(id) || !is_product(program.nodes.get(id)) {
        return None;
    }
    let own = tree(program, facts, id, false);
    let with_shared = tree(program, facts, id, true);
    let best = if with_shared.cost() <= own.cost() {
        with_shared
    } else {
        own
    };
    let before = best.replaced.len();
    let after = best.cost();
    let worth_a_look =
        after < before || (after == before && best.varying.len() >= 2 && !best.fixed.is_empty());
    (worth_a_look && best.len() <= MAX_FACTORS).then_some((best, after < before))
}

/// `program` with its product trees reassociated (see the module doc).
#[must_use]
pub fn reassociate_products(program: &Program) -> Program {
    let facts = Facts::of(program);
    let live = program.live();
    // The trees to rewrite, from the last node down, so that a tree under
    // a rewritten one is part of it and not rewritten on its own.
    let mut plans: Vec<Option<Tree>> = vec![None; program.nodes.len()];
    let mut inside = vec![false; program.nodes.len()];
    let mut pays_alone = vec![false; program.nodes.len()];
    for id in (0..program.nodes.len()).rev() {
        if !live.get(id).copied().unwrap_or(false) || inside.get(id).copied().unwrap_or(true) {
            continue;
        }
        let Some((plan, saves)) = plan(program, &facts, id) else {
            continue;
        };
        for &node in &plan.replaced {
            if let Some(flag) = inside.get_mut(node) {
                *flag = true;
            }
        }
        if let Some(slot) = plans.get_mut(id) {
            *slot = Some(plan);
        }
        if let Some(flag) = pays_alone.get_mut(id) {
            *flag = saves;
        }
    }
    // How many rewritten trees pair each per-call leaf with each per-model
    // product, to multiply the most shared pair first.
    let key = |plan: &Tree| {
        let mut fixed = plan.fixed.clone();
        fixed.sort_unstable();
        (fixed, plan.negative)
    };
    let mut pairs: BTreeMap<((Vec<Id>, bool), Id), usize> = BTreeMap::new();
    for plan in plans.iter().flatten() {
        if plan.fixed.is_empty() && !plan.negative {
            continue;
        }
        let mut leaves = plan.varying.clone();
        leaves.sort_unstable();
        leaves.dedup();
        for leaf in leaves {
            *pairs.entry((key(plan), leaf)).or_insert(0) += 1;
        }
    }
    // A tree that saves nothing by itself is rewritten only if another one
    // shares its first product.
    for (id, slot) in plans.iter_mut().enumerate() {
        let shared = slot.as_ref().is_some_and(|plan| {
            plan.varying.iter().any(|&leaf| {
                pairs
                    .get(&(key(plan), leaf))
                    .is_some_and(|&count| count >= 2)
            })
        });
        if !pays_alone.get(id).copied().unwrap_or(false) && !shared {
            *slot = None;
        }
    }
    let mut new_of: Vec<Id> = Vec::with_capacity(program.nodes.len());
    let rewritten = rebuild(program, |b, old, node| {
        let id = match plans.get(old).cloned().flatten() {
            Some(plan) => {
                let new = |id: Id| new_of.get(id).copied().unwrap_or(usize::MAX);
                let mut fixed: Vec<Id> = plan.fixed.iter().map(|&f| new(f)).collect();
                fixed.sort_unstable();
                let mut factor: Option<Id> = None;
                for f in fixed {
                    factor = Some(match factor {
                        None => f,
                        Some(p) => simplify(b, Node::Mul(p, f)),
                    });
                }
                if plan.negative {
                    factor = Some(match factor {
                        Some(p) => simplify(b, Node::Neg(p)),
                        None => b.constant(-1.0),
                    });
                }
                // The per-call leaf most often paired with this product,
                // if another tree pairs it too.
                let plan_key = key(&plan);
                let shared = |leaf: Id| pairs.get(&(plan_key.clone(), leaf)).copied().unwrap_or(0);
                let partner = plan
                    .varying
                    .iter()
                    .enumerate()
                    .filter(|(_, leaf)| shared(**leaf) >= 2)
                    .max_by_key(|(position, leaf)| (shared(**leaf), *position))
                    .map(|(position, _)| position);
                let mut value: Option<Id> = None;
                let mut paired = None;
                if let (Some(position), Some(p)) = (partner, factor) {
                    if let Some(&leaf) = plan.varying.get(position) {
                        value = Some(simplify(b, Node::Mul(new(leaf), p)));
                        factor = None;
                        paired = Some(position);
                    }
                }
                for (position, &leaf) in plan.varying.iter().enumerate() {
                    if Some(position) == paired {
                        continue;
                    }
                    let leaf = new(leaf);
                    value = Some(match value {
                        None => leaf,
                        Some(v) => simplify(b, Node::Mul(v, leaf)),
                    });
                }
                match (value, factor) {
                    (Some(v), Some(p)) => simplify(b, Node::Mul(v, p)),
                    (Some(v), None) => v,
                    (None, Some(p)) => p,
                    (None, None) => simplify(b, node),
                }
            }
            None => simplify(b, node),
        };
        new_of.push(id);
        id
    });
    debug_assert_eq!(rewritten.check(), Ok(()));
    rewritten
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::enclose::{Budget, PRODUCT_BUDGET, enclose};
    use crate::opt::eval::eval;
    use crate::opt::hoist::split;
    use crate::opt::program::InputKind;
    use crate::opt::{Counts, cleanup};

    /// Per-call inputs `x[0..3]`, parameters `p[0..3]`.
    fn x(index: usize) -> Node {
        Node::Input { input: 0, index }
    }

    fn p(index: usize) -> Node {
        Node::Input { input: 1, index }
    }

    fn program(nodes: Vec<Node>, outputs: Vec<Id>) -> Program {
        Program {
            nodes,
            outputs: vec![outputs],
            inputs: vec![InputKind::PerCall(3), InputKind::Parameter(3)],
        }
    }

    /// Reassociated, cleaned and split: the per-call and prepare counts,
    /// after checking the values against the bound at a few points.
    fn counts(p: &Program) -> (Counts, Counts) {
        let q = cleanup(&reassociate_products(p));
        assert_eq!(q.check(), Ok(()));
        let budget = Budget {
            product: PRODUCT_BUDGET,
            ..Budget::EXACT
        };
        for (xs, ps) in [
            ([0.3, -1.7, 2.5], [1.1, 9.81, -0.02]),
            ([1e10, 3e-7, -4.0], [6e-5, 0.254, 1.225]),
        ] {
            let inputs: [&[f64]; 2] = [&xs, &ps];
            let got = eval(&q, &inputs);
            for (value, bound) in got[0].iter().zip(&enclose(p, &inputs, &budget)[0]) {
                assert!(bound.contains(*value), "{value:e} outside {bound:?}");
            }
        }
        let parts = split(&q);
        (Counts::of(&parts.per_call), Counts::of(&parts.prepare))
    }

    #[test]
    fn per_model_factors_are_multiplied_once_per_model() {
        // (k * s) * c -> s * (k * c)
        let (per_call, prepare) = counts(&program(
            vec![x(0), p(0), p(1), Node::Mul(1, 0), Node::Mul(3, 2)],
            vec![4],
        ));
        assert_eq!(per_call.to_string(), "total 1: mul 1");
        assert_eq!(prepare.to_string(), "total 1: mul 1");
        // c * (p * x) * 2 -> x * (2 c p), the constant folded into it.
        let (per_call, _) = counts(&program(
            vec![
                x(0),
                p(0),
                p(1),
                Node::Mul(2, 0),
                Node::Mul(1, 3),
                Node::constant(2.0),
                Node::Mul(4, 5),
            ],
            vec![6],
        ));
        assert_eq!(per_call.to_string(), "total 1: mul 1");
    }

    #[test]
    fn negations_go_into_the_per_model_product() {
        // -(a * x) * y -> (x * y) * (-a)
        let (per_call, prepare) = counts(&program(
            vec![
                x(0),
                x(1),
                p(0),
                Node::Mul(2, 0),
                Node::Neg(3),
                Node::Mul(4, 1),
            ],
            vec![5],
        ));
        assert_eq!(per_call.to_string(), "total 2: mul 2");
        assert_eq!(prepare.to_string(), "total 1: neg 1");
        // -(x * y): nothing per model, the negation stays.
        let (per_call, _) = counts(&program(
            vec![x(0), x(1), Node::Mul(0, 1), Node::Neg(2)],
            vec![3],
        ));
        assert_eq!(per_call.to_string(), "total 2: mul 1, neg 1");
    }

    #[test]
    fn a_per_call_factor_shared_with_a_per_model_product_is_multiplied_first() {
        // (u * (n * c1)) * c2 and (v * (n * c1)) * c2: five multiplications
        // per call, then n * (c1 * c2) once and u * that, v * that.
        let nodes = vec![
            x(0),
            x(1),
            x(2),
            p(0),
            p(1),
            Node::Mul(2, 3),
            Node::Mul(0, 5),
            Node::Mul(6, 4),
            Node::Mul(1, 5),
            Node::Mul(8, 4),
        ];
        let before = Counts::of(&split(&program(nodes.clone(), vec![7, 9])).per_call);
        assert_eq!(before.get("mul"), 5);
        let (per_call, prepare) = counts(&program(nodes, vec![7, 9]));
        assert_eq!(per_call.to_string(), "total 3: mul 3");
        assert_eq!(prepare.to_string(), "total 1: mul 1");
    }

    #[test]
    fn products_that_save_nothing_are_left_alone() {
        // x * y * z: per call only; (x * p) used twice: shared as it is.
        for (nodes, outputs) in [
            (
                vec![x(0), x(1), x(2), Node::Mul(0, 1), Node::Mul(3, 2)],
                vec![4],
            ),
            (
                vec![x(0), x(1), p(0), Node::Mul(0, 2), Node::Mul(3, 1)],
                vec![3, 4],
            ),
        ] {
            let p = program(nodes, outputs);
            assert_eq!(reassociate_products(&p), cleanup(&p));
        }
    }

    #[test]
    fn deep_products_are_followed_a_bounded_depth() {
        // x * p0 * p1 * p0 * p1 ... (100 000 factors): no stack overflow, the
        // values within the bound; trees of more than MAX_FACTORS leaves
        // are left alone, the last few are folded.
        let mut nodes = vec![x(0), p(0), p(1), Node::Mul(0, 1)];
        for k in 0..100_000 {
            let last = nodes.len() - 1;
            nodes.push(Node::Mul(last, 1 + k % 2));
        }
        let last = nodes.len() - 1;
        let p = program(nodes, vec![last]);
        let q = reassociate_products(&p);
        assert_eq!(q.check(), Ok(()));
        assert!(Counts::of(&q).total <= Counts::of(&p).total);
        let inputs: [&[f64]; 2] = [&[0.7, 0.0, 0.0], &[1.000_001, 0.999_999, 0.0]];
        let budget = Budget {
            product: PRODUCT_BUDGET,
            ..Budget::EXACT
        };
        let bound = enclose(&p, &inputs, &budget)[0][0];
        assert!(bound.contains(eval(&q, &inputs)[0][0]), "{bound:?}");
    }
}
