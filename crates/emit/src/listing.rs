//! The instruction listing of a function: its SSA with inputs written by
//! label, for debugging the emitter (a model edit is reviewed in the
//! symbolic view, `crate::symbolic`).

use std::fmt::Write as _;

use crate::ir::{Function, Instruction, Ir, Op, Output};
use crate::literal;
use crate::rust::split_lines;

/// How an operand or an output entry is written: an input by its label, a
/// constant feeding an output by its value, anything else as `t{id}`.
fn operand(function: &Function, id: usize) -> String {
    match function.instructions.get(id) {
        Some(Instruction::Input { input, index }) => function
            .inputs
            .get(*input)
            .and_then(|input| input.labels().get(*index))
            .cloned()
            .unwrap_or_else(|| format!("t{id}")),
        _ => format!("t{id}"),
    }
}

fn output_value(function: &Function, id: usize) -> String {
    match function.instructions.get(id) {
        Some(Instruction::Const { bits }) => literal::shortest(f64::from_bits(*bits)),
        _ => operand(function, id),
    }
}

/// The right-hand side of one instruction.
fn rhs(function: &Function, instruction: &Instruction) -> Option<String> {
    let (op, args) = match instruction {
        Instruction::Input { .. } => return None,
        Instruction::Const { bits } => return Some(literal::shortest(f64::from_bits(*bits))),
        Instruction::Apply { op, args } => (*op, args),
    };
    let args: Vec<String> = args.iter().map(|&id| operand(function, id)).collect();
    let infix = match op {
        Op::Add => Some("+"),
        Op::Sub => Some("-"),
        Op::Mul => Some("*"),
        Op::Div => Some("/"),
        _ => None,
    };
    Some(match (infix, args.as_slice()) {
        (Some(symbol), [a, b]) => format!("{a} {symbol} {b}"),
        (None, [a]) if op == Op::Neg => format!("-{a}"),
        _ => format!("{}({})", op.name(), args.join(", ")),
    })
}

fn entry_label(output: &Output, row: usize, col: usize) -> String {
    let row_label = output
        .row_labels
        .as_ref()
        .and_then(|labels| labels.get(row));
    let col_label = output
        .col_labels
        .as_ref()
        .and_then(|labels| labels.get(col));
    if output.cols == 1 {
        return match row_label {
            Some(label) => format!("[{row}] ({label})"),
            None => format!("[{row}]"),
        };
    }
    match (row_label, col_label) {
        (None, None) => format!("[{row}, {col}]"),
        (r, c) => {
            let r = r.cloned().unwrap_or_else(|| row.to_string());
            let c = c.cloned().unwrap_or_else(|| col.to_string());
            format!("[{row}, {col}] ({r}, {c})")
        }
    }
}

/// The listing of one (validated) function of `ir`.
pub(crate) fn function_listing(ir: &Ir, function: &Function) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}::{}", ir.model, function.name);
    for line in function.doc.iter().flat_map(|line| split_lines(line)) {
        if line.is_empty() {
            text.push('\n');
        } else {
            let _ = writeln!(text, "  {line}");
        }
    }
    text.push_str("inputs:\n");
    for input in &function.inputs {
        let _ = writeln!(
            text,
            "  {}[{}]: {}",
            input.name,
            input.len(),
            input.labels().join(" ")
        );
    }
    let live = ir_liveness(function);
    for (id, instruction) in function.instructions.iter().enumerate() {
        if let Some(rhs) = rhs(function, instruction) {
            let dead = if live[id] { "" } else { "  # unused" };
            let _ = writeln!(text, "t{id} = {rhs}{dead}");
        }
    }
    text.push_str("outputs:\n");
    for output in &function.outputs {
        if output.nonzeros.is_empty() {
            let _ = writeln!(
                text,
                "  {} ({}x{}): all zero",
                output.name, output.rows, output.cols
            );
        }
        for nonzero in &output.nonzeros {
            let _ = writeln!(
                text,
                "  {}{} = {}",
                output.name,
                entry_label(output, nonzero.row, nonzero.col),
                output_value(function, nonzero.value)
            );
        }
    }
    let counts = &function.op_counts;
    let _ = write!(text, "ops: total {}", counts.total);
    let parts: Vec<String> = counts
        .by_op
        .iter()
        .map(|(name, count)| format!("{name} {count}"))
        .collect();
    if !parts.is_empty() {
        let _ = write!(text, ": {}", parts.join(", "));
    }
    text.push('\n');
    text
}

/// Which instructions some output needs, through the IR's own operands (a
/// `constpow`'s exponent included, although the printer writes small powers
/// as products).
fn ir_liveness(function: &Function) -> Vec<bool> {
    let mut live = vec![false; function.instructions.len()];
    for output in &function.outputs {
        for nonzero in &output.nonzeros {
            live[nonzero.value] = true;
        }
    }
    // Operands come strictly earlier, so one backward sweep suffices.
    for id in (0..live.len()).rev() {
        if !live[id] {
            continue;
        }
        let operands = function
            .instructions
            .get(id)
            .map_or(&[][..], Instruction::args);
        for &operand in operands {
            live[operand] = true;
        }
    }
    live
}
