//! The IR's one validator: every rule of `generated/ir/README.md`, checked
//! while the JSON form is turned into the validated [`Ir`].
//!
//! The derivation (`codegen/`) runs this code on what it writes (through the
//! `dronegen-ir-check` binary), so the rules live here only.
//!
//! This file holds the walk over the file ([`validate`]) and what the
//! checks share: where an error is ([`Checker`]), unique names, shape
//! errors. The vectors and constant tables are checked in `vectors`, the
//! functions (inputs, instructions, outputs, op counts) in `functions`.

mod functions;
mod kind;
mod vectors;

use std::collections::BTreeSet;

use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{Ir, RawIr, Vector};
use crate::names::{identifier_problem, is_snake_case};
use functions::check_function;
use vectors::{check_constants, check_vectors};

/// Where things are, for the errors of one file.
struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn at(&self) -> Location {
        Location::file(self.file)
    }

    fn in_function(&self, function: &str) -> Location {
        self.at().function(function)
    }

    fn identifier(&self, location: Location, name: &str) -> Result<(), EmitError> {
        match identifier_problem(name) {
            None => Ok(()),
            Some(reason) => Err(EmitError::new(
                location,
                ErrorKind::InvalidIdentifier,
                format!("`{name}` is not usable as a Rust identifier: {reason}"),
            )),
        }
    }

    fn snake_identifier(&self, location: Location, name: &str) -> Result<(), EmitError> {
        self.identifier(location.clone(), name)?;
        if is_snake_case(name) {
            Ok(())
        } else {
            Err(EmitError::new(
                location,
                ErrorKind::InvalidIdentifier,
                format!("`{name}` must be snake case (it names a Rust module or function)"),
            ))
        }
    }
}

/// Records `name` in `seen`; [`ErrorKind::DuplicateName`] if it was there already.
fn insert_unique<'a>(
    seen: &mut BTreeSet<&'a str>,
    name: &'a str,
    location: impl FnOnce() -> Location,
    what: &str,
) -> Result<(), EmitError> {
    if seen.insert(name) {
        Ok(())
    } else {
        Err(EmitError::new(
            location(),
            ErrorKind::DuplicateName,
            format!("duplicate {what} `{name}`"),
        ))
    }
}

fn shape_error(location: Location, message: String) -> EmitError {
    EmitError::new(location, ErrorKind::Shape, message)
}

/// Checks a file read as JSON against every rule of the README and returns
/// it as the validated [`Ir`]. Format and version were checked before.
pub(crate) fn validate(raw: RawIr, file: &str) -> Result<Ir, EmitError> {
    let check = Checker { file };
    check.snake_identifier(check.at().item("model name"), &raw.model)?;
    let vectors = check_vectors(&check, raw.vectors)?;
    let constants = check_constants(&check, raw.constants, &vectors)?;
    let mut names = BTreeSet::new();
    let mut functions = Vec::with_capacity(raw.functions.len());
    for (position, function) in raw.functions.iter().enumerate() {
        let location = || check.at().item(format!("function {position}"));
        check.snake_identifier(location().item("name"), &function.name)?;
        insert_unique(
            &mut names,
            function.name.as_str(),
            location,
            "function name",
        )?;
    }
    for function in raw.functions {
        functions.push(check_function(&check, function, &vectors)?);
    }
    kind::check_kind(&check, &raw.kind, &raw.model, &functions)?;
    Ok(Ir {
        file: file.to_owned(),
        generator: raw.generator,
        casadi_version: raw.casadi_version,
        model: raw.model,
        doc: raw.doc,
        kind: raw.kind,
        vectors,
        constants,
        functions,
    })
}

fn vector_names(vectors: &[Vector]) -> String {
    if vectors.is_empty() {
        return "none".to_owned();
    }
    vectors
        .iter()
        .map(|v| format!("`{}`", v.name))
        .collect::<Vec<_>>()
        .join(", ")
}
