//! Lowering a program to a statement list, the one place that decides what
//! is computed where and in which form; each printer ([`crate::rust`]'s
//! scalar, `_into` and lane-wise functions) writes the statements in its
//! own syntax and decides nothing of its own about them.
//!
//! The statements: the inputs' entries read (one statement per input); the
//! sines and cosines of input entries (attitude angles), all in one call
//! over lanes when there are several; a sine and a cosine of one argument
//! together; every other live value, one assignment, in node order; in the
//! [`Form::Stored`] form each output entry stored right after the statement
//! that computes it (so no value stays live to the end); in the
//! [`Form::Lanes`] form, what is the same for every lane (the reads of
//! parameter inputs, the sines and cosines over the lanes) before
//! [`Statement::Lanes`], the rest per lane after it.

use std::collections::BTreeMap;

use crate::opt::{self, Id, InputKind, Node, NodeMap, Program};

/// The form a program is lowered to, decided once per program by the
/// driver ([`crate::compiled`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Form {
    /// The outputs returned after the statements, as array literals of
    /// their values (functions whose outputs are dense, and the prepare
    /// step); the batched sines and cosines called ([`BatchCall::Called`]).
    Returned,
    /// Each structural non-zero stored right after its statement
    /// ([`Statement::Store`]; functions whose outputs have structural
    /// zeros); the batched sines and cosines inlined.
    Stored,
    /// One call per lane of a batch: the statements before
    /// [`Statement::Lanes`] once, the ones after it per lane, the outputs
    /// written at the end of each lane; the sines and cosines of input
    /// angles over the lanes, inlined.
    Lanes,
}

/// How the batched sines and cosines ([`Statement::SinCosBatch`]) are
/// computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BatchCall {
    /// `sin_cos_lanes`, which the compiler keeps a call: the smaller
    /// functions (`dynamics`), which are faster so (docs/performance.md).
    Called,
    /// `sin_cos_lanes_inlined`: functions with structural zeros (the
    /// Jacobians), whose code after the angles is long enough that the
    /// call's boundary (no value kept in a register across it, no work
    /// scheduled by the compiler across it) costs more than inlining
    /// (docs/performance.md); and the lane-wise functions, one call per
    /// angle over the lanes.
    Inlined,
}

/// One statement of a lowered program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Statement {
    /// The entries of input `input` that a later statement or an output
    /// reads, `(node, entry)` in node order (an entry read twice has two
    /// nodes).
    Read {
        input: usize,
        nodes: Vec<(Id, usize)>,
    },
    /// The sines and cosines of [`Lowered::batch`], in one call over the
    /// angles (the lane-wise form: one call over the lanes per angle).
    SinCosBatch,
    /// A sine and a cosine of one argument, in one call.
    SinCos(opt::SinCosPair),
    /// The value of node `id` (neither an input nor a constant) from its
    /// operands.
    Assign(Id),
    /// Structural non-zero `entry` of output `output` stored (its value is
    /// `program.outputs()[output][entry]`).
    Store { output: usize, entry: usize },
    /// The lane-wise form: the statements after this one run once per lane.
    Lanes,
}

/// A program as statements.
pub(crate) struct Lowered {
    /// Per node: whether an output needs it.
    pub(crate) live: NodeMap<bool>,
    pub(crate) statements: Vec<Statement>,
    /// How [`Statement::SinCosBatch`] is computed.
    pub(crate) batch_call: BatchCall,
    /// The lanes of [`Statement::SinCosBatch`]: empty when the program has
    /// no such statement (fewer than two input entries whose sine or cosine
    /// it takes).
    pub(crate) batch: Vec<BatchLane>,
    /// Per node: whether [`Statement::SinCosBatch`] computes it.
    pub(crate) batched: NodeMap<bool>,
    /// Per input of the program: whether a statement reads it (a printer
    /// marks the others unused).
    pub(crate) used: Vec<bool>,
}

