//! [`EmitError`]: one location (file, function, instruction or other item)
//! plus a kind and a message, for everything that can be wrong with an IR
//! file or its emission.

use std::fmt;

/// What went wrong, for code that matches on it; the message says the rest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The text is not JSON, or not JSON of the IR's shape.
    Json,
    /// `format` is not `"dronegen-ir"`.
    UnsupportedFormat,
    /// `version` is not the one this emitter reads.
    UnsupportedVersion,
    /// An op name this emitter does not know.
    UnknownOp,
    /// An instruction lacks a field its op needs, or has one it does not take.
    MalformedInstruction,
    /// An op with the wrong number of operands.
    Arity,
    /// An operand, an output value or an input entry that refers to nothing.
    Undefined,
    /// A constant whose `bits` are malformed or disagree with its `value`,
    /// a non-finite default or table value, or a `constpow` exponent that is
    /// not a constant.
    Constant,
    /// A non-zero outside its output's shape, out of column-major order, or
    /// listed twice.
    Nonzero,
    /// A name or label that is not usable as a Rust identifier.
    InvalidIdentifier,
    /// A name or label used twice where it must be unique.
    DuplicateName,
    /// Lengths that must agree but do not, an empty vector or output list, or
    /// a shape that is zero or too large.
    Shape,
    /// `op_counts` does not match the instruction list.
    OpCounts,
    /// A vector that is declared wrongly or that an input names but the file
    /// does not declare.
    Vector,
    /// A `kind` that the file's functions or vectors contradict, or a rotor
    /// table that breaks a rule (README "KIND").
    Kind,
    /// [`crate::emit_function`], [`crate::listing`] or [`crate::symbolic`]
    /// asked for a function the file does not have.
    UnknownFunction,
    /// An [`crate::EmitOptions`] path that is not a Rust path.
    Options,
    /// The emitted tokens did not parse as Rust (a bug in the emitter).
    Format,
    /// [`crate::evaluate`] was given inputs that do not fit the function.
    Evaluate,
}

/// Where an error is: the file, and within it the function and the
/// instruction, or another item (`output `A`, nonzero 3`, `vector `state``,
/// `line 4, column 3`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// Display name of the file (e.g. `generated/ir/quadrotor.json`).
    pub file: String,
    /// The function, if the error is inside one.
    pub function: Option<String>,
    /// The 0-based instruction index, if the error is at an instruction.
    pub instruction: Option<usize>,
    /// Any other item, written as it reads in the message.
    pub item: Option<String>,
}

impl Location {
    /// The file as a whole.
    #[must_use]
    pub fn file(file: &str) -> Self {
        Location {
            file: file.to_owned(),
            ..Location::default()
        }
    }

    /// This location, inside function `function`.
    #[must_use]
    pub fn function(mut self, function: &str) -> Self {
        self.function = Some(function.to_owned());
        self
    }

    /// This location, at instruction `instruction`.
    #[must_use]
    pub fn instruction(mut self, instruction: usize) -> Self {
        self.instruction = Some(instruction);
        self
    }

    /// This location, at `item` (after any item it already names:
    /// `output `A``, then `nonzero 3`).
    #[must_use]
    pub fn item(mut self, item: impl Into<String>) -> Self {
        let item = item.into();
        self.item = Some(match self.item.take() {
            Some(outer) => format!("{outer}, {item}"),
            None => item,
        });
        self
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // An IR built in memory has no file name: the location starts at the function.
        f.write_str(&self.file)?;
        let mut separator = if self.file.is_empty() { "" } else { ": " };
        if let Some(function) = &self.function {
            write!(f, "{separator}function `{function}`")?;
            separator = ", ";
        }
        if let Some(instruction) = self.instruction {
            write!(f, "{separator}instruction {instruction}")?;
            separator = ", ";
        }
        if let Some(item) = &self.item {
            write!(f, "{separator}{item}")?;
        }
        Ok(())
    }
}

/// An error reading, validating, emitting or evaluating an IR: where, what
/// kind, and a message saying what was wrong.
///
/// Displays as `FILE: function `F`, instruction N: MESSAGE`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EmitError(Box<Inner>);

/// Boxed, so that a `Result` with an [`EmitError`] stays one pointer wide.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Inner {
    location: Location,
    kind: ErrorKind,
    message: String,
    tokens: Option<String>,
}

impl EmitError {
    /// An error of `kind` at `location`.
    #[must_use]
    pub fn new(location: Location, kind: ErrorKind, message: impl Into<String>) -> Self {
        EmitError(Box::new(Inner {
            location,
            kind,
            message: message.into(),
            tokens: None,
        }))
    }

    /// An [`ErrorKind::Format`] error carrying the unformatted tokens.
    #[must_use]
    pub(crate) fn format(file: &str, message: impl Into<String>, tokens: String) -> Self {
        let mut error = EmitError::new(Location::file(file), ErrorKind::Format, message);
        error.0.tokens = Some(tokens);
        error
    }

    /// Where the error is.
    #[must_use]
    pub fn location(&self) -> &Location {
        &self.0.location
    }

    /// What kind of error it is.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        self.0.kind
    }

    /// What was wrong, without the location.
    #[must_use]
    pub fn message(&self) -> &str {
        &self.0.message
    }

    /// For [`ErrorKind::Format`]: the emitted tokens, unformatted.
    #[must_use]
    pub fn tokens(&self) -> Option<&str> {
        self.0.tokens.as_deref()
    }
}

impl fmt::Display for EmitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let location = self.0.location.to_string();
        if location.is_empty() {
            f.write_str(&self.0.message)
        } else {
            write!(f, "{location}: {}", self.0.message)
        }
    }
}

impl std::error::Error for EmitError {}
