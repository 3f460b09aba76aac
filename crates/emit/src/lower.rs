//! Lowering a program to a statement list, the one place that decides what
//! is computed where; each printer ([`crate::rust`]'s scalar, `_into` and
//! lane-wise functions) writes the statements in its own syntax and
//! decides nothing of its own about them.
//!
//! The statements: the inputs' entries read (one statement per input); the
//! sines and cosines of input entries (attitude angles), all in one call
//! over lanes when there are several; a sine and a cosine of one argument
//! together; every other live value, one assignment, in node order. For
//! each output entry the lowered form says after which statement its value
//! is known, so that a printer storing it there keeps no value live to the
//! end.

use std::collections::BTreeMap;

use crate::opt::{self, Id, Node, Program};

/// One statement of a lowered program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Statement {
    /// The live entries of input `input`, `(node, entry)` in node order
    /// (an entry read twice has two nodes).
    Read {
        input: usize,
        nodes: Vec<(Id, usize)>,
    },
    /// The sines and cosines of [`Lowered::batch`], in one call over lanes.
    SinCosBatch,
    /// A sine and a cosine of one argument, in one call.
    SinCos(opt::SinCosPair),
    /// The value of node `id` (neither an input nor a constant) from its
    /// operands.
    Assign(Id),
}

/// A program as statements.
pub(crate) struct Lowered {
    /// Per node: whether an output needs it.
    pub(crate) live: Vec<bool>,
    pub(crate) statements: Vec<Statement>,
    /// The lanes of [`Statement::SinCosBatch`]: empty when the program has
    /// no such statement (fewer than two input entries whose sine or cosine
    /// it takes).
    pub(crate) batch: Vec<BatchLane>,
    /// Per node: whether [`Statement::SinCosBatch`] computes it.
    pub(crate) batched: Vec<bool>,
    /// Per node: whether a statement other than the reads and the batched
    /// call reads it, or an output is it (so an input entry only the
    /// batched call reads is not).
    pub(crate) read: Vec<bool>,
    /// Per output, per structural non-zero: the index of the statement
    /// after which its value is known (`None` for a constant).
    pub(crate) placement: Vec<Vec<Option<usize>>>,
}

/// Lowers `program`: its inputs read first, then the batched sines and
/// cosines of inputs, then the rest in node order.
pub(crate) fn lower(program: &Program) -> Lowered {
    let len = program.nodes.len();
    let live = program.live();
    let pairs = Pairs::of(program);
    let mut batch = trig_batch(program, &live);
    if batch.len() < 2 {
        batch.clear();
    }
    let batched = batched(&batch, len);
    let mut statements = Vec::new();
    // The statement defining each node.
    let mut defined_at: Vec<Option<usize>> = vec![None; len];
    for (input, nodes) in reads_by_input(program, |id| live[id])
        .into_iter()
        .enumerate()
    {
        if nodes.is_empty() {
            continue;
        }
        for &(id, _) in &nodes {
            defined_at[id] = Some(statements.len());
        }
        statements.push(Statement::Read { input, nodes });
    }
    if !batch.is_empty() {
        for id in batch.iter().flat_map(|lane| [lane.sin, lane.cos]).flatten() {
            defined_at[id] = Some(statements.len());
        }
        statements.push(Statement::SinCosBatch);
    }
    for (id, node) in program.nodes.iter().enumerate() {
        if !live[id] || batched[id] || matches!(node, Node::Input { .. } | Node::Const(_)) {
            continue;
        }
        if let Some(pair) = pairs.at(id) {
            if pair.first() == id {
                for id in [pair.sin, pair.cos] {
                    defined_at[id] = Some(statements.len());
                }
                statements.push(Statement::SinCos(*pair));
            }
            continue;
        }
        defined_at[id] = Some(statements.len());
        statements.push(Statement::Assign(id));
    }
    let mut read = vec![false; len];
    for statement in &statements {
        match *statement {
            Statement::SinCos(pair) => read[pair.argument] = true,
            Statement::Assign(id) => {
                for operand in program.nodes[id].operands() {
                    read[operand] = true;
                }
            }
            Statement::Read { .. } | Statement::SinCosBatch => {}
        }
    }
    for &id in program.outputs.iter().flatten() {
        read[id] = true;
    }
    let placement = program
        .outputs
        .iter()
        .map(|ids| ids.iter().map(|&id| defined_at[id]).collect())
        .collect();
    Lowered {
        live,
        statements,
        batch,
        batched,
        read,
        placement,
    }
}

/// Per input of `program`, the `(id, index)` of its `Input` nodes that
/// `is_read`, in node order (what a read statement lists), in one sweep.
fn reads_by_input(program: &Program, is_read: impl Fn(Id) -> bool) -> Vec<Vec<(Id, usize)>> {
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
fn trig_batch(program: &Program, live: &[bool]) -> Vec<BatchLane> {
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
/// (only when the batch has several lanes).
fn batched(batch: &[BatchLane], len: usize) -> Vec<bool> {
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
struct Pairs {
    pairs: Vec<opt::SinCosPair>,
    /// Per node: the index in `pairs` of the pair it is the sine or cosine
    /// of, the first if several.
    of: Vec<Option<usize>>,
}

impl Pairs {
    fn of(program: &Program) -> Self {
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
    fn at(&self, id: Id) -> Option<&opt::SinCosPair> {
        self.of
            .get(id)
            .copied()
            .flatten()
            .and_then(|k| self.pairs.get(k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::InputKind;

    /// `x0` and `x1` read, their sine and cosine batched, the pair of
    /// `sin(x0) * cos(x1)` in one call, the rest assigned in node order.
    #[test]
    fn statements_reads_then_batch_then_node_order() {
        let program = Program {
            nodes: vec![
                Node::Input { input: 0, index: 0 },
                Node::Input { input: 0, index: 1 },
                Node::Sin(0),
                Node::Cos(1),
                Node::Mul(2, 3),
                Node::constant(2.0),
                Node::Sin(4),
                Node::Cos(4),
                Node::Add(6, 7),
            ],
            outputs: vec![vec![8, 5, 0]],
            inputs: vec![InputKind::PerCall(3)],
        };
        assert_eq!(program.check(), Ok(()));
        let lowered = lower(&program);
        let pair = opt::SinCosPair {
            argument: 4,
            sin: 6,
            cos: 7,
        };
        assert_eq!(
            lowered.statements,
            [
                Statement::Read {
                    input: 0,
                    nodes: vec![(0, 0), (1, 1)]
                },
                Statement::SinCosBatch,
                Statement::Assign(4),
                Statement::SinCos(pair),
                Statement::Assign(8),
            ]
        );
        assert_eq!(lowered.batch.len(), 2);
        assert_eq!(
            (0..9).filter(|&id| lowered.batched[id]).collect::<Vec<_>>(),
            [2, 3]
        );
        // `x1` only feeds the batched call; `x0` is an output too.
        assert!(lowered.read[0] && !lowered.read[1]);
        assert_eq!(lowered.placement, [vec![Some(4), None, Some(0)]]);
    }

    #[test]
    fn a_single_angle_is_not_batched() {
        let program = Program {
            nodes: vec![
                Node::Input { input: 0, index: 0 },
                Node::Sin(0),
                Node::Cos(0),
                Node::Mul(1, 2),
            ],
            outputs: vec![vec![3]],
            inputs: vec![InputKind::PerCall(1)],
        };
        let lowered = lower(&program);
        assert!(lowered.batch.is_empty());
        assert!(!lowered.statements.contains(&Statement::SinCosBatch));
        assert!(lowered.batched.iter().all(|&b| !b));
    }
}
