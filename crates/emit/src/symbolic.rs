//! The symbolic view of a function, for reviewing a model edit: every
//! structural non-zero of every output on its own line, labelled by its row
//! and column, as an infix expression in the inputs' labels.
//!
//! An entry's text depends only on its own expression, so a model edit
//! changes the text of exactly the entries whose expression it changes:
//!
//! - terms are compared by structure, not by SSA id ([`terms`]);
//! - a subexpression of [`terms::MIN_NAMED_OPS`] or more operations that the
//!   entry uses twice or more is written once, on an indented line under the
//!   entry, and referred to by a name local to the entry; smaller repeats
//!   (`cos(theta)`, `(D^2)^2`, `rho*(D^2)^2`) are easier to read again than
//!   to look up;
//! - a name is a short hash of the named subexpression (`s3f1`), not its
//!   position: a subexpression that appears or disappears in an entry does
//!   not rename the others, so the entry's diff is its own line plus the
//!   definitions that really changed. Definitions are listed in order of
//!   first appearance.
//!
//! The infix rules are [`infix`]'s.

mod entry;
mod infix;
mod terms;
#[cfg(test)]
mod tests;

use std::fmt::Write as _;

use crate::compiled::Compiled;
use crate::ir::{Function, Ir, OpCounts, Output, VectorKind};
use crate::opt;
use crate::rust::split_lines;

use terms::Terms;

/// The view of one (validated) function of `ir`, its op counts from
/// `compiled` (compiled with every pass, as the Rust printer's default).
pub(crate) fn function_view(ir: &Ir, compiled: &Compiled<'_>) -> String {
    let function = compiled.function;
    let mut text = String::new();
    let _ = writeln!(text, "{}::{}", ir.model, function.name);
    if let Some(line) = function
        .doc
        .iter()
        .flat_map(|line| split_lines(line))
        .find(|line| !line.is_empty())
    {
        let _ = writeln!(text, "  {line}");
    }
    text.push_str("inputs:\n");
    for input in &function.inputs {
        let kind = match input.vector.kind {
            VectorKind::Parameter => " (parameter)",
            VectorKind::PerCall => "",
        };
        let _ = writeln!(text, "  {}{kind}: {}", input.name, input.labels().join(" "));
    }
    push_counts(&mut text, compiled);

    let terms = Terms::of(function);
    let prefix = name_prefix(function);
    for output in &function.outputs {
        let _ = writeln!(
            text,
            "\n{} ({}x{}, {} non-zeros, column by column): {}",
            output.name,
            output.rows,
            output.cols,
            output.nonzeros.len(),
            output.doc
        );
        for nonzero in &output.nonzeros {
            let label = entry_label(output, nonzero.row, nonzero.col);
            let entry = terms.entry(terms.value(nonzero.value), &prefix);
            let _ = writeln!(text, "{label} = {}", entry.expression);
            for (name, definition) in &entry.bindings {
                let _ = writeln!(text, "    {name} = {definition}");
            }
        }
    }
    text
}

/// The op counts as derived and, per call and once per model, after the
/// optimizing middle end: what the generated `F_prepared` and `prepare_F`
/// cost (the Rust printer reads the same compiled form).
fn push_counts(text: &mut String, compiled: &Compiled<'_>) {
    let function = compiled.function;
    let _ = writeln!(text, "ops as derived: {}", ir_counts(&function.op_counts));
    let _ = writeln!(
        text,
        "ops per call, optimized: {}",
        opt::Counts::of(&compiled.per_call.program)
    );
    let (prepare, prepared_len) = compiled.optimized.as_ref().map_or_else(
        || (opt::Counts::default(), 0),
        |optimized| {
            (
                opt::Counts::of(&optimized.prepare.program),
                optimized.prepared_len,
            )
        },
    );
    let _ = writeln!(
        text,
        "ops once per model, optimized: {prepare}; prepared values: {prepared_len}"
    );
}

fn ir_counts(counts: &OpCounts) -> String {
    let mut text = format!("total {}", counts.total);
    let mut separator = ": ";
    for (name, count) in &counts.by_op {
        let _ = write!(text, "{separator}{name} {count}");
        separator = ", ";
    }
    text
}

/// `xdot[w]` for a column, `A[q, p]` for a matrix; an index where the output
/// has no labels.
fn entry_label(output: &Output, row: usize, col: usize) -> String {
    let label = |labels: Option<&Vec<String>>, index: usize| {
        labels
            .and_then(|labels| labels.get(index))
            .cloned()
            .unwrap_or_else(|| index.to_string())
    };
    let row = label(output.row_labels.as_ref(), row);
    if output.cols == 1 {
        format!("{}[{row}]", output.name)
    } else {
        let col = label(output.col_labels.as_ref(), col);
        format!("{}[{row}, {col}]", output.name)
    }
}

/// The prefix of the local names, `s` unless an input label already looks
/// like a local name (`s1`, `sec`: `s` and hex digits), then `s_`, `s__`,
/// ...
fn name_prefix(function: &Function) -> String {
    let mut prefix = String::from("s");
    let clashes = |prefix: &str| {
        function
            .inputs
            .iter()
            .flat_map(|input| input.labels())
            .any(|label| {
                label.strip_prefix(prefix).is_some_and(|rest| {
                    !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_hexdigit())
                })
            })
    };
    while clashes(&prefix) {
        prefix.push('_');
    }
    prefix
}
