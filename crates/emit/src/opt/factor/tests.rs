//! Tests of the common-factor passes, in the s-expression notation of
//! `opt::sexpr`.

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

/// Checks the values of `q`, a rewrite of `p`, against `p`'s bound at
/// a few points (the parameter small and positive, then large and
/// negative).
fn assert_within_bound(p: &Program, q: &Program) {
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
fn built(nodes: NodeMap<Node>, output: Id) -> Program {
    let inputs = vec![InputKind::PerCall(5), InputKind::Parameter(1)];
    Program::new(nodes, vec![vec![output]], inputs).expect("a valid program")
}

/// Nodes of `x0`, `x1` and `p`, and their ids.
fn leaves() -> (NodeMap<Node>, [Id; 3]) {
    let mut nodes = NodeMap::new();
    let x0 = nodes.push(Node::Input { input: 0, index: 0 });
    let x1 = nodes.push(Node::Input { input: 0, index: 1 });
    let p = nodes.push(Node::Input { input: 1, index: 0 });
    (nodes, [x0, x1, p])
}

#[test]
fn a_deep_product_beside_the_scale_is_no_deep_recursion() {
    // P * (chain * P + x1 * P), chain = ((x0 * x1) * x1) * ... 200,000
    // deep, each product read once: the walk to the per-model factor
    // stays shallow, no stack overflow.
    let (mut nodes, [x0, x1, p]) = leaves();
    let mut chain = x0;
    for _ in 0..200_000 {
        chain = nodes.push(Node::Mul(chain, x1));
    }
    let scaled = nodes.push(Node::Mul(chain, p));
    let other = nodes.push(Node::Mul(x1, p));
    let sum = nodes.push(Node::Add(scaled, other));
    let out = nodes.push(Node::Mul(p, sum));
    let p = built(nodes, out);
    let q = common_factors(&distribute_scales(&p));
    assert!(per_call(&q).total <= per_call(&p).total);
}

#[test]
fn long_sums_are_left_alone_quickly() {
    // (((x0 * x1 + x0 * x1) + x0 * x1) + ...): 100 000 terms, no stack
    // overflow and no quadratic walk; past MAX_TERMS nothing changes
    // but the last few terms.
    let (mut nodes, [x0, x1, _]) = leaves();
    let mut last = nodes.push(Node::Mul(x0, x1));
    nodes.push(Node::Mul(x1, x0));
    for _ in 0..100_000 {
        let term = nodes.push(Node::Mul(x0, x1));
        last = nodes.push(Node::Add(last, term));
    }
    let p = cleanup(&built(nodes, last));
    let q = common_factors(&p);
    assert!(Counts::of(&q).total <= Counts::of(&p).total);
}
