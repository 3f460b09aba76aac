//! The instruction listings of a function, for debugging the emitter (a
//! model edit is reviewed in the symbolic view, `crate::symbolic`): the
//! IR's SSA with inputs written by label ([`function_listing`]), and the
//! compiled form's statements as the printers print them
//! ([`compiled_listing`]).

use std::fmt::Write as _;

use crate::compiled::{Compiled, Named};
use crate::ir::{Function, Instruction, Ir, Op, Output};
use crate::literal;
use crate::lower::Statement;
use crate::names::PREPARED;
use crate::opt::{self, Id, Node};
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

/// The listing of `compiled`, what the printers print: the prepare step's
/// statements (with optimization, when something is prepared), then the
/// per-call ones, each value under the local name the generated Rust gives
/// it, each store or returned entry after the statement computing it.
pub(crate) fn compiled_listing(ir: &Ir, compiled: &Compiled<'_>) -> String {
    let function = compiled.function;
    let mut text = String::new();
    let _ = writeln!(text, "{}::{} (compiled)", ir.model, function.name);
    let mut input_names: Vec<(String, Vec<String>)> = function
        .inputs
        .iter()
        .map(|input| (input.name.clone(), input.labels().to_vec()))
        .collect();
    input_names.push((PREPARED.to_owned(), Vec::new()));
    if let Some(optimized) = compiled.optimized.as_ref().filter(|o| o.is_split()) {
        let names: Vec<(String, Vec<String>)> = optimized
            .parameter_inputs
            .iter()
            .map(|&i| input_names[i].clone())
            .collect();
        let _ = writeln!(
            text,
            "prepare ({} values, once per model):",
            optimized.prepared_len
        );
        statements(&mut text, &optimized.prepare, &names, &[]);
        let named = &optimized.prepare;
        for (k, &id) in named.program.outputs().iter().flatten().enumerate() {
            let _ = writeln!(text, "  {PREPARED}[{k}] = {}", value(named, id));
        }
    }
    text.push_str("per call:\n");
    statements(
        &mut text,
        &compiled.per_call,
        &input_names,
        &function.outputs,
    );
    let named = &compiled.per_call;
    if !named
        .lowered
        .statements
        .iter()
        .any(|s| matches!(s, Statement::Store { .. }))
    {
        for (output, ids) in function.outputs.iter().zip(named.program.outputs()) {
            for (nonzero, &id) in output.nonzeros.iter().zip(ids) {
                let label = entry_label(output, nonzero.row, nonzero.col);
                let _ = writeln!(text, "  {}{label} = {}", output.name, value(named, id));
            }
        }
    }
    let counts = opt::Counts::of(&named.program);
    let _ = writeln!(text, "ops per call: {counts}");
    text
}

/// A value as the listing writes it: a constant by its value, anything
/// else by its local name.
fn value(named: &Named, id: Id) -> String {
    match named.program.nodes()[id] {
        Node::Const(bits) => literal::shortest(f64::from_bits(bits)),
        _ => named.locals[id].to_string(),
    }
}

/// The statements of `named`, input `i` named `inputs[i]` (its name and
/// its entries' labels, by index where it has none), output `o`'s stores
/// into `outputs[o]`.
fn statements(
    text: &mut String,
    named: &Named,
    inputs: &[(String, Vec<String>)],
    outputs: &[Output],
) {
    let v = |id: Id| value(named, id);
    for statement in &named.lowered.statements {
        let line = match statement {
            Statement::Read { input, nodes } => {
                let (name, labels) = &inputs[*input];
                let mut nodes = nodes.clone();
                nodes.sort_by_key(|&(id, index)| (index, id));
                let entries: Vec<String> = nodes
                    .iter()
                    .map(|&(id, index)| {
                        let label = labels.get(index).cloned();
                        format!("{}={}", label.unwrap_or_else(|| index.to_string()), v(id))
                    })
                    .collect();
                format!("read {name}: {}", entries.join(" "))
            }
            Statement::SinCosBatch => {
                let lanes: Vec<String> = named
                    .lowered
                    .batch
                    .iter()
                    .map(|lane| {
                        let pick = |id: Option<Id>| id.map_or_else(|| "_".to_owned(), v);
                        format!(
                            "({}, {}) = sin_cos({})",
                            pick(lane.sin),
                            pick(lane.cos),
                            v(lane.argument)
                        )
                    })
                    .collect();
                format!("batch: {}", lanes.join("; "))
            }
            Statement::SinCos(pair) => format!(
                "({}, {}) = sin_cos({})",
                v(pair.sin),
                v(pair.cos),
                v(pair.argument)
            ),
            Statement::Assign(id) => {
                let node = named.program.nodes()[*id];
                let operands: Vec<String> = node.operands().into_iter().map(v).collect();
                let rhs = match (node, operands.as_slice()) {
                    (Node::Add(..), [a, b]) => format!("{a} + {b}"),
                    (Node::Sub(..), [a, b]) => format!("{a} - {b}"),
                    (Node::Mul(..), [a, b]) => format!("{a} * {b}"),
                    (Node::Div(..), [a, b]) => format!("{a} / {b}"),
                    (Node::Neg(_), [a]) => format!("-{a}"),
                    (Node::Recip(_), [a]) => format!("1 / {a}"),
                    (Node::Sin(_), [a]) => format!("sin({a})"),
                    (Node::Cos(_), [a]) => format!("cos({a})"),
                    (Node::Sign(_), [a]) => format!("sign({a})"),
                    (Node::Call1(op, _) | Node::Call2(op, ..), args) => {
                        format!("{}({})", op.name(), args.join(", "))
                    }
                    _ => panic!("listing: node {id} ({node:?}) is not an assignment"),
                };
                format!("{} = {rhs}", v(*id))
            }
            Statement::Store { output, entry } => {
                let id = named.program.outputs()[*output][*entry];
                let output = &outputs[*output];
                let nonzero = &output.nonzeros[*entry];
                let label = entry_label(output, nonzero.row, nonzero.col);
                format!("store {}{label} = {}", output.name, v(id))
            }
            Statement::Lanes => "per lane:".to_owned(),
        };
        let _ = writeln!(text, "  {line}");
    }
}
