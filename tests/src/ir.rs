//! Counts and structure read from the committed IR (`generated/ir/*.json`),
//! so that tests state no operation or non-zero count of their own.

use dronegen_emit::Ir;

/// The folder of the committed IR files.
pub const IR_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/ir");

/// The IR of `model` (`quadrotor`, `rigid_body`, `blocks`), parsed and
/// validated by the emitter.
///
/// # Panics
/// If the file is missing or invalid, naming the file and the fix.
#[must_use]
pub fn load(model: &str) -> Ir {
    let path = format!("{IR_DIR}/{model}.json");
    let json = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {path}: {e}; run `make generate`"));
    dronegen_emit::parse(&json, &format!("generated/ir/{model}.json"))
        .unwrap_or_else(|e| panic!("{e}; run `make generate`"))
}

/// The function `name` of `ir`.
///
/// # Panics
/// If there is none.
#[must_use]
pub fn function<'a>(ir: &'a Ir, name: &str) -> &'a dronegen_emit::ir::Function {
    ir.function(name)
        .unwrap_or_else(|| panic!("{}: no function `{name}`", ir.file()))
}

/// `(row, col)` of each structural non-zero of output `output` of function
/// `function`, sorted by `(col, row)` (column-major storage order).
///
/// # Panics
/// If there is no such function or output.
#[must_use]
pub fn nonzero_positions(ir: &Ir, function_name: &str, output: &str) -> Vec<(usize, usize)> {
    let function = function(ir, function_name);
    let output = function
        .outputs()
        .iter()
        .find(|o| o.name() == output)
        .unwrap_or_else(|| panic!("{}: `{function_name}` has no output `{output}`", ir.file()));
    output
        .nonzeros()
        .iter()
        .map(|nz| (nz.row, nz.col))
        .collect()
}

/// The labels of input `input` of function `function`: the parameter names
/// of a `params` input, for example.
///
/// # Panics
/// If there is no such function or input.
#[must_use]
pub fn input_labels<'a>(ir: &'a Ir, function_name: &str, input: &str) -> &'a [String] {
    let function = function(ir, function_name);
    function
        .inputs()
        .iter()
        .find(|i| i.name() == input)
        .unwrap_or_else(|| panic!("{}: `{function_name}` has no input `{input}`", ir.file()))
        .labels()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_quadrotor_ir() {
        let ir = load("quadrotor");
        let a = nonzero_positions(&ir, "jacobians", "A");
        assert!(!a.is_empty() && a.windows(2).all(|w| (w[0].1, w[0].0) < (w[1].1, w[1].0)));
        assert_eq!(input_labels(&ir, "dynamics", "u")[0], "n1");
    }
}