/// Lowers `program` to `form`: its inputs read first, then the batched
/// sines and cosines of inputs, then the rest in node order, each store
/// right after the value it stores.
pub(crate) fn lower(program: &Program, form: Form) -> Lowered {
    let live = program.live();
    let pairs = Pairs::of(program);
    let mut batch = trig_batch(program, &live);
    if batch.len() < 2 {
        batch.clear();
    }
    let batched = batched(program, &batch);
    // The values after the reads and the batch, in node order.
    let mut values = Vec::new();
    for (id, node) in program.nodes().iter_enumerated() {
        if !live[id] || batched[id] || matches!(node, Node::Input { .. } | Node::Const(_)) {
            continue;
        }
        if let Some(pair) = pairs.at(id) {
            if pair.first() == id {
                values.push(Statement::SinCos(*pair));
            }
            continue;
        }
        values.push(Statement::Assign(id));
    }
    // What reads each node: a statement after the batch (or, outside the
    // lane-wise form, the batch itself, which reads its arguments' locals),
    // or an output.
    let mut read = program.map(|_| false);
    for statement in &values {
        match *statement {
            Statement::SinCos(pair) => read[pair.argument] = true,
            Statement::Assign(id) => {
                for operand in program.nodes()[id].operands() {
                    read[operand] = true;
                }
            }
            _ => {}
        }
    }
    if form != Form::Lanes {
        for lane in &batch {
            read[lane.argument] = true;
        }
    }
    for &id in program.outputs().iter().flatten() {
        read[id] = true;
    }
    let mut used = vec![false; program.inputs().len()];
    if form == Form::Lanes {
        for lane in &batch {
            used[lane.input] = true;
        }
    }
    let reads: Vec<Statement> = reads_by_input(program, |id| read[id])
        .into_iter()
        .enumerate()
        .filter(|(_, nodes)| !nodes.is_empty())
        .map(|(input, nodes)| {
            used[input] = true;
            Statement::Read { input, nodes }
        })
        .collect();
    let batch_statement = (!batch.is_empty()).then_some(Statement::SinCosBatch);
    let statements: Vec<Statement> = match form {
        Form::Returned | Form::Stored => reads
            .into_iter()
            .chain(batch_statement)
            .chain(values)
            .collect(),
        Form::Lanes => {
            let shared = |statement: &Statement| {
                matches!(statement, Statement::Read { input, .. }
                    if matches!(program.inputs()[*input], InputKind::Parameter(_)))
            };
            let (once, per_lane): (Vec<Statement>, Vec<Statement>) =
                reads.into_iter().partition(shared);
            once.into_iter()
                .chain(batch_statement)
                .chain([Statement::Lanes])
                .chain(per_lane)
                .chain(values)
                .collect()
        }
    };
    let statements = match form {
        Form::Stored => with_stores(program, &batched, statements),
        Form::Returned | Form::Lanes => statements,
    };
    let batch_call = match form {
        Form::Returned => BatchCall::Called,
        Form::Stored | Form::Lanes => BatchCall::Inlined,
    };
    Lowered {
        live,
        statements,
        batch_call,
        batch,
        batched,
        used,
    }
}

