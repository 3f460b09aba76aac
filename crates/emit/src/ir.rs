//! The IR, format version 2, as Rust types (see `generated/ir/README.md`).
//!
//! [`crate::parse`] is the only way to get an [`Ir`]: it reads the JSON,
//! checks every rule of the README, and returns these types with private
//! fields, so an [`Ir`] in hand is a valid one. Emission, listings and the
//! evaluator take it without checking again.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;

/// The value of `format` in every IR file.
pub const FORMAT: &str = "dronegen-ir";

/// The only format version this crate reads.
pub const VERSION: u64 = 2;

/// The most entries (`rows * cols`) an output may have: each becomes an
/// element of an array literal in the emitted code.
pub const MAX_OUTPUT_LEN: usize = 1 << 20;

/// One validated IR file: a model, its vectors and constant tables, and its
/// functions.
#[derive(Clone, Debug, PartialEq)]
pub struct Ir {
    pub(crate) file: String,
    pub(crate) generator: String,
    pub(crate) casadi_version: String,
    pub(crate) model: String,
    pub(crate) doc: Vec<String>,
    pub(crate) vectors: Vec<Vector>,
    pub(crate) constants: Vec<Constant>,
    pub(crate) functions: Vec<Function>,
}

impl Ir {
    /// Display name of the file this IR was read from (e.g.
    /// `generated/ir/quadrotor.json`), used in errors and in the header of
    /// the emitted file.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Name and version of the program that wrote the file.
    #[must_use]
    pub fn generator(&self) -> &str {
        &self.generator
    }

    /// CasADi version used by the derivation (informational).
    #[must_use]
    pub fn casadi_version(&self) -> &str {
        &self.casadi_version
    }

    /// The model name, a snake-case Rust identifier.
    #[must_use]
    pub fn model(&self) -> &str {
        &self.model
    }

    /// Doc lines of the model.
    #[must_use]
    pub fn doc(&self) -> &[String] {
        &self.doc
    }

    /// The model's named vectors, in file order.
    #[must_use]
    pub fn vectors(&self) -> &[Vector] {
        &self.vectors
    }

    /// The vector called `name`, if any.
    #[must_use]
    pub fn vector(&self, name: &str) -> Option<&Vector> {
        self.vectors.iter().find(|v| v.name == name)
    }

    /// The constant tables, in file order.
    #[must_use]
    pub fn constants(&self) -> &[Constant] {
        &self.constants
    }

    /// The exported functions, in file order.
    #[must_use]
    pub fn functions(&self) -> &[Function] {
        &self.functions
    }

    /// The function named `name`, if any.
    #[must_use]
    pub fn function(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }
}

/// Whether a vector changes on every call or is fixed for a model value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
pub enum VectorKind {
    /// Passed on every call (states, inputs).
    #[serde(rename = "per_call")]
    PerCall,
    /// Fixed for the life of a model value (parameters): work that depends
    /// only on parameters can be done once.
    #[serde(rename = "parameter")]
    Parameter,
}

impl VectorKind {
    /// The IR spelling, `per_call` or `parameter`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            VectorKind::PerCall => "per_call",
            VectorKind::Parameter => "parameter",
        }
    }
}

/// What the value of a vector entry must obey (the IR's `constraints`).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Constraint {
    /// `value > 0`.
    Positive,
    /// `value >= 0`.
    NonNegative,
    /// Any finite value.
    Free,
    /// `min <= value <= max`.
    Range([f64; 2]),
}

impl Constraint {
    /// Whether `value` obeys the constraint (NaN obeys none but `Free`'s
    /// finiteness is the caller's to check).
    #[must_use]
    pub fn admits(self, value: f64) -> bool {
        match self {
            Constraint::Positive => value > 0.0,
            Constraint::NonNegative => value >= 0.0,
            Constraint::Free => !value.is_nan(),
            Constraint::Range([min, max]) => min <= value && value <= max,
        }
    }
}

/// The range tests and sweeps draw a vector entry from (the IR's `samples`).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Sample {
    /// Uniform in `[min, max]`.
    Uniform([f64; 2]),
    /// Uniform in `log(value)` over `[min, max]`, `0 < min`.
    LogUniform([f64; 2]),
}

impl Sample {
    /// `[min, max]`.
    #[must_use]
    pub fn bounds(self) -> [f64; 2] {
        match self {
            Sample::Uniform(bounds) | Sample::LogUniform(bounds) => bounds,
        }
    }
}

