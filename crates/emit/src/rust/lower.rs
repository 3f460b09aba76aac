//! Lowering a program to statements: the inputs read by destructuring,
//! the sines and cosines of input angles batched into one call over lanes,
//! sine/cosine pairs of one argument as one `sin_cos`, every other live
//! node one `let`, and for each output entry the statement it must be
//! stored after.

use std::collections::BTreeMap;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use crate::error::EmitError;
use crate::ir::Function;
use crate::opt::{self, Id, Node, Program};

use super::printer::{Emitter, Operands, node_value};

impl Emitter<'_> {
    /// The statements of `program`'s live nodes, input `i` read from
    /// `names[i]`; a sine and a cosine of one argument as one `sin_cos`.
    pub(crate) fn body(
        &mut self,
        program: &Program,
        names: &[Ident],
        locals: &[Ident],
        trig: Trig,
    ) -> Result<Body, EmitError> {
        let live = program.live();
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
                let math = self.math();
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
                    let math = self.math();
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
                _ => match node_value(*node, self.math(), v, t) {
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

/// How a scalar function's sines and cosines of inputs, computed together
/// over lanes, are called (the lane-wise functions always inline them, see
/// [`crate::lanes`]).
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
    pub(crate) fn for_function(function: &Function) -> Self {
        if has_structural_zeros(function) {
            Self::Inlined
        } else {
            Self::Call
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

/// Whether some output of `function` has fewer structural non-zeros than
/// entries.
pub(crate) fn has_structural_zeros(function: &Function) -> bool {
    function
        .outputs
        .iter()
        .any(|output| output.nonzeros.len() < output.len())
}
