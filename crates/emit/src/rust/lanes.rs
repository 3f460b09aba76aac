//! The lane-wise variant of a per-call function: `F_lanes::<N>` evaluates
//! `F_prepared` for `N` calls at once (sampling controllers roll out
//! thousands of states), from one set of prepared values.
//!
//! The layout: the calls' inputs and results in any layout of the math
//! module's `Lanes` trait (`x: &impl math::Lanes<12, N>`: an array of `N`
//! vectors, `[[f64; 12]; N]`, as a batch of states is held, or entry-major
//! `math::Columns`, `N` lanes per entry, whose loads are contiguous), read
//! with `x.lane(lane)` and written with `out.set_lane(lane, ..)`, and the
//! body one loop over the lanes whose iteration is the per-call code, which
//! the compiler vectorises across the lanes, one vector operation per
//! scalar one. So the code stays plain arrays of `f64`: no SIMD dependency, and
//! `no_std`. The sines and cosines that the per-call code takes with one
//! `sin_cos_lanes` call over its input angles are taken before the loop,
//! one `sin_cos_lanes_inlined` over the `N` lanes per angle, inlined
//! because a call's boundary keeps the compiler from scheduling across it;
//! the prepared values are read once, before the loop. The loop's
//! statements are in the one-sweep depth-first order of
//! `opt::schedule_for_lanes`, since inside the loop nothing waits for a
//! sine. `docs/performance.md` has what each choice measured, against the
//! layouts not taken (returning the results, a transposition per call,
//! `wide`).
//!
//! Each lane runs the per-call code's operations, on the same values, in
//! the same order, so each lane's result is bit for bit what `F_prepared`
//! returns for that call, given a `sin_cos_lanes` that computes every lane
//! as `sin_cos` does (the contract of `dronegen-sincos`).

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::compiled::Named;
use crate::error::EmitError;
use crate::ir::Function;
use crate::lower::Statement;
use crate::names::{LANE, LANES, OUT};
use crate::opt::{self, Id};

use super::body::destructure;
use super::docs::{allow_case, doc_attrs};
use super::printer::{Emitter, Operands, node_value, output_array};

/// What the lane-wise function is made of: the per-call program and how
/// the per-call function reads it.
pub(crate) struct PerCall<'a> {
    /// The per-call part of the split in the lane-wise order, lowered, its
    /// locals named as the scalar functions name them (by where they
    /// stand, not by node order), so the same values have the same names.
    pub(crate) named: &'a Named,
    /// Input `i` of the program is named `names[i]` (the last is `prepared`).
    pub(crate) names: &'a [Ident],
    /// The indices of the per-call inputs, in signature order.
    pub(crate) inputs: &'a [usize],
    /// The index of the prepared values among the program's inputs.
    pub(crate) prepared_input: usize,
    /// The length constant of the prepared values.
    pub(crate) prepared_len: &'a Ident,
    /// The per-call function (`F_prepared`), for the docs.
    pub(crate) per_call_name: &'a Ident,
}

/// The statements of `F_lanes`, by where they stand.
struct LanesBody {
    /// Per input of the program: whether a statement reads it.
    used: Vec<bool>,
    /// Before the loop.
    before: Vec<TokenStream>,
    /// At the start of each lane: its inputs read.
    inputs: Vec<TokenStream>,
    /// The per-call statements.
    statements: Vec<TokenStream>,
    /// At the end of each lane: its outputs written.
    writes: Vec<TokenStream>,
}