/// A named vector of the model: the labels, units and docs of its entries,
/// the constraint and sampling range of each, and for parameters their
/// defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Vector {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) kind: VectorKind,
    pub(crate) labels: Vec<String>,
    pub(crate) units: Vec<String>,
    pub(crate) entry_docs: Vec<String>,
    pub(crate) defaults: Option<Vec<f64>>,
    pub(crate) constraints: Vec<Constraint>,
    pub(crate) samples: Vec<Sample>,
}

impl Vector {
    /// A snake-case Rust identifier, unique within the file.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// One line of documentation.
    #[must_use]
    pub fn doc(&self) -> &str {
        &self.doc
    }

    /// Per call or parameter.
    #[must_use]
    pub fn kind(&self) -> VectorKind {
        self.kind
    }

    /// One label per entry, each a Rust identifier.
    #[must_use]
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// Number of entries (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.labels.len()
    }

    /// Never true for a valid vector.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.labels.is_empty()
    }

    /// One SI unit string per entry (`"-"` for dimensionless).
    #[must_use]
    pub fn units(&self) -> &[String] {
        &self.units
    }

    /// One line of documentation per entry.
    #[must_use]
    pub fn entry_docs(&self) -> &[String] {
        &self.entry_docs
    }

    /// The default of each entry: present exactly for parameter vectors.
    #[must_use]
    pub fn defaults(&self) -> Option<&[f64]> {
        self.defaults.as_deref()
    }

    /// The constraint of each entry.
    #[must_use]
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// The sampling range of each entry, inside its constraint.
    #[must_use]
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }
}

/// A constant table with one row per entry of a vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Constant {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) vector: String,
    pub(crate) col_labels: Vec<String>,
    pub(crate) values: Vec<Vec<f64>>,
}

impl Constant {
    /// A snake-case Rust identifier, unique within its vector.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// One line of documentation.
    #[must_use]
    pub fn doc(&self) -> &str {
        &self.doc
    }

    /// The vector whose entries the rows belong to.
    #[must_use]
    pub fn vector(&self) -> &str {
        &self.vector
    }

    /// One label per column (at least one).
    #[must_use]
    pub fn col_labels(&self) -> &[String] {
        &self.col_labels
    }

    /// The values, row by row (one row per vector entry), all finite.
    #[must_use]
    pub fn values(&self) -> &[Vec<f64>] {
        &self.values
    }
}

/// One exported function: inputs, outputs and the algorithm in SSA form.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    pub(crate) name: String,
    pub(crate) doc: Vec<String>,
    pub(crate) inputs: Vec<Input>,
    pub(crate) outputs: Vec<Output>,
    pub(crate) instructions: Vec<Instruction>,
    pub(crate) op_counts: OpCounts,
}

impl Function {
    /// A Rust identifier, unique within the file.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Doc lines (plain text, may contain Markdown).
    #[must_use]
    pub fn doc(&self) -> &[String] {
        &self.doc
    }

    /// The arguments, in order.
    #[must_use]
    pub fn inputs(&self) -> &[Input] {
        &self.inputs
    }

    /// The results, in order (at least one).
    #[must_use]
    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }

    /// The algorithm: instruction `i` defines SSA value `i`; operands are
    /// earlier values.
    #[must_use]
    pub fn instructions(&self) -> &[Instruction] {
        &self.instructions
    }

    /// Number of instructions of each op, `input` and `const` excluded.
    #[must_use]
    pub fn op_counts(&self) -> &OpCounts {
        &self.op_counts
    }
}

/// A function argument: a name and the vector it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    pub(crate) name: String,
    pub(crate) vector: Vector,
}

impl Input {
    /// A Rust identifier, unique among the function's inputs.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The vector the argument carries.
    #[must_use]
    pub fn vector(&self) -> &Vector {
        &self.vector
    }

    /// The vector's labels.
    #[must_use]
    pub fn labels(&self) -> &[String] {
        &self.vector.labels
    }

    /// The vector's length.
    #[must_use]
    pub fn len(&self) -> usize {
        self.vector.len()
    }

    /// Never true for a valid input.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.vector.is_empty()
    }
}

/// A matrix output, stored column-major, of which only the structural
/// non-zeros are computed.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    pub(crate) row_labels: Option<Vec<String>>,
    pub(crate) col_labels: Option<Vec<String>>,
    pub(crate) nonzeros: Vec<Nonzero>,
}

