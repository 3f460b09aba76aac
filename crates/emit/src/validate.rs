//! The checks the IR README asks of a reader, in file order, stopping at the
//! first problem.

use std::collections::{BTreeMap, BTreeSet};

use crate::error::EmitError;
use crate::ir::{FORMAT, Function, Input, Instruction, Ir, MAX_OUTPUT_LEN, Op, Output, VERSION};

/// Rust's strict and reserved keywords (edition 2024, so `gen` too): none
/// of them can name a function or a parameter.
const KEYWORDS: &[&str] = &[
    "Self", "abstract", "as", "async", "await", "become", "box", "break", "const", "continue",
    "crate", "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if",
    "impl", "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub",
    "ref", "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// The file's display name, or a placeholder for an IR built in memory.
pub(crate) fn display_file(ir: &Ir) -> &str {
    if ir.file.is_empty() { "<ir>" } else { &ir.file }
}

/// Why `name` is not a plain (ASCII, non-raw) Rust identifier, if it is not.
pub(crate) fn identifier_problem(name: &str) -> Option<&'static str> {
    let mut chars = name.chars();
    let Some(first) = chars.next() else {
        return Some("it is empty");
    };
    if !(first.is_ascii_alphabetic() || first == '_') {
        return Some("it must start with an ASCII letter or `_`");
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Some("it may contain only ASCII letters, digits and `_`");
    }
    if name == "_" {
        return Some("`_` alone is not an identifier");
    }
    if KEYWORDS.contains(&name) {
        return Some("it is a Rust keyword");
    }
    None
}

/// Whether rustc's `non_snake_case` lint accepts `name`.
pub(crate) fn is_snake_case(name: &str) -> bool {
    let trimmed = name.trim_matches('_');
    !trimmed.contains("__") && !trimmed.chars().any(|c| c.is_ascii_uppercase())
}

fn check_identifier(
    file: &str,
    location: impl FnOnce() -> String,
    name: &str,
) -> Result<(), EmitError> {
    match identifier_problem(name) {
        None => Ok(()),
        Some(reason) => Err(EmitError::InvalidIdentifier {
            file: file.to_owned(),
            location: location(),
            name: name.to_owned(),
            reason: reason.to_owned(),
        }),
    }
}

/// Checks an IR against the README: format and version, names, shapes,
/// non-zeros, SSA order, constants and op counts.
pub fn validate(ir: &Ir) -> Result<(), EmitError> {
    let file = display_file(ir);
    if ir.format != FORMAT {
        return Err(EmitError::UnsupportedFormat {
            file: file.to_owned(),
            found: serde_json::Value::String(ir.format.clone()).to_string(),
        });
    }
    if ir.version != VERSION {
        return Err(EmitError::UnsupportedVersion {
            file: file.to_owned(),
            found: ir.version.to_string(),
        });
    }
    check_identifier(file, || "model name".to_owned(), &ir.model)?;
    let mut names = BTreeSet::new();
    for (position, function) in ir.functions.iter().enumerate() {
        check_identifier(
            file,
            || format!("function {position}, name"),
            &function.name,
        )?;
        insert_unique(
            &mut names,
            function.name.as_str(),
            file,
            || format!("function {position}"),
            "function name",
        )?;
        validate_function(file, function)?;
    }
    Ok(())
}

/// Checks one function; `file` only names it in errors.
pub(crate) fn validate_function(file: &str, function: &Function) -> Result<(), EmitError> {
    check_inputs(file, function)?;
    check_instructions(file, function)?;
    check_outputs(file, function)?;
    check_op_counts(file, function)
}

