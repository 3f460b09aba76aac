//! The printer's state and its leaves: the `math` path, the float
//! literals (remembered for the round-trip test), identifiers, the Rust
//! expression of each node, and formatting.

use std::collections::BTreeSet;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::error::{EmitError, ErrorKind, Location};
use crate::ir::{Function, Output};
use crate::names::LITERAL_TEST_MODULE;
use crate::opt::{Id, Node, NodeMap, Program};
use crate::scalar::Scalar;

/// Emits functions and remembers the constants they use, for the literal
/// round-trip test.
pub(crate) struct Emitter<'a> {
    file: &'a str,
    math: syn::Path,
    scalar: Scalar,
    pub(crate) literals: Vec<u64>,
    seen: BTreeSet<u64>,
}

impl<'a> Emitter<'a> {
    /// `math_path` is where `sin`, `cos`, ... live, e.g. `crate::math`;
    /// `scalar` the type the code computes in.
    pub(crate) fn new(file: &'a str, math_path: &str, scalar: Scalar) -> Result<Self, EmitError> {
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
            scalar,
            literals: Vec::new(),
            seen: BTreeSet::new(),
        })
    }

    /// The IR file's display name, for errors.
    pub(crate) fn file(&self) -> &'a str {
        self.file
    }

    pub(crate) fn ident(
        &self,
        location: impl FnOnce() -> Location,
        name: &str,
    ) -> Result<Ident, EmitError> {
        syn::parse_str::<Ident>(name).map_err(|e| {
            EmitError::new(
                location(),
                ErrorKind::InvalidIdentifier,
                format!("`{name}` is not usable as a Rust identifier: {e}"),
            )
        })
    }

    /// The type the code computes in.
    pub(crate) fn scalar(&self) -> Scalar {
        self.scalar
    }

    /// The type the code computes in, as tokens (`f64`, `f32`).
    pub(crate) fn real(&self) -> TokenStream {
        self.scalar.ty()
    }

    fn float(&mut self, bits: u64) -> Result<TokenStream, EmitError> {
        self.remember(bits);
        self.tokens(&self.scalar.literal(bits))
    }

    /// Adds `bits` to the literals of the round-trip test, unless it is
    /// there already.
    pub(crate) fn remember(&mut self, bits: u64) {
        if self.seen.insert(bits) {
            self.literals.push(bits);
        }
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

    /// The parameter names (that they clash with no local, the parser
    /// checked).
    pub(crate) fn parameters(&self, function: &Function) -> Result<Vec<Ident>, EmitError> {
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
                self.ident(location, &input.name)
            })
            .collect()
    }

    /// The output arguments of an `_into` function: `name: &mut [f64; N]` (in the scalar type)
    /// per output, named as the outputs (that they clash with no other
    /// argument, the parser checked).
    pub(crate) fn output_arguments(
        &self,
        function: &Function,
    ) -> Result<Vec<(Ident, TokenStream)>, EmitError> {
        function
            .outputs
            .iter()
            .enumerate()
            .map(|(position, output)| {
                let location = || {
                    Location::file(self.file)
                        .function(&function.name)
                        .item(format!("output {position}, name"))
                };
                let ident = self.ident(location, &output.name)?;
                let len = Literal::usize_unsuffixed(output.len());
                let real = self.real();
                let argument = quote!(#ident: &mut [#real; #len]);
                Ok((ident, argument))
            })
            .collect()
    }

    /// The name of input `input` among `names`.
    pub(crate) fn input_name<'n>(
        &self,
        names: &'n [Ident],
        input: usize,
    ) -> Result<&'n Ident, EmitError> {
        names.get(input).ok_or_else(|| {
            EmitError::format(
                self.file,
                format!("input {input} has no name"),
                String::new(),
            )
        })
    }

    /// The literal of each live constant of `program` (`None` elsewhere),
    /// each remembered for the literal test, with whether it is negative.
    pub(crate) fn literals_of(
        &mut self,
        program: &Program,
        live: &NodeMap<bool>,
    ) -> Result<NodeMap<Option<(TokenStream, bool)>>, EmitError> {
        let mut literals: NodeMap<Option<(TokenStream, bool)>> = program.map(|_| None);
        for (id, node) in program.nodes().iter_enumerated() {
            if let (Node::Const(bits), true) = (node, live[id]) {
                let literal = self.float(*bits)?;
                let negative = literal.to_string().starts_with('-');
                literals[id] = Some((literal, negative));
            }
        }
        Ok(literals)
    }

    /// The path of the `math` module.
    pub(crate) fn math(&self) -> &syn::Path {
        &self.math
    }

    /// A `#[cfg(test)]` module asserting that every float literal emitted so
    /// far compiles to the bits the IR gave, or nothing if there were none.
    pub(crate) fn literal_test(&self) -> Result<TokenStream, EmitError> {
        if self.literals.is_empty() {
            return Ok(quote!());
        }
        let module = format_ident!("{}", LITERAL_TEST_MODULE);
        let mut cases = Vec::with_capacity(self.literals.len());
        // In `f32` the IR's values rounded once: the bits of each rounding
        // (the same rounding may serve several IR values).
        let mut seen = BTreeSet::new();
        for &bits in &self.literals {
            if !seen.insert(self.scalar.bits(bits)) {
                continue;
            }
            let value = self.tokens(&self.scalar.literal(bits))?;
            let pattern = self.tokens(&self.scalar.bits_literal(bits))?;
            cases.push(quote!((#value, #pattern)));
        }
        let len = Literal::usize_unsuffixed(cases.len());
        let (real, bits_ty) = (self.real(), self.scalar.bits_ty());
        Ok(quote! {
            #[cfg(test)]
            mod #module {
                /// Every float literal of this file, with the IR's bits for it.
                const LITERALS: [(#real, #bits_ty); #len] = [#(#cases),*];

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

/// How a program's values are written where they are read: constants as
/// literals (written where they are used, so that `a - -1.0` reads
/// `a - (-1.0)`), every other value by `local(id)`.
pub(crate) struct Operands<F> {
    literals: NodeMap<Option<(TokenStream, bool)>>,
    local: F,
}

impl<F: Fn(Id) -> TokenStream> Operands<F> {
    /// `literals` from [`Emitter::literals_of`]; `local` writes a non-constant value.
    pub(crate) fn new(literals: NodeMap<Option<(TokenStream, bool)>>, local: F) -> Self {
        Operands { literals, local }
    }

    /// A value where it stands alone (an argument, an array element).
    pub(crate) fn value(&self, id: Id) -> TokenStream {
        match &self.literals[id] {
            Some((literal, _)) => literal.clone(),
            None => (self.local)(id),
        }
    }

    /// An operand of an operator: a negative literal in parentheses.
    pub(crate) fn operand(&self, id: Id) -> TokenStream {
        match &self.literals[id] {
            Some((literal, true)) => quote!((#literal)),
            _ => self.value(id),
        }
    }
}

/// The expression computing `node` from its operands (`v` writes an operand
/// standing alone, `t` an operand of an operator); `None` for an input or
/// a constant, which have no expression of their own. The one place that
/// says which Rust operation each node is, for the per-call functions and
/// their lane-wise variants alike.
pub(crate) fn node_value(
    node: Node,
    math: &syn::Path,
    v: impl Fn(Id) -> TokenStream,
    t: impl Fn(Id) -> TokenStream,
) -> Option<TokenStream> {
    Some(match node {
        Node::Input { .. } | Node::Const(_) => return None,
        Node::Add(a, b) => {
            let (a, b) = (t(a), t(b));
            quote!(#a + #b)
        }
        Node::Sub(a, b) => {
            let (a, b) = (t(a), t(b));
            quote!(#a - #b)
        }
        Node::Mul(a, b) => {
            let (a, b) = (t(a), t(b));
            quote!(#a * #b)
        }
        Node::Div(a, b) => {
            let (a, b) = (t(a), t(b));
            quote!(#a / #b)
        }
        Node::Neg(a) => {
            let a = t(a);
            quote!(-#a)
        }
        Node::Recip(a) => {
            let a = t(a);
            quote!(1.0 / #a)
        }
        Node::Sin(a) => {
            let a = v(a);
            quote!(#math::sin(#a))
        }
        Node::Cos(a) => {
            let a = v(a);
            quote!(#math::cos(#a))
        }
        Node::Sign(a) => {
            // CasADi's sign: a zero keeps its sign, NaN falls through as NaN.
            let (a, bare) = (t(a), v(a));
            quote!(if #a > 0.0 { 1.0 } else if #a < 0.0 { -1.0 } else { #bare })
        }
        Node::Call1(op, a) => {
            let function = format_ident!("{}", op.name());
            let a = v(a);
            quote!(#math::#function(#a))
        }
        Node::Call2(op, a, b) => {
            let function = format_ident!("{}", op.name());
            let (a, b) = (v(a), v(b));
            quote!(#math::#function(#a, #b))
        }
    })
}

/// The array literal of one output: `values[k]` at structural non-zero `k`,
/// `zero` elsewhere, column-major.
pub(crate) fn output_array(
    output: &Output,
    values: &[TokenStream],
    zero: &TokenStream,
) -> TokenStream {
    let mut entries: Vec<Option<&TokenStream>> = vec![None; output.len()];
    for (nonzero, value) in output.nonzeros.iter().zip(values) {
        let flat = nonzero.row + nonzero.col * output.rows;
        entries[flat] = Some(value);
    }
    let entries = entries.into_iter().map(|entry| match entry {
        Some(value) => value.clone(),
        None => zero.clone(),
    });
    quote!([#(#entries),*])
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
}