/// `statements` with a [`Statement::Store`] of each output entry right
/// after the statement that defines its value (in output order, then entry
/// order); the stores of constants first.
fn with_stores(
    program: &Program,
    batched: &NodeMap<bool>,
    statements: Vec<Statement>,
) -> Vec<Statement> {
    let mut defined_at: NodeMap<Option<usize>> = program.map(|_| None);
    for (at, statement) in statements.iter().enumerate() {
        let defined: Vec<Id> = match statement {
            Statement::Read { nodes, .. } => nodes.iter().map(|&(id, _)| id).collect(),
            Statement::SinCos(pair) => vec![pair.sin, pair.cos],
            Statement::Assign(id) => vec![*id],
            Statement::SinCosBatch | Statement::Store { .. } | Statement::Lanes => Vec::new(),
        };
        for id in defined {
            defined_at[id] = Some(at);
        }
    }
    // The batch defines its sines and cosines.
    if let Some(at) = statements
        .iter()
        .position(|statement| *statement == Statement::SinCosBatch)
    {
        for (id, _) in batched.iter_enumerated().filter(|&(_, &b)| b) {
            defined_at[id] = Some(at);
        }
    }
    let mut after: Vec<Vec<Statement>> = vec![Vec::new(); statements.len()];
    let mut first = Vec::new();
    for (output, ids) in program.outputs().iter().enumerate() {
        for (entry, &id) in ids.iter().enumerate() {
            let store = Statement::Store { output, entry };
            match program.nodes()[id] {
                Node::Const(_) => first.push(store),
                _ => {
                    let at = defined_at[id]
                        .unwrap_or_else(|| panic!("lower: output {output} entry {entry} (node {id}) has no defining statement"));
                    after[at].push(store);
                }
            }
        }
    }
    first
        .into_iter()
        .chain(
            statements
                .into_iter()
                .zip(after)
                .flat_map(|(statement, stores)| std::iter::once(statement).chain(stores)),
        )
        .collect()
}