impl Emitter<'_> {
    /// The lane-wise statements of `per_call`'s lowered program: what runs
    /// before the loop (the prepared values read, the sines and cosines of
    /// input angles over the lanes), and per lane the inputs read, the
    /// per-call statements and the outputs written.
    fn lanes_body(
        &mut self,
        function: &Function,
        per_call: &PerCall<'_>,
    ) -> Result<LanesBody, EmitError> {
        let named = per_call.named;
        let (program, lowered) = (&named.program, &named.lowered);
        let names = per_call.names;
        let local_of = |id: Id| -> Ident { named.locals[id].clone() };
        let is_batched = |id: Id| lowered.batched[id];

        let lane = format_ident!("{}", LANE);
        let out = format_ident!("{}", OUT);
        let lanes = format_ident!("{}", LANES);
        let math = self.math().clone();
        let real = self.real();
        let operands = Operands::new(self.literals_of(program, &lowered.live)?, |id| {
            let local = local_of(id);
            if is_batched(id) {
                quote!(#local[#lane])
            } else {
                quote!(#local)
            }
        });
        let (v, t) = (|id| operands.value(id), |id| operands.operand(id));
        // An input the same for every lane (the prepared values) is read as
        // it is, the others in lane `lane`.
        let shared = |input: usize| matches!(program.inputs()[input], opt::InputKind::Parameter(_));

        let mut before = Vec::new();
        let mut inputs = Vec::new();
        let mut statements = Vec::new();
        let mut in_loop = false;
        for statement in &lowered.statements {
            match statement {
                Statement::Read { input, nodes } => {
                    let input = *input;
                    let name = self.input_name(names, input)?;
                    let source = if shared(input) {
                        quote!(*#name)
                    } else {
                        quote!(#name.lane(#lane))
                    };
                    let len = Some(program.inputs()[input].len());
                    let (read, copies) = destructure(nodes, len, local_of, &source, &real)
                        .expect("lower: a read statement reads an entry");
                    let target = if in_loop { &mut inputs } else { &mut before };
                    target.push(read);
                    target.extend(copies);
                }
                Statement::SinCosBatch => {
                    for angle in &lowered.batch {
                        let pick = |id: Option<Id>| match id {
                            Some(id) => {
                                let local = local_of(id);
                                quote!(#local)
                            }
                            None => quote!(_),
                        };
                        let (sin, cos) = (pick(angle.sin), pick(angle.cos));
                        // Entry `index` of input `input`, in lane `lane`.
                        let name = self.input_name(names, angle.input)?;
                        let index = Literal::usize_unsuffixed(angle.index);
                        let argument = if shared(angle.input) {
                            quote!(#name[#index])
                        } else {
                            quote!(#name.lane(#lane)[#index])
                        };
                        before.push(quote! {
                            let (#sin, #cos): ([#real; #lanes], [#real; #lanes]) =
                                #math::sin_cos_lanes_inlined(&::core::array::from_fn(|#lane| #argument));
                        });
                    }
                }
                Statement::Lanes => in_loop = true,
                Statement::SinCos(pair) => {
                    let (s, c) = (local_of(pair.sin), local_of(pair.cos));
                    let a = v(pair.argument);
                    statements.push(quote!(let (#s, #c): (#real, #real) = #math::sin_cos(#a);));
                }
                Statement::Assign(id) => {
                    let value = node_value(program.nodes()[*id], &math, v, t)
                        .expect("lower: an assignment computes a value");
                    let local = local_of(*id);
                    statements.push(quote!(let #local: #real = #value;));
                }
                Statement::Store { .. } => {
                    panic!("rust::lanes: a stored program given to the lane-wise printer")
                }
            }
        }
        let writes: Vec<TokenStream> = function
            .outputs
            .iter()
            .zip(program.outputs())
            .enumerate()
            .map(|(position, (output, ids))| {
                let values: Vec<TokenStream> = ids.iter().map(|&id| v(id)).collect();
                let array = output_array(output, &values, &quote!(0.0));
                if function.outputs.len() == 1 {
                    quote!(#out.set_lane(#lane, #array);)
                } else {
                    let position = Literal::usize_unsuffixed(position);
                    quote!(#out.#position.set_lane(#lane, #array);)
                }
            })
            .collect();

        Ok(LanesBody {
            used: lowered.used.clone(),
            before,
            inputs,
            statements,
            writes,
        })
    }

    /// `F_lanes::<N>(inputs as lanes of N, prepared, out)`: the per-call
    /// function of `function` on `N` calls at once.
    pub(crate) fn lanes_item(
        &mut self,
        function: &Function,
        per_call: &PerCall<'_>,
    ) -> Result<TokenStream, EmitError> {
        let LanesBody {
            used,
            before,
            inputs,
            statements,
            writes,
        } = self.lanes_body(function, per_call)?;
        let names = per_call.names;
        let out = format_ident!("{}", OUT);
        let lane = format_ident!("{}", LANE);
        let lanes = format_ident!("{}", LANES);
        let real = self.real();
        let math = self.math().clone();
        let mut arguments: Vec<TokenStream> = per_call
            .inputs
            .iter()
            .filter_map(|&i| {
                let input = function.inputs.get(i)?;
                let name = names.get(i)?;
                let len = Literal::usize_unsuffixed(input.len());
                Some(quote!(#name: &impl #math::Lanes<#len, #lanes>))
            })
            .collect();
        let prepared = self.input_name(names, per_call.prepared_input)?;
        let prepared_len = per_call.prepared_len;
        arguments.push(quote!(#prepared: &[#real; #prepared_len]));
        let out_types: Vec<TokenStream> = function
            .outputs
            .iter()
            .map(|output| {
                let len = Literal::usize_unsuffixed(output.len());
                quote!(&mut impl #math::Lanes<#len, #lanes>)
            })
            .collect();
        // One destination per output, as the per-call function returns one
        // array per output; a tuple of three makes clippy's type complexity fire.
        let (out_argument, allow_complexity) = match out_types.as_slice() {
            [single] => (quote!(#out: #single), quote!()),
            _ => (
                quote!(#out: (#(#out_types),*)),
                quote!(#[allow(
                    clippy::type_complexity,
                    reason = "one destination per output, as the per-call function returns them"
                )]),
            ),
        };
        arguments.push(out_argument);
        let mut unused_inputs: Vec<usize> = per_call.inputs.to_vec();
        unused_inputs.push(per_call.prepared_input);
        let unused = unused_inputs
            .iter()
            .filter(|&&i| !used[i])
            .filter_map(|&i| names.get(i))
            .map(|arg| quote!(let _ = #arg;));

        let name = format_ident!("{}_lanes", function.name);
        let docs = lanes_doc(function, per_call);
        let allow_case = allow_case(function);
        Ok(quote! {
            #docs
            #[inline]
            #allow_case
            #allow_complexity
            pub fn #name<const #lanes: usize>(#(#arguments),*) {
                #(#unused)*
                #(#before)*
                for #lane in 0..#lanes {
                    #(#inputs)*
                    #(#statements)*
                    #(#writes)*
                }
            }
        })
    }
}

/// The doc comment of `F_lanes`.
fn lanes_doc(function: &Function, per_call: &PerCall<'_>) -> TokenStream {
    let (program, lowered) = (&per_call.named.program, &per_call.named.lowered);
    let per_call_name = per_call.per_call_name;
    let counts = opt::Counts::of(program);
    let what = if let [_, _, ..] = function.outputs.as_slice() {
        let names: Vec<String> = function
            .outputs
            .iter()
            .enumerate()
            .map(|(i, output)| format!("`{OUT}.{i}[k]` its `{}`", output.name))
            .collect();
        names.join(", ")
    } else {
        format!("`{OUT}[k]` its result")
    };
    doc_attrs(&[
        format!(
            "[`{per_call_name}()`] for `{LANES}` calls at once: lane `k` (entry `k` of each input) is one call, {what}, bit for bit what [`{per_call_name}()`] returns for it."
        ),
        String::new(),
        if !lowered.batch.is_empty() {
            "The loop over the lanes is the per-call code, which the compiler vectorises across the lanes; the sines and cosines of input angles come from one `sin_cos_lanes_inlined` per angle over the lanes."
        } else {
            "The loop over the lanes is the per-call code, which the compiler vectorises across the lanes."
        }
        .to_owned(),
        String::new(),
        format!("Per lane, optimized: {counts}."),
    ])
}
