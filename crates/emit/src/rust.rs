//! Rust emission: one `pub fn` per IR function, built with `quote!`,
//! formatted with prettyplease.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{Function, Input, Output};
use crate::literal;
use crate::lower::{self, BinOp, Lowered};
use crate::validate::is_snake_case;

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

/// Name of the generated test module that checks every float literal.
const LITERAL_TEST_MODULE: &str = "literal_round_trip";

/// Emits functions and remembers the constants they use, for the literal
/// round-trip test.
pub(crate) struct Emitter<'a> {
    file: &'a str,
    math: syn::Path,
    pub(crate) literals: Vec<u64>,
    seen: BTreeSet<u64>,
}

impl<'a> Emitter<'a> {
    /// `math_path` is where `sin`, `cos`, ... live, e.g. `crate::math`.
    pub(crate) fn new(file: &'a str, math_path: &str) -> Result<Self, EmitError> {
        let math = syn::parse_str::<syn::Path>(math_path).map_err(|e| {
            EmitError::new(
                Location::file(file),
                ErrorKind::Options,
                format!("math path `{math_path}` is not a Rust path: {e}"),
            )
        })?;
        Ok(Emitter {
            file,
            math,
            literals: Vec::new(),
            seen: BTreeSet::new(),
        })
    }

    fn ident(&self, location: impl FnOnce() -> Location, name: &str) -> Result<Ident, EmitError> {
        syn::parse_str::<Ident>(name).map_err(|e| {
            EmitError::new(
                location(),
                ErrorKind::InvalidIdentifier,
                format!("`{name}` is not usable as a Rust identifier: {e}"),
            )
        })
    }

    fn float(&mut self, bits: u64) -> Result<TokenStream, EmitError> {
        if self.seen.insert(bits) {
            self.literals.push(bits);
        }
        self.tokens(&literal::rust_expr(bits))
    }

    fn tokens(&self, text: &str) -> Result<TokenStream, EmitError> {
        text.parse::<TokenStream>().map_err(|e| {
            EmitError::format(
                self.file,
                format!("cannot lex `{text}`: {e}"),
                text.to_owned(),
            )
        })
    }

    /// The parameter names, checked against the emitter's local names.
    fn parameters(&self, function: &Function) -> Result<Vec<Ident>, EmitError> {
        function
            .inputs
            .iter()
            .enumerate()
            .map(|(position, input)| {
                let location = || {
                    Location::file(self.file)
                        .function(&function.name)
                        .item(format!("input {position}, name"))
                };
                if is_local_name(&input.name) {
                    return Err(EmitError::new(
                        location(),
                        ErrorKind::InvalidIdentifier,
                        format!(
                            "`{}` clashes with the emitter's local names `t0`, `t1`, ...",
                            input.name
                        ),
                    ));
                }
                self.ident(location, &input.name)
            })
            .collect()
    }