/// Per input of `program`, the `(id, index)` of its `Input` nodes that
/// `is_read`, in node order (what a read statement lists), in one sweep.
fn reads_by_input(program: &Program, is_read: impl Fn(Id) -> bool) -> Vec<Vec<(Id, usize)>> {
    let mut reads: Vec<Vec<(Id, usize)>> = vec![Vec::new(); program.inputs().len()];
    for (id, node) in program.nodes().iter_enumerated() {
        if let Node::Input { input, index } = *node {
            if is_read(id) {
                reads[input].push((id, index));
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
fn trig_batch(program: &Program, live: &NodeMap<bool>) -> Vec<BatchLane> {
    let mut lanes: Vec<BatchLane> = Vec::new();
    // The lane of each argument so far (a search of the lanes per sine was
    // quadratic in the number of angles).
    let mut lane_of: BTreeMap<Id, usize> = BTreeMap::new();
    for (id, node) in program.nodes().iter_enumerated() {
        if !live[id] {
            continue;
        }
        let (argument, is_sin) = match *node {
            Node::Sin(a) => (a, true),
            Node::Cos(a) => (a, false),
            _ => continue,
        };
        let Node::Input { input, index } = program.nodes()[argument] else {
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

/// Whether each node of `program` is a sine or cosine of the batched call
/// (only when the batch has several lanes).
fn batched(program: &Program, batch: &[BatchLane]) -> NodeMap<bool> {
    let mut flags = program.map(|_| false);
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
    of: NodeMap<Option<usize>>,
}

impl Pairs {
    fn of(program: &Program) -> Self {
        let pairs = opt::sin_cos_pairs(program);
        let mut of = program.map(|_| None);
        for (k, pair) in pairs.iter().enumerate() {
            for id in [pair.sin, pair.cos] {
                of[id].get_or_insert(k);
            }
        }
        Self { pairs, of }
    }

    /// The pair node `id` is the sine or cosine of.
    fn at(&self, id: Id) -> Option<&opt::SinCosPair> {
        self.of[id].map(|k| &self.pairs[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    /// `a` and `b` read, their sine and cosine batched, the pair of
    /// `sin(a) * cos(b)` in one call; outputs a value of that pair, the
    /// constant 2 and `a`; `c` unread.
    const EXAMPLE: &str = "(out (+ (sin (* (sin a) (cos b))) (cos (* (sin a) (cos b)))) 2 a)";

    /// The sum [`EXAMPLE`] outputs first.
    const SUM: &str = "(+ (sin (* (sin a) (cos b))) (cos (* (sin a) (cos b))))";

    /// The statements of `lowered`, each in a line of `n`'s notation.
    fn statements(n: &Notation, program: &Program, lowered: &Lowered) -> Vec<String> {
        let e = |id| n.expression(program, id);
        lowered
            .statements
            .iter()
            .map(|statement| match statement {
                Statement::Read { input, nodes } => {
                    let read: Vec<String> = nodes.iter().map(|&(id, _)| e(id)).collect();
                    format!("read {input}: {}", read.join(" "))
                }
                Statement::SinCosBatch => "sin_cos batch".to_owned(),
                Statement::SinCos(pair) => format!("sin_cos {}", e(pair.argument)),
                Statement::Assign(id) => format!("let {}", e(*id)),
                Statement::Store { output, entry } => format!("store {output}[{entry}]"),
                Statement::Lanes => "lanes".to_owned(),
            })
            .collect()
    }

    #[test]
    fn statements_reads_then_batch_then_node_order() {
        let n = Notation::new("(a b c)");
        let program = n.program(EXAMPLE);
        let lowered = lower(&program, Form::Returned);
        assert_eq!(
            statements(&n, &program, &lowered),
            [
                "read 0: a b",
                "sin_cos batch",
                "let (* (sin a) (cos b))",
                "sin_cos (* (sin a) (cos b))",
                &format!("let {SUM}"),
            ]
        );
        assert_eq!(lowered.batch_call, BatchCall::Called);
        assert_eq!(lowered.batch.len(), 2);
        let batched: Vec<String> = lowered
            .batched
            .iter_enumerated()
            .filter(|&(_, &batched)| batched)
            .map(|(id, _)| n.expression(&program, id))
            .collect();
        assert_eq!(batched, ["(sin a)", "(cos b)"]);
        assert_eq!(lowered.used, [true]);
    }

    #[test]
    fn each_store_follows_the_statement_defining_its_value() {
        let n = Notation::new("(a b c)");
        let program = n.program(EXAMPLE);
        let lowered = lower(&program, Form::Stored);
        assert_eq!(
            statements(&n, &program, &lowered),
            [
                // The constant first, `a` after its read.
                "store 0[1]",
                "read 0: a b",
                "store 0[2]",
                "sin_cos batch",
                "let (* (sin a) (cos b))",
                "sin_cos (* (sin a) (cos b))",
                &format!("let {SUM}"),
                "store 0[0]",
            ]
        );
        assert_eq!(lowered.batch_call, BatchCall::Inlined);
    }

    #[test]
    fn lanes_read_shared_inputs_once_and_the_batch_from_the_inputs() {
        // Input 1 is a parameter: read before the loop.
        let n = Notation::new("(a b c) (param p)");
        let program = n.program(&format!("(out (* {SUM} p) 2 a)"));
        let lowered = lower(&program, Form::Lanes);
        assert_eq!(
            statements(&n, &program, &lowered),
            [
                "read 1: p",
                "sin_cos batch",
                "lanes",
                // `b` only feeds the batch, which reads it from the input
                // array: only `a`, an output, is read into a local.
                "read 0: a",
                "let (* (sin a) (cos b))",
                "sin_cos (* (sin a) (cos b))",
                &format!("let {SUM}"),
                &format!("let (* {SUM} p)"),
            ]
        );
        assert_eq!(lowered.used, [true, true]);
    }

    #[test]
    fn an_input_nothing_reads_is_unused() {
        let program = Notation::new("(x) (y)").program("(neg x)");
        for form in [Form::Returned, Form::Stored, Form::Lanes] {
            assert_eq!(lower(&program, form).used, [true, false], "{form:?}");
        }
    }

    #[test]
    fn a_single_angle_is_not_batched() {
        let program = Notation::new("(x)").program("(* (sin x) (cos x))");
        let lowered = lower(&program, Form::Returned);
        assert!(lowered.batch.is_empty());
        assert!(!lowered.statements.contains(&Statement::SinCosBatch));
        assert!(lowered.batched.iter().all(|&b| !b));
    }
}
