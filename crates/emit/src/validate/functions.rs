//! The checks of one function: its inputs, its instructions (operands
//! defined before use, arities), its outputs (shapes, labels, sorted
//! structural non-zeros) and its op counts.

use std::collections::{BTreeMap, BTreeSet};

use super::{Checker, insert_unique, shape_error, vector_names};
use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{
    Function, Input, Instruction, MAX_OUTPUT_LEN, Op, OpCounts, Output, RawError, RawFunction,
    RawOutput, Vector,
};
use crate::names::{entry_name, input_clash, output_clash};

pub(super) fn check_function(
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