fn check_inputs(file: &str, function: &Function) -> Result<(), EmitError> {
    let name = &function.name;
    let mut input_names = BTreeSet::new();
    let mut labels = BTreeSet::new();
    for (position, input) in function.inputs.iter().enumerate() {
        check_identifier(
            file,
            || format!("function `{name}`, input {position}, name"),
            &input.name,
        )?;
        insert_unique(
            &mut input_names,
            input.name.as_str(),
            file,
            || format!("function `{name}`, input {position}"),
            "input name",
        )?;
        check_input_shape(file, name, input)?;
        for (index, label) in input.labels.iter().enumerate() {
            let location = || format!("function `{name}`, input `{}`, label {index}", input.name);
            check_identifier(file, location, label)?;
            insert_unique(
                &mut labels,
                label.as_str(),
                file,
                location,
                "label (labels are unique across all inputs of a function)",
            )?;
        }
    }
    Ok(())
}

fn check_input_shape(file: &str, function: &str, input: &Input) -> Result<(), EmitError> {
    let location = || format!("function `{function}`, input `{}`", input.name);
    if input.labels.is_empty() {
        return Err(EmitError::Empty {
            file: file.to_owned(),
            location: location(),
            message: "the input has no labels, so no entries (at least one is needed)".to_owned(),
        });
    }
    if input.units.len() != input.labels.len() {
        return Err(EmitError::Shape {
            file: file.to_owned(),
            location: location(),
            message: format!(
                "{} labels but {} units (one unit per label)",
                input.labels.len(),
                input.units.len()
            ),
        });
    }
    Ok(())
}

fn check_instructions(file: &str, function: &Function) -> Result<(), EmitError> {
    let name = &function.name;
    for (id, instruction) in function.instructions.iter().enumerate() {
        match instruction {
            Instruction::Input { input, index } => {
                let Some(declared) = function.inputs.get(*input) else {
                    return Err(EmitError::InputOutOfRange {
                        file: file.to_owned(),
                        function: name.clone(),
                        instruction: id,
                        input: *input,
                        inputs: function.inputs.len(),
                    });
                };
                if *index >= declared.labels.len() {
                    return Err(EmitError::InputIndexOutOfRange {
                        file: file.to_owned(),
                        function: name.clone(),
                        instruction: id,
                        input: declared.name.clone(),
                        index: *index,
                        len: declared.labels.len(),
                    });
                }
            }
            Instruction::Const { value, bits } => check_const(file, name, id, *value, *bits)?,
            Instruction::Apply { op, args } => {
                if args.len() != op.arity() {
                    return Err(EmitError::Arity {
                        file: file.to_owned(),
                        function: name.clone(),
                        instruction: id,
                        op: op.name().to_owned(),
                        expected: op.arity(),
                        found: args.len(),
                    });
                }
                if let Some(&operand) = args.iter().find(|&&arg| arg >= id) {
                    return Err(EmitError::UndefinedOperand {
                        file: file.to_owned(),
                        function: name.clone(),
                        instruction: id,
                        operand,
                    });
                }
            }
        }
    }
    Ok(())
}

fn check_const(
    file: &str,
    function: &str,
    id: usize,
    value: Option<f64>,
    bits: u64,
) -> Result<(), EmitError> {
    let number = f64::from_bits(bits);
    let agrees = match value {
        Some(v) => number.is_finite() && v.to_bits() == bits,
        None => !number.is_finite(),
    };
    if agrees {
        return Ok(());
    }
    Err(EmitError::ConstMismatch {
        file: file.to_owned(),
        function: function.to_owned(),
        instruction: id,
        bits,
        value,
    })
}

fn check_outputs(file: &str, function: &Function) -> Result<(), EmitError> {
    let name = &function.name;
    if function.outputs.is_empty() {
        return Err(EmitError::Empty {
            file: file.to_owned(),
            location: format!("function `{name}`"),
            message: "the function has no outputs (at least one is needed)".to_owned(),
        });
    }
    let mut output_names = BTreeSet::new();
    for (position, output) in function.outputs.iter().enumerate() {
        check_identifier(
            file,
            || format!("function `{name}`, output {position}, name"),
            &output.name,
        )?;
        insert_unique(
            &mut output_names,
            output.name.as_str(),
            file,
            || format!("function `{name}`, output {position}"),
            "output name",
        )?;
        check_output_shape(file, name, output)?;
        check_nonzeros(file, function, output)?;
    }
    Ok(())
}

