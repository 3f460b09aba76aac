//! The doc comments and lint allowances of the emitted items.

use std::fmt::Write as _;

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use crate::ir::{Function, Input, Output};
use crate::names::is_snake_case;
use crate::scalar::Scalar;

/// `#[doc = " line"]` attributes, one per line (an empty line stays empty).
pub(crate) fn doc_attrs(lines: &[String]) -> TokenStream {
    let attrs = lines.iter().flat_map(|line| split_lines(line)).map(|line| {
        let line = if line.is_empty() {
            line
        } else {
            format!(" {line}")
        };
        quote!(#[doc = #line])
    });
    quote!(#(#attrs)*)
}

/// `#[allow(non_snake_case)]` where a function or input name needs it.
pub(crate) fn allow_case(function: &Function) -> TokenStream {
    if is_snake_case(&function.name)
        && function
            .inputs
            .iter()
            .all(|input| is_snake_case(&input.name))
    {
        quote!()
    } else {
        quote!(#[allow(non_snake_case)])
    }
}

/// `#[allow(non_snake_case)]` where a name of an `_into` function (input
/// and output names included) needs it.
pub(crate) fn allow_case_into(function: &Function) -> TokenStream {
    if function
        .outputs
        .iter()
        .all(|output| is_snake_case(&output.name))
    {
        allow_case(function)
    } else {
        quote!(#[allow(non_snake_case)])
    }
}

/// The doc comment of `F_into` beside `F` (or `F_prepared`).
pub(crate) fn into_doc(function: &Function, name: &Ident) -> Vec<String> {
    let outputs: Vec<String> = function
        .outputs
        .iter()
        .map(|output| {
            format!(
                "`{}` ({} of {} entries)",
                output.name,
                output.nonzeros.len(),
                output.len()
            )
        })
        .collect();
    vec![format!(
        "[`{name}()`] into caller-owned arrays: writes only the structural non-zeros of {}, \
             at the flat column-major indices [`{name}()`] returns them at; every other entry \
             is left as it was (a structural zero: zero the arrays once, then call this as \
             often as needed).",
        outputs.join(", ")
    )]
}

/// The doc comment of a function, line by line, in SymForce's shape: what it
/// computes, its inputs, its outputs, its operation count.
pub(crate) fn function_doc(
    function: &Function,
    used: &[bool],
    ops: &[String],
    scalar: Scalar,
) -> Vec<String> {
    let mut lines: Vec<String> = function
        .doc
        .iter()
        .flat_map(|line| split_lines(line))
        .collect();
    if !lines.is_empty() {
        lines.push(String::new());
    }
    lines.push("# Inputs".to_owned());
    lines.push(String::new());
    if function.inputs.is_empty() {
        lines.push("None.".to_owned());
    }
    for (index, input) in function.inputs.iter().enumerate() {
        // Without a record of what is read (`used` empty), every input counts as used.
        input_doc(&mut lines, input, used.is_empty() || used[index]);
    }
    lines.push(String::new());
    lines.push("# Outputs".to_owned());
    lines.push(String::new());
    if let [_, _, ..] = function.outputs.as_slice() {
        let names: Vec<&str> = function.outputs.iter().map(|o| o.name.as_str()).collect();
        lines.push(format!("Returns `({})`.", names.join(", ")));
        lines.push(String::new());
    }
    for output in &function.outputs {
        output_doc(&mut lines, output, scalar);
    }
    lines.push(String::new());
    lines.extend(ops.iter().cloned());
    lines
}

/// The lines of one doc entry; an empty entry stays an empty line.
pub(crate) fn split_lines(text: &str) -> Vec<String> {
    if text.is_empty() {
        return vec![String::new()];
    }
    text.lines()
        .map(|line| line.trim_end().to_owned())
        .collect()
}

fn input_doc(lines: &mut Vec<String>, input: &Input, used: bool) {
    let unused = if used {
        ""
    } else {
        " (not used by this function)"
    };
    let len = input.len();
    lines.push(format!(
        "- `{}`: {}; {len} entr{}{unused}:",
        input.name,
        one_line(&input.vector.doc),
        if len == 1 { "y" } else { "ies" },
    ));
    for (index, (label, unit)) in input.labels().iter().zip(&input.vector.units).enumerate() {
        lines.push(format!("  - {index}: `{label}` ({})", one_line(unit)));
    }
}

fn output_doc(lines: &mut Vec<String>, output: &Output, scalar: Scalar) {
    let real = scalar.name();
    let len = output.len();
    let nonzeros = output.nonzeros.len();
    lines.push(format!(
        "- `{}`: {}; {}x{}, column-major, flat index = `row + col*rows` (`[{real}; {len}]`); \
         {nonzeros} structural non-zero{} of {len}.",
        output.name,
        one_line(&output.doc),
        output.rows,
        output.cols,
        if nonzeros == 1 { "" } else { "s" },
    ));
    match (&output.row_labels, &output.col_labels, output.cols) {
        (Some(rows), None, 1) => {
            for (index, label) in rows.iter().enumerate() {
                lines.push(format!("  - {index}: `{}`", one_line(label)));
            }
        }
        (row_labels, col_labels, _) => {
            for (what, labels) in [("rows", row_labels), ("columns", col_labels)] {
                if let Some(labels) = labels {
                    let list: Vec<String> = labels
                        .iter()
                        .map(|label| format!("`{}`", one_line(label)))
                        .collect();
                    lines.push(format!("  - {what}: {}", list.join(", ")));
                }
            }
        }
    }
}

/// `Total ops: N (add 12, cos 3, ...).` from the (validated) op counts.
pub(crate) fn total_ops_line(function: &Function) -> String {
    let counts = &function.op_counts;
    let mut line = format!("Total ops: {}", counts.total);
    if !counts.by_op.is_empty() {
        let parts: Vec<String> = counts
            .by_op
            .iter()
            .map(|(name, count)| format!("{name} {count}"))
            .collect();
        let _ = write!(line, " ({})", parts.join(", "));
    }
    line.push('.');
    line
}

/// A one-line doc string: line breaks become spaces.
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}
