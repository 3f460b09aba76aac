//! The items of one compiled function, one builder per kind of item: the
//! whole function `F` (and `F_into`) when nothing is prepared; for a split
//! function the prepare step `prepare_F` with `F_PREPARED_LEN`, the
//! per-call `F_prepared` (and `F_prepared_into`), the lane-wise `F_lanes`
//! ([`crate::rust::lanes`]), and the stateless `F` (and `F_into`) calling them.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::lanes;
use crate::compiled::{Compiled, Optimized, Outputs};
use crate::error::{EmitError, Location};
use crate::ir::Function;
use crate::names::{OUT, PREPARED};
use crate::opt;

use super::body::{Body, Destination};
use crate::scalar::Scalar;

use super::docs::{allow_case, allow_case_into, doc_attrs, function_doc, into_doc, total_ops_line};
use super::printer::{Emitter, output_array};

/// A function's arguments by name, what every item's signature is built
/// from.
struct Signature<'a> {
    function: &'a Function,
    /// `F`, the function's own name.
    name: Ident,
    /// Input `i`'s argument is `names[i]`; the last is the prepared values.
    names: Vec<Ident>,
    /// The type of every value.
    scalar: Scalar,
}

impl Signature<'_> {
    /// The argument names of `inputs`.
    fn pick(&self, inputs: &[usize]) -> Vec<&Ident> {
        inputs.iter().map(|&i| &self.names[i]).collect()
    }

    /// The arguments of every input of the function.
    fn all_arguments(&self) -> Vec<TokenStream> {
        let all: Vec<usize> = (0..self.function.inputs.len()).collect();
        arguments(self.function, &self.names, &all, None, self.scalar)
    }
}

/// The names of a split function's items.
struct SplitNames {
    /// `prepare_F`.
    prepare: Ident,
    /// `F_prepared`.
    per_call: Ident,
    /// `F_PREPARED_LEN`.
    len: Ident,
}