impl Output {
    /// A Rust identifier (may be upper case), unique among the outputs.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// One line of documentation.
    #[must_use]
    pub fn doc(&self) -> &str {
        &self.doc
    }

    /// Number of rows, at least 1.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns, at least 1 (1 for a column vector).
    #[must_use]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Number of entries, `rows * cols` (validation keeps it in range).
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows.saturating_mul(self.cols)
    }

    /// Never true for a valid output.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Labels of the rows, if the IR gives them.
    #[must_use]
    pub fn row_labels(&self) -> Option<&[String]> {
        self.row_labels.as_deref()
    }

    /// Labels of the columns, if the IR gives them.
    #[must_use]
    pub fn col_labels(&self) -> Option<&[String]> {
        self.col_labels.as_deref()
    }

    /// The structural non-zeros, sorted by `(col, row)`, no duplicates.
    #[must_use]
    pub fn nonzeros(&self) -> &[Nonzero] {
        &self.nonzeros
    }
}

/// One structural non-zero of an output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nonzero {
    /// Row, `< rows`.
    pub row: usize,
    /// Column, `< cols`.
    pub col: usize,
    /// The SSA value id holding the entry.
    pub value: usize,
}

/// Instruction counts of a function, `input` and `const` excluded.
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpCounts {
    /// Sum of [`OpCounts::by_op`].
    pub total: usize,
    /// Count per op name, keys sorted.
    pub by_op: BTreeMap<String, usize>,
}

/// One SSA instruction; it defines the value whose id is its index.
///
/// In JSON: `{"op": "input", "input": 0, "index": 4}`,
/// `{"op": "const", "value": 0.5, "bits": "3fe0000000000000"}` or
/// `{"op": "cos", "args": [1]}`.
#[derive(Clone, Debug, PartialEq)]
pub enum Instruction {
    /// Entry `index` of input number `input`.
    Input {
        /// Index into [`Function::inputs`].
        input: usize,
        /// Index into that input's entries.
        index: usize,
    },
    /// A constant (its `value` agreed with its `bits`).
    Const {
        /// The IEEE-754 binary64 bit pattern.
        bits: u64,
    },
    /// An operation on earlier values.
    Apply {
        /// The operation.
        op: Op,
        /// Operand value ids, each smaller than this instruction's id.
        args: Vec<usize>,
    },
}

impl Instruction {
    /// The op name as written in the IR (`input`, `const`, `cos`, ...).
    #[must_use]
    pub fn op_name(&self) -> &'static str {
        match self {
            Instruction::Input { .. } => "input",
            Instruction::Const { .. } => "const",
            Instruction::Apply { op, .. } => op.name(),
        }
    }

    /// The operand value ids (empty for `input` and `const`).
    #[must_use]
    pub fn args(&self) -> &[usize] {
        match self {
            Instruction::Apply { args, .. } => args,
            Instruction::Input { .. } | Instruction::Const { .. } => &[],
        }
    }
}

