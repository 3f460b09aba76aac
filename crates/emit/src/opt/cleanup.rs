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
use super::program::{Id, Node, Program};

/// One clean-up sweep over `program`: every node simplified, identical nodes
/// merged, dead values removed.
#[must_use]
pub fn cleanup(program: &Program) -> Program {
    let cleaned = rebuild(program, |b, _, node, _| simplify(b, node));
    debug_assert_eq!(cleaned.check(), Ok(()));
    cleaned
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
        operands
            .iter()
            .position(|&o| o == id)
            .and_then(|i| constants.get(i))
            .copied()
            .unwrap_or(f64::NAN)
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
    use crate::opt::eval::eval;
    use crate::opt::program::InputKind;

    /// Builds `x`, `y` (inputs) and whatever `body` adds, cleans it up.
    fn clean(body: impl FnOnce(&mut Vec<Node>) -> Id) -> Program {
        let mut nodes = vec![
            Node::Input { input: 0, index: 0 },
            Node::Input { input: 0, index: 1 },
        ];
        let out = body(&mut nodes);
        let program = Program {
            nodes,
            outputs: vec![vec![out]],
            inputs: vec![InputKind::PerCall(2)],
        };
        let cleaned = cleanup(&program);
        // Exact: same bits at awkward points.
        for (x, y) in [
            (0.3, -0.7),
            (-0.0, 0.0),
            (0.0, -0.0),
            (f64::INFINITY, 1e-310),
        ] {
            let want = eval(&program, &[&[x, y]]);
            let got = eval(&cleaned, &[&[x, y]]);
            let (w, g) = (want[0][0], got[0][0]);
            assert!(
                w.to_bits() == g.to_bits() || (w.is_nan() && g.is_nan()),
                "at ({x}, {y}): {g} vs {w}"
            );
        }
        cleaned
    }

    fn push(nodes: &mut Vec<Node>, node: Node) -> Id {
        nodes.push(node);
        nodes.len() - 1
    }

    const X: Node = Node::Input { input: 0, index: 0 };
    const Y: Node = Node::Input { input: 0, index: 1 };

    #[test]
    fn constants_fold_with_f64_semantics() {
        let p = clean(|n| {
            let two = push(n, Node::constant(2.0));
            let three = push(n, Node::constant(3.0));
            let sum = push(n, Node::Add(two, three));
            let q = push(n, Node::Div(sum, three));
            let r = push(n, Node::Call1(Op::Sqrt, q));
            push(n, Node::Neg(r))
        });
        assert_eq!(p.nodes, [Node::constant(-(5.0_f64 / 3.0).sqrt())]);
        // -0.0 stays -0.0; 0 * inf folds to NaN, as computed.
        let p = clean(|n| {
            let zero = push(n, Node::constant(0.0));
            push(n, Node::Neg(zero))
        });
        assert_eq!(p.nodes, [Node::constant(-0.0)]);
    }

    #[test]
    fn transcendental_functions_of_constants_are_left_for_hoisting() {
        let p = clean(|n| {
            let one = push(n, Node::constant(1.0));
            push(n, Node::Sin(one))
        });
        assert_eq!(p.nodes, [Node::constant(1.0), Node::Sin(0)]);
        let p = clean(|n| {
            let zero = push(n, Node::constant(0.0));
            let minus_zero = push(n, Node::constant(-0.0));
            push(n, Node::Call2(Op::Fmin, zero, minus_zero))
        });
        assert_eq!(p.nodes.len(), 3);
    }

    #[test]
    fn negations_fold_exactly() {
        // a - (-b) -> a + b
        let p = clean(|n| {
            let minus_y = push(n, Node::Neg(1));
            push(n, Node::Sub(0, minus_y))
        });
        assert_eq!(p.nodes, [X, Y, Node::Add(0, 1)]);
        // -(-a) -> a
        let p = clean(|n| {
            let m = push(n, Node::Neg(0));
            push(n, Node::Neg(m))
        });
        assert_eq!(p.nodes, [X]);
        // a + (-b) -> a - b, (-a) + b -> b - a
        let p = clean(|n| {
            let minus_y = push(n, Node::Neg(1));
            push(n, Node::Add(0, minus_y))
        });
        assert_eq!(p.nodes, [X, Y, Node::Sub(0, 1)]);
        let p = clean(|n| {
            let minus_x = push(n, Node::Neg(0));
            push(n, Node::Add(minus_x, 1))
        });
        assert_eq!(p.nodes, [X, Y, Node::Sub(1, 0)]);
        // (-a) * (-b) -> a * b; (-a) / (-b) -> a / b
        let p = clean(|n| {
            let minus_x = push(n, Node::Neg(0));
            let minus_y = push(n, Node::Neg(1));
            push(n, Node::Mul(minus_x, minus_y))
        });
        assert_eq!(p.nodes, [X, Y, Node::Mul(0, 1)]);
        let p = clean(|n| {
            let minus_x = push(n, Node::Neg(0));
            let minus_y = push(n, Node::Neg(1));
            push(n, Node::Div(minus_x, minus_y))
        });
        assert_eq!(p.nodes, [X, Y, Node::Div(0, 1)]);
        // (-a) * 3 -> a * -3
        let p = clean(|n| {
            let minus_x = push(n, Node::Neg(0));
            let three = push(n, Node::constant(3.0));
            push(n, Node::Mul(minus_x, three))
        });
        assert_eq!(p.nodes, [X, Node::constant(-3.0), Node::Mul(0, 1)]);
    }

    #[test]
    fn units_and_minus_units() {
        for (k, want) in [(1.0, vec![X]), (-1.0, vec![X, Node::Neg(0)])] {
            let p = clean(|n| {
                let c = push(n, Node::constant(k));
                push(n, Node::Mul(0, c))
            });
            assert_eq!(p.nodes, want, "x * {k}");
            let p = clean(|n| {
                let c = push(n, Node::constant(k));
                push(n, Node::Mul(c, 0))
            });
            assert_eq!(p.nodes, want, "{k} * x");
            let p = clean(|n| {
                let c = push(n, Node::constant(k));
                push(n, Node::Div(0, c))
            });
            assert_eq!(p.nodes, want, "x / {k}");
        }
        // 1 / x is the reciprocal.
        let p = clean(|n| {
            let one = push(n, Node::constant(1.0));
            push(n, Node::Div(one, 0))
        });
        assert_eq!(p.nodes, [X, Node::Recip(0)]);
    }

    #[test]
    fn signed_zero_and_zero_products_are_not_simplified() {
        let p = clean(|n| {
            let zero = push(n, Node::constant(0.0));
            push(n, Node::Add(0, zero))
        });
        assert_eq!(p.nodes.len(), 3);
        let p = clean(|n| {
            let zero = push(n, Node::constant(0.0));
            push(n, Node::Mul(0, zero))
        });
        assert_eq!(p.nodes.len(), 3);
        let p = clean(|n| {
            let d = push(n, Node::Sub(0, 1));
            push(n, Node::Neg(d))
        });
        assert_eq!(p.nodes, [X, Y, Node::Sub(0, 1), Node::Neg(2)]);
    }

    #[test]
    fn divisions_by_powers_of_two_become_exact_products() {
        for (k, r) in [
            (2.0, 0.5),
            (-0.25, -4.0),
            (2f64.powi(1023), 2f64.powi(-1023)),
        ] {
            let p = clean(|n| {
                let c = push(n, Node::constant(k));
                push(n, Node::Div(0, c))
            });
            assert_eq!(p.nodes, [X, Node::constant(r), Node::Mul(0, 1)], "x / {k}");
        }
        // 3 is no power of two; the reciprocal of 2^-1074 overflows; 0 and
        // inf have none.
        for k in [3.0, 5e-324, 0.0, f64::INFINITY] {
            let p = clean(|n| {
                let c = push(n, Node::constant(k));
                push(n, Node::Div(0, c))
            });
            assert!(matches!(p.nodes.last(), Some(Node::Div(..))), "x / {k}");
        }
    }

    #[test]
    fn identical_nodes_and_constants_merge() {
        let p = clean(|n| {
            let a = push(n, Node::constant(0.5));
            let b = push(n, Node::constant(0.5));
            let s1 = push(n, Node::Mul(0, a));
            let s2 = push(n, Node::Mul(b, 0));
            let c1 = push(n, Node::Cos(s1));
            let c2 = push(n, Node::Call1(Op::Cos, s2));
            push(n, Node::Sub(c1, c2))
        });
        assert_eq!(
            p.nodes,
            [
                X,
                Node::constant(0.5),
                Node::Mul(0, 1),
                Node::Cos(2),
                Node::Sub(3, 3)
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
