//! Common factors of sums: `a*t*x + b*t*y - c` becomes `t*(a*x + b*y) - c`
//! when `t` is a per-call factor of two or more terms, one multiplication
//! less for each term past the first (the kinematics' `p + s*tan*q +
//! c*tan*r` becomes `p + tan*(s*q + c*r)`, and `s*q + c*r` is then shared
//! with `(s*q + c*r) / cos`).
//!
//! A sum is an `+` or `-` node with the `+` and `-` nodes below it that
//! nothing else reads, up to [`MAX_TERMS`] terms; a term is a product of
//! up to [`MAX_FACTORS`] factors through the `*` and unary `-` below it
//! that nothing else reads. The factor shared by the most terms is taken
//! out (on a tie, the first by the shape of the expression it computes,
//! not by node order, which an edit elsewhere shifts); the pass runs until
//! no sum has one. The shared product stands where the first term that
//! had the factor stood, and a positive term comes first (`t*(a - b) - c`,
//! not `-(c - t*(a - b))`): the sum keeps its orientation, and no negation
//! is left over to fold into a new per-model factor (which an edit of the
//! sum then added to the prepared values). Only per-call factors: taking
//! out a per-model factor (`p*x + p*y` as `p*(x + y)`) saves as much on
//! paper but makes the generated dynamics slower (docs/performance.md).
//!
//! This changes rounding: the terms are summed in another order, and the
//! products of the terms that share the factor are rounded differently,
//! within the sum budget of [`super::accuracy`].

use super::builder::{Builder, rebuild};
use super::cleanup::simplify;
use super::ids::{Id, NodeMap};
use super::program::{Node, Program};
use super::reassociate::shapes;

mod distribute;

pub use distribute::distribute_scales;

/// The most terms of a sum that is rewritten.
pub const MAX_TERMS: usize = 8;

/// The most factors of a term.
pub const MAX_FACTORS: usize = 8;

/// One term of a sum: its sign and factors (old ids, in order), the node
/// of its product, and whether anything but the sum reads that.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Term {
    negative: bool,
    factors: Vec<Id>,
    top: Id,
    /// The sign the sum gives the term (`negative` also counts the
    /// negations within it).
    subtracted: bool,
    shared: bool,
}

/// What the pass knows of the program it rewrites.
struct Facts {
    fixed: NodeMap<bool>,
    /// Uses by live nodes, plus one per output entry.
    uses: NodeMap<usize>,
}

impl Facts {
    fn of(program: &Program) -> Facts {
        let mut uses = program.use_counts();
        for &id in program.outputs().iter().flatten() {
            uses[id] += 1;
        }
        Facts {
            fixed: program.parameter_only(),
            uses,
        }
    }

    fn single_use(&self, id: Id) -> bool {
        self.uses[id] == 1
    }

    fn is_fixed(&self, id: Id) -> bool {
        self.fixed[id]
    }
}

/// The terms of the sum at `id` and its `+`/`-` nodes, or `None` past
/// [`MAX_TERMS`].
fn sum(program: &Program, facts: &Facts, id: Id) -> Option<(Vec<Term>, Vec<Id>)> {
    let mut terms = Vec::new();
    let mut nodes = Vec::new();
    // Depth first, left to right, with an explicit stack: (node, negated).
    let mut stack = vec![(id, false, true)];
    while let Some((at, negative, top)) = stack.pop() {
        let inner = top || facts.single_use(at);
        match program.nodes()[at] {
            Node::Add(a, b) if inner && !facts.is_fixed(at) => {
                // A sum of T terms has T - 1 additions: stop early on long ones.
                if nodes.len() >= MAX_TERMS {
                    return None;
                }
                nodes.push(at);
                stack.push((b, negative, false));
                stack.push((a, negative, false));
            }
            Node::Sub(a, b) if inner && !facts.is_fixed(at) => {
                if nodes.len() >= MAX_TERMS {
                    return None;
                }
                nodes.push(at);
                stack.push((b, !negative, false));
                stack.push((a, negative, false));
            }
            _ => {
                terms.push(term(program, facts, at, negative));
                if terms.len() > MAX_TERMS {
                    return None;
                }
            }
        }
    }
    Some((terms, nodes))
}