macro_rules! ops {
    ($($(#[$doc:meta])* $variant:ident = $name:literal, $arity:literal;)*) => {
        /// An operation with operands: every IR op except `input` and `const`.
        ///
        /// Names are CasADi's operation names, lower case, without `OP_`.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Op {
            $(
                $(#[$doc])*
                $variant,
            )*
        }

        impl Op {
            /// Every op, in the order of the IR README.
            pub const ALL: &'static [Op] = &[$(Op::$variant),*];

            /// The IR name of the op (`add`, `cos`, ...).
            #[must_use]
            pub const fn name(self) -> &'static str {
                match self {
                    $(Op::$variant => $name,)*
                }
            }

            /// The number of operands.
            #[must_use]
            pub const fn arity(self) -> usize {
                match self {
                    $(Op::$variant => $arity,)*
                }
            }

            /// The op with IR name `name`; `None` for an unknown name and
            /// for `input` and `const`, which are not [`Op`]s.
            #[must_use]
            pub fn from_name(name: &str) -> Option<Op> {
                match name {
                    $($name => Some(Op::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

ops! {
    /// `a + b`
    Add = "add", 2;
    /// `a - b`
    Sub = "sub", 2;
    /// `a * b`
    Mul = "mul", 2;
    /// `a / b`
    Div = "div", 2;
    /// `-a`
    Neg = "neg", 1;
    /// `a * a`
    Sq = "sq", 1;
    /// `2 * a`
    Twice = "twice", 1;
    /// `1 / a`
    Inv = "inv", 1;
    /// Square root.
    Sqrt = "sqrt", 1;
    /// Natural exponential.
    Exp = "exp", 1;
    /// Natural logarithm.
    Log = "log", 1;
    /// Sine (radians).
    Sin = "sin", 1;
    /// Cosine (radians).
    Cos = "cos", 1;
    /// Tangent (radians).
    Tan = "tan", 1;
    /// Arcsine.
    Asin = "asin", 1;
    /// Arccosine.
    Acos = "acos", 1;
    /// Arctangent.
    Atan = "atan", 1;
    /// Hyperbolic sine.
    Sinh = "sinh", 1;
    /// Hyperbolic cosine.
    Cosh = "cosh", 1;
    /// Hyperbolic tangent.
    Tanh = "tanh", 1;
    /// Absolute value.
    Fabs = "fabs", 1;
    /// `-1`, `0` or `1`; a zero keeps its sign, NaN stays NaN.
    Sign = "sign", 1;
    /// Round down.
    Floor = "floor", 1;
    /// Round up.
    Ceil = "ceil", 1;
    /// `a^b`, real power.
    Pow = "pow", 2;
    /// `a^b` where `b` is a constant.
    Constpow = "constpow", 2;
    /// `atan2(a, b)`, `a` = y, `b` = x.
    Atan2 = "atan2", 2;
    /// Minimum (the number if the other is NaN).
    Fmin = "fmin", 2;
    /// Maximum (the number if the other is NaN).
    Fmax = "fmax", 2;
    /// Magnitude of `a`, sign of `b`.
    Copysign = "copysign", 2;
    /// `sqrt(a^2 + b^2)`.
    Hypot = "hypot", 2;
}

impl fmt::Display for Op {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The bit pattern as the IR writes it: 16 lower-case hex digits.
#[must_use]
pub fn format_bits(bits: u64) -> String {
    format!("{bits:016x}")
}

/// Reads a bit pattern written as exactly 16 lower-case hex digits.
#[must_use]
pub fn parse_bits(text: &str) -> Option<u64> {
    let well_formed = text.len() == 16
        && text
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b));
    if well_formed {
        u64::from_str_radix(text, 16).ok()
    } else {
        None
    }
}

/// An instruction exactly as it is spelled in JSON, before the op name is
/// checked. [`crate::parse`] reads this form so that its errors can name the
/// function and the instruction.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "an instruction object")]
pub(crate) struct RawInstruction {
    pub(crate) op: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) input: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) index: Option<usize>,
    /// Present-but-null and absent are told apart: `Some(None)` is `null`.
    #[serde(
        default,
        deserialize_with = "present_or_null",
        skip_serializing_if = "Option::is_none"
    )]
    pub(crate) value: Option<Option<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) bits: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) args: Option<Vec<usize>>,
}

fn present_or_null<'de, D>(deserializer: D) -> Result<Option<Option<f64>>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    Option::<f64>::deserialize(deserializer).map(Some)
}

/// Why a [`RawInstruction`] is not an [`Instruction`]; the caller adds where.
#[derive(Debug)]
pub(crate) enum RawError {
    UnknownOp(String),
    Malformed(String),
    Bits(String),
    Mismatch { value: Option<f64>, bits: u64 },
}

impl fmt::Display for RawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RawError::UnknownOp(op) => write!(f, "unknown op `{op}`"),
            RawError::Malformed(message) => f.write_str(message),
            RawError::Bits(bits) => {
                write!(f, "const bits `{bits}` are not 16 lower-case hex digits")
            }
            RawError::Mismatch { value, bits } => {
                let number = f64::from_bits(*bits);
                let value = value.map_or_else(|| "null".to_owned(), |v| format!("{v:?}"));
                if number.is_finite() {
                    write!(
                        f,
                        "const value {value} does not match bits {bits:016x} (the bits are {number:?})"
                    )
                } else {
                    write!(
                        f,
                        "const value {value} does not match bits {bits:016x} (the bits are {number:?}, so the value must be null)"
                    )
                }
            }
        }
    }
}

impl RawInstruction {
    /// The fields present that `allowed` does not list.
    fn unexpected(&self, allowed: &[&str]) -> Option<String> {
        let present = [
            ("input", self.input.is_some()),
            ("index", self.index.is_some()),
            ("value", self.value.is_some()),
            ("bits", self.bits.is_some()),
            ("args", self.args.is_some()),
        ];
        let extra: Vec<String> = present
            .iter()
            .filter(|(name, here)| *here && !allowed.contains(name))
            .map(|(name, _)| format!("`{name}`"))
            .collect();
        if extra.is_empty() {
            None
        } else {
            Some(format!(
                "op `{}` takes no field {}",
                self.op,
                extra.join(", ")
            ))
        }
    }

