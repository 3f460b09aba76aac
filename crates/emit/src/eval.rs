//! A reference evaluator: runs a function's SSA directly, with the same
//! lowering as the emitted Rust (`opt::from_function`, unoptimized), so
//! tests can check the emitted code's numbers without compiling it.

use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::Function;
use crate::opt;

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
    // The unoptimized program: exactly the arithmetic the printer starts from.
    let program = opt::from_function(function);
    let values = opt::eval(&program, inputs);
    Ok(function
        .outputs
        .iter()
        .zip(values)
        .map(|(output, values)| {
            let mut dense = vec![0.0; output.len()];
            for (nonzero, value) in output.nonzeros.iter().zip(values) {
                // Inside the shape: the parser checked it.
                dense[nonzero.row + nonzero.col * output.rows] = value;
            }
            dense
        })
        .collect())
}
