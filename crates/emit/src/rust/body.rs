//! The scalar printer of a lowered program ([`crate::lower`]): each
//! statement as Rust, the inputs read from the argument arrays, the batched
//! sines and cosines one `sin_cos_lanes` call over the angles.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use crate::compiled::{Named, Outputs};
use crate::error::EmitError;
use crate::lower::{BatchLane, Statement};
use crate::opt::Id;

use super::printer::{Emitter, Operands, node_value};

impl Emitter<'_> {
    /// The statements of `named`'s lowered program, one printed statement
    /// per lowered one, input `i` read from `names[i]`.
    pub(crate) fn body(
        &mut self,
        named: &Named,
        names: &[Ident],
        trig: Trig,
    ) -> Result<Body, EmitError> {
        let (program, lowered) = (&named.program, &named.lowered);
        let local = |id: Id| -> Ident { named.locals[id].clone() };
        let mut used = vec![false; names.len()];
        let operands = Operands::new(self.literals_of(program, &lowered.live)?, |id| {
            let name = local(id);
            quote!(#name)
        });
        let (v, t) = (|id| operands.value(id), |id| operands.operand(id));
        let math = self.math();
        let mut statements = Vec::with_capacity(lowered.statements.len());
        for statement in &lowered.statements {
            statements.push(match statement {
                Statement::Read { input, nodes } => {
                    let name = self.input_name(names, *input)?;
                    let len = Some(program.inputs[*input].len());
                    let (read, copies) = destructure(nodes, len, local, &quote!(*#name))
                        .expect("lower: a read statement reads an entry");
                    used[*input] = true;
                    quote!(#read #(#copies)*)
                }
                Statement::SinCosBatch => {
                    let batch = &lowered.batch;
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
                    let function = match trig {
                        Trig::Call => quote!(sin_cos_lanes),
                        Trig::Inlined => quote!(sin_cos_lanes_inlined),
                    };
                    quote! {
                        let ([#(#sines),*], [#(#cosines),*]): ([f64; #n], [f64; #n]) =
                            #math::#function(&[#(#arguments),*]);
                    }
                }
                Statement::SinCos(pair) => {
                    let (s, c) = (local(pair.sin), local(pair.cos));
                    let a = v(pair.argument);
                    quote!(let (#s, #c): (f64, f64) = #math::sin_cos(#a);)
                }
                Statement::Assign(id) => {
                    let name = local(*id);
                    let value = node_value(program.nodes[*id], math, v, t)
                        .expect("lower: an assignment computes a value");
                    quote!(let #name: f64 = #value;)
                }
            });
        }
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
            placement: lowered.placement.clone(),
        })
    }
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

/// How a scalar function's sines and cosines of inputs, computed together
/// over lanes, are called (the lane-wise functions always inline them, see
/// [`crate::rust::lanes`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Trig {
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
    /// The per-call functions' call, by how they hand back their outputs.
    pub(crate) fn for_outputs(outputs: Outputs) -> Self {
        match outputs {
            Outputs::Stored => Self::Inlined,
            Outputs::Returned => Self::Call,
        }
    }
}

/// The printed statements of a program and what they read.
pub(crate) struct Body {
    pub(crate) names: Vec<Ident>,
    pub(crate) used: Vec<bool>,
    pub(crate) statements: Vec<TokenStream>,
    /// Per output, per structural non-zero: the expression holding it.
    pub(crate) outputs: Vec<Vec<TokenStream>>,
    /// Per output, per structural non-zero: the statement defining it
    /// (`None` for a literal).
    pub(crate) placement: Vec<Vec<Option<usize>>>,
}

impl Body {
    /// The statements with `stores[o][k]` (the store of non-zero `k` of
    /// output `o`) right after the statement defining its value, so that
    /// the value need not stay live to the end; stores of literals first.
    pub(crate) fn with_stores(&self, stores: &[Vec<TokenStream>]) -> Vec<TokenStream> {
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
    pub(crate) fn unused(&self, names: &[Ident]) -> Vec<TokenStream> {
        names
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.used[*i])
            .map(|(_, arg)| quote!(let _ = #arg;))
            .collect()
    }
}
