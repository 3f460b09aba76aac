//! From an IR function to a [`Program`], computing exactly what the printer
//! computes: `sq` is `a * a`, `twice` is `2.0 * a`,
//! `inv` is `1.0 / a`, a `constpow` with exponent 2, 3, 4 or -1 is `a * a`,
//! `a * a * a`, `(a * a) * (a * a)` or `1.0 / a`, any other `constpow` is
//! `pow`. Nothing is merged or removed: that is the clean-up's work.

use crate::ir::{Function, Instruction, Op, VectorKind};

use super::ids::{Id, NodeMap};
use super::program::{InputKind, Node, Program};

/// Lowers `function`; an input is a parameter (fixed per model) when the
/// IR declares its vector of kind [`VectorKind::Parameter`] and some other
/// input is per call, per call otherwise.
///
/// The function is valid ([`crate::parse`] is the only way to get one:
/// operands earlier, arities right, a `constpow`'s exponent a constant), so
/// the result passes [`Program::check`].
#[must_use]
pub fn from_function(function: &Function) -> Program {
    // A function of parameters alone (an airframe's allocation matrix) is
    // computed whole, its inputs per call: hoisting would leave nothing per
    // call but a copy of the prepared values.
    let hoistable = function
        .inputs
        .iter()
        .any(|input| input.vector.kind == VectorKind::PerCall);
    let inputs = function
        .inputs
        .iter()
        .map(|input| match input.vector.kind {
            VectorKind::Parameter if hoistable => InputKind::Parameter(input.len()),
            VectorKind::Parameter | VectorKind::PerCall => InputKind::PerCall(input.len()),
        })
        .collect();
    let mut lowering = Lowering {
        nodes: NodeMap::with_capacity(function.instructions.len()),
        ids: Vec::with_capacity(function.instructions.len()),
    };
    for instruction in &function.instructions {
        let id = lowering.instruction(function, instruction);
        lowering.ids.push(id);
    }
    let outputs = function
        .outputs
        .iter()
        .map(|output| {
            output
                .nonzeros
                .iter()
                .map(|nonzero| lowering.value(nonzero.value))
                .collect()
        })
        .collect();
    Program::built("from_function", lowering.nodes, outputs, inputs)
}

struct Lowering {
    nodes: NodeMap<Node>,
    /// The node of each IR value so far.
    ids: Vec<Id>,
}

impl Lowering {
    fn push(&mut self, node: Node) -> Id {
        self.nodes.push(node)
    }

    /// The node of IR value `value`, an earlier one.
    fn value(&self, value: usize) -> Id {
        *self
            .ids
            .get(value)
            .unwrap_or_else(|| panic!("from_function: value {value} is used before it is defined"))
    }

    fn instruction(&mut self, function: &Function, instruction: &Instruction) -> Id {
        let (op, args) = match instruction {
            Instruction::Input { input, index } => {
                return self.push(Node::Input {
                    input: *input,
                    index: *index,
                });
            }
            Instruction::Const { bits, .. } => return self.push(Node::Const(*bits)),
            Instruction::Apply { op, args } => (*op, args),
        };
        let operand = |k: usize| {
            *args
                .get(k)
                .unwrap_or_else(|| panic!("from_function: `{}` has no operand {k}", op.name()))
        };
        let a = self.value(operand(0));
        let second = || operand(1);
        let node = match op {
            Op::Add => Node::Add(a, self.value(second())),
            Op::Sub => Node::Sub(a, self.value(second())),
            Op::Mul => Node::Mul(a, self.value(second())),
            Op::Div => Node::Div(a, self.value(second())),
            Op::Neg => Node::Neg(a),
            Op::Sq => Node::Mul(a, a),
            Op::Twice => {
                let two = self.push(Node::constant(2.0));
                Node::Mul(two, a)
            }
            Op::Inv => Node::Recip(a),
            Op::Sign => Node::Sign(a),
            Op::Sin => Node::Sin(a),
            Op::Cos => Node::Cos(a),
            Op::Constpow => {
                let Instruction::Const { bits, .. } = function.instructions[second()] else {
                    panic!("from_function: the exponent of a `constpow` is not a constant");
                };
                match f64::from_bits(bits) {
                    2.0 => Node::Mul(a, a),
                    3.0 => {
                        let square = self.push(Node::Mul(a, a));
                        Node::Mul(square, a)
                    }
                    4.0 => {
                        let square = self.push(Node::Mul(a, a));
                        Node::Mul(square, square)
                    }
                    -1.0 => Node::Recip(a),
                    _ => Node::Call2(Op::Pow, a, self.value(second())),
                }
            }
            Op::Sqrt
            | Op::Exp
            | Op::Log
            | Op::Tan
            | Op::Asin
            | Op::Acos
            | Op::Atan
            | Op::Sinh
            | Op::Cosh
            | Op::Tanh
            | Op::Fabs
            | Op::Floor
            | Op::Ceil => Node::Call1(op, a),
            Op::Pow | Op::Atan2 | Op::Fmin | Op::Fmax | Op::Copysign | Op::Hypot => {
                Node::Call2(op, a, self.value(second()))
            }
        };
        self.push(node)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::eval::eval;

    const EXAMPLE: &str = include_str!("../../tests/fixtures/example.json");

    /// The crate's evaluator (which shares its lowering with the printer)
    /// and the Program agree bit for bit on every function of the fixture,
    /// which uses every op, at generic points and at awkward ones.
    #[test]
    fn lowering_evaluates_like_the_printer_bit_for_bit() {
        let ir = crate::parse(EXAMPLE, "example.json").expect("the fixture is valid");
        for function in &ir.functions {
            let program = from_function(function);
            assert_eq!(program.check(), Ok(()), "{}", function.name);
            for fill in [0.37, -1.25, 0.0, -0.0, 2.0, 1e-310, 3.0e300] {
                let inputs: Vec<Vec<f64>> = function
                    .inputs
                    .iter()
                    .enumerate()
                    .map(|(i, input)| {
                        (0..input.len())
                            .map(|k| fill * (1.0 + 0.25 * (i + k) as f64))
                            .collect()
                    })
                    .collect();
                let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
                let dense = crate::evaluate(function, &slices).expect("evaluates");
                let ours = eval(&program, &slices);
                for (o, output) in function.outputs.iter().enumerate() {
                    for (k, nonzero) in output.nonzeros.iter().enumerate() {
                        let want = dense[o][nonzero.row + nonzero.col * output.rows];
                        let got = ours[o][k];
                        assert!(
                            want.to_bits() == got.to_bits() || (want.is_nan() && got.is_nan()),
                            "{} output {o} entry {k} at {fill}: {got} vs {want}",
                            function.name
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn lowering_keeps_every_instruction_and_marks_parameters() {
        let ir = crate::parse(EXAMPLE, "example.json").expect("the fixture is valid");
        for function in &ir.functions {
            let program = from_function(function);
            assert!(program.nodes().len() >= function.instructions.len());
            for (kind, input) in program.inputs().iter().zip(&function.inputs) {
                assert_eq!(
                    kind.is_parameter(),
                    input.vector.kind == VectorKind::Parameter,
                    "{}: input {}",
                    function.name,
                    input.name
                );
            }
        }
        // The fixture has both kinds of input.
        let all_ops = ir.function("all_ops").expect("the fixture has all_ops");
        let program = from_function(all_ops);
        assert!(program.inputs()[1].is_parameter());
        assert!(!program.inputs()[0].is_parameter());
    }
}
