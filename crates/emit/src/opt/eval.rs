//! The reference evaluator of a [`Program`], with the printer's semantics
//! and the transcendental functions of `std` (the crate's evaluator uses the
//! same ones).

use crate::ir::Op;

use super::ids::{Id, NodeMap};
use super::program::{Node, Program};

/// Evaluates `program` at `inputs` (one slice per input) and returns, per
/// output, the value of each structural non-zero.
///
/// `inputs` must hold every entry the program reads: a missing input or
/// entry panics, naming the node, the input and the entry.
#[must_use]
pub fn eval(program: &Program, inputs: &[&[f64]]) -> Vec<Vec<f64>> {
    let values = eval_nodes(program, inputs);
    program
        .outputs()
        .iter()
        .map(|entries| entries.iter().map(|&id| values[id]).collect())
        .collect()
}

/// The value of every node of `program` at `inputs`, in node order.
#[must_use]
pub fn eval_nodes(program: &Program, inputs: &[&[f64]]) -> NodeMap<f64> {
    let mut values: NodeMap<f64> = NodeMap::with_capacity(program.nodes().len());
    for node in program.nodes() {
        let value = match *node {
            Node::Input { input, index } => inputs
                .get(input)
                .and_then(|values| values.get(index))
                .copied()
                .unwrap_or_else(|| {
                    panic!(
                        "eval: node {} reads entry {index} of input {input}, which {}",
                        values.next_id(),
                        match inputs.get(input) {
                            Some(values) => format!("has {} entries", values.len()),
                            None => format!("is not given ({} inputs)", inputs.len()),
                        }
                    )
                }),
            _ => apply(node, |id| {
                *values.get(id).unwrap_or_else(|| {
                    panic!(
                        "eval: node {} reads node {id}, which is not earlier",
                        values.next_id()
                    )
                })
            }),
        };
        values.push(value);
    }
    values
}

/// The value of `node` given its operands' values by `at`; NaN for an
/// input (which has no operands to compute it from).
pub(crate) fn apply(node: &Node, at: impl Fn(Id) -> f64) -> f64 {
    match *node {
        Node::Input { .. } => f64::NAN,
        Node::Const(bits) => f64::from_bits(bits),
        Node::Add(a, b) => at(a) + at(b),
        Node::Sub(a, b) => at(a) - at(b),
        Node::Mul(a, b) => at(a) * at(b),
        Node::Div(a, b) => at(a) / at(b),
        Node::Neg(a) => -at(a),
        Node::Recip(a) => 1.0 / at(a),
        Node::Sin(a) => at(a).sin(),
        Node::Cos(a) => at(a).cos(),
        Node::Call1(op, a) => unary(op, at(a)),
        Node::Call2(op, a, b) => binary(op, at(a), at(b)),
        Node::Sign(a) => sign(at(a)),
    }
}

/// CasADi's sign: `-1` or `1`, and the argument itself for a zero or NaN.
pub(crate) fn sign(a: f64) -> f64 {
    if a > 0.0 {
        1.0
    } else if a < 0.0 {
        -1.0
    } else {
        a
    }
}

/// A one-argument `math` function; NaN for an op that is not one.
pub(crate) fn unary(op: Op, a: f64) -> f64 {
    match op {
        Op::Sqrt => a.sqrt(),
        Op::Exp => a.exp(),
        Op::Log => a.ln(),
        Op::Sin => a.sin(),
        Op::Cos => a.cos(),
        Op::Tan => a.tan(),
        Op::Asin => a.asin(),
        Op::Acos => a.acos(),
        Op::Atan => a.atan(),
        Op::Sinh => a.sinh(),
        Op::Cosh => a.cosh(),
        Op::Tanh => a.tanh(),
        Op::Fabs => a.abs(),
        Op::Floor => a.floor(),
        Op::Ceil => a.ceil(),
        _ => f64::NAN,
    }
}

/// A two-argument `math` function; NaN for an op that is not one.
pub(crate) fn binary(op: Op, a: f64, b: f64) -> f64 {
    match op {
        Op::Pow => a.powf(b),
        Op::Atan2 => a.atan2(b),
        Op::Fmin => a.min(b),
        Op::Fmax => a.max(b),
        Op::Copysign => a.copysign(b),
        Op::Hypot => a.hypot(b),
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::program::InputKind;
    use crate::opt::sexpr::Notation;

    #[test]
    fn every_node_kind_has_the_printers_meaning() {
        let p = Notation::new("(a b)").program(
            "(out (+ a b) (- a b) (* a b) (/ a b) (neg a) (recip b) (sin a) (cos a) (sqrt b) \
             (atan2 a b) (sign (neg a)) (sign a) -0 (sign -0))",
        );
        let (a, b) = (0.75_f64, 4.0_f64);
        let out = eval(&p, &[&[a, b]]);
        let want = [
            a + b,
            a - b,
            a * b,
            a / b,
            -a,
            0.25,
            a.sin(),
            a.cos(),
            2.0,
            a.atan2(b),
            -1.0,
            1.0,
            -0.0,
            -0.0,
        ];
        let got: Vec<u64> = out[0].iter().map(|v| v.to_bits()).collect();
        let want: Vec<u64> = want.iter().map(|v| v.to_bits()).collect();
        assert_eq!(got, want);
    }

    /// Reads entry 2 of input 1 (as node 3, after the entries before it).
    fn reads_entry_2_of_input_1() -> Program {
        Notation::new("(u) (a b c)").program("(out c (neg c))")
    }

    #[test]
    #[should_panic(
        expected = "eval: node 1 reads entry 0 of input 1, which is not given (1 inputs)"
    )]
    fn a_missing_input_panics_naming_it() {
        let _ = eval(&reads_entry_2_of_input_1(), &[&[1.0]]);
    }

    #[test]
    #[should_panic(expected = "eval: node 3 reads entry 2 of input 1, which has 2 entries")]
    fn a_missing_entry_panics_naming_it() {
        let _ = eval(&reads_entry_2_of_input_1(), &[&[1.0], &[1.0, 2.0]]);
    }

    /// A program that fails [`Program::check`] stops the evaluator.
    #[test]
    #[should_panic(expected = "eval: node 1 reads node 5, which is not earlier")]
    fn a_forward_operand_panics() {
        let mut nodes = NodeMap::new();
        nodes.push(Node::Input { input: 0, index: 0 });
        let neg = nodes.push(Node::Neg(Id::new(5)));
        let p = Program::unchecked(nodes, vec![vec![neg]], vec![InputKind::PerCall(1)]);
        let _ = eval(&p, &[&[1.0]]);
    }
}
