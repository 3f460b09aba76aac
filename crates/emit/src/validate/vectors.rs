//! The checks of the model's vectors (names, labels, entries' constraints,
//! sampling ranges and defaults) and of its constant tables.

use std::collections::{BTreeMap, BTreeSet};

use super::{Checker, insert_unique, shape_error, vector_names};
use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{Constant, Constraint, RawConstant, RawVector, Sample, Vector, VectorKind};
use crate::names::VECTOR_MODULE_ITEMS;

pub(super) fn check_vectors(
    check: &Checker<'_>,
    raw: Vec<RawVector>,
) -> Result<Vec<Vector>, EmitError> {
    let mut names = BTreeSet::new();
    for (position, vector) in raw.iter().enumerate() {
        let location = || check.at().item(format!("vector {position}"));
        check.snake_identifier(location().item("name"), &vector.name)?;
        insert_unique(&mut names, vector.name.as_str(), location, "vector name")?;
    }
    raw.into_iter().map(|v| check_vector(check, v)).collect()
}

fn check_vector(check: &Checker<'_>, raw: RawVector) -> Result<Vector, EmitError> {
    let name = raw.name.clone();
    let at = || check.at().item(format!("vector `{name}`"));
    if raw.labels.is_empty() {
        return Err(shape_error(
            at(),
            "the vector has no labels, so no entries (at least one is needed)".to_owned(),
        ));
    }
    let len = raw.labels.len();
    for (what, found) in [
        ("units", raw.units.len()),
        ("entry_docs", raw.entry_docs.len()),
        ("constraints", raw.constraints.len()),
        ("samples", raw.samples.len()),
    ] {
        if found != len {
            return Err(shape_error(
                at(),
                format!("{len} labels but {found} {what} (one per label)"),
            ));
        }
    }
    // Labels become index constants (upper case) and, for parameters, struct
    // fields (lower case): both spellings must be identifiers and unique.
    let mut labels = BTreeSet::new();
    let mut upper = BTreeSet::new();
    let mut lower = BTreeSet::new();
    for (index, label) in raw.labels.iter().enumerate() {
        let location = || at().item(format!("label {index}"));
        check.identifier(location(), label)?;
        insert_unique(&mut labels, label.as_str(), location, "label")?;
        let constant = label.to_ascii_uppercase();
        if VECTOR_MODULE_ITEMS.contains(&constant.as_str()) || !upper.insert(constant.clone()) {
            return Err(EmitError::new(
                location(),
                ErrorKind::DuplicateName,
                format!(
                    "label `{label}` gives the index constant `{constant}`, which another label or a generated item already takes"
                ),
            ));
        }
        if raw.kind == VectorKind::Parameter {
            let field = label.to_ascii_lowercase();
            check.identifier(location(), &field)?;
            if !lower.insert(field.clone()) {
                return Err(EmitError::new(
                    location(),
                    ErrorKind::DuplicateName,
                    format!(
                        "label `{label}` gives the field `{field}`, which another label already takes"
                    ),
                ));
            }
        }
    }
    match (raw.kind, &raw.defaults) {
        (VectorKind::Parameter, None) => {
            return Err(EmitError::new(
                at(),
                ErrorKind::Vector,
                "a parameter vector needs `defaults`, one per label",
            ));
        }
        (VectorKind::PerCall, Some(_)) => {
            return Err(EmitError::new(
                at(),
                ErrorKind::Vector,
                "a per_call vector has no `defaults` (only parameters do)",
            ));
        }
        (_, Some(defaults)) if defaults.len() != len => {
            return Err(shape_error(
                at(),
                format!(
                    "{len} labels but {} defaults (one per label)",
                    defaults.len()
                ),
            ));
        }
        _ => {}
    }
    for (index, label) in raw.labels.iter().enumerate() {
        let location = || at().item(format!("entry `{label}`"));
        check_entry(
            location,
            raw.constraints[index],
            raw.samples[index],
            raw.defaults.as_ref().map(|d| d[index]),
        )?;
    }
    Ok(Vector {
        name: raw.name,
        doc: raw.doc,
        kind: raw.kind,
        labels: raw.labels,
        units: raw.units,
        entry_docs: raw.entry_docs,
        defaults: raw.defaults,
        constraints: raw.constraints,
        samples: raw.samples,
    })
}

