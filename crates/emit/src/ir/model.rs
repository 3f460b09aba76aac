//! The model's named vectors ([`Vector`], with their [`VectorKind`], and
//! each entry's [`Constraint`] and [`Sample`] range) and its constant
//! tables ([`Constant`]).

use serde::Deserialize;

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