impl Emitter<'_> {
    /// The items of one compiled function. With parameter-only work
    /// hoisted (parameter inputs, optimization on): `prepare_F` (the
    /// parameter-only values, computed once per model), `F_prepared` (the
    /// per-call part, reading them), `F_lanes` (`F_prepared` for `N` calls
    /// at once, see [`crate::rust::lanes`]), `F` (the stateless convenience) and
    /// `F_PREPARED_LEN`. Otherwise one `pub fn F`. Each beside its `_into`
    /// form where the outputs have structural zeros.
    pub(crate) fn function(&mut self, compiled: &Compiled<'_>) -> Result<TokenStream, EmitError> {
        let function = compiled.function;
        let name = self.ident(
            || Location::file(self.file()).function(&function.name),
            &function.name,
        )?;
        let mut names = self.parameters(function)?;
        names.push(format_ident!("{}", PREPARED));
        let signature = Signature {
            function,
            name,
            names,
            scalar: self.scalar(),
        };
        match &compiled.optimized {
            Some(optimized) if optimized.is_split() => {
                self.split_items(compiled, optimized, &signature)
            }
            _ => self.whole_items(compiled, &signature),
        }
    }

    /// `F` and `F_into` of a function with nothing prepared.
    fn whole_items(
        &mut self,
        compiled: &Compiled<'_>,
        signature: &Signature<'_>,
    ) -> Result<TokenStream, EmitError> {
        let function = compiled.function;
        let per_call = &compiled.per_call;
        let mut ops = vec![total_ops_line(function)];
        if compiled.optimized.is_some() {
            let counts = opt::Counts::of(&per_call.program);
            ops.push(format!("Per call, optimized: {counts}."));
        }
        let docs = function_doc(function, &per_call.lowered.used, &ops, signature.scalar);
        let inputs = compiled.per_call_inputs();
        let name = &signature.name;
        let item = self.item(compiled, signature, name, &docs, &inputs, None)?;
        let into = self.item_into(compiled, signature, name, &inputs, None)?;
        Ok(quote!(#item #into))
    }

    /// The items of a function whose parameter-only work is prepared.
    fn split_items(
        &mut self,
        compiled: &Compiled<'_>,
        optimized: &Optimized,
        signature: &Signature<'_>,
    ) -> Result<TokenStream, EmitError> {
        let function = compiled.function;
        let per_call_inputs = compiled.per_call_inputs();
        let split = SplitNames {
            prepare: format_ident!("prepare_{}", function.name),
            per_call: format_ident!("{}_prepared", function.name),
            len: format_ident!("{}_PREPARED_LEN", function.name.to_ascii_uppercase()),
        };

        let per_call = opt::Counts::of(&compiled.per_call.program);
        let per_call_docs = vec![
            format!(
                "[`{}()`] with its parameter-only work done: `{PREPARED}` is [`{}()`] of the parameters.",
                function.name, split.prepare
            ),
            String::new(),
            format!("Per call, optimized: {per_call}."),
        ];
        let per_call_item = self.item(
            compiled,
            signature,
            &split.per_call,
            &per_call_docs,
            &per_call_inputs,
            Some(&split.len),
        )?;
        // After the per-call function, so that the literal test lists the
        // per-call literals first.
        let prepare_item = self.prepare_item(optimized, signature, &split)?;
        let lanes = optimized
            .lanes
            .as_ref()
            .expect("compiled: a split function has a lane-wise program");
        let lanes_item = self.lanes_item(
            function,
            &lanes::PerCall {
                named: lanes,
                names: &signature.names,
                inputs: &per_call_inputs,
                prepared_input: optimized.prepared_input,
                prepared_len: &split.len,
                per_call_name: &split.per_call,
            },
        )?;
        let stateless_item = stateless_item(compiled, optimized, signature, &split, per_call);
        let per_call_into = self.item_into(
            compiled,
            signature,
            &split.per_call,
            &per_call_inputs,
            Some(&split.len),
        )?;
        let stateless_into = self.stateless_into(compiled, optimized, signature, &split)?;
        Ok(quote! {
            #prepare_item

            #per_call_item

            #lanes_item

            #stateless_item

            #per_call_into

            #stateless_into
        })
    }

    /// `F_PREPARED_LEN` and `prepare_F`: the parameter inputs in, the
    /// prepared values out.
    fn prepare_item(
        &mut self,
        optimized: &Optimized,
        signature: &Signature<'_>,
        split: &SplitNames,
    ) -> Result<TokenStream, EmitError> {
        let function = signature.function;
        let prepare_names: Vec<Ident> = optimized
            .parameter_inputs
            .iter()
            .map(|&i| signature.names[i].clone())
            .collect();
        let prepare = &optimized.prepare;
        let prepare_body = self.body(prepare, &prepare_names, &[])?;
        let prepare_counts = opt::Counts::of(&prepare.program);
        let (len_name, prepare_name) = (&split.len, &split.prepare);
        let len = Literal::usize_unsuffixed(optimized.prepared_len);
        let parameter_args = arguments(
            function,
            &signature.names,
            &optimized.parameter_inputs,
            None,
            signature.scalar,
        );
        let len_doc = doc_attrs(&[format!(
            "Number of parameter-only values of [`{}()`], computed once by [`{prepare_name}()`].",
            function.name
        )]);
        let prepare_doc = doc_attrs(&[
            format!(
                "The parameter-only work of [`{}()`]: {} value(s) that [`{}()`] reads, computed once per model.",
                function.name, optimized.prepared_len, split.per_call
            ),
            String::new(),
            format!("Operations: {prepare_counts}."),
        ]);
        let unused_prepare = prepare_body.unused(&prepare_names);
        let prepare_statements = &prepare_body.statements;
        let prepare_values = prepare_body.outputs.first().cloned().unwrap_or_default();
        let allow_case = allow_case(function);
        let real = signature.scalar.ty();
        Ok(quote! {
            #len_doc
            pub const #len_name: usize = #len;

            #prepare_doc
            #[inline]
            #[must_use]
            #allow_case
            pub fn #prepare_name(#(#parameter_args),*) -> [#real; #len_name] {
                #(#unused_prepare)*
                #(#prepare_statements)*
                [#(#prepare_values),*]
            }
        })
    }

    /// `F_into`, beside a function `F` (or `F_prepared_into` beside
    /// `F_prepared`) whose outputs have structural zeros: the same values,
    /// written into caller-owned arrays, structural non-zeros only (the
    /// zeros are the caller's, written once); nothing for a function whose
    /// outputs are dense.
    fn item_into(
        &mut self,
        compiled: &Compiled<'_>,
        signature: &Signature<'_>,
        name: &Ident,
        inputs: &[usize],
        prepared: Option<&Ident>,
    ) -> Result<TokenStream, EmitError> {
        if compiled.outputs == Outputs::Returned {
            return Ok(quote!());
        }
        let function = compiled.function;
        let outputs = self.output_arguments(function)?;
        let destinations: Vec<Destination> = function
            .outputs
            .iter()
            .zip(&outputs)
            .map(|(output, (array, _))| Destination::new(output, quote!(#array)))
            .collect();
        let body = self.body(&compiled.per_call, &signature.names, &destinations)?;
        let names = &body.names;
        let into_name = format_ident!("{}_into", name);
        let docs = doc_attrs(&into_doc(function, name));
        let allow_case = allow_case_into(function);
        let mut arguments = arguments(function, names, inputs, prepared, signature.scalar);
        arguments.extend(outputs.iter().map(|(_, argument)| argument.clone()));
        let unused = unused(&body, inputs, prepared.is_some());
        let statements = &body.statements;
        Ok(quote! {
            #docs
            #[inline]
            #allow_case
            pub fn #into_name(#(#arguments),*) {
                #(#unused)*
                #(#statements)*
            }
        })
    }

    /// `F_into` of a split function: `F_prepared_into` after `prepare_F`.
    fn stateless_into(
        &self,
        compiled: &Compiled<'_>,
        optimized: &Optimized,
        signature: &Signature<'_>,
        split: &SplitNames,
    ) -> Result<TokenStream, EmitError> {
        if compiled.outputs == Outputs::Returned {
            return Ok(quote!());
        }
        let function = compiled.function;
        let outputs = self.output_arguments(function)?;
        let name = &signature.name;
        let into_name = format_ident!("{}_into", name);
        let prepared_into = format_ident!("{}_into", split.per_call);
        let prepare_name = &split.prepare;
        let docs = doc_attrs(&into_doc(function, name));
        let allow_case = allow_case_into(function);
        let mut arguments = signature.all_arguments();
        arguments.extend(outputs.iter().map(|(_, argument)| argument.clone()));
        let arrays = outputs.iter().map(|(array, _)| array);
        let call_names = signature.pick(&compiled.per_call_inputs());
        let parameter_names = signature.pick(&optimized.parameter_inputs);
        Ok(quote! {
            #docs
            #[inline]
            #allow_case
            pub fn #into_name(#(#arguments),*) {
                #prepared_into(#(#call_names,)* &#prepare_name(#(#parameter_names),*), #(#arrays),*);
            }
        })
    }

    /// One `pub fn` over the inputs `inputs` (indices into the function's
    /// inputs) and, with `prepared`, the prepared values.
    fn item(
        &mut self,
        compiled: &Compiled<'_>,
        signature: &Signature<'_>,
        name: &Ident,
        docs: &[String],
        inputs: &[usize],
        prepared: Option<&Ident>,
    ) -> Result<TokenStream, EmitError> {
        let function = compiled.function;
        let result_type = result_type(function, signature.scalar);
        let out = format_ident!("{}", OUT);
        let (body, zeroed, result) = match compiled.outputs {
            Outputs::Stored => {
                // The result zeroed first (one `memset`, while hardly a
                // value is live), each non-zero stored into it right after
                // its statement, as the `_into` form does, so that no value
                // stays live to the end; the compiler builds the local in
                // the caller's return slot (a tuple local, assigned by
                // field: separate locals per output were copied into it
                // instead). See docs/performance.md.
                let zeros: Vec<TokenStream> = function
                    .outputs
                    .iter()
                    .map(|output| {
                        let len = Literal::usize_unsuffixed(output.len());
                        quote!([0.0; #len])
                    })
                    .collect();
                let single = function.outputs.len() == 1;
                let destinations: Vec<Destination> = function
                    .outputs
                    .iter()
                    .enumerate()
                    .map(|(o, output)| {
                        let field = syn::Index::from(o);
                        let array = if single {
                            quote!(#out)
                        } else {
                            quote!(#out.#field)
                        };
                        Destination::new(output, array)
                    })
                    .collect();
                let body = self.body(&compiled.per_call, &signature.names, &destinations)?;
                let zeroed = match zeros.as_slice() {
                    [single] => single.clone(),
                    _ => quote!((#(#zeros),*)),
                };
                (
                    body,
                    Some(quote!(let mut #out: #result_type = #zeroed;)),
                    quote!(#out),
                )
            }
            Outputs::Returned => {
                let body = self.body(&compiled.per_call, &signature.names, &[])?;
                let result = results(function, &body.outputs);
                (body, None, result)
            }
        };
        let names = &body.names;
        let docs = doc_attrs(docs);
        let allow_case = allow_case(function);
        let arguments = arguments(function, names, inputs, prepared, signature.scalar);
        let unused = unused(&body, inputs, prepared.is_some());
        let statements = &body.statements;
        Ok(quote! {
            #docs
            #[inline]
            #[must_use]
            #allow_case
            pub fn #name(#(#arguments),*) -> #result_type {
                #(#unused)*
                #zeroed
                #(#statements)*
                #result
            }
        })
    }
}

/// `let _ = name;` for each of the arguments `inputs` (and, with
/// `prepared`, the prepared values) that no statement of `body` reads.
fn unused(body: &Body, inputs: &[usize], prepared: bool) -> Vec<TokenStream> {
    let mut all: Vec<usize> = inputs.to_vec();
    if prepared {
        all.push(body.names.len() - 1);
    }
    all.iter()
        .filter(|&&i| !body.used[i])
        .map(|&i| {
            let arg = &body.names[i];
            quote!(let _ = #arg;)
        })
        .collect()
}

/// `F` of a split function: `F_prepared` after `prepare_F`.
fn stateless_item(
    compiled: &Compiled<'_>,
    optimized: &Optimized,
    signature: &Signature<'_>,
    split: &SplitNames,
    per_call: opt::Counts,
) -> TokenStream {
    let function = compiled.function;
    let ops = [
        total_ops_line(function),
        format!(
            "Per call, optimized: {per_call}; prepared once ([`{}()`]): {} value(s), {}.",
            split.prepare,
            optimized.prepared_len,
            opt::Counts::of(&optimized.prepare.program)
        ),
    ];
    let docs = doc_attrs(&function_doc(function, &[], &ops, signature.scalar));
    let arguments = signature.all_arguments();
    let result_type = result_type(function, signature.scalar);
    let allow_case = allow_case(function);
    let name = &signature.name;
    let (per_call_name, prepare_name) = (&split.per_call, &split.prepare);
    let call_names = signature.pick(&compiled.per_call_inputs());
    let parameter_names = signature.pick(&optimized.parameter_inputs);
    quote! {
        #docs
        #[inline]
        #[must_use]
        #allow_case
        pub fn #name(#(#arguments),*) -> #result_type {
            #per_call_name(#(#call_names,)* &#prepare_name(#(#parameter_names),*))
        }
    }
}

/// The arguments: the function's inputs `inputs`, then, with `prepared`,
/// the prepared values (an array of length `prepared`), arrays of `scalar`.
fn arguments(
    function: &Function,
    names: &[Ident],
    inputs: &[usize],
    prepared: Option<&Ident>,
    scalar: Scalar,
) -> Vec<TokenStream> {
    let real = scalar.ty();
    let mut arguments: Vec<TokenStream> = inputs
        .iter()
        .filter_map(|&i| {
            let input = function.inputs.get(i)?;
            let name = names.get(i)?;
            let len = Literal::usize_unsuffixed(input.len());
            Some(quote!(#name: &[#real; #len]))
        })
        .collect();
    if let Some(len) = prepared {
        let name = format_ident!("{}", PREPARED);
        arguments.push(quote!(#name: &[#real; #len]));
    }
    arguments
}

/// `[f64; N]` (of `scalar`), or a tuple of them for several outputs.
fn result_type(function: &Function, scalar: Scalar) -> TokenStream {
    let real = scalar.ty();
    let types: Vec<TokenStream> = function
        .outputs
        .iter()
        .map(|output| {
            let len = Literal::usize_unsuffixed(output.len());
            quote!([#real; #len])
        })
        .collect();
    match types.as_slice() {
        [single] => single.clone(),
        _ => quote!((#(#types),*)),
    }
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
