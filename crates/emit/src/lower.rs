//! Lowering of IR instructions to the small set of forms the reference
//! evaluator computes (the same arithmetic as `opt::from_function`, which
//! the printer starts from), and liveness (which values an output needs).

use crate::ir::{Function, Instruction, Op};

/// An arithmetic operator written as Rust infix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// One SSA value as the emitted code computes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Lowered {
    /// `input[index]`.
    Input { input: usize, index: usize },
    /// A constant with these bits.
    Const(u64),
    /// `a OP b`.
    Binary(BinOp, usize, usize),
    /// `-a`.
    Neg(usize),
    /// `a * a` (`sq`, `constpow` with exponent 2).
    Square(usize),
    /// `a * a * a` (`constpow` with exponent 3).
    Cube(usize),
    /// `(a * a) * (a * a)` (`constpow` with exponent 4).
    Fourth(usize),
    /// `2.0 * a`.
    Twice(usize),
    /// `1.0 / a` (`inv`, `constpow` with exponent -1).
    Recip(usize),
    /// `-1`, `1`, or `a` itself for a zero or NaN.
    Sign(usize),
    /// `math::NAME(a)`, `NAME` the op's name.
    Call1(Op, usize),
    /// `math::NAME(a, b)`, `NAME` the op's name (`pow` for `constpow`).
    Call2(Op, usize, usize),
}

/// The constant exponent of a `constpow`, if operand `b` is a `const`.
fn const_exponent(function: &Function, b: usize) -> Option<f64> {
    match function.instructions.get(b) {
        Some(Instruction::Const { bits }) => Some(f64::from_bits(*bits)),
        _ => None,
    }
}

/// Lowers one instruction. Arity is assumed checked; a missing operand reads
/// as value 0 (which validation rules out) rather than panicking.
pub(crate) fn lower_instruction(function: &Function, instruction: &Instruction) -> Lowered {
    let (op, args) = match instruction {
        Instruction::Input { input, index } => {
            return Lowered::Input {
                input: *input,
                index: *index,
            };
        }
        Instruction::Const { bits } => return Lowered::Const(*bits),
        Instruction::Apply { op, args } => (*op, args),
    };
    let a = args.first().copied().unwrap_or(0);
    let b = args.get(1).copied().unwrap_or(0);
    match op {
        Op::Add => Lowered::Binary(BinOp::Add, a, b),
        Op::Sub => Lowered::Binary(BinOp::Sub, a, b),
        Op::Mul => Lowered::Binary(BinOp::Mul, a, b),
        Op::Div => Lowered::Binary(BinOp::Div, a, b),
        Op::Neg => Lowered::Neg(a),
        Op::Sq => Lowered::Square(a),
        Op::Twice => Lowered::Twice(a),
        Op::Inv => Lowered::Recip(a),
        Op::Sign => Lowered::Sign(a),
        Op::Constpow => match const_exponent(function, b) {
            // Exact small powers as products: cheaper than `pow`, no libm call.
            Some(2.0) => Lowered::Square(a),
            Some(3.0) => Lowered::Cube(a),
            Some(4.0) => Lowered::Fourth(a),
            Some(-1.0) => Lowered::Recip(a),
            _ => Lowered::Call2(Op::Pow, a, b),
        },
        Op::Sqrt
        | Op::Exp
        | Op::Log
        | Op::Sin
        | Op::Cos
        | Op::Tan
        | Op::Asin
        | Op::Acos
        | Op::Atan
        | Op::Sinh
        | Op::Cosh
        | Op::Tanh
        | Op::Fabs
        | Op::Floor
        | Op::Ceil => Lowered::Call1(op, a),
        Op::Pow | Op::Atan2 | Op::Fmin | Op::Fmax | Op::Copysign | Op::Hypot => {
            Lowered::Call2(op, a, b)
        }
    }
}

/// Lowers every instruction of a function, in order.
pub(crate) fn lower(function: &Function) -> Vec<Lowered> {
    function
        .instructions
        .iter()
        .map(|instruction| lower_instruction(function, instruction))
        .collect()
}

/// Which values some output needs, through the IR's own operands.
pub(crate) fn ir_liveness(function: &Function) -> Vec<bool> {
    live_values(function, |id| {
        function
            .instructions
            .get(id)
            .map_or(&[][..], Instruction::args)
            .iter()
            .copied()
    })
}

fn live_values<I: Iterator<Item = usize>>(
    function: &Function,
    operands: impl Fn(usize) -> I,
) -> Vec<bool> {
    let mut live = vec![false; function.instructions.len()];
    for output in &function.outputs {
        for nonzero in &output.nonzeros {
            if let Some(flag) = live.get_mut(nonzero.value) {
                *flag = true;
            }
        }
    }
    // Operands come strictly earlier, so one backward sweep suffices.
    for id in (0..live.len()).rev() {
        if !live.get(id).copied().unwrap_or(false) {
            continue;
        }
        for operand in operands(id) {
            if let Some(flag) = live.get_mut(operand) {
                *flag = true;
            }
        }
    }
    live
}
