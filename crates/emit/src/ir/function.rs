//! One exported [`Function`]: its inputs, its matrix outputs with their
//! structural non-zeros, its op counts, and its SSA [`Instruction`]s.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::model::Vector;
use super::op::Op;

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