    pub(crate) fn into_instruction(self) -> Result<Instruction, RawError> {
        let missing =
            |field: &str| RawError::Malformed(format!("op `{}` needs field `{field}`", self.op));
        match self.op.as_str() {
            "input" => {
                if let Some(message) = self.unexpected(&["input", "index"]) {
                    return Err(RawError::Malformed(message));
                }
                let input = self.input.ok_or_else(|| missing("input"))?;
                let index = self.index.ok_or_else(|| missing("index"))?;
                Ok(Instruction::Input { input, index })
            }
            "const" => {
                if let Some(message) = self.unexpected(&["value", "bits"]) {
                    return Err(RawError::Malformed(message));
                }
                let value = self.value.ok_or_else(|| missing("value"))?;
                let text = self.bits.as_deref().ok_or_else(|| missing("bits"))?;
                let bits = parse_bits(text).ok_or_else(|| RawError::Bits(text.to_owned()))?;
                if !const_agrees(value, bits) {
                    return Err(RawError::Mismatch { value, bits });
                }
                Ok(Instruction::Const { bits })
            }
            name => {
                let op = Op::from_name(name).ok_or_else(|| RawError::UnknownOp(name.to_owned()))?;
                if let Some(message) = self.unexpected(&["args"]) {
                    return Err(RawError::Malformed(message));
                }
                Ok(Instruction::Apply {
                    op,
                    args: self.args.unwrap_or_default(),
                })
            }
        }
    }
}

/// Whether a `const`'s `value` is the number its `bits` spell (`null` for
/// a non-finite one).
fn const_agrees(value: Option<f64>, bits: u64) -> bool {
    let number = f64::from_bits(bits);
    match value {
        Some(v) => number.is_finite() && v.to_bits() == bits,
        None => !number.is_finite(),
    }
}

/// [`Ir`] as spelled in JSON, before validation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "an IR object")]
pub(crate) struct RawIr {
    #[allow(dead_code, reason = "checked before the whole file is read")]
    pub(crate) format: String,
    #[allow(dead_code, reason = "checked before the whole file is read")]
    pub(crate) version: u64,
    pub(crate) generator: String,
    pub(crate) casadi_version: String,
    pub(crate) model: String,
    pub(crate) doc: Vec<String>,
    pub(crate) vectors: Vec<RawVector>,
    pub(crate) constants: Vec<RawConstant>,
    pub(crate) functions: Vec<RawFunction>,
}

/// [`Vector`] as spelled in JSON.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "a vector object")]
pub(crate) struct RawVector {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) kind: VectorKind,
    pub(crate) labels: Vec<String>,
    pub(crate) units: Vec<String>,
    pub(crate) entry_docs: Vec<String>,
    #[serde(default)]
    pub(crate) defaults: Option<Vec<f64>>,
    pub(crate) constraints: Vec<Constraint>,
    pub(crate) samples: Vec<Sample>,
}

/// [`Constant`] as spelled in JSON.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "a constant object")]
pub(crate) struct RawConstant {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) vector: String,
    pub(crate) col_labels: Vec<String>,
    pub(crate) values: Vec<Vec<f64>>,
}

/// [`Function`] as spelled in JSON, instructions unchecked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "a function object")]
pub(crate) struct RawFunction {
    pub(crate) name: String,
    pub(crate) doc: Vec<String>,
    pub(crate) inputs: Vec<RawInput>,
    pub(crate) outputs: Vec<RawOutput>,
    pub(crate) instructions: Vec<RawInstruction>,
    pub(crate) op_counts: OpCounts,
}

/// [`Input`] as spelled in JSON: the vector by name.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "an input object")]
pub(crate) struct RawInput {
    pub(crate) name: String,
    pub(crate) vector: String,
}

/// [`Output`] as spelled in JSON.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "an output object")]
pub(crate) struct RawOutput {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    #[serde(default)]
    pub(crate) row_labels: Option<Vec<String>>,
    #[serde(default)]
    pub(crate) col_labels: Option<Vec<String>>,
    pub(crate) nonzeros: Vec<Nonzero>,
}
