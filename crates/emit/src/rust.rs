//! Rust emission: one `pub fn` per IR function, built with `quote!`,
//! formatted with prettyplease.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::error::{EmitError, ErrorKind, Location};
use crate::hash;
use crate::ir::{Function, Input, Output};
use crate::lanes;
use crate::literal;
use crate::names::{LITERAL_TEST_MODULE, OUT, PREPARED, entry_name, is_snake_case};
use crate::opt::{self, Id, Node, Program};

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
        self.remember(bits);
        self.tokens(&literal::rust_expr(bits))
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
                self.ident(location, &input.name)
            })
            .collect()
    }

    /// The items of one IR function. With parameter inputs (vectors of kind
    /// `parameter`) and optimization on: `prepare_F` (the parameter-only
    /// values, computed once per model), `F_prepared` (the per-call part,
    /// reading them), `F_lanes` (`F_prepared` for `N` calls at once, see
    /// [`crate::lanes`]), `F` (the stateless convenience) and
    /// `F_PREPARED_LEN`. Otherwise one `pub fn F`.
    pub(crate) fn function(
        &mut self,
        function: &Function,
        optimization: Optimization,
    ) -> Result<TokenStream, EmitError> {
        let name = self.ident(
            || Location::file(self.file).function(&function.name),
            &function.name,
        )?;
        let mut names = self.parameters(function)?;
        names.push(format_ident!("{}", PREPARED));
        let program = opt::from_function(function);
        let derived = total_ops_line(function);
        let mut entries = input_entries(function);
        entries.push(Vec::new());
        let options = match optimization {
            Optimization::None => {
                let body = self.body(&program, &names, &entries, Trig::for_function(function))?;
                let docs = function_doc(function, &body.used, &[derived]);
                let all: Vec<usize> = (0..function.inputs.len()).collect();
                let item = self.item(function, &name, &docs, &all, None, &body);
                let into = self.item_into(function, &name, &all, None, &body)?;
                return Ok(quote!(#item #into));
            }
            Optimization::Exact => opt::Options::exact(),
            Optimization::Full => opt::Options::default(),
        };
        let split = opt::optimize(&program, &options);
        let per_call = opt::Counts::of(&split.per_call);
        // The prepared values are named by what they compute, like any other value.
        let prepare_entries: Vec<Vec<Entry>> = split
            .parameter_inputs
            .iter()
            .filter_map(|&i| entries.get(i).cloned())
            .collect();
        let prepare_hashes = node_hashes(&split.prepare, &prepare_entries);
        if let Some(prepared) = entries.last_mut() {
            *prepared = split
                .prepare
                .outputs
                .first()
                .map(|ids| {
                    ids.iter()
                        .map(|&id| {
                            let hash = prepare_hashes[id];
                            Entry {
                                name: format!("c_{:06x}", hash >> 40),
                                hash,
                            }
                        })
                        .collect()
                })
                .unwrap_or_default();
        }
        let body = self.body(
            &split.per_call,
            &names,
            &entries,
            Trig::for_function(function),
        )?;
        let per_call_inputs: Vec<usize> = (0..function.inputs.len())
            .filter(|&i| !split.parameter_inputs.contains(&i))
            .collect();
        if split.parameter_inputs.is_empty() {
            let ops = [derived, format!("Per call, optimized: {per_call}.")];
            let docs = function_doc(function, &body.used, &ops);
            let item = self.item(function, &name, &docs, &per_call_inputs, None, &body);
            let into = self.item_into(function, &name, &per_call_inputs, None, &body)?;
            return Ok(quote!(#item #into));
        }

        // The prepare step: the parameter inputs in, the prepared values out.
        let prepare_names: Vec<Ident> = split
            .parameter_inputs
            .iter()
            .filter_map(|&i| names.get(i).cloned())
            .collect();
        let prepare_body =
            self.body(&split.prepare, &prepare_names, &prepare_entries, Trig::Call)?;
        let prepare_counts = opt::Counts::of(&split.prepare);
        let upper = function.name.to_ascii_uppercase();
        let len_name = format_ident!("{upper}_PREPARED_LEN");
        let prepare_name = format_ident!("prepare_{}", function.name);
        let prepared_name = format_ident!("{}_prepared", function.name);
        let len = Literal::usize_unsuffixed(split.prepared_len);
        let parameter_args: Vec<TokenStream> = split
            .parameter_inputs
            .iter()
            .filter_map(|&i| {
                let input = function.inputs.get(i)?;
                let arg = names.get(i)?;
                let size = Literal::usize_unsuffixed(input.len());
                Some(quote!(#arg: &[f64; #size]))
            })
            .collect();
        let parameter_names: Vec<&Ident> = split
            .parameter_inputs
            .iter()
            .filter_map(|&i| names.get(i))
            .collect();
        let call_names: Vec<&Ident> = per_call_inputs
            .iter()
            .filter_map(|&i| names.get(i))
            .collect();

        let len_doc = doc_attrs(&[format!(
            "Number of parameter-only values of [`{}()`], computed once by [`{prepare_name}()`].",
            function.name
        )]);
        let prepare_doc = doc_attrs(&[
            format!(
                "The parameter-only work of [`{}()`]: {} value(s) that [`{prepared_name}()`] reads, computed once per model.",
                function.name, split.prepared_len
            ),
            String::new(),
            format!("Operations: {prepare_counts}."),
        ]);
        let unused_prepare = prepare_body.unused(&prepare_names);
        let prepare_statements = &prepare_body.statements;
        let prepare_values = prepare_body.outputs.first().cloned().unwrap_or_default();
        let allow_case = allow_case(function);
        let prepare_item = quote! {
            #len_doc
            pub const #len_name: usize = #len;

            #prepare_doc
            #[inline]
            #[must_use]
            #allow_case
            pub fn #prepare_name(#(#parameter_args),*) -> [f64; #len_name] {
                #(#unused_prepare)*
                #(#prepare_statements)*
                [#(#prepare_values),*]
            }
        };

        let per_call_docs = vec![
            format!(
                "[`{}()`] with its parameter-only work done: `{PREPARED}` is [`{prepare_name}()`] of the parameters.",
                function.name
            ),
            String::new(),
            format!("Per call, optimized: {per_call}."),
        ];
        let per_call_item = self.item(
            function,
            &prepared_name,
            &per_call_docs,
            &per_call_inputs,
            Some(&len_name),
            &body,
        );
        // The lane-wise form in its own order (`opt::schedule_for_lanes`):
        // the same values, so the same names.
        let lanes_program = opt::schedule_for_lanes(&split.per_call);
        let lanes_item = self.lanes_item(
            function,
            &lanes::PerCall {
                program: &lanes_program,
                names: &names,
                inputs: &per_call_inputs,
                prepared_input: split.prepared_input(),
                prepared_len: &len_name,
                per_call_name: &prepared_name,
                locals: &local_names(&lanes_program, &entries, &lanes_program.live()),
            },
        )?;
        let ops = [
            derived,
            format!(
                "Per call, optimized: {per_call}; prepared once ([`{prepare_name}()`]): {} value(s), {prepare_counts}.",
                split.prepared_len
            ),
        ];
        let docs = doc_attrs(&function_doc(function, &[], &ops));
        let signature = signature(
            function,
            &names,
            &(0..function.inputs.len()).collect::<Vec<_>>(),
            None,
        );
        let result_type = result_type(function);
        let per_call_into = self.item_into(
            function,
            &prepared_name,
            &per_call_inputs,
            Some(&len_name),
            &body,
        )?;
        let stateless_into = self.stateless_into(
            function,
            &name,
            &names,
            &prepared_name,
            &prepare_name,
            &call_names,
            &parameter_names,
        )?;
        Ok(quote! {
            #prepare_item

            #per_call_item

            #lanes_item

            #docs
            #[inline]
            #[must_use]
            #allow_case
            pub fn #name(#(#signature),*) -> #result_type {
                #prepared_name(#(#call_names,)* &#prepare_name(#(#parameter_names),*))
            }

            #per_call_into

            #stateless_into
        })
    }

    /// The output arguments of an `_into` function: `name: &mut [f64; N]`
    /// per output, named as the outputs (that they clash with no other
    /// argument, the parser checked).
    fn output_arguments(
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
                let argument = quote!(#ident: &mut [f64; #len]);
                Ok((ident, argument))
            })
            .collect()
    }

    /// `F_into`, beside a function `F` (or `F_prepared_into` beside
    /// `F_prepared`) whose outputs have structural zeros: the same values,
    /// written into caller-owned arrays, structural non-zeros only (the
    /// zeros are the caller's, written once); nothing for a function whose
    /// outputs are dense.
    fn item_into(
        &self,
        function: &Function,
        name: &Ident,
        inputs: &[usize],
        prepared: Option<&Ident>,
        body: &Body,
    ) -> Result<TokenStream, EmitError> {
        if !has_structural_zeros(function) {
            return Ok(quote!());
        }
        let outputs = self.output_arguments(function)?;
        let names = &body.names;
        let into_name = format_ident!("{}_into", name);
        let docs = doc_attrs(&into_doc(function, name));
        let allow_case = allow_case_into(function);
        let mut signature = signature(function, names, inputs, prepared);
        signature.extend(outputs.iter().map(|(_, argument)| argument.clone()));
        let mut unused_inputs: Vec<usize> = inputs.to_vec();
        if prepared.is_some() {
            unused_inputs.push(function.inputs.len());
        }
        let unused = unused_inputs
            .iter()
            .filter(|&&i| !body.used[i])
            .filter_map(|&i| names.get(i))
            .map(|arg| quote!(let _ = #arg;));
        let arrays: Vec<&Ident> = outputs.iter().map(|(array, _)| array).collect();
        let statements = body.with_stores(&stores(function, &body.outputs, &arrays));
        Ok(quote! {
            #docs
            #[inline]
            #allow_case
            pub fn #into_name(#(#signature),*) {
                #(#unused)*
                #(#statements)*
            }
        })
    }

    /// `F_into` of a split function: `F_prepared_into` after `prepare_F`.
    #[allow(clippy::too_many_arguments)]
    fn stateless_into(
        &self,
        function: &Function,
        name: &Ident,
        names: &[Ident],
        prepared_name: &Ident,
        prepare_name: &Ident,
        call_names: &[&Ident],
        parameter_names: &[&Ident],
    ) -> Result<TokenStream, EmitError> {
        if !has_structural_zeros(function) {
            return Ok(quote!());
        }
        let outputs = self.output_arguments(function)?;
        let into_name = format_ident!("{}_into", name);
        let prepared_into = format_ident!("{}_into", prepared_name);
        let docs = doc_attrs(&into_doc(function, name));
        let allow_case = allow_case_into(function);
        let mut signature = signature(
            function,
            names,
            &(0..function.inputs.len()).collect::<Vec<_>>(),
            None,
        );
        signature.extend(outputs.iter().map(|(_, argument)| argument.clone()));
        let arrays = outputs.iter().map(|(array, _)| array);
        Ok(quote! {
            #docs
            #[inline]
            #allow_case
            pub fn #into_name(#(#signature),*) {
                #prepared_into(#(#call_names,)* &#prepare_name(#(#parameter_names),*), #(#arrays),*);
            }
        })
    }

    /// One `pub fn` over the inputs `inputs` (indices into the function's
    /// inputs) and, with `prepared`, the prepared values.
    fn item(
        &self,
        function: &Function,
        name: &Ident,
        docs: &[String],
        inputs: &[usize],
        prepared: Option<&Ident>,
        body: &Body,
    ) -> TokenStream {
        let names = &body.names;
        let docs = doc_attrs(docs);
        let allow_case = allow_case(function);
        let signature = signature(function, names, inputs, prepared);
        let mut unused_inputs: Vec<usize> = inputs.to_vec();
        if prepared.is_some() {
            unused_inputs.push(function.inputs.len());
        }
        let unused = unused_inputs
            .iter()
            .filter(|&&i| !body.used[i])
            .filter_map(|&i| names.get(i))
            .map(|arg| quote!(let _ = #arg;));
        let result_type = result_type(function);
        let (statements, result) = if has_structural_zeros(function) {
            // The result zeroed first (one `memset`, while hardly a value is
            // live), each non-zero stored into it right after its statement,
            // as the `_into` form does, so that no value stays live to the
            // end; the compiler builds the local in the caller's return slot
            // (a tuple local, assigned by field: separate locals per output
            // were copied into it instead). See docs/performance.md.
            let out = format_ident!("{}", OUT);
            let zeros: Vec<TokenStream> = function
                .outputs
                .iter()
                .map(|output| {
                    let len = Literal::usize_unsuffixed(output.len());
                    quote!([0.0; #len])
                })
                .collect();
            let (zeroed, places): (TokenStream, Vec<TokenStream>) = match zeros.as_slice() {
                [single] => (single.clone(), vec![quote!(#out)]),
                _ => (
                    quote!((#(#zeros),*)),
                    (0..zeros.len())
                        .map(|o| {
                            let field = syn::Index::from(o);
                            quote!(#out.#field)
                        })
                        .collect(),
                ),
            };
            let places: Vec<&TokenStream> = places.iter().collect();
            let mut statements = vec![quote!(let mut #out: #result_type = #zeroed;)];
            statements.extend(body.with_stores(&stores(function, &body.outputs, &places)));
            (statements, quote!(#out))
        } else {
            let result = results(function, &body.outputs);
            (body.statements.clone(), result)
        };
        quote! {
            #docs
            #[inline]
            #[must_use]
            #allow_case
            pub fn #name(#(#signature),*) -> #result_type {
                #(#unused)*
                #(#statements)*
                #result
            }
        }
    }

    /// The statements of `program`'s live nodes, input `i` read from
    /// `names[i]`; a sine and a cosine of one argument as one `sin_cos`.
    fn body(
        &mut self,
        program: &Program,
        names: &[Ident],
        entries: &[Vec<Entry>],
        trig: Trig,
    ) -> Result<Body, EmitError> {
        let live = program.live();
        let locals = local_names(program, entries, &live);
        let local = |id: usize| -> Ident { locals[id].clone() };
        let pairs = Pairs::of(program);
        let mut used = vec![false; names.len()];
        let mut statements = Vec::new();
        // The statement defining each node, for stores placed right after it.
        let mut defined_at: Vec<Option<usize>> = vec![None; program.nodes.len()];
        let operands = Operands::new(self.literals_of(program, &live)?, |id| {
            let name = local(id);
            quote!(#name)
        });
        let (v, t) = (|id| operands.value(id), |id| operands.operand(id));
        // The inputs are read first; then the sines and cosines of inputs
        // (attitude angles), all in one call over lanes; then the rest in order.
        let batch = trig_batch(program, &live);
        let batched = batched(&batch, program.nodes.len());
        let mut order: Vec<usize> = (0..program.nodes.len())
            .filter(|&id| matches!(program.nodes[id], Node::Input { .. }))
            .collect();
        let inputs_end = order.len();
        order.extend(
            (0..program.nodes.len()).filter(|&id| !matches!(program.nodes[id], Node::Input { .. })),
        );
        // The inputs, one destructuring statement each.
        let reads = reads_by_input(program, |id| live[id]);
        for (input, nodes) in reads.iter().enumerate() {
            let name = self.input_name(names, input)?;
            let len = Some(program.inputs[input].len());
            let Some((read, copies)) = destructure(nodes, len, local, &quote!(*#name)) else {
                continue;
            };
            used[input] = true;
            statements.push(read);
            statements.extend(copies);
            for &(id, _) in nodes {
                defined_at[id] = Some(statements.len() - 1);
            }
        }
        for (position, &id) in order.iter().enumerate() {
            let node = &program.nodes[id];
            if position == inputs_end && batch.len() > 1 {
                let lanes = |pick: fn(&BatchLane) -> Option<Id>| -> Vec<TokenStream> {
                    batch
                        .iter()
                        .map(|lane| match pick(lane) {
                            Some(id) => {
                                let name = local(id);
                                quote!(#name)
                            }
                            None => quote!(_),
                        })
                        .collect()
                };
                let (sines, cosines) = (lanes(|l| l.sin), lanes(|l| l.cos));
                let arguments: Vec<TokenStream> =
                    batch.iter().map(|lane| v(lane.argument)).collect();
                let n = Literal::usize_unsuffixed(batch.len());
                let math = &self.math;
                let function = match trig {
                    Trig::Call => quote!(sin_cos_lanes),
                    Trig::Inlined => quote!(sin_cos_lanes_inlined),
                };
                statements.push(quote! {
                    let ([#(#sines),*], [#(#cosines),*]): ([f64; #n], [f64; #n]) =
                        #math::#function(&[#(#arguments),*]);
                });
                for lane in &batch {
                    for id in [lane.sin, lane.cos].into_iter().flatten() {
                        defined_at[id] = Some(statements.len() - 1);
                    }
                }
            }
            if !live[id] {
                continue;
            }
            if batched[id] {
                continue;
            }
            if matches!(node, Node::Const(_)) {
                continue;
            }
            if let Some(pair) = pairs.at(id) {
                if pair.first() == id {
                    let (s, c) = (local(pair.sin), local(pair.cos));
                    let a = v(pair.argument);
                    let math = &self.math;
                    statements.push(quote!(let (#s, #c): (f64, f64) = #math::sin_cos(#a);));
                    for id in [pair.sin, pair.cos] {
                        defined_at[id] = Some(statements.len() - 1);
                    }
                }
                continue;
            }
            let name = local(id);
            let value = match *node {
                // Read above.
                Node::Input { .. } => continue,
                _ => match node_value(*node, &self.math, v, t) {
                    Some(value) => value,
                    None => continue,
                },
            };
            statements.push(quote!(let #name: f64 = #value;));
            defined_at[id] = Some(statements.len() - 1);
        }
        let placement = program
            .outputs
            .iter()
            .map(|ids| ids.iter().map(|&id| defined_at[id]).collect())
            .collect();
        let outputs = program
            .outputs
            .iter()
            .map(|ids| ids.iter().map(|&id| v(id)).collect())
            .collect();
        Ok(Body {
            names: names.to_vec(),
            used,
            statements,
            outputs,
            placement,
        })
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
        live: &[bool],
    ) -> Result<Vec<Option<(TokenStream, bool)>>, EmitError> {
        let mut literals: Vec<Option<(TokenStream, bool)>> = vec![None; program.nodes.len()];
        for (id, node) in program.nodes.iter().enumerate() {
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

/// Per input of `program`, the `(id, index)` of its `Input` nodes that
/// `is_read`, in node order: what [`destructure`] takes, in one sweep.
pub(crate) fn reads_by_input(
    program: &Program,
    is_read: impl Fn(Id) -> bool,
) -> Vec<Vec<(Id, usize)>> {
    let mut reads: Vec<Vec<(Id, usize)>> = vec![Vec::new(); program.inputs.len()];
    for (id, node) in program.nodes.iter().enumerate() {
        if let Node::Input { input, index } = *node {
            if let (true, Some(list)) = (is_read(id), reads.get_mut(input)) {
                list.push((id, index));
            }
        }
    }
    reads
}

/// The reads of input `input`'s entries into locals, as one destructuring
/// statement, `let [_, _, x_phi, x_theta, ..] = *x;` (`source` is what is
/// destructured, `*x` there), one name per entry read: a value added to or removed from
/// an input (a new prepared value) changes one line, not the index of every
/// later read. `nodes` are the `(id, index)` of the input's nodes that are
/// read, `local` names each; a second node of one entry gets a copy of the
/// first; `len` is the array's length where known. `None` when none is read.
pub(crate) fn destructure(
    nodes: &[(Id, usize)],
    len: Option<usize>,
    local: impl Fn(Id) -> Ident,
    source: &TokenStream,
) -> Option<(TokenStream, Vec<TokenStream>)> {
    let last = nodes.iter().map(|&(_, index)| index).max()?;
    let mut slots: Vec<Option<Id>> = vec![None; last + 1];
    let mut copies = Vec::new();
    for &(id, index) in nodes {
        match slots.get_mut(index) {
            Some(slot @ None) => *slot = Some(id),
            Some(Some(first)) => {
                let (copy, first) = (local(id), local(*first));
                copies.push(quote!(let #copy: f64 = #first;));
            }
            None => {}
        }
    }
    let pattern = slots.iter().map(|slot| match slot {
        Some(id) => {
            let name = local(*id);
            quote!(#name)
        }
        None => quote!(_),
    });
    // `..` for the entries after the last one read (`len`, the array's
    // length, when it is known).
    let rest = if len == Some(slots.len()) {
        quote!()
    } else {
        quote!(..)
    };
    Some((quote!(let [#(#pattern,)* #rest] = #source;), copies))
}

/// An entry of a program input: the local it is read into, and the hash
/// that names the values computed from it.
#[derive(Clone, Debug)]
struct Entry {
    name: String,
    hash: u64,
}

/// The entries of the function's inputs: read into `INPUT_LABEL` (`x_theta`),
/// hashed by that name.
fn input_entries(function: &Function) -> Vec<Vec<Entry>> {
    function
        .inputs
        .iter()
        .map(|input| {
            input
                .labels()
                .iter()
                .map(|label| {
                    let name = entry_name(&input.name, label);
                    Entry {
                        hash: hash::fnv(hash::OFFSET, name.as_bytes()),
                        name,
                    }
                })
                .collect()
        })
        .collect()
}

/// A hash of each node's expression: of its kind and its operands' hashes,
/// inputs by their entries' hashes, constants by their bits. Equal
/// expressions hash alike wherever they stand, so a name made from the hash
/// survives edits elsewhere in the model.
fn node_hashes(program: &Program, entries: &[Vec<Entry>]) -> Vec<u64> {
    let mut hashes: Vec<u64> = Vec::with_capacity(program.nodes.len());
    for node in &program.nodes {
        let operand = |id: usize| hashes[id].to_le_bytes();
        let hash = match *node {
            Node::Input { input, index } => {
                entries.get(input).and_then(|e| e.get(index)).map_or_else(
                    || hash::fnv(hash::OFFSET, format!("input {input} {index}").as_bytes()),
                    |e| e.hash,
                )
            }
            Node::Const(bits) => hash::fnv(hash::fnv(hash::OFFSET, b"const"), &bits.to_le_bytes()),
            _ => {
                let mut state = hash::fnv(hash::OFFSET, node.name().as_bytes());
                if let Node::Call1(op, _) | Node::Call2(op, _, _) = node {
                    state = hash::fnv(state, op.name().as_bytes());
                }
                for id in node.operands() {
                    state = hash::fnv(state, &operand(id));
                }
                state
            }
        };
        hashes.push(hash);
    }
    hashes
}

/// The local name of each live node: an input entry by its entry's name,
/// any other value `t_` and six hex digits of its expression's hash (a second
/// value with the same digits gets `_2`, and so on, in node order).
fn local_names(program: &Program, entries: &[Vec<Entry>], live: &[bool]) -> Vec<Ident> {
    let hashes = node_hashes(program, entries);
    let mut taken: BTreeMap<String, usize> = BTreeMap::new();
    program
        .nodes
        .iter()
        .enumerate()
        .map(|(id, node)| {
            let base = match *node {
                Node::Input { input, index } => entries
                    .get(input)
                    .and_then(|e| e.get(index))
                    .map_or_else(|| format!("in{input}_{index}"), |e| e.name.clone()),
                _ => format!("t_{:06x}", hashes[id] >> 40),
            };
            if !live[id] {
                return format_ident!("{}", base);
            }
            let count = taken.entry(base.clone()).or_insert(0);
            *count += 1;
            if *count == 1 {
                format_ident!("{}", base)
            } else {
                format_ident!("{}_{}", base, *count)
            }
        })
        .collect()
}

/// How much of the middle end [`crate::emit_with`] runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Optimization {
    /// The IR's instructions as they are (dead values dropped): the emitted
    /// code computes exactly what [`crate::evaluate`] computes.
    None,
    /// The exact passes only (clean-up, hoisting): the same bits as
    /// [`crate::evaluate`], less work per call.
    Exact,
    /// Every pass, reciprocals, `tan` as `sin / cos` and regrouped products
    /// included: a few ulp from [`crate::evaluate`] (see the `opt` module's
    /// accuracy notes).
    #[default]
    Full,
}

/// One lane of the batched sine/cosine call: an input the program takes
/// the sine or cosine (or both) of.
pub(crate) struct BatchLane {
    pub(crate) argument: Id,
    /// The argument is entry `index` of input `input`.
    pub(crate) input: usize,
    pub(crate) index: usize,
    pub(crate) sin: Option<Id>,
    pub(crate) cos: Option<Id>,
}

/// The live sines and cosines whose argument is an input, one lane per
/// input, in the order of the inputs' entries.
pub(crate) fn trig_batch(program: &Program, live: &[bool]) -> Vec<BatchLane> {
    let mut lanes: Vec<BatchLane> = Vec::new();
    // The lane of each argument so far (a search of the lanes per sine was
    // quadratic in the number of angles).
    let mut lane_of: BTreeMap<Id, usize> = BTreeMap::new();
    for (id, node) in program.nodes.iter().enumerate() {
        if !live[id] {
            continue;
        }
        let (argument, is_sin) = match *node {
            Node::Sin(a) => (a, true),
            Node::Cos(a) => (a, false),
            _ => continue,
        };
        let Node::Input { input, index } = program.nodes[argument] else {
            continue;
        };
        let lane = match lane_of.get(&argument) {
            Some(&position) => &mut lanes[position],
            None => {
                lane_of.insert(argument, lanes.len());
                lanes.push(BatchLane {
                    argument,
                    input,
                    index,
                    sin: None,
                    cos: None,
                });
                let last = lanes.len() - 1;
                &mut lanes[last]
            }
        };
        let slot = if is_sin { &mut lane.sin } else { &mut lane.cos };
        slot.get_or_insert(id);
    }
    // In the inputs' memory order (`phi, theta, psi` are `x[3..6]`): the
    // argument array of `sin_cos_lanes` is then a copy of contiguous
    // entries, which the compiler moves in whole registers, faster than the
    // order of first use (docs/performance.md).
    lanes.sort_by_key(|lane| (lane.input, lane.index));
    lanes
}

/// Whether each of `len` nodes is a sine or cosine of the batched call
/// (only when the batch has several lanes, as [`Emitter::body`] writes it).
pub(crate) fn batched(batch: &[BatchLane], len: usize) -> Vec<bool> {
    let mut flags = vec![false; len];
    if batch.len() > 1 {
        for id in batch.iter().flat_map(|lane| [lane.sin, lane.cos]).flatten() {
            flags[id] = true;
        }
    }
    flags
}

/// A program's sine/cosine pairs (`opt::sin_cos_pairs`), each node's looked
/// up by id (where a search of the pairs was quadratic in their number).
pub(crate) struct Pairs {
    pairs: Vec<opt::SinCosPair>,
    /// Per node: the index in `pairs` of the pair it is the sine or cosine
    /// of, the first if several.
    of: Vec<Option<usize>>,
}

impl Pairs {
    pub(crate) fn of(program: &Program) -> Self {
        let pairs = opt::sin_cos_pairs(program);
        let mut of = vec![None; program.nodes.len()];
        for (k, pair) in pairs.iter().enumerate() {
            for id in [pair.sin, pair.cos] {
                of[id].get_or_insert(k);
            }
        }
        Self { pairs, of }
    }

    /// The pair node `id` is the sine or cosine of.
    pub(crate) fn at(&self, id: Id) -> Option<&opt::SinCosPair> {
        self.of
            .get(id)
            .copied()
            .flatten()
            .and_then(|k| self.pairs.get(k))
    }
}

/// How a program's values are written where they are read: constants as
/// literals (written where they are used, so that `a - -1.0` reads
/// `a - (-1.0)`), every other value by `local(id)`.
pub(crate) struct Operands<F> {
    literals: Vec<Option<(TokenStream, bool)>>,
    local: F,
}

impl<F: Fn(Id) -> TokenStream> Operands<F> {
    /// `literals` from [`Emitter::literals_of`]; `local` writes a non-constant value.
    pub(crate) fn new(literals: Vec<Option<(TokenStream, bool)>>, local: F) -> Self {
        Operands { literals, local }
    }

    /// A value where it stands alone (an argument, an array element).
    pub(crate) fn value(&self, id: Id) -> TokenStream {
        match self.literals.get(id) {
            Some(Some((literal, _))) => literal.clone(),
            _ => (self.local)(id),
        }
    }

    /// An operand of an operator: a negative literal in parentheses.
    pub(crate) fn operand(&self, id: Id) -> TokenStream {
        match self.literals.get(id) {
            Some(Some((literal, true))) => quote!((#literal)),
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

/// How a scalar function's sines and cosines of inputs, computed together
/// over lanes, are called (the lane-wise functions always inline them, see
/// [`crate::lanes`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Trig {
    /// `sin_cos_lanes`, which the compiler keeps a call: the smaller
    /// functions (`dynamics`), which are faster so (docs/performance.md).
    Call,
    /// `sin_cos_lanes_inlined`: functions with structural zeros (the
    /// Jacobians), whose code after the angles is long enough that the
    /// call's boundary (no value kept in a register across it, no work
    /// scheduled by the compiler across it) costs more than inlining
    /// (docs/performance.md).
    Inlined,
}

impl Trig {
    fn for_function(function: &Function) -> Self {
        if has_structural_zeros(function) {
            Self::Inlined
        } else {
            Self::Call
        }
    }
}

/// The printed statements of a program and what they read.
struct Body {
    names: Vec<Ident>,
    used: Vec<bool>,
    statements: Vec<TokenStream>,
    /// Per output, per structural non-zero: the expression holding it.
    outputs: Vec<Vec<TokenStream>>,
    /// Per output, per structural non-zero: the statement defining it
    /// (`None` for a literal).
    placement: Vec<Vec<Option<usize>>>,
}

impl Body {
    /// The statements with `stores[o][k]` (the store of non-zero `k` of
    /// output `o`) right after the statement defining its value, so that
    /// the value need not stay live to the end; stores of literals first.
    fn with_stores(&self, stores: &[Vec<TokenStream>]) -> Vec<TokenStream> {
        let mut after: Vec<Vec<&TokenStream>> = vec![Vec::new(); self.statements.len()];
        let mut first: Vec<&TokenStream> = Vec::new();
        for (stores, placement) in stores.iter().zip(&self.placement) {
            for (store, at) in stores.iter().zip(placement) {
                match at.and_then(|at| after.get_mut(at)) {
                    Some(slot) => slot.push(store),
                    None => first.push(store),
                }
            }
        }
        let mut all: Vec<TokenStream> = first.into_iter().cloned().collect();
        for (statement, stores) in self.statements.iter().zip(after) {
            all.push(statement.clone());
            all.extend(stores.into_iter().cloned());
        }
        all
    }

    /// `let _ = name;` for each of `names` no statement reads.
    fn unused(&self, names: &[Ident]) -> Vec<TokenStream> {
        names
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.used[*i])
            .map(|(_, arg)| quote!(let _ = #arg;))
            .collect()
    }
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

/// The arguments: the function's inputs `inputs`, then, with `prepared`,
/// the prepared values (an array of length `prepared`).
fn signature(
    function: &Function,
    names: &[Ident],
    inputs: &[usize],
    prepared: Option<&Ident>,
) -> Vec<TokenStream> {
    let mut arguments: Vec<TokenStream> = inputs
        .iter()
        .filter_map(|&i| {
            let input = function.inputs.get(i)?;
            let name = names.get(i)?;
            let len = Literal::usize_unsuffixed(input.len());
            Some(quote!(#name: &[f64; #len]))
        })
        .collect();
    if let Some(len) = prepared {
        let name = format_ident!("{}", PREPARED);
        arguments.push(quote!(#name: &[f64; #len]));
    }
    arguments
}

/// Whether some output of `function` has fewer structural non-zeros than
/// entries.
fn has_structural_zeros(function: &Function) -> bool {
    function
        .outputs
        .iter()
        .any(|output| output.nonzeros.len() < output.len())
}

/// `#[allow(non_snake_case)]` where a name of an `_into` function (input
/// and output names included) needs it.
fn allow_case_into(function: &Function) -> TokenStream {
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
fn into_doc(function: &Function, name: &Ident) -> Vec<String> {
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

/// `[f64; N]`, or a tuple of them for several outputs.
fn result_type(function: &Function) -> TokenStream {
    let types: Vec<TokenStream> = function
        .outputs
        .iter()
        .map(|output| {
            let len = Literal::usize_unsuffixed(output.len());
            quote!([f64; #len])
        })
        .collect();
    match types.as_slice() {
        [single] => single.clone(),
        _ => quote!((#(#types),*)),
    }
}

/// `array[flat] = value;` per structural non-zero of each output, into
/// `arrays[o]`.
fn stores<A: quote::ToTokens>(
    function: &Function,
    values: &[Vec<TokenStream>],
    arrays: &[&A],
) -> Vec<Vec<TokenStream>> {
    function
        .outputs
        .iter()
        .zip(values)
        .zip(arrays)
        .map(|((output, values), array)| {
            output
                .nonzeros
                .iter()
                .zip(values)
                .map(|(nonzero, value)| {
                    let flat = Literal::usize_unsuffixed(nonzero.row + nonzero.col * output.rows);
                    quote!(#array[#flat] = #value;)
                })
                .collect()
        })
        .collect()
}

/// The returned arrays of a function without structural zeros,
/// `values[o][k]` holding entry `k` of output `o`.
fn results(function: &Function, values: &[Vec<TokenStream>]) -> TokenStream {
    let arrays: Vec<TokenStream> = function
        .outputs
        .iter()
        .zip(values)
        .map(|(output, values)| output_array(output, values, &quote!(0.0)))
        .collect();
    match arrays.as_slice() {
        [single] => single.clone(),
        _ => quote!((#(#arrays),*)),
    }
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

/// The doc comment of a function, line by line, in SymForce's shape: what it
/// computes, its inputs, its outputs, its operation count.
pub(crate) fn function_doc(function: &Function, used: &[bool], ops: &[String]) -> Vec<String> {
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
        output_doc(&mut lines, output);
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
}
