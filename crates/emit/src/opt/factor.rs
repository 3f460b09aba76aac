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
use super::program::{Id, Node, Program};
use super::reassociate::shapes;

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
    fixed: Vec<bool>,
    /// Uses by live nodes, plus one per output entry.
    uses: Vec<usize>,
}

impl Facts {
    fn of(program: &Program) -> Facts {
        let mut uses = program.use_counts();
        for &id in program.outputs.iter().flatten() {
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
        match program.nodes[at] {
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
        match program.nodes[at] {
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
fn common_factor(facts: &Facts, shape: &[u64], terms: &[Term]) -> Option<(Id, usize)> {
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
    let mut plans: Vec<Option<(Vec<Term>, Id)>> = vec![None; program.nodes.len()];
    let mut inside = vec![false; program.nodes.len()];
    for id in (0..program.nodes.len()).rev() {
        let candidate = live[id]
            && !inside[id]
            && !facts.is_fixed(id)
            && matches!(program.nodes[id], Node::Add(..) | Node::Sub(..));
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
    let rewritten = rebuild(program, |b, old, node, new_of| {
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
    });
    debug_assert_eq!(rewritten.check(), Ok(()));
    rewritten
}

/// One sweep of [`distribute_scales`]: every `s * sum` rewritten.
fn distribute_sweep(program: &Program) -> Program {
    let facts = Facts::of(program);
    let live = program.live();
    // At `s * sum`: the terms of the sum and the scale `s`.
    let mut plans: Vec<Option<(Vec<Term>, Id)>> = vec![None; program.nodes.len()];
    let mut inside = vec![false; program.nodes.len()];
    for id in (0..program.nodes.len()).rev() {
        let Node::Mul(a, b) = program.nodes[id] else {
            continue;
        };
        if !live[id] || inside[id] || facts.is_fixed(id) {
            continue;
        }
        let (scale, summed) = if facts.is_fixed(a) { (a, b) } else { (b, a) };
        let is_sum = matches!(program.nodes[summed], Node::Add(..) | Node::Sub(..));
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
    let rewritten = rebuild(program, |b, old, node, new_of| {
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
    });
    debug_assert_eq!(rewritten.check(), Ok(()));
    rewritten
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
        match self.program.nodes[at] {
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
fn drop_costly_plans(facts: &Facts, plans: &mut [Option<(Vec<Term>, Id)>]) {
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

/// The operations `program` leaves per call once hoisted: what both passes
/// of this module must lower to keep a rewrite.
fn per_call_cost(program: &Program) -> usize {
    super::Counts::of(&super::split(program).per_call).total
}

/// `program` with each per-model scale of a sum that only it reads
/// multiplied into the sum's terms instead, `s * (a*x + b*y)` as
/// `(s*a)*x + (s*b)*y` (every term must have a per-model factor to take
/// `s`; the products `s*a` are prepared): the per-call multiplication by
/// `s` goes. The rotor polynomials are such sums, `rho*D^4*(CT0*n^2 +
/// CT1*n*V/D + CT2*(V/D)^2)`; with `s` inside, [`common_factors`] takes `n`
/// out of the first two terms and `(s*CT1/D)*V` is shared by the four
/// rotors. Kept only while it saves per-call work, like [`common_factors`].
///
/// This changes rounding like [`common_factors`]: each term's product has
/// one factor more (at most 8), the sum is rounded before the scaling no
/// more; within `2 (T + K) u` of the terms' magnitudes, which
/// [`super::SUM_BUDGET`] per addition of the reference covers.
#[must_use]
pub fn distribute_scales(program: &Program) -> Program {
    let cost = per_call_cost(program);
    let next = super::cleanup(&distribute_sweep(program));
    if per_call_cost(&next) < cost {
        next
    } else {
        program.clone()
    }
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
mod tests {
    use super::*;
    use crate::opt::accuracy::{Budget, PRODUCT_BUDGET, SUM_BUDGET};
    use crate::opt::cleanup;
    use crate::opt::counts::Counts;
    use crate::opt::enclose::enclose;
    use crate::opt::eval::eval;
    use crate::opt::program::InputKind;
    use crate::opt::sexpr::Notation;

    /// Per-call inputs `a` to `e`, the parameter `p`.
    fn notation() -> Notation {
        Notation::new("(a b c d e) (param p)")
    }

    fn program(text: &str) -> Program {
        notation().program(text)
    }

    fn print(program: &Program) -> String {
        notation().print(program)
    }

    /// Checks `q`, a rewrite of `p`, and its values against `p`'s bound at
    /// a few points (the parameter small and positive, then large and
    /// negative).
    fn assert_within_bound(p: &Program, q: &Program) {
        assert_eq!(q.check(), Ok(()));
        let budget = Budget {
            product: PRODUCT_BUDGET,
            sum: SUM_BUDGET,
            ..Budget::EXACT
        };
        for (xs, parameter) in [
            ([0.3, -1.7, 2.5, 0.9, -4.0], 0.75),
            ([1e10, 3e-7, -4.0, 1.0, 1.0 + 1e-15], -3.0e5),
        ] {
            let inputs: [&[f64]; 2] = [&xs, &[parameter]];
            for (value, bound) in eval(q, &inputs)[0]
                .iter()
                .zip(&enclose(p, &inputs, &budget)[0])
            {
                assert!(bound.contains(*value), "{value:e} outside {bound:?}");
            }
        }
    }

    /// The rewritten program's counts, after checking it.
    fn rewritten(p: &Program) -> Counts {
        let q = common_factors(p);
        assert_within_bound(p, &q);
        Counts::of(&q)
    }

    #[test]
    fn a_factor_shared_by_terms_is_taken_out() {
        // a + (b * c) * d + (e * c) * a -> a + c * (b * d + e * a)
        let before = program("(+ (+ a (* (* b c) d)) (* (* e c) a))");
        assert_eq!(Counts::of(&before).to_string(), "total 6: add 2, mul 4");
        assert_eq!(rewritten(&before).to_string(), "total 5: add 2, mul 3");
        assert_eq!(
            print(&common_factors(&before)),
            "(+ a (* c (+ (* b d) (* a e))))"
        );
        // Signs: c * a - (b * c) -> c * (a - b); -(a * c) - b * c -> -(c * (a + b)).
        let difference = program("(- (* c a) (* b c))");
        assert_eq!(rewritten(&difference).to_string(), "total 2: mul 1, sub 1");
        assert_eq!(print(&common_factors(&difference)), "(* c (- a b))");
        let negated = program("(- (neg (* a c)) (* b c))");
        assert_eq!(
            rewritten(&negated).to_string(),
            "total 3: add 1, mul 1, neg 1"
        );
        assert_eq!(print(&common_factors(&negated)), "(neg (* c (+ a b)))");
        // The shared product stands where its first term stood, a positive
        // term first: a*c - d - b*c -> c*(a - b) - d, not -(d - c*(a - b)).
        let placed = program("(- (- (* a c) d) (* b c))");
        assert_eq!(rewritten(&placed).to_string(), "total 3: mul 1, sub 2");
        assert_eq!(print(&common_factors(&placed)), "(- (* c (- a b)) d)");
    }

    #[test]
    fn per_model_factors_shared_values_and_lone_factors_stay() {
        // p * a + p * b: a per-model factor; c * a + c * b with c * a used
        // twice: no saving; a + b * a: nothing to save.
        for text in [
            "(+ (* p a) (* p b))",
            "(out (+ (* c a) (* c b)) (* c a))",
            "(+ a (* b a))",
        ] {
            let p = cleanup(&program(text));
            assert_eq!(common_factors(&p), p, "{text}");
        }
    }

    /// The counts of `p`'s per-call part, once hoisted.
    fn per_call(p: &Program) -> Counts {
        Counts::of(&crate::opt::split(p).per_call)
    }

    /// `distribute_scales` then `common_factors`, checked; the counts of
    /// the per-call part.
    fn distributed(p: &Program) -> Counts {
        let q = common_factors(&distribute_scales(p));
        assert_within_bound(p, &q);
        per_call(&q)
    }

    #[test]
    fn a_scale_goes_into_the_terms_of_its_sum() {
        // (p * p) * (p * a + b * (p * c)): the scale p * p joins each
        // term's per-model factor (prepared), the multiplication by it goes.
        let before = cleanup(&program("(* (* p p) (+ (* p a) (* b (* p c))))"));
        assert_eq!(per_call(&before).to_string(), "total 5: add 1, mul 4");
        assert_eq!(distributed(&before).to_string(), "total 4: add 1, mul 3");
        // Both terms' per-model factors are p * (p * p), prepared as `k`.
        let q = common_factors(&distribute_scales(&before));
        assert_eq!(
            Notation::new("(a b c d e) (param p) (param k)").print(&crate::opt::split(&q).per_call),
            "(+ (* a k) (* b (* c k)))"
        );
    }

    #[test]
    fn a_scaled_quadratic_becomes_horner_form() {
        // With a the rotor speed and b the airspeed: p * (p*a*a - (a*p)*b +
        // p*b*b) is a * (P*a - P*b) + P*b*b with P = p*p prepared.
        let before = cleanup(&program(
            "(* p (+ (- (* p (* a a)) (* (* a p) b)) (* p (* b b))))",
        ));
        // a*a, p*a*a, a*p, *b, -, b*b, p*b*b, +, p*(...)
        assert_eq!(
            per_call(&before).to_string(),
            "total 9: add 1, mul 7, sub 1"
        );
        let after = common_factors(&distribute_scales(&before));
        assert_within_bound(&before, &after);
        // P*a, P*b, -, a*(...), b*b, P*b*b, + (clean-up orders the sum's
        // operands).
        assert_eq!(
            print(&crate::opt::split(&after).per_call),
            "(+ (* (* b b) (input 2 0)) (* a (- (* a (input 2 0)) (* b (input 2 0)))))"
        );
    }

    #[test]
    fn a_square_read_elsewhere_stays_when_horner_form_saves_nothing() {
        // The same sum with a*a also an output: taking `a` out costs as
        // much as the square it leaves (8 operations either way), so the
        // sum keeps its terms, P*(a*a) reading the shared square.
        let before = cleanup(&program(
            "(out (* p (+ (- (* p (* a a)) (* (* a p) b)) (* p (* b b)))) (* a a))",
        ));
        let after = common_factors(&distribute_scales(&before));
        assert_within_bound(&before, &after);
        assert_eq!(per_call(&after).to_string(), "total 8: add 1, mul 6, sub 1");
        assert_eq!(
            print(&crate::opt::split(&after).per_call),
            "(out (+ (* (* b b) (input 2 0)) (- (* (* a a) (input 2 0)) (* b (* a (input 2 0))))) (* a a))"
        );
    }

    #[test]
    fn scales_stay_where_a_term_is_read_elsewhere_or_terms_cancel() {
        // p * (p*a + p*b) with p*b also an output: scaling it would add a
        // multiplication for the output's sake; p * (p*a - a*p + b*p):
        // rebuilt, the sum would compute `x - x`.
        for text in [
            "(out (* p (+ (* p a) (* p b))) (* p b))",
            "(* p (+ (- (* p a) (* a p)) (* b p)))",
        ] {
            let p = cleanup(&program(text));
            assert_eq!(distribute_scales(&p), p, "{text}");
        }
    }

    /// A program of hand-built `nodes` over inputs `a` to `e` and `p`,
    /// for the stress tests, whose programs are loops, not text.
    fn built(nodes: Vec<Node>, output: Id) -> Program {
        Program {
            nodes,
            outputs: vec![vec![output]],
            inputs: vec![InputKind::PerCall(5), InputKind::Parameter(1)],
        }
    }

    fn x(index: usize) -> Node {
        Node::Input { input: 0, index }
    }

    const P: Node = Node::Input { input: 1, index: 0 };

    #[test]
    fn a_deep_product_beside_the_scale_is_no_deep_recursion() {
        // P * (chain * P + x1 * P), chain = ((x0 * x1) * x1) * ... 200,000
        // deep, each product read once: the walk to the per-model factor
        // stays shallow, no stack overflow.
        let mut nodes = vec![x(0), x(1), P];
        let mut chain = 0;
        for _ in 0..200_000 {
            nodes.push(Node::Mul(chain, 1));
            chain = nodes.len() - 1;
        }
        let n = nodes.len();
        nodes.extend([
            Node::Mul(chain, 2),
            Node::Mul(1, 2),
            Node::Add(n, n + 1),
            Node::Mul(2, n + 2),
        ]);
        let p = built(nodes, n + 3);
        let q = common_factors(&distribute_scales(&p));
        assert_eq!(q.check(), Ok(()));
        assert!(per_call(&q).total <= per_call(&p).total);
    }

    #[test]
    fn long_sums_are_left_alone_quickly() {
        // (((x0 * x1 + x0 * x1) + x0 * x1) + ...): 100 000 terms, no stack
        // overflow and no quadratic walk; past MAX_TERMS nothing changes
        // but the last few terms.
        let mut nodes = vec![x(0), x(1), Node::Mul(0, 1), Node::Mul(1, 0)];
        let mut last = 2;
        for _ in 0..100_000 {
            nodes.push(Node::Mul(0, 1));
            let term = nodes.len() - 1;
            nodes.push(Node::Add(last, term));
            last = nodes.len() - 1;
        }
        let p = cleanup(&built(nodes, last));
        let q = common_factors(&p);
        assert_eq!(q.check(), Ok(()));
        assert!(Counts::of(&q).total <= Counts::of(&p).total);
    }
}
