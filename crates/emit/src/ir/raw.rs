//! The IR as spelled in JSON, before validation: the serde layer that
//! [`crate::parse`] reads, and the check that turns a [`RawInstruction`]
//! into an [`Instruction`].

use std::fmt;

use serde::Deserialize;

use super::function::{Instruction, Nonzero, OpCounts};
use super::kind::ModelKind;
use super::model::{Constraint, Sample, VectorKind};
use super::op::Op;
use super::parse_bits;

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

/// [`Ir`](super::Ir) as spelled in JSON, before validation.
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
    #[serde(default)]
    pub(crate) kind: ModelKind,
    pub(crate) vectors: Vec<RawVector>,
    pub(crate) constants: Vec<RawConstant>,
    pub(crate) functions: Vec<RawFunction>,
}

/// [`Vector`](super::Vector) as spelled in JSON.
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

/// [`Constant`](super::Constant) as spelled in JSON.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "a constant object")]
pub(crate) struct RawConstant {
    pub(crate) name: String,
    pub(crate) doc: String,
    pub(crate) vector: String,
    pub(crate) col_labels: Vec<String>,
    pub(crate) values: Vec<Vec<f64>>,
}

/// [`Function`](super::Function) as spelled in JSON, instructions unchecked.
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

/// [`Input`](super::Input) as spelled in JSON: the vector by name.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, expecting = "an input object")]
pub(crate) struct RawInput {
    pub(crate) name: String,
    pub(crate) vector: String,
}

/// [`Output`](super::Output) as spelled in JSON.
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