/// An entry's constraint is well formed, its sampling range a finite,
/// non-empty interval inside the constraint, and its default obeys it.
fn check_entry(
    location: impl Fn() -> Location,
    constraint: Constraint,
    sample: Sample,
    default: Option<f64>,
) -> Result<(), EmitError> {
    let fail = |message: String| Err(EmitError::new(location(), ErrorKind::Vector, message));
    if let Constraint::Range([min, max]) = constraint {
        if !(min.is_finite() && max.is_finite() && min < max) {
            return fail(format!(
                "constraint range [{min}, {max}] is not a finite interval with min < max"
            ));
        }
    }
    let [low, high] = sample.bounds();
    if !(low.is_finite() && high.is_finite() && low < high) {
        return fail(format!(
            "sampling range [{low}, {high}] is not a finite interval with min < max"
        ));
    }
    if matches!(sample, Sample::LogUniform(_)) && low <= 0.0 {
        return fail(format!(
            "log_uniform sampling range [{low}, {high}] must start above 0"
        ));
    }
    if !(constraint.admits(low) && constraint.admits(high)) {
        return fail(format!(
            "sampling range [{low}, {high}] leaves the constraint {}",
            constraint_text(constraint)
        ));
    }
    if let Some(value) = default {
        if !(value.is_finite() && constraint.admits(value)) {
            return fail(format!(
                "default {value} breaks the constraint {}",
                constraint_text(constraint)
            ));
        }
    }
    Ok(())
}

/// The IR spelling of a constraint, for messages.
fn constraint_text(constraint: Constraint) -> String {
    match constraint {
        Constraint::Positive => "`positive`".to_owned(),
        Constraint::NonNegative => "`non_negative`".to_owned(),
        Constraint::Free => "`free`".to_owned(),
        Constraint::Range([min, max]) => format!("`range` [{min}, {max}]"),
    }
}

pub(super) fn check_constants(
    check: &Checker<'_>,
    raw: Vec<RawConstant>,
    vectors: &[Vector],
) -> Result<Vec<Constant>, EmitError> {
    let mut names: BTreeMap<&str, BTreeSet<String>> = BTreeMap::new();
    for vector in vectors {
        names.insert(
            vector.name.as_str(),
            vector
                .labels
                .iter()
                .map(|l| l.to_ascii_uppercase())
                .collect(),
        );
    }
    let mut constants = Vec::with_capacity(raw.len());
    for (position, constant) in raw.into_iter().enumerate() {
        let at = || {
            check
                .at()
                .item(format!("constant {position} (`{}`)", constant.name))
        };
        check.snake_identifier(at(), &constant.name)?;
        let Some(vector) = vectors.iter().find(|v| v.name == constant.vector) else {
            return Err(EmitError::new(
                at(),
                ErrorKind::Vector,
                format!(
                    "no vector `{}` (the file declares: {})",
                    constant.vector,
                    vector_names(vectors)
                ),
            ));
        };
        let taken = names.entry(vector.name.as_str()).or_default();
        let upper = constant.name.to_ascii_uppercase();
        if VECTOR_MODULE_ITEMS.contains(&upper.as_str()) || !taken.insert(upper.clone()) {
            return Err(EmitError::new(
                at(),
                ErrorKind::DuplicateName,
                format!(
                    "`{upper}` is already an item of vector `{}`'s module",
                    vector.name
                ),
            ));
        }
        if constant.col_labels.is_empty() {
            return Err(shape_error(
                at(),
                "a constant table needs at least one column label".to_owned(),
            ));
        }
        let mut labels = BTreeSet::new();
        for (index, label) in constant.col_labels.iter().enumerate() {
            let location = || at().item(format!("column label {index}"));
            check.identifier(location(), label)?;
            insert_unique(&mut labels, label.as_str(), location, "column label")?;
        }
        if constant.values.len() != vector.len() {
            return Err(shape_error(
                at(),
                format!(
                    "{} rows, vector `{}` has {} entries (one row per entry)",
                    constant.values.len(),
                    vector.name,
                    vector.len()
                ),
            ));
        }
        for (row, values) in constant.values.iter().enumerate() {
            if values.len() != constant.col_labels.len() {
                return Err(shape_error(
                    at().item(format!("row {row}")),
                    format!(
                        "{} values, the table has {} columns",
                        values.len(),
                        constant.col_labels.len()
                    ),
                ));
            }
        }
        constants.push(Constant {
            name: constant.name,
            doc: constant.doc,
            vector: constant.vector,
            col_labels: constant.col_labels,
            values: constant.values,
        });
    }
    Ok(constants)
}
