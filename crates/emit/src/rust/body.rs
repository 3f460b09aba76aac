//! The scalar printer of a lowered program ([`crate::lower`]): each
//! statement as Rust, the inputs read from the argument arrays, the batched
//! sines and cosines one `sin_cos_lanes` call over the angles.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use crate::compiled::Named;
use crate::error::EmitError;
use crate::lower::{BatchCall, BatchLane, Statement};
use crate::opt::Id;

use super::printer::{Emitter, Operands, node_value};

impl Emitter<'_> {
    /// The statements of `named`'s lowered program (not in the lane-wise
    /// form), one printed statement per lowered one, input `i` read from
    /// `names[i]`, output `o` stored into `destinations[o]`.
    pub(crate) fn body(
        &mut self,
        named: &Named,
        names: &[Ident],
        destinations: &[Destination],
    ) -> Result<Body, EmitError> {
        let (program, lowered) = (&named.program, &named.lowered);
        let local = |id: Id| -> Ident { named.locals[id].clone() };
        let operands = Operands::new(self.literals_of(program, &lowered.live)?, |id| {
            let name = local(id);
            quote!(#name)
        });
        let (v, t) = (|id| operands.value(id), |id| operands.operand(id));
        let math = self.math();
        let real = self.real();
        let mut statements = Vec::with_capacity(lowered.statements.len());
        for statement in &lowered.statements {
            statements.push(match statement {
                Statement::Read { input, nodes } => {
                    let name = self.input_name(names, *input)?;
                    let len = Some(program.inputs()[*input].len());
                    let (read, copies) = destructure(nodes, len, local, &quote!(*#name), &real)
                        .expect("lower: a read statement reads an entry");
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
                    let function = match lowered.batch_call {
                        BatchCall::Called => quote!(sin_cos_lanes),
                        BatchCall::Inlined => quote!(sin_cos_lanes_inlined),
                    };
                    quote! {
                        let ([#(#sines),*], [#(#cosines),*]): ([#real; #n], [#real; #n]) =
                            #math::#function(&[#(#arguments),*]);
                    }
                }
                Statement::SinCos(pair) => {
                    let (s, c) = (local(pair.sin), local(pair.cos));
                    let a = v(pair.argument);
                    quote!(let (#s, #c): (#real, #real) = #math::sin_cos(#a);)
                }
                Statement::Assign(id) => {
                    let name = local(*id);
                    let value = node_value(program.nodes()[*id], math, v, t)
                        .expect("lower: an assignment computes a value");
                    quote!(let #name: #real = #value;)
                }
                Statement::Store { output, entry } => {
                    let destination = destinations
                        .get(*output)
                        .expect("lower: a store's output has a destination");
                    let array = &destination.array;
                    let flat = Literal::usize_unsuffixed(destination.flat[*entry]);
                    let value = v(program.outputs()[*output][*entry]);
                    quote!(#array[#flat] = #value;)
                }
                Statement::Lanes => {
                    panic!("rust::body: a lane-wise program given to the scalar printer")
                }
            });
        }
        let outputs = program
            .outputs()
            .iter()
            .map(|ids| ids.iter().map(|&id| v(id)).collect())
            .collect();
        Ok(Body {
            names: names.to_vec(),
            used: lowered.used.clone(),
            statements,
            outputs,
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
    real: &TokenStream,
) -> Option<(TokenStream, Vec<TokenStream>)> {
    let last = nodes.iter().map(|&(_, index)| index).max()?;
    let mut slots: Vec<Option<Id>> = vec![None; last + 1];
    let mut copies = Vec::new();
    for &(id, index) in nodes {
        match slots[index] {
            None => slots[index] = Some(id),
            Some(first) => {
                let (copy, first) = (local(id), local(first));
                copies.push(quote!(let #copy: #real = #first;));
            }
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

/// Where the stores of one output go: the array, and the flat
/// (column-major) index of each structural non-zero in it.
pub(crate) struct Destination {
    pub(crate) array: TokenStream,
    pub(crate) flat: Vec<usize>,
}

impl Destination {
    /// Output `output`'s structural non-zeros into `array`.
    pub(crate) fn new(output: &crate::ir::Output, array: TokenStream) -> Self {
        let flat = output
            .nonzeros
            .iter()
            .map(|nonzero| nonzero.row + nonzero.col * output.rows)
            .collect();
        Self { array, flat }
    }
}

/// The printed statements of a program and what they read.
pub(crate) struct Body {
    pub(crate) names: Vec<Ident>,
    pub(crate) used: Vec<bool>,
    pub(crate) statements: Vec<TokenStream>,
    /// Per output, per structural non-zero: the expression holding it.
    pub(crate) outputs: Vec<Vec<TokenStream>>,
}

impl Body {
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
