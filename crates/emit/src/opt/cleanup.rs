//! Clean-up: constant folding, exact algebraic identities, exact divisions
//! by powers of two, merging of identical nodes (hash-consing, with `+` and
//! `*` operands ordered) and removal of dead values.
//!
//! Every rewrite here is exact: the program computes the same bits for
//! every input (a NaN may come out as another NaN: IEEE and Rust leave the
//! sign and payload of a NaN result unspecified anyway). So these rewrites
//! are absent on purpose:
//!
//! - `a + 0` -> `a`: wrong for `a = -0.0` (`-0.0 + 0.0` is `+0.0`);
//! - `a * 0` -> `0`: wrong for infinite, NaN and negative `a`;
//! - `-(a - b)` -> `b - a`: wrong when `a == b` (`-(+0)` is `-0`);
//! - folding transcendental functions (`sin`, `exp`, `pow`, ...) of
//!   constants: the printed code calls the `math` module, which may be
//!   `libm` and differ from `std` in the last bit. Such a value is fixed
//!   per model and parameter hoisting moves it into the prepare step, so
//!   folding would save nothing per call. `fmin`/`fmax` are not folded
//!   either: Rust lets them return either zero for `(0.0, -0.0)`.

use crate::ir::Op;

use super::builder::{Builder, rebuild};
use super::eval::apply;
use super::ids::Id;
use super::program::{Node, Program};

/// One clean-up sweep over `program`: every node simplified, identical nodes
/// merged, dead values removed.
#[must_use]
pub fn cleanup(program: &Program) -> Program {
    rebuild("cleanup", program, |b, _, node, _| simplify(b, node))
}

/// The id of `node` (operands already built in `b`), simplified.
pub(crate) fn simplify(b: &mut Builder, node: Node) -> Id {
    if let Some(value) = fold(b, &node) {
        return b.constant(value);
    }
    let neg = |b: &Builder, id: Id| match b.node(id) {
        Node::Neg(x) => Some(x),
        _ => None,
    };
    match node {
        // -(-a) = a
        Node::Neg(a) => {
            if let Some(x) = neg(b, a) {
                return x;
            }
        }
        // a - (-b) = a + b
        Node::Sub(a, c) => {
            if let Some(y) = neg(b, c) {
                return simplify(b, Node::Add(a, y));
            }
        }
        // a + (-b) = a - b; (-a) + b = b - a
        Node::Add(a, c) => {
            if let Some(y) = neg(b, c) {
                return simplify(b, Node::Sub(a, y));
            }
            if let Some(x) = neg(b, a) {
                return simplify(b, Node::Sub(c, x));
            }
        }
        Node::Mul(a, c) => {
            for (x, k) in [(a, c), (c, a)] {
                match b.constant_of(k) {
                    // a * 1 = a
                    Some(1.0) => return x,
                    // a * -1 = -a
                    Some(-1.0) => return simplify(b, Node::Neg(x)),
                    // (-a) * k = a * (-k)
                    Some(k) => {
                        if let Some(y) = neg(b, x) {
                            let minus_k = b.constant(-k);
                            return simplify(b, Node::Mul(y, minus_k));
                        }
                    }
                    None => {}
                }
            }
            // (-a) * (-b) = a * b
            if let (Some(x), Some(y)) = (neg(b, a), neg(b, c)) {
                return simplify(b, Node::Mul(x, y));
            }
        }
        Node::Div(a, c) => {
            match b.constant_of(c) {
                // a / 1 = a
                Some(1.0) => return a,
                // a / -1 = -a
                Some(-1.0) => return simplify(b, Node::Neg(a)),
                Some(k) => {
                    // a / 2^k = a * 2^-k, exactly when 2^-k is a number.
                    if let Some(reciprocal) = exact_reciprocal(k) {
                        let r = b.constant(reciprocal);
                        return simplify(b, Node::Mul(a, r));
                    }
                    // (-a) / k = a / (-k)
                    if let Some(x) = neg(b, a) {
                        let minus_k = b.constant(-k);
                        return simplify(b, Node::Div(x, minus_k));
                    }
                }
                None => {}
            }
            // 1 / a is the reciprocal node, so that `div(1, a)` and `inv(a)` merge.
            if b.constant_of(a) == Some(1.0) {
                return simplify(b, Node::Recip(c));
            }
            // (-a) / (-b) = a / b
            if let (Some(x), Some(y)) = (neg(b, a), neg(b, c)) {
                return simplify(b, Node::Div(x, y));
            }
        }
        Node::Call1(Op::Sin, a) => return b.intern(Node::Sin(a)),
        Node::Call1(Op::Cos, a) => return b.intern(Node::Cos(a)),
        _ => {}
    }
    b.intern(node)
}