fn check_output_shape(file: &str, function: &str, output: &Output) -> Result<(), EmitError> {
    let shape_error = |message: String| EmitError::Shape {
        file: file.to_owned(),
        location: format!("function `{function}`, output `{}`", output.name),
        message,
    };
    if output.rows == 0 || output.cols == 0 {
        return Err(shape_error(format!(
            "shape {}x{}: rows and cols must be at least 1",
            output.rows, output.cols
        )));
    }
    if output.len().is_none_or(|len| len > MAX_OUTPUT_LEN) {
        return Err(shape_error(format!(
            "shape {}x{} is too large (more than {MAX_OUTPUT_LEN} entries)",
            output.rows, output.cols
        )));
    }
    for (what, labels, expected) in [
        ("row_labels", &output.row_labels, output.rows),
        ("col_labels", &output.col_labels, output.cols),
    ] {
        match labels {
            Some(labels) if labels.len() != expected => {
                return Err(shape_error(format!(
                    "{what} has {} entries, the shape needs {expected}",
                    labels.len()
                )));
            }
            _ => {}
        }
    }
    Ok(())
}

fn check_nonzeros(file: &str, function: &Function, output: &Output) -> Result<(), EmitError> {
    let mut previous: Option<(usize, usize)> = None;
    for (position, nonzero) in output.nonzeros.iter().enumerate() {
        if nonzero.value >= function.instructions.len() {
            return Err(EmitError::UndefinedOutputValue {
                file: file.to_owned(),
                function: function.name.clone(),
                output: output.name.clone(),
                nonzero: position,
                value: nonzero.value,
                instructions: function.instructions.len(),
            });
        }
        if nonzero.row >= output.rows || nonzero.col >= output.cols {
            return Err(EmitError::NonzeroOutOfShape {
                file: file.to_owned(),
                function: function.name.clone(),
                output: output.name.clone(),
                nonzero: position,
                row: nonzero.row,
                col: nonzero.col,
                rows: output.rows,
                cols: output.cols,
            });
        }
        let key = (nonzero.col, nonzero.row);
        if let Some(before) = previous {
            if key == before {
                return Err(EmitError::NonzeroDuplicate {
                    file: file.to_owned(),
                    function: function.name.clone(),
                    output: output.name.clone(),
                    nonzero: position,
                    row: nonzero.row,
                    col: nonzero.col,
                });
            }
            if key < before {
                return Err(EmitError::NonzeroNotSorted {
                    file: file.to_owned(),
                    function: function.name.clone(),
                    output: output.name.clone(),
                    nonzero: position,
                    row: nonzero.row,
                    col: nonzero.col,
                    previous_row: before.1,
                    previous_col: before.0,
                });
            }
        }
        previous = Some(key);
    }
    Ok(())
}

/// Counts the instructions of each op, `input` and `const` excluded.
pub(crate) fn count_ops(function: &Function) -> BTreeMap<&'static str, usize> {
    let mut counts = BTreeMap::new();
    for instruction in &function.instructions {
        if let Instruction::Apply { op, .. } = instruction {
            *counts.entry(op.name()).or_insert(0) += 1;
        }
    }
    counts
}

fn check_op_counts(file: &str, function: &Function) -> Result<(), EmitError> {
    let error = |message: String| EmitError::OpCounts {
        file: file.to_owned(),
        function: function.name.clone(),
        message,
    };
    let actual = count_ops(function);
    let declared = &function.op_counts;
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

/// Records `name` in `seen`; [`EmitError::DuplicateName`] if it was there already.
fn insert_unique<'a>(
    seen: &mut BTreeSet<&'a str>,
    name: &'a str,
    file: &str,
    location: impl FnOnce() -> String,
    what: &str,
) -> Result<(), EmitError> {
    if seen.insert(name) {
        Ok(())
    } else {
        Err(EmitError::DuplicateName {
            file: file.to_owned(),
            location: location(),
            what: what.to_owned(),
            name: name.to_owned(),
        })
    }
}
