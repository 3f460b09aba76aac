//! A reference evaluator: runs a function's SSA directly, with the same
//! lowering as the emitted Rust, so tests can check the emitted code's numbers
//! without compiling it.

use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{Function, Op};
use crate::lower::{self, BinOp, Lowered};

/// Evaluates `function` at `inputs` (one slice per input, each of the
/// input's length) and returns each output dense, column-major
/// (`rows * cols` entries, zeros where the IR has no structural non-zero).
///
/// The arithmetic is the emitted code's: the same lowering (`sq` as `a * a`,
/// `constpow` with exponent 2 as `a * a`, ...), with the transcendental
/// functions of `std` (the emitted code calls a `math` module instead, which
/// may use `libm` and differ in the last bit).
///
/// # Errors
///
/// [`ErrorKind::Evaluate`] when the number or the lengths of `inputs` do not
/// fit the function.
pub fn evaluate(function: &Function, inputs: &[&[f64]]) -> Result<Vec<Vec<f64>>, EmitError> {
    let error = |message: String| {
        EmitError::new(
            Location::default().function(&function.name),
            ErrorKind::Evaluate,
            message,
        )
    };
    if inputs.len() != function.inputs.len() {
        return Err(error(format!(
            "expected {} input(s), got {}",
            function.inputs.len(),
            inputs.len()
        )));
    }
    for (input, values) in function.inputs.iter().zip(inputs) {
        if values.len() != input.len() {
            return Err(error(format!(
                "input `{}` has {} entries, got {}",
                input.name,
                input.len(),
                values.len()
            )));
        }
    }
    let lowered = lower::lower(function);
    let mut values: Vec<f64> = Vec::with_capacity(lowered.len());
    for form in &lowered {
        // A validated function reads only earlier values; NaN is unreachable.
        let at = |id: usize| values.get(id).copied().unwrap_or(f64::NAN);
        let value = match *form {
            Lowered::Input { input, index } => inputs
                .get(input)
                .and_then(|values| values.get(index))
                .copied()
                .unwrap_or(f64::NAN),
            Lowered::Const(bits) => f64::from_bits(bits),
            Lowered::Binary(op, a, b) => {
                let (a, b) = (at(a), at(b));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                }
            }
            Lowered::Neg(a) => -at(a),
            Lowered::Square(a) => at(a) * at(a),
            Lowered::Cube(a) => at(a) * at(a) * at(a),
            Lowered::Fourth(a) => (at(a) * at(a)) * (at(a) * at(a)),
            Lowered::Twice(a) => 2.0 * at(a),
            Lowered::Recip(a) => 1.0 / at(a),
            Lowered::Sign(a) => sign(at(a)),
            Lowered::Call1(op, a) => unary(op, at(a)),
            Lowered::Call2(op, a, b) => binary(op, at(a), at(b)),
        };
        values.push(value);
    }
    Ok(function
        .outputs
        .iter()
        .map(|output| {
            let mut dense = vec![0.0; output.len()];
            for nonzero in &output.nonzeros {
                let flat = nonzero.row + nonzero.col * output.rows;
                if let Some(entry) = dense.get_mut(flat) {
                    *entry = values.get(nonzero.value).copied().unwrap_or(f64::NAN);
                }
            }
            dense
        })
        .collect())
}

/// CasADi's sign: `-1` or `1`, and the argument itself for a zero or NaN.
fn sign(a: f64) -> f64 {
    if a > 0.0 {
        1.0
    } else if a < 0.0 {
        -1.0
    } else {
        a
    }
}

fn unary(op: Op, a: f64) -> f64 {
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
        // Never lowered to a one-argument call.
        _ => f64::NAN,
    }
}

fn binary(op: Op, a: f64, b: f64) -> f64 {
    match op {
        Op::Pow => a.powf(b),
        Op::Atan2 => a.atan2(b),
        Op::Fmin => a.min(b),
        Op::Fmax => a.max(b),
        Op::Copysign => a.copysign(b),
        Op::Hypot => a.hypot(b),
        // Never lowered to a two-argument call.
        _ => f64::NAN,
    }
}