/// The value of `node` if its operands are constants and its arithmetic is
/// exact or correctly rounded on every target (see the module doc).
fn fold(b: &Builder, node: &Node) -> Option<f64> {
    let foldable = match node {
        Node::Add(..)
        | Node::Sub(..)
        | Node::Mul(..)
        | Node::Div(..)
        | Node::Neg(_)
        | Node::Recip(_)
        | Node::Sign(_) => true,
        Node::Call1(op, _) => matches!(op, Op::Sqrt | Op::Fabs | Op::Floor | Op::Ceil),
        Node::Call2(op, ..) => *op == Op::Copysign,
        Node::Input { .. } | Node::Const(_) | Node::Sin(_) | Node::Cos(_) => false,
    };
    let constants: Option<Vec<f64>> = node
        .operands()
        .into_iter()
        .map(|id| b.constant_of(id))
        .collect();
    let constants = constants?;
    if !foldable {
        return None;
    }
    let operands: Vec<Id> = node.operands().into_iter().collect();
    Some(apply(node, |id| {
        let k = operands
            .iter()
            .position(|&o| o == id)
            .unwrap_or_else(|| panic!("cleanup: node {id} is not an operand of {node:?}"));
        constants[k]
    }))
}

/// `1 / k` when `k` is a power of two whose reciprocal is a number too (so
/// `a / k` and `a * (1 / k)` are the same real number, rounded once).
pub(crate) fn exact_reciprocal(k: f64) -> Option<f64> {
    let reciprocal = 1.0 / k;
    (is_power_of_two(k) && is_power_of_two(reciprocal)).then_some(reciprocal)
}