/// The factors of the term `id` (negated if `negative`): through single-use
/// per-call `*` and `-`, up to [`MAX_FACTORS`].
fn term(program: &Program, facts: &Facts, id: Id, negative: bool) -> Term {
    let mut out = Term {
        negative,
        factors: Vec::new(),
        top: id,
        subtracted: negative,
        shared: !facts.single_use(id),
    };
    // The term's own product even if something else reads it too (it stays
    // for that; whether the sweep pays is checked on the whole program),
    // the products below it only if nothing else reads them.
    let mut stack = vec![(id, true)];
    while let Some((at, top)) = stack.pop() {
        let room = out.factors.len() + stack.len() < MAX_FACTORS;
        let per_call = !facts.is_fixed(at) && room;
        let inner = (top || facts.single_use(at)) && per_call;
        match program.nodes()[at] {
            // A square of a per-call value counts as its two factors even
            // when other values read it too (the rotor speeds' `n * n` are
            // in the drag as well): `a*n^2 + b*n*v` is then `n*(a*n + b*v)`,
            // the Horner form, and the square stays for its other readers.
            Node::Mul(a, b) if inner || (per_call && a == b) => {
                stack.push((b, false));
                stack.push((a, false));
            }
            Node::Neg(a) if inner => {
                out.negative = !out.negative;
                stack.push((a, false));
            }
            _ => out.factors.push(at),
        }
    }
    out
}

/// Whether two of `terms` are the same product with opposite signs. Such a
/// sum is left as it is: rebuilt from its terms it could read `x - x`,
/// which is not `0` (NaN for an infinite `x`) and so stays, computed.
fn cancelling(terms: &[Term]) -> bool {
    let sorted: Vec<Vec<Id>> = terms
        .iter()
        .map(|t| {
            let mut factors = t.factors.clone();
            factors.sort_unstable();
            factors
        })
        .collect();
    terms.iter().enumerate().any(|(i, t)| {
        terms
            .iter()
            .zip(&sorted)
            .skip(i + 1)
            .any(|(other, factors)| other.negative != t.negative && sorted.get(i) == Some(factors))
    })
}

/// The per-call factor most terms of two or more factors share (two at
/// least) and how many share it.
fn common_factor(facts: &Facts, shape: &NodeMap<u64>, terms: &[Term]) -> Option<(Id, usize)> {
    let mut candidates: Vec<Id> = terms
        .iter()
        .flat_map(|t| t.factors.iter().copied())
        .filter(|&f| !facts.is_fixed(f))
        .collect();
    // By the expression each computes, not by node order: which factor is
    // taken out on a tie does not change when an edit elsewhere moves the
    // nodes.
    candidates.sort_unstable_by_key(|&f| (shape[f], f));
    candidates.dedup();
    // The most terms; on a tie, the most terms that nothing else reads
    // (taking a factor out of a shared product keeps that product for its
    // other readers: `a*n^2 - b*n*v + c*v^2` with `c*v^2` shared by four
    // rotors becomes `n*(a*n - b*v) + c*v^2`, not `v*(c*v - b*n) + a*n^2`).
    let mut best: Option<(Id, (usize, usize))> = None;
    for candidate in candidates {
        // Terms that are the factor alone gain nothing from it.
        let with: Vec<&Term> = terms
            .iter()
            .filter(|t| t.factors.len() >= 2 && t.factors.contains(&candidate))
            .collect();
        let score = (with.len(), with.iter().filter(|t| !t.shared).count());
        if score.0 >= 2 && best.is_none_or(|(_, most)| score > most) {
            best = Some((candidate, score));
        }
    }
    best.map(|(id, (count, _))| (id, count))
}

/// The product of `factors` (new ids), left to right, or `None` for none;
/// a factor that occurs twice as its square, where the first stood (so
/// that `a * n * n` reads the square `n * n` the other readers of `n^2`
/// share, instead of two multiplications of its own).
fn product(b: &mut Builder, factors: impl IntoIterator<Item = Id>) -> Option<Id> {
    let mut factors: Vec<Option<Id>> = factors.into_iter().map(Some).collect();
    for k in 0..factors.len() {
        let Some(f) = factors[k] else {
            continue;
        };
        let twin = factors
            .iter()
            .skip(k + 1)
            .position(|&other| other == Some(f));
        if let Some(offset) = twin {
            let square = simplify(b, Node::Mul(f, f));
            factors[k] = Some(square);
            factors[k + 1 + offset] = None;
        }
    }
    let mut value = None;
    for f in factors.into_iter().flatten() {
        value = Some(match value {
            None => f,
            Some(v) => simplify(b, Node::Mul(v, f)),
        });
    }
    value
}

