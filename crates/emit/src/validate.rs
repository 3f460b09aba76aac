//! The IR's one validator: every rule of `generated/ir/README.md`, checked
//! while the JSON form is turned into the validated [`Ir`].
//!
//! The derivation (`codegen/`) runs this code on what it writes (through the
//! `dronegen-ir-check` binary), so the rules live here only.

use std::collections::{BTreeMap, BTreeSet};

use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{
    Constant, Constraint, Function, Input, Instruction, Ir, MAX_OUTPUT_LEN, Op, OpCounts, Output,
    RawConstant, RawError, RawFunction, RawIr, RawOutput, RawVector, Sample, Vector, VectorKind,
};
use crate::names::{
    VECTOR_MODULE_ITEMS, entry_name, identifier_problem, input_clash, is_snake_case, output_clash,
};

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
    Ok(Ir {
        file: file.to_owned(),
        generator: raw.generator,
        casadi_version: raw.casadi_version,
        model: raw.model,
        doc: raw.doc,
        vectors,
        constants,
        functions,
    })
}

fn check_vectors(check: &Checker<'_>, raw: Vec<RawVector>) -> Result<Vec<Vector>, EmitError> {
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

fn check_constants(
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

fn check_function(
    check: &Checker<'_>,
    raw: RawFunction,
    vectors: &[Vector],
) -> Result<Function, EmitError> {
    let name = raw.name.clone();
    let inputs = check_inputs(check, &raw, vectors)?;
    let mut instructions = Vec::with_capacity(raw.instructions.len());
    for (id, instruction) in raw.instructions.into_iter().enumerate() {
        let at = || check.in_function(&name).instruction(id);
        let instruction = instruction.into_instruction().map_err(|e| {
            let kind = match e {
                RawError::UnknownOp(_) => ErrorKind::UnknownOp,
                RawError::Malformed(_) => ErrorKind::MalformedInstruction,
                RawError::Bits(_) | RawError::Mismatch { .. } => ErrorKind::Constant,
            };
            EmitError::new(at(), kind, e.to_string())
        })?;
        check_instruction(&instruction, &inputs, &instructions, at)?;
        instructions.push(instruction);
    }
    if raw.outputs.is_empty() {
        return Err(shape_error(
            check.in_function(&name),
            "the function has no outputs (at least one is needed)".to_owned(),
        ));
    }
    let mut output_names = BTreeSet::new();
    for (position, output) in raw.outputs.iter().enumerate() {
        let location = || check.in_function(&name).item(format!("output {position}"));
        check.identifier(location().item("name"), &output.name)?;
        insert_unique(
            &mut output_names,
            output.name.as_str(),
            location,
            "output name",
        )?;
    }
    let outputs = raw
        .outputs
        .into_iter()
        .map(|output| check_output(check, &name, output, instructions.len()))
        .collect::<Result<Vec<_>, _>>()?;
    check_op_counts(check, &name, &instructions, &raw.op_counts)?;
    // A function with structural zeros also has an `F_into` form, whose
    // arguments are the inputs, maybe the prepared values, and the outputs.
    if outputs
        .iter()
        .any(|output| output.nonzeros.len() < output.len())
    {
        let input_names: Vec<&str> = inputs.iter().map(|input| input.name.as_str()).collect();
        for (position, output) in outputs.iter().enumerate() {
            if let Some(message) = output_clash(&output.name, &name, &input_names) {
                return Err(EmitError::new(
                    check
                        .in_function(&name)
                        .item(format!("output {position}, name")),
                    ErrorKind::InvalidIdentifier,
                    message,
                ));
            }
        }
    }
    Ok(Function {
        name: raw.name,
        doc: raw.doc,
        inputs,
        outputs,
        instructions,
        op_counts: raw.op_counts,
    })
}

fn check_inputs(
    check: &Checker<'_>,
    raw: &RawFunction,
    vectors: &[Vector],
) -> Result<Vec<Input>, EmitError> {
    let name = &raw.name;
    let mut input_names = BTreeSet::new();
    let mut labels = BTreeSet::new();
    let mut inputs = Vec::with_capacity(raw.inputs.len());
    for (position, input) in raw.inputs.iter().enumerate() {
        let at = || check.in_function(name).item(format!("input {position}"));
        check.identifier(at().item("name"), &input.name)?;
        insert_unique(&mut input_names, input.name.as_str(), at, "input name")?;
        let Some(vector) = vectors.iter().find(|v| v.name == input.vector) else {
            return Err(EmitError::new(
                at(),
                ErrorKind::Vector,
                format!(
                    "no vector `{}` (the file declares: {})",
                    input.vector,
                    vector_names(vectors)
                ),
            ));
        };
        for label in &vector.labels {
            insert_unique(
                &mut labels,
                label.as_str(),
                || {
                    check
                        .in_function(name)
                        .item(format!("input `{}` (vector `{}`)", input.name, vector.name))
                },
                "label (labels are unique across all inputs of a function)",
            )?;
        }
        inputs.push(Input {
            name: input.name.clone(),
            vector: vector.clone(),
        });
    }
    // The emitted functions read each input entry into a local of its own
    // and name their values `t_...`: no input may take one of those names.
    let entries: Vec<String> = inputs
        .iter()
        .flat_map(|input| {
            input
                .labels()
                .iter()
                .map(|label| entry_name(&input.name, label))
        })
        .collect();
    for (position, input) in inputs.iter().enumerate() {
        if let Some(message) = input_clash(&input.name, &entries) {
            return Err(EmitError::new(
                check
                    .in_function(name)
                    .item(format!("input {position}"))
                    .item("name"),
                ErrorKind::InvalidIdentifier,
                message,
            ));
        }
    }
    Ok(inputs)
}

fn check_instruction(
    instruction: &Instruction,
    inputs: &[Input],
    earlier: &[Instruction],
    at: impl Fn() -> Location,
) -> Result<(), EmitError> {
    match instruction {
        Instruction::Input { input, index } => {
            let Some(declared) = inputs.get(*input) else {
                return Err(EmitError::new(
                    at(),
                    ErrorKind::Undefined,
                    format!(
                        "input {input} is out of range (the function has {} input(s))",
                        inputs.len()
                    ),
                ));
            };
            if *index >= declared.len() {
                return Err(EmitError::new(
                    at(),
                    ErrorKind::Undefined,
                    format!(
                        "index {index} of input `{}` is out of range (it has {} entries)",
                        declared.name,
                        declared.len()
                    ),
                ));
            }
        }
        Instruction::Const { .. } => {}
        Instruction::Apply { op, args } => {
            if args.len() != op.arity() {
                return Err(EmitError::new(
                    at(),
                    ErrorKind::Arity,
                    format!(
                        "op `{op}` takes {} operand(s), got {}",
                        op.arity(),
                        args.len()
                    ),
                ));
            }
            if let Some(&operand) = args.iter().find(|&&arg| arg >= earlier.len()) {
                return Err(EmitError::new(
                    at(),
                    ErrorKind::Undefined,
                    format!("operand {operand} is not defined before use"),
                ));
            }
            if *op == Op::Constpow {
                let exponent = args.get(1).and_then(|&b| earlier.get(b));
                if !matches!(exponent, Some(Instruction::Const { .. })) {
                    return Err(EmitError::new(
                        at(),
                        ErrorKind::Constant,
                        "the exponent of `constpow` must be a `const`",
                    ));
                }
            }
        }
    }
    Ok(())
}

fn check_output(
    check: &Checker<'_>,
    function: &str,
    raw: RawOutput,
    instructions: usize,
) -> Result<Output, EmitError> {
    let at = || {
        check
            .in_function(function)
            .item(format!("output `{}`", raw.name))
    };
    if raw.rows == 0 || raw.cols == 0 {
        return Err(shape_error(
            at(),
            format!(
                "shape {}x{}: rows and cols must be at least 1",
                raw.rows, raw.cols
            ),
        ));
    }
    if raw
        .rows
        .checked_mul(raw.cols)
        .is_none_or(|len| len > MAX_OUTPUT_LEN)
    {
        return Err(shape_error(
            at(),
            format!(
                "shape {}x{} is too large (more than {MAX_OUTPUT_LEN} entries)",
                raw.rows, raw.cols
            ),
        ));
    }
    for (what, labels, expected) in [
        ("row_labels", &raw.row_labels, raw.rows),
        ("col_labels", &raw.col_labels, raw.cols),
    ] {
        let Some(labels) = labels else { continue };
        if labels.len() != expected {
            return Err(shape_error(
                at(),
                format!(
                    "{what} has {} entries, the shape needs {expected}",
                    labels.len()
                ),
            ));
        }
        for (index, label) in labels.iter().enumerate() {
            check.identifier(at().item(format!("{what} {index}")), label)?;
        }
    }
    let mut previous: Option<(usize, usize)> = None;
    for (position, nonzero) in raw.nonzeros.iter().enumerate() {
        let here = || {
            check
                .in_function(function)
                .item(format!("output `{}`, nonzero {position}", raw.name))
        };
        if nonzero.value >= instructions {
            return Err(EmitError::new(
                here(),
                ErrorKind::Undefined,
                format!(
                    "value {} is not defined (the function has {instructions} instruction(s))",
                    nonzero.value
                ),
            ));
        }
        let (row, col) = (nonzero.row, nonzero.col);
        if row >= raw.rows || col >= raw.cols {
            return Err(EmitError::new(
                here(),
                ErrorKind::Nonzero,
                format!(
                    "({row}, {col}) is outside the {}x{} shape",
                    raw.rows, raw.cols
                ),
            ));
        }
        let key = (col, row);
        if let Some(before) = previous {
            if key == before {
                return Err(EmitError::new(
                    here(),
                    ErrorKind::Nonzero,
                    format!("({row}, {col}) is listed twice"),
                ));
            }
            if key < before {
                return Err(EmitError::new(
                    here(),
                    ErrorKind::Nonzero,
                    format!(
                        "({row}, {col}) follows ({}, {}); non-zeros must be sorted column-major, by (col, row)",
                        before.1, before.0
                    ),
                ));
            }
        }
        previous = Some(key);
    }
    Ok(Output {
        name: raw.name,
        doc: raw.doc,
        rows: raw.rows,
        cols: raw.cols,
        row_labels: raw.row_labels,
        col_labels: raw.col_labels,
        nonzeros: raw.nonzeros,
    })
}

/// Counts the instructions of each op, `input` and `const` excluded.
pub(crate) fn count_ops(instructions: &[Instruction]) -> BTreeMap<&'static str, usize> {
    let mut counts = BTreeMap::new();
    for instruction in instructions {
        if let Instruction::Apply { op, .. } = instruction {
            *counts.entry(op.name()).or_insert(0) += 1;
        }
    }
    counts
}

fn check_op_counts(
    check: &Checker<'_>,
    function: &str,
    instructions: &[Instruction],
    declared: &OpCounts,
) -> Result<(), EmitError> {
    let error = |message: String| {
        EmitError::new(
            check.in_function(function).item("op_counts"),
            ErrorKind::OpCounts,
            message,
        )
    };
    let actual = count_ops(instructions);
    for (name, &count) in &declared.by_op {
        if Op::from_name(name).is_none() {
            return Err(error(if name == "input" || name == "const" {
                format!("by_op counts `{name}`, which op_counts excludes")
            } else {
                format!("by_op names unknown op `{name}`")
            }));
        }
        let found = actual.get(name.as_str()).copied().unwrap_or(0);
        if count != found {
            return Err(error(format!(
                "by_op says {count} `{name}`, the instructions have {found}"
            )));
        }
    }
    if let Some((name, found)) = actual
        .iter()
        .find(|(name, _)| !declared.by_op.contains_key(**name))
    {
        return Err(error(format!(
            "by_op does not list `{name}`, the instructions have {found}"
        )));
    }
    let sum = declared
        .by_op
        .values()
        .try_fold(0usize, |sum, &count| sum.checked_add(count));
    if sum != Some(declared.total) {
        return Err(error(match sum {
            Some(sum) => format!("total is {}, by_op sums to {sum}", declared.total),
            None => format!("total is {}, by_op overflows", declared.total),
        }));
    }
    Ok(())
}