/// Whether `x` is `±2^e` for some integer `e` (subnormal powers included).
fn is_power_of_two(x: f64) -> bool {
    if !x.is_finite() || x == 0.0 {
        return false;
    }
    let bits = x.to_bits() & !(1 << 63);
    let exponent = bits >> 52;
    let mantissa = bits & ((1 << 52) - 1);
    if exponent == 0 {
        mantissa.is_power_of_two()
    } else {
        mantissa == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::builder::prune;
    use crate::opt::eval::eval;
    use crate::opt::ids::NodeMap;
    use crate::opt::program::InputKind;
    use crate::opt::sexpr::Notation;

    /// Programs of the per-call inputs `x`, `y`.
    fn notation() -> Notation {
        Notation::new("(x y)")
    }

    /// `program` cleaned up, after checking that it is exact: the same bits
    /// at awkward points.
    fn clean(program: &Program) -> Program {
        let cleaned = cleanup(program);
        for (x, y) in [
            (0.3, -0.7),
            (-0.0, 0.0),
            (0.0, -0.0),
            (f64::INFINITY, 1e-310),
        ] {
            let want = eval(program, &[&[x, y]]);
            let got = eval(&cleaned, &[&[x, y]]);
            let (w, g) = (want[0][0], got[0][0]);
            assert!(
                w.to_bits() == g.to_bits() || (w.is_nan() && g.is_nan()),
                "at ({x}, {y}): {g} vs {w}"
            );
        }
        cleaned
    }

    /// Cleaning `text` up gives the nodes of `want`, in its order: identical
    /// nodes merged, dead ones (an unread `y`) dropped.
    #[track_caller]
    fn assert_cleans(text: &str, want: &str) {
        let n = notation();
        let cleaned = clean(&n.program(text));
        let want = prune(n.program(want));
        assert_eq!(n.print(&cleaned), n.print(&want), "{text}");
        assert_eq!(cleaned.nodes(), want.nodes(), "{text}");
    }

    #[test]
    fn constants_fold_with_f64_semantics() {
        let folded = -(5.0_f64 / 3.0).sqrt();
        assert_cleans("(neg (sqrt (/ (+ 2 3) 3)))", &format!("{folded:?}"));
        // -0.0 stays -0.0; 0 * inf folds to NaN, as computed.
        assert_cleans("(neg 0)", "-0.0");
    }

    #[test]
    fn transcendental_functions_of_constants_are_left_for_hoisting() {
        assert_cleans("(sin 1)", "(sin 1)");
        assert_cleans("(fmin 0 -0)", "(fmin 0 -0)");
    }

    #[test]
    fn negations_fold_exactly() {
        assert_cleans("(- x (neg y))", "(+ x y)");
        assert_cleans("(neg (neg x))", "x");
        assert_cleans("(+ x (neg y))", "(- x y)");
        assert_cleans("(+ (neg x) y)", "(- y x)");
        assert_cleans("(* (neg x) (neg y))", "(* x y)");
        assert_cleans("(/ (neg x) (neg y))", "(/ x y)");
        assert_cleans("(* (neg x) 3)", "(* x -3)");
    }

    #[test]
    fn units_and_minus_units() {
        for (k, want) in [("1", "x"), ("-1", "(neg x)")] {
            assert_cleans(&format!("(* x {k})"), want);
            assert_cleans(&format!("(* {k} x)"), want);
            assert_cleans(&format!("(/ x {k})"), want);
        }
        // 1 / x is the reciprocal.
        assert_cleans("(/ 1 x)", "(recip x)");
    }

    #[test]
    fn signed_zero_and_zero_products_are_not_simplified() {
        assert_cleans("(+ x 0)", "(+ x 0)");
        assert_cleans("(* x 0)", "(* x 0)");
        assert_cleans("(neg (- x y))", "(neg (- x y))");
    }

    #[test]
    fn divisions_by_powers_of_two_become_exact_products() {
        for (k, r) in [
            (2.0, 0.5),
            (-0.25, -4.0),
            (2f64.powi(1023), 2f64.powi(-1023)),
        ] {
            assert_cleans(&format!("(/ x {k:?})"), &format!("(* x {r:?})"));
        }
        // 3 is no power of two; the reciprocal of 2^-1074 overflows; 0 and
        // inf have none.
        for k in [3.0, 5e-324, 0.0, f64::INFINITY] {
            let text = format!("(/ x {k:?})");
            assert_cleans(&text, &text);
        }
    }

    #[test]
    fn identical_nodes_and_constants_merge() {
        // Two constants 0.5, `x * 0.5` and `0.5 * x`, `cos` and the call of
        // `cos`: built by hand, since the notation merges what it reads.
        let mut nodes = NodeMap::new();
        let x = nodes.push(Node::Input { input: 0, index: 0 });
        let [half, other_half] = [0.5; 2].map(|k| nodes.push(Node::constant(k)));
        let product = nodes.push(Node::Mul(x, half));
        let reversed = nodes.push(Node::Mul(other_half, x));
        let cos = nodes.push(Node::Cos(product));
        let call = nodes.push(Node::Call1(Op::Cos, reversed));
        let difference = nodes.push(Node::Sub(cos, call));
        // `(call cos ..)` is no well-formed node: unchecked.
        let program =
            Program::unchecked(nodes, vec![vec![difference]], vec![InputKind::PerCall(2)]);
        let n = notation();
        assert_eq!(
            n.print(&program),
            "(- (cos (* x 0.5)) (call cos (* 0.5 x)))"
        );
        assert_eq!(
            n.print_nodes(&clean(&program)),
            [
                "x",
                "0.5",
                "(* x 0.5)",
                "(cos (* x 0.5))",
                "(- (cos (* x 0.5)) (cos (* x 0.5)))"
            ]
        );
    }

    #[test]
    fn powers_of_two_are_recognised() {
        for x in [
            1.0,
            2.0,
            0.5,
            -8.0,
            5e-324,
            2f64.powi(-1030),
            2f64.powi(1023),
        ] {
            assert!(is_power_of_two(x), "{x}");
        }
        for x in [0.0, -0.0, 3.0, 0.75, f64::INFINITY, f64::NAN, 1.5e-323] {
            assert!(!is_power_of_two(x), "{x}");
        }
    }
}
