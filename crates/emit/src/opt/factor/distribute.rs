//! Per-model scales distributed over their sums, `s * (a*x + b*y)` as
//! `(s*a)*x + (s*b)*y`, where that saves per-call work: the step before
//! each sweep of [`super::common_factors`], which then sees the terms'
//! per-call factors.

use super::{Facts, MAX_FACTORS, Term, cancelling, per_call_cost, signed_sum, sum};
use crate::opt::builder::{Builder, rebuild};
use crate::opt::cleanup::simplify;
use crate::opt::ids::{Id, NodeMap};
use crate::opt::program::{Node, Program};

/// One sweep of [`distribute_scales`]: every `s * sum` rewritten.
fn distribute_sweep(program: &Program) -> Program {
    let facts = Facts::of(program);
    let live = program.live();
    // At `s * sum`: the terms of the sum and the scale `s`.
    let mut plans: NodeMap<Option<(Vec<Term>, Id)>> = program.map(|_| None);
    let mut inside = program.map(|_| false);
    for id in program.nodes().ids().rev() {
        let Node::Mul(a, b) = program.nodes()[id] else {
            continue;
        };
        if !live[id] || inside[id] || facts.is_fixed(id) {
            continue;
        }
        let (scale, summed) = if facts.is_fixed(a) { (a, b) } else { (b, a) };
        let is_sum = matches!(program.nodes()[summed], Node::Add(..) | Node::Sub(..));
        if !facts.is_fixed(scale) || !is_sum || !facts.single_use(summed) {
            continue;
        }
        let Some((terms, nodes)) = sum(program, &facts, summed) else {
            continue;
        };
        // Every term absorbs the scale into a per-model factor (so no term
        // gains a multiplication per call), and has room for it within the
        // rounding budget (at most `MAX_FACTORS` factors then).
        let absorbs = |t: &Term| {
            t.factors.len() < MAX_FACTORS && t.factors.iter().any(|&f| facts.is_fixed(f))
        };
        if !terms.iter().all(absorbs) || cancelling(&terms) {
            continue;
        }
        for node in nodes.into_iter().chain([summed]) {
            inside[node] = true;
        }
        plans[id] = Some((terms, scale));
    }
    drop_costly_plans(&facts, &mut plans);
    rebuild("distribute_scales", program, |b, old, node, new_of| {
        match plans[old].clone() {
            Some((terms, scale)) => {
                let new = |id: Id| new_of[id];
                let mut values = Vec::with_capacity(terms.len());
                for t in &terms {
                    // The scale joins a per-model factor of the term, in
                    // place: the rest of the term's products stay as they
                    // were (so `n * c` stays single-use, and the sweeps of
                    // common_factors can still see `n` through it).
                    let scaling = Scaling {
                        program,
                        facts: &facts,
                        scale: new(scale),
                        new: &new,
                    };
                    let value = scaling
                        .scaled(b, t.top, true, 2 * MAX_FACTORS + 2)
                        .unwrap_or_else(|| simplify(b, Node::Mul(new(scale), new(t.top))));
                    values.push((t.subtracted, value));
                }
                match signed_sum(b, values) {
                    Some((true, value)) => simplify(b, Node::Neg(value)),
                    Some((false, value)) => value,
                    None => simplify(b, node),
                }
            }
            None => simplify(b, node),
        }
    })
}

/// What [`Scaling::scaled`] multiplies into a term: the program and its
/// facts, the scale (a new id), and the new id of each old one.
struct Scaling<'a> {
    program: &'a Program,
    facts: &'a Facts,
    scale: Id,
    new: &'a dyn Fn(Id) -> Id,
}

impl Scaling<'_> {
    /// The term at `at` with the scale multiplied into one of its
    /// per-model factors, rebuilding only the products on the way to it
    /// (through the `*` and unary `-` that [`term`] looks through), or
    /// `None` when no per-model factor is reachable within `depth` more
    /// levels. [`term`] finds its factors within [`MAX_FACTORS`] products
    /// (and the negations between them, which clean-up keeps from
    /// doubling); the caller grants twice that, so the recursion stays
    /// shallow whatever the program (a 100,000-deep chain of products
    /// beside the per-model factor included).
    fn scaled(&self, b: &mut Builder, at: Id, top: bool, depth: usize) -> Option<Id> {
        let new = self.new;
        if self.facts.is_fixed(at) {
            return Some(simplify(b, Node::Mul(self.scale, new(at))));
        }
        if !(top || self.facts.single_use(at)) || depth == 0 {
            return None;
        }
        let below = depth - 1;
        match self.program.nodes()[at] {
            Node::Mul(x, y) => {
                if let Some(x) = self.scaled(b, x, false, below) {
                    Some(simplify(b, Node::Mul(x, new(y))))
                } else {
                    let y = self.scaled(b, y, false, below)?;
                    Some(simplify(b, Node::Mul(new(x), y)))
                }
            }
            Node::Neg(x) => {
                let x = self.scaled(b, x, false, below)?;
                Some(simplify(b, Node::Neg(x)))
            }
            _ => None,
        }
    }
}

/// Keeps the distributions that cost no multiplication: a term whose
/// product something else reads keeps that product, and its scaled copy is
/// one more, unless every reader of the product is a distributed sum with
/// the same scale (the four rotor sums of `c*v^2`: `(s*c)*v^2` serves them
/// all). Dropping one plan can spoil another's condition: to a fixed point.
fn drop_costly_plans(facts: &Facts, plans: &mut NodeMap<Option<(Vec<Term>, Id)>>) {
    loop {
        // Per shared term product and scale: how many kept plans' terms it is.
        let mut readers: std::collections::BTreeMap<(Id, Id), usize> = Default::default();
        for (terms, scale) in plans.iter().flatten() {
            for t in terms.iter().filter(|t| t.shared) {
                *readers.entry((t.top, *scale)).or_default() += 1;
            }
        }
        let mut changed = false;
        for slot in plans.iter_mut() {
            let costly = slot.as_ref().is_some_and(|(terms, scale)| {
                terms.iter().filter(|t| t.shared).any(|t| {
                    // Absent: no kept plan reads it.
                    let within = readers.get(&(t.top, *scale)).copied().unwrap_or(0);
                    facts.uses[t.top] > within
                })
            });
            if costly {
                *slot = None;
                changed = true;
            }
        }
        if !changed {
            return;
        }
    }
}

/// `program` with each per-model scale of a sum that only it reads
/// multiplied into the sum's terms instead, `s * (a*x + b*y)` as
/// `(s*a)*x + (s*b)*y` (every term must have a per-model factor to take
/// `s`; the products `s*a` are prepared): the per-call multiplication by
/// `s` goes. The rotor polynomials are such sums, `rho*D^4*(CT0*n^2 +
/// CT1*n*V/D + CT2*(V/D)^2)`; with `s` inside, [`super::common_factors`] takes `n`
/// out of the first two terms and `(s*CT1/D)*V` is shared by the four
/// rotors. Kept only while it saves per-call work, like [`super::common_factors`].
///
/// This changes rounding like [`super::common_factors`]: each term's product has
/// one factor more (at most 8), the sum is rounded before the scaling no
/// more; within `2 (T + K) u` of the terms' magnitudes, which
/// [`crate::opt::SUM_BUDGET`] per addition of the reference covers.
#[must_use]
pub fn distribute_scales(program: &Program) -> Program {
    let cost = per_call_cost(program);
    let next = crate::opt::cleanup(&distribute_sweep(program));
    if per_call_cost(&next) < cost {
        next
    } else {
        program.clone()
    }
}
