//! The IR, format version 3, as Rust types (see `generated/ir/README.md`).
//!
//! [`crate::parse`] is the only way to get an [`Ir`]: it reads the JSON,
//! checks every rule of the README, and returns these types with private
//! fields, so an [`Ir`] in hand is a valid one. Emission, listings and the
//! evaluator take it without checking again.
//!
//! This file holds [`Ir`], the file-level constants and the spelling of
//! bit patterns; the vectors and constant tables are in `model`, the
//! functions and their instructions in `function`, the ops in `op`, and
//! the JSON form before validation in `raw`.

mod function;
mod kind;
mod model;
mod op;
mod raw;

pub use function::{Function, Input, Instruction, Nonzero, OpCounts, Output};
pub use kind::{Attitude, Coordinate, KindType, ModelKind, Representation, Rotor};
pub use model::{Constant, Constraint, Sample, Vector, VectorKind};
pub use op::Op;
pub(crate) use raw::{RawConstant, RawError, RawFunction, RawIr, RawOutput, RawVector};

/// The value of `format` in every IR file.
pub const FORMAT: &str = "dronegen-ir";

/// The only format version this crate reads.
pub const VERSION: u64 = 3;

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
    pub(crate) kind: ModelKind,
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

    /// What the model is: kind, attitude, airframe, twin, rotor table.
    #[must_use]
    pub fn kind(&self) -> &ModelKind {
        &self.kind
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