    /// One `pub fn` item, with its doc comment.
    pub(crate) fn function(&mut self, function: &Function) -> Result<TokenStream, EmitError> {
        let lowered = lower::lower(function);
        let live = lower::liveness(function, &lowered);
        let used = lower::used_inputs(function, &lowered, &live);
        let name = self.ident(
            || Location::file(self.file).function(&function.name),
            &function.name,
        )?;
        let parameters = self.parameters(function)?;

        let docs = function_doc(function, &used).into_iter().map(|line| {
            let line = if line.is_empty() {
                line
            } else {
                format!(" {line}")
            };
            quote!(#[doc = #line])
        });
        let allow_case = if is_snake_case(&function.name)
            && function
                .inputs
                .iter()
                .all(|input| is_snake_case(&input.name))
        {
            quote!()
        } else {
            quote!(#[allow(non_snake_case)])
        };
        let signature = parameters
            .iter()
            .zip(&function.inputs)
            .map(|(param, input)| {
                let len = Literal::usize_unsuffixed(input.len());
                quote!(#param: &[f64; #len])
            });
        let unused = parameters
            .iter()
            .zip(&used)
            .filter(|(_, used)| !**used)
            .map(|(param, _)| quote!(let _ = #param;));
        let mut statements = Vec::new();
        for (id, form) in lowered.iter().enumerate() {
            if live.get(id).copied().unwrap_or(false) {
                let local = format_ident!("t{}", id);
                let value = self.expression(form, &parameters)?;
                statements.push(quote!(let #local: f64 = #value;));
            }
        }
        let arrays: Vec<TokenStream> = function.outputs.iter().map(output_array).collect();
        let types: Vec<TokenStream> = function
            .outputs
            .iter()
            .map(|output| {
                let len = Literal::usize_unsuffixed(output.len());
                quote!([f64; #len])
            })
            .collect();
        let (result_type, result) = match (types.as_slice(), arrays.as_slice()) {
            ([single_type], [single]) => (single_type.clone(), single.clone()),
            _ => (quote!((#(#types),*)), quote!((#(#arrays),*))),
        };
        Ok(quote! {
            #(#docs)*
            #[inline]
            #[must_use]
            #allow_case
            pub fn #name(#(#signature),*) -> #result_type {
                #(#unused)*
                #(#statements)*
                #result
            }
        })
    }

    fn expression(
        &mut self,
        form: &Lowered,
        parameters: &[Ident],
    ) -> Result<TokenStream, EmitError> {
        let t = |id: usize| format_ident!("t{}", id);
        let math = &self.math;
        Ok(match *form {
            Lowered::Input { input, index } => {
                let param = parameters.get(input).ok_or_else(|| {
                    EmitError::format(
                        self.file,
                        format!("input {input} has no parameter"),
                        String::new(),
                    )
                })?;
                let index = Literal::usize_unsuffixed(index);
                quote!(#param[#index])
            }
            Lowered::Const(bits) => return self.float(bits),
            Lowered::Binary(op, a, b) => {
                let (a, b) = (t(a), t(b));
                match op {
                    BinOp::Add => quote!(#a + #b),
                    BinOp::Sub => quote!(#a - #b),
                    BinOp::Mul => quote!(#a * #b),
                    BinOp::Div => quote!(#a / #b),
                }
            }
            Lowered::Neg(a) => {
                let a = t(a);
                quote!(-#a)
            }
            Lowered::Square(a) => {
                let a = t(a);
                quote!(#a * #a)
            }
            Lowered::Cube(a) => {
                let a = t(a);
                quote!(#a * #a * #a)
            }
            Lowered::Fourth(a) => {
                let a = t(a);
                quote!((#a * #a) * (#a * #a))
            }
            Lowered::Twice(a) => {
                let a = t(a);
                quote!(2.0 * #a)
            }
            Lowered::Recip(a) => {
                let a = t(a);
                quote!(1.0 / #a)
            }
            Lowered::Sign(a) => {
                // CasADi's sign: a zero keeps its sign, NaN falls through as NaN.
                let a = t(a);
                quote!(if #a > 0.0 { 1.0 } else if #a < 0.0 { -1.0 } else { #a })
            }
            Lowered::Call1(op, a) => {
                let function = format_ident!("{}", op.name());
                let a = t(a);
                quote!(#math::#function(#a))
            }
            Lowered::Call2(op, a, b) => {
                let function = format_ident!("{}", op.name());
                let (a, b) = (t(a), t(b));
                quote!(#math::#function(#a, #b))
            }
        })
    }

    /// A `#[cfg(test)]` module asserting that every float literal emitted so
    /// far compiles to the bits the IR gave, or nothing if there were none.
    pub(crate) fn literal_test(&self) -> Result<TokenStream, EmitError> {
        if self.literals.is_empty() {
            return Ok(quote!());
        }
        let module = format_ident!("{}", LITERAL_TEST_MODULE);
        let len = Literal::usize_unsuffixed(self.literals.len());
        let mut cases = Vec::with_capacity(self.literals.len());
        for &bits in &self.literals {
            let value = self.tokens(&literal::rust_expr(bits))?;
            let pattern = self.tokens(&literal::hex_u64(bits))?;
            cases.push(quote!((#value, #pattern)));
        }
        Ok(quote! {
            #[cfg(test)]
            mod #module {
                /// Every float literal of this file, with the IR's bits for it.
                const LITERALS: [(f64, u64); #len] = [#(#cases),*];

                #[test]
                fn every_literal_round_trips_bit_for_bit() {
                    for (i, &(value, bits)) in LITERALS.iter().enumerate() {
                        assert_eq!(value.to_bits(), bits, "literal {i}: {value:?}");
                    }
                }
            }
        })
    }
}

/// Whether `name` has the shape of the emitter's locals, `t` and digits.
fn is_local_name(name: &str) -> bool {
    name.strip_prefix('t')
        .is_some_and(|digits| !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
}

/// The array literal of one output: `t{id}` at structural non-zeros,
/// `0.0` elsewhere, column-major.
fn output_array(output: &Output) -> TokenStream {
    let len = output.len();
    let mut entries: Vec<Option<usize>> = vec![None; len];
    for nonzero in &output.nonzeros {
        let flat = nonzero.row + nonzero.col * output.rows;
        if let Some(entry) = entries.get_mut(flat) {
            *entry = Some(nonzero.value);
        }
    }
    let entries = entries.into_iter().map(|entry| match entry {
        Some(id) => {
            let local = format_ident!("t{}", id);
            quote!(#local)
        }
        None => quote!(0.0),
    });
    quote!([#(#entries),*])
}

/// The doc comment of a function, line by line, in SymForce's shape: what it
/// computes, its inputs, its outputs, its operation count.
pub(crate) fn function_doc(function: &Function, used: &[bool]) -> Vec<String> {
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
    for (input, used) in function.inputs.iter().zip(used) {
        input_doc(&mut lines, input, *used);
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
        output_doc(&mut lines, output);
    }
    lines.push(String::new());
    lines.push(total_ops_line(function));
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

fn output_doc(lines: &mut Vec<String>, output: &Output) {
    let len = output.len();
    let nonzeros = output.nonzeros.len();
    lines.push(format!(
        "- `{}`: {}; {}x{}, column-major, flat index = `row + col*rows` (`[f64; {len}]`); \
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

/// Formats tokens as a Rust file; on failure the error carries the tokens.
pub(crate) fn format_file(file: &str, tokens: TokenStream) -> Result<String, EmitError> {
    let parsed = syn::parse2::<syn::File>(tokens.clone())
        .map_err(|e| EmitError::format(file, e.to_string(), tokens.to_string()))?;
    // Item by item, so that items are separated by a blank line, as rustfmt
    // would leave them (prettyplease puts none).
    let items: Vec<String> = parsed
        .items
        .into_iter()
        .map(|item| {
            prettyplease::unparse(&syn::File {
                shebang: None,
                attrs: Vec::new(),
                items: vec![item],
            })
        })
        .collect();
    Ok(items.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unparsable_tokens_are_a_format_error_carrying_them() {
        let tokens = quote!(pub fn broken() -> -> {});
        let error = format_file("x.json", tokens).unwrap_err();
        assert_eq!(error.kind(), ErrorKind::Format);
        assert_eq!(error.location().file, "x.json");
        let tokens = error.tokens().unwrap_or_default();
        assert!(tokens.contains("pub fn broken"), "{tokens}");
    }

    #[test]
    fn local_names_are_recognised() {
        assert!(is_local_name("t0"));
        assert!(is_local_name("t123"));
        assert!(!is_local_name("t"));
        assert!(!is_local_name("theta"));
        assert!(!is_local_name("t1a"));
    }
}
