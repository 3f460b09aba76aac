//! The IR, format version 1, as Rust types (see `generated/ir/README.md`).
//!
//! These types mirror the JSON one to one and (de)serialise with serde; every
//! struct rejects unknown fields. [`crate::parse`] reads them with errors that
//! name the file, the function and the instruction; deserialising them
//! directly with serde works too, with plainer errors and no validation.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

/// The value of [`Ir::format`] in every IR file.
pub const FORMAT: &str = "dronegen-ir";

/// The only format version this crate reads and writes.
pub const VERSION: u64 = 1;

/// The most entries (`rows * cols`) an output may have: each becomes an
/// element of an array literal in the emitted code.
pub const MAX_OUTPUT_LEN: usize = 1 << 20;

/// One IR file: a model and its functions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ir {
    /// Always [`FORMAT`].
    pub format: String,
    /// The format version; [`VERSION`] is the only one accepted.
    pub version: u64,
    /// Name and version of the program that wrote the file.
    pub generator: String,
    /// CasADi version used by the derivation (informational).
    pub casadi_version: String,
    /// The model name, a snake-case Rust identifier.
    pub model: String,
    /// Doc lines of the model.
    pub doc: Vec<String>,
    /// The exported functions, in file order.
    pub functions: Vec<Function>,
    /// Display name of the file this IR was read from (e.g.
    /// `generated/ir/quadrotor.json`), used in error messages and in the
    /// header of the emitted file. Not part of the JSON.
    #[serde(skip)]
    pub file: String,
}

impl Ir {
    /// The function named `name`, if any.
    #[must_use]
    pub fn function(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }
}

/// One exported function: inputs, outputs and the algorithm in SSA form.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Function {
    /// A Rust identifier, unique within the file.
    pub name: String,
    /// Doc lines (plain text, may contain Markdown).
    pub doc: Vec<String>,
    /// The arguments, in order.
    pub inputs: Vec<Input>,
    /// The results, in order (at least one).
    pub outputs: Vec<Output>,
    /// The algorithm: instruction `i` defines SSA value `i`.
    pub instructions: Vec<Instruction>,
    /// Number of instructions of each op, `input` and `const` excluded.
    pub op_counts: OpCounts,
}

/// A dense input vector.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Input {
    /// A Rust identifier, unique among the function's inputs.
    pub name: String,
    /// One line of documentation.
    pub doc: String,
    /// One label per entry, each a Rust identifier, unique across all
    /// inputs of the function.
    pub labels: Vec<String>,
    /// One SI unit string per entry (`"-"` for dimensionless).
    pub units: Vec<String>,
}

/// A matrix output, stored column-major, of which only the structural
/// non-zeros are computed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// A Rust identifier (may be upper case), unique among the outputs.
    pub name: String,
    /// One line of documentation.
    pub doc: String,
    /// Number of rows, at least 1.
    pub rows: usize,
    /// Number of columns, at least 1 (1 for a column vector).
    pub cols: usize,
    /// Optional labels of the rows (`rows` of them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub row_labels: Option<Vec<String>>,
    /// Optional labels of the columns (`cols` of them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub col_labels: Option<Vec<String>>,
    /// The structural non-zeros, sorted by `(col, row)`, no duplicates.
    pub nonzeros: Vec<Nonzero>,
}

impl Output {
    /// Number of entries, `rows * cols`, or `None` on overflow.
    #[must_use]
    pub fn len(&self) -> Option<usize> {
        self.rows.checked_mul(self.cols)
    }

    /// Whether the output has no entries (never, in a valid IR).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == Some(0)
    }
}

/// One structural non-zero of an output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawInstruction", into = "RawInstruction")]
pub enum Instruction {
    /// Entry `index` of input number `input`.
    Input {
        /// Index into [`Function::inputs`].
        input: usize,
        /// Index into that input's entries.
        index: usize,
    },
    /// A constant; `bits` is authoritative.
    Const {
        /// The number for human readers; `None` (JSON `null`) when the
        /// constant is not finite.
        value: Option<f64>,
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
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        pub enum Op {
            $(
                $(#[$doc])*
                #[serde(rename = $name)]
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
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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
}

impl fmt::Display for RawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RawError::UnknownOp(op) => write!(f, "unknown op `{op}`"),
            RawError::Malformed(message) => f.write_str(message),
            RawError::Bits(bits) => {
                write!(f, "const bits `{bits}` are not 16 lower-case hex digits")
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
                Ok(Instruction::Const { value, bits })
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

impl TryFrom<RawInstruction> for Instruction {
    type Error = String;

    fn try_from(raw: RawInstruction) -> Result<Self, Self::Error> {
        raw.into_instruction().map_err(|e| e.to_string())
    }
}

impl From<Instruction> for RawInstruction {
    fn from(instruction: Instruction) -> Self {
        match instruction {
            Instruction::Input { input, index } => RawInstruction {
                op: "input".to_owned(),
                input: Some(input),
                index: Some(index),
                ..RawInstruction::default()
            },
            Instruction::Const { value, bits } => RawInstruction {
                op: "const".to_owned(),
                value: Some(value),
                bits: Some(format_bits(bits)),
                ..RawInstruction::default()
            },
            Instruction::Apply { op, args } => RawInstruction {
                op: op.name().to_owned(),
                args: Some(args),
                ..RawInstruction::default()
            },
        }
    }
}

/// [`Ir`] as spelled in JSON, instructions unchecked; see [`RawInstruction`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "an IR object")]
pub(crate) struct RawIr {
    pub(crate) format: String,
    pub(crate) version: u64,
    pub(crate) generator: String,
    pub(crate) casadi_version: String,
    pub(crate) model: String,
    pub(crate) doc: Vec<String>,
    pub(crate) functions: Vec<RawFunction>,
}

/// [`Function`] as spelled in JSON, instructions unchecked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "a function object")]
pub(crate) struct RawFunction {
    pub(crate) name: String,
    pub(crate) doc: Vec<String>,
    pub(crate) inputs: Vec<Input>,
    pub(crate) outputs: Vec<Output>,
    pub(crate) instructions: Vec<RawInstruction>,
    pub(crate) op_counts: OpCounts,
}