/// `a ± b` for signed values, keeping the sign of `a`.
fn combine(b: &mut Builder, (negative, a): (bool, Id), (other, c): (bool, Id)) -> (bool, Id) {
    let node = if negative == other {
        Node::Add(a, c)
    } else {
        Node::Sub(a, c)
    };
    (negative, simplify(b, node))
}

/// The signed sum of `values`, left to right.
fn signed_sum(b: &mut Builder, values: Vec<(bool, Id)>) -> Option<(bool, Id)> {
    let mut values = values.into_iter();
    let first = values.next()?;
    Some(values.fold(first, |acc, value| combine(b, acc, value)))
}

/// One sweep: every sum with a shared per-call factor, rewritten.
fn sweep(program: &Program) -> Program {
    let facts = Facts::of(program);
    let shape = shapes(program);
    let live = program.live();
    let mut plans: NodeMap<Option<(Vec<Term>, Id)>> = program.map(|_| None);
    let mut inside = program.map(|_| false);
    for id in program.nodes().ids().rev() {
        let candidate = live[id]
            && !inside[id]
            && !facts.is_fixed(id)
            && matches!(program.nodes()[id], Node::Add(..) | Node::Sub(..));
        if !candidate {
            continue;
        }
        let Some((terms, nodes)) = sum(program, &facts, id) else {
            continue;
        };
        if cancelling(&terms) {
            continue;
        }
        let Some((factor, _)) = common_factor(&facts, &shape, &terms) else {
            continue;
        };
        for node in nodes {
            inside[node] = true;
        }
        plans[id] = Some((terms, factor));
    }
    rebuild("common_factors", program, |b, old, node, new_of| {
        match plans[old].clone() {
            Some((terms, factor)) => {
                let new = |id: Id| new_of[id];
                let one = b.constant(1.0);
                let (mut with, mut without) = (Vec::new(), Vec::new());
                // Where the shared product goes among the other terms: where
                // the first term that had the factor stood.
                let mut at = None;
                for t in &terms {
                    let position = t.factors.iter().position(|&f| f == factor);
                    let rest = t
                        .factors
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| Some(k) != position)
                        .map(|(_, &f)| new(f));
                    let value = product(b, rest).unwrap_or(one);
                    if position.is_some() {
                        at.get_or_insert(without.len());
                        with.push((t.negative, value));
                    } else {
                        without.push((t.negative, value));
                    }
                }
                match signed_sum(b, with) {
                    Some((negative, inner)) => {
                        let shared = simplify(b, Node::Mul(inner, new(factor)));
                        without.insert(at.unwrap_or(0).min(without.len()), (negative, shared));
                        // A positive term first, if there is one: `b - a`
                        // rather than `-(a - b)`.
                        if let Some(k) = without.iter().position(|&(negative, _)| !negative) {
                            let first = without.remove(k);
                            without.insert(0, first);
                        }
                        match signed_sum(b, without) {
                            Some((true, value)) => simplify(b, Node::Neg(value)),
                            Some((false, value)) => value,
                            None => simplify(b, node),
                        }
                    }
                    None => simplify(b, node),
                }
            }
            None => simplify(b, node),
        }
    })
}

/// The operations `program` leaves per call once hoisted: what both passes
/// of this module must lower to keep a rewrite.
fn per_call_cost(program: &Program) -> usize {
    super::Counts::of(&super::split(program).per_call).total
}

/// `program` with the shared per-call factors of its sums taken out, sweep
/// after sweep while that saves per-call work (at most `MAX_SWEEPS`).
#[must_use]
pub fn common_factors(program: &Program) -> Program {
    let mut current = program.clone();
    let mut cost = per_call_cost(&current);
    for _ in 0..MAX_SWEEPS {
        let next = super::cleanup(&sweep(&current));
        let next_cost = per_call_cost(&next);
        // A term's product that something else reads stays: a sweep that
        // takes a factor out of such terms may cost more than it saves.
        if next_cost >= cost {
            break;
        }
        (current, cost) = (next, next_cost);
    }
    current
}

/// The most sweeps of [`common_factors`]; two or three reach the fixed point.
const MAX_SWEEPS: usize = 8;

#[cfg(test)]
mod tests;
