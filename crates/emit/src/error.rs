//! [`EmitError`]: everything that can be wrong with an IR file or its
//! emission, each message naming the file and, where it applies, the
//! function and the instruction, input or output.

use thiserror::Error;

/// An error reading, validating, emitting or evaluating an IR.
///
/// `file` is the display name given to [`crate::parse`] (e.g.
/// `generated/ir/quadrotor.json`); `instruction` and `nonzero` are 0-based
/// indices into the function's `instructions` and the output's `nonzeros`.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum EmitError {
    /// The text is not JSON, or not JSON of the IR's shape.
    #[error("{file}: line {line}, column {column}: {message}")]
    Json {
        /// The file.
        file: String,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// What serde_json reported, without its position.
        message: String,
    },

    /// `format` is not `"dronegen-ir"`.
    #[error("{file}: unsupported format {found} (expected \"dronegen-ir\")")]
    UnsupportedFormat {
        /// The file.
        file: String,
        /// The `format` value found, as JSON (`missing` if absent).
        found: String,
    },

    /// `version` is not 1.
    #[error("{file}: unsupported IR version {found} (this emitter reads version 1)")]
    UnsupportedVersion {
        /// The file.
        file: String,
        /// The `version` value found, as JSON (`missing` if absent).
        found: String,
    },

    /// An op name this emitter does not know.
    #[error("{file}: function `{function}`, instruction {instruction}: unknown op `{op}`")]
    UnknownOp {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The unknown name.
        op: String,
    },

    /// An instruction lacks a field its op needs, or has one it does not take.
    #[error("{file}: function `{function}`, instruction {instruction}: {message}")]
    MalformedInstruction {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// What is wrong.
        message: String,
    },

    /// An op with the wrong number of operands.
    #[error(
        "{file}: function `{function}`, instruction {instruction}: op `{op}` takes {expected} operand(s), got {found}"
    )]
    Arity {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The op name.
        op: String,
        /// The op's arity.
        expected: usize,
        /// The number of operands given.
        found: usize,
    },

    /// An operand that does not refer to an earlier instruction.
    #[error(
        "{file}: function `{function}`, instruction {instruction}: operand {operand} is not defined before use"
    )]
    UndefinedOperand {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The operand value id.
        operand: usize,
    },

    /// An `input` instruction naming an input the function does not have.
    #[error(
        "{file}: function `{function}`, instruction {instruction}: input {input} is out of range (the function has {inputs} input(s))"
    )]
    InputOutOfRange {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The input number given.
        input: usize,
        /// The number of inputs.
        inputs: usize,
    },

    /// An `input` instruction reading past the end of its input.
    #[error(
        "{file}: function `{function}`, instruction {instruction}: index {index} of input `{input}` is out of range (it has {len} entries)"
    )]
    InputIndexOutOfRange {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The input's name.
        input: String,
        /// The entry index given.
        index: usize,
        /// The input's length.
        len: usize,
    },

    /// A `const` whose `bits` are not 16 lower-case hex digits.
    #[error(
        "{file}: function `{function}`, instruction {instruction}: const bits `{bits}` are not 16 lower-case hex digits"
    )]
    MalformedBits {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The text found.
        bits: String,
    },

    /// A `const` whose `value` is not the number its `bits` spell.
    #[error(
        "{file}: function `{function}`, instruction {instruction}: const value {} does not match bits {bits:016x} ({})",
        json_number(*value),
        meaning(*bits)
    )]
    ConstMismatch {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The instruction index.
        instruction: usize,
        /// The `bits`.
        bits: u64,
        /// The `value` (`None` for JSON `null` or absent).
        value: Option<f64>,
    },

    /// A non-zero whose value id is not an instruction of the function.
    #[error(
        "{file}: function `{function}`, output `{output}`, nonzero {nonzero}: value {value} is not defined (the function has {instructions} instruction(s))"
    )]
    UndefinedOutputValue {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The output.
        output: String,
        /// The non-zero's index.
        nonzero: usize,
        /// The value id given.
        value: usize,
        /// The number of instructions.
        instructions: usize,
    },

    /// A non-zero outside the output's shape.
    #[error(
        "{file}: function `{function}`, output `{output}`, nonzero {nonzero}: ({row}, {col}) is outside the {rows}x{cols} shape"
    )]
    NonzeroOutOfShape {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The output.
        output: String,
        /// The non-zero's index.
        nonzero: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// The output's rows.
        rows: usize,
        /// The output's columns.
        cols: usize,
    },

    /// A non-zero that comes before its predecessor in column-major order.
    #[error(
        "{file}: function `{function}`, output `{output}`, nonzero {nonzero}: ({row}, {col}) follows ({previous_row}, {previous_col}); non-zeros must be sorted column-major, by (col, row)"
    )]
    NonzeroNotSorted {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The output.
        output: String,
        /// The non-zero's index.
        nonzero: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// The previous non-zero's row.
        previous_row: usize,
        /// The previous non-zero's column.
        previous_col: usize,
    },

    /// A non-zero listed twice.
    #[error(
        "{file}: function `{function}`, output `{output}`, nonzero {nonzero}: ({row}, {col}) is listed twice"
    )]
    NonzeroDuplicate {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// The output.
        output: String,
        /// The non-zero's index.
        nonzero: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
    },

    /// A name or label that is not a plain Rust identifier, or is a keyword,
    /// or would clash with the names the emitter generates.
    #[error("{file}: {location}: `{name}` is not usable as a Rust identifier: {reason}")]
    InvalidIdentifier {
        /// The file.
        file: String,
        /// Where the name is, e.g. ``function `dynamics`, input `x`, label 3``.
        location: String,
        /// The name.
        name: String,
        /// Why it is not usable.
        reason: String,
    },

    /// A name or label used twice where it must be unique.
    #[error("{file}: {location}: duplicate {what} `{name}`")]
    DuplicateName {
        /// The file.
        file: String,
        /// Where the second one is, e.g. ``function `dynamics`, input 2``.
        location: String,
        /// What kind of name (`function name`, `input name`, `label`, ...).
        what: String,
        /// The name.
        name: String,
    },

    /// A function without outputs, or an input without entries.
    #[error("{file}: {location}: {message}")]
    Empty {
        /// The file.
        file: String,
        /// Where, e.g. ``function `dynamics`, input `x` ``.
        location: String,
        /// What is empty.
        message: String,
    },

    /// Lengths that must agree but do not (labels and units, labels and
    /// shape), or a shape that is zero or too large.
    #[error("{file}: {location}: {message}")]
    Shape {
        /// The file.
        file: String,
        /// Where, e.g. ``function `jacobians`, output `A` ``.
        location: String,
        /// What disagrees.
        message: String,
    },

    /// `op_counts` does not match the instruction list.
    #[error("{file}: function `{function}`: op_counts: {message}")]
    OpCounts {
        /// The file.
        file: String,
        /// The function.
        function: String,
        /// What disagrees.
        message: String,
    },

    /// [`crate::emit_function`] or [`crate::listing`] asked for a function
    /// the file does not have.
    #[error("{file}: no function `{function}` (the file has: {available})")]
    UnknownFunction {
        /// The file.
        file: String,
        /// The name asked for.
        function: String,
        /// The names there are, comma separated.
        available: String,
    },

    /// [`crate::EmitOptions::math_path`] is not a Rust path.
    #[error("math path `{path}` is not a Rust path: {message}")]
    MathPath {
        /// The path given.
        path: String,
        /// What syn reported.
        message: String,
    },

    /// The emitted tokens did not parse as a Rust file (a bug in the
    /// emitter); `tokens` holds them unformatted for inspection.
    #[error("{file}: emitted code does not parse as Rust: {message}")]
    Format {
        /// The file.
        file: String,
        /// What syn reported.
        message: String,
        /// The unformatted tokens.
        tokens: String,
    },

    /// [`crate::evaluate`] was given inputs that do not fit the function.
    #[error("function `{function}`: {message}")]
    Evaluate {
        /// The function.
        function: String,
        /// What does not fit.
        message: String,
    },
}

/// A `value` as the IR would spell it.
fn json_number(value: Option<f64>) -> String {
    value.map_or_else(|| "null".to_owned(), |v| format!("{v:?}"))
}

/// What a `bits` pattern means for its `value`.
fn meaning(bits: u64) -> String {
    let number = f64::from_bits(bits);
    if number.is_finite() {
        format!("the bits are {number:?}")
    } else {
        format!("the bits are {number:?}, so the value must be null")
    }
}
