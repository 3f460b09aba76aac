//! The optimizer's SSA: a flat list of nodes over `f64`, each reading only
//! earlier nodes, and the outputs as lists of node ids.

use std::fmt;

use super::ids::{Id, NodeMap};
use crate::ir::Op;

/// One SSA value. Operands are ids of strictly earlier nodes.
///
/// The arithmetic is the printer's: `Add` is `a + b`, `Recip` is `1.0 / a`,
/// `Sign` is CasADi's sign (`-1`, `1`, or `a` itself for a zero or NaN),
/// `Call1`/`Call2` are the `math` functions of the op's name (`Call2(Op::Pow,
/// ..)` for `pow` and for a `constpow` that is not a small integer power).
/// Sine and cosine have their own nodes so that a pair on one argument is
/// visible ([`super::sin_cos_pairs`]); `Call1` never holds `Op::Sin` or
/// `Op::Cos` in a well-formed program ([`Program::check`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Node {
    /// Entry `index` of function input `input`.
    Input {
        /// Index into [`Program::inputs`].
        input: usize,
        /// Index into that input's entries.
        index: usize,
    },
    /// A constant, by its IEEE-754 bits.
    Const(u64),
    /// `a + b`
    Add(Id, Id),
    /// `a - b`
    Sub(Id, Id),
    /// `a * b`
    Mul(Id, Id),
    /// `a / b`
    Div(Id, Id),
    /// `-a`
    Neg(Id),
    /// `1.0 / a`
    Recip(Id),
    /// `sin(a)`
    Sin(Id),
    /// `cos(a)`
    Cos(Id),
    /// A one-argument `math` function: one of [`UNARY_CALLS`].
    Call1(Op, Id),
    /// A two-argument `math` function: one of [`BINARY_CALLS`].
    Call2(Op, Id, Id),
    /// `-1`, `1`, or `a` itself for a zero or NaN.
    Sign(Id),
}

/// The ops a [`Node::Call1`] may hold.
pub const UNARY_CALLS: &[Op] = &[
    Op::Sqrt,
    Op::Exp,
    Op::Log,
    Op::Tan,
    Op::Asin,
    Op::Acos,
    Op::Atan,
    Op::Sinh,
    Op::Cosh,
    Op::Tanh,
    Op::Fabs,
    Op::Floor,
    Op::Ceil,
];

/// The ops a [`Node::Call2`] may hold.
pub const BINARY_CALLS: &[Op] = &[
    Op::Pow,
    Op::Atan2,
    Op::Fmin,
    Op::Fmax,
    Op::Copysign,
    Op::Hypot,
];

impl Node {
    /// A constant node holding `value`.
    #[must_use]
    pub fn constant(value: f64) -> Node {
        Node::Const(value.to_bits())
    }

    /// The operands, in order (none, one or two).
    #[must_use]
    pub fn operands(&self) -> Operands {
        match *self {
            // Places past the count are never yielded; they hold any id.
            Node::Input { .. } | Node::Const(_) => Operands([Id::new(0); 2], 0),
            Node::Neg(a)
            | Node::Recip(a)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Call1(_, a)
            | Node::Sign(a) => Operands([a, a], 1),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Call2(_, a, b) => Operands([a, b], 2),
        }
    }

    /// The same node with every operand `a` replaced by `map(a)`.
    #[must_use]
    pub fn map_operands(self, mut map: impl FnMut(Id) -> Id) -> Node {
        match self {
            Node::Input { .. } | Node::Const(_) => self,
            Node::Add(a, b) => Node::Add(map(a), map(b)),
            Node::Sub(a, b) => Node::Sub(map(a), map(b)),
            Node::Mul(a, b) => Node::Mul(map(a), map(b)),
            Node::Div(a, b) => Node::Div(map(a), map(b)),
            Node::Neg(a) => Node::Neg(map(a)),
            Node::Recip(a) => Node::Recip(map(a)),
            Node::Sin(a) => Node::Sin(map(a)),
            Node::Cos(a) => Node::Cos(map(a)),
            Node::Call1(op, a) => Node::Call1(op, map(a)),
            Node::Call2(op, a, b) => {
                let a = map(a);
                Node::Call2(op, a, map(b))
            }
            Node::Sign(a) => Node::Sign(map(a)),
        }
    }

    /// The constant's value, for a `Const`.
    #[must_use]
    pub fn as_const(&self) -> Option<f64> {
        match *self {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// The name counted in [`super::Counts`]: `add`, `sub`, `mul`, `div`,
    /// `neg`, `recip`, `sin`, `cos`, `sign`, the op's name for a call, and
    /// `input` / `const` for the leaves (which are not counted).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Node::Input { .. } => "input",
            Node::Const(_) => "const",
            Node::Add(..) => "add",
            Node::Sub(..) => "sub",
            Node::Mul(..) => "mul",
            Node::Div(..) => "div",
            Node::Neg(_) => "neg",
            Node::Recip(_) => "recip",
            Node::Sin(_) => "sin",
            Node::Cos(_) => "cos",
            Node::Call1(op, _) | Node::Call2(op, ..) => op.name(),
            Node::Sign(_) => "sign",
        }
    }
}

/// Up to two operand ids; iterate with `.into_iter()`.
#[derive(Clone, Copy, Debug)]
pub struct Operands([Id; 2], usize);

impl IntoIterator for Operands {
    type Item = Id;
    type IntoIter = std::iter::Take<std::array::IntoIter<Id, 2>>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter().take(self.1)
    }
}

/// What a function input is, with its number of entries.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum InputKind {
    /// Changes from call to call (a state, a control).
    PerCall(usize),
    /// Fixed per model (the parameters): work on it alone can be hoisted.
    Parameter(usize),
}

impl InputKind {
    /// The number of entries.
    #[must_use]
    pub fn len(self) -> usize {
        match self {
            InputKind::PerCall(len) | InputKind::Parameter(len) => len,
        }
    }

    /// Whether the input has no entries.
    #[must_use]
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// Whether the input is fixed per model.
    #[must_use]
    pub fn is_parameter(self) -> bool {
        matches!(self, InputKind::Parameter(_))
    }
}

/// A function as the optimizer sees it, well formed ([`Program::check`]):
/// checked once where it is built ([`Program::new`]; a pass builds it valid
/// by construction), so that every id it holds names one of its nodes.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Program {
    /// The values, each reading only earlier ones.
    nodes: NodeMap<Node>,
    /// Per output, per structural non-zero (in IR order), the node holding it.
    outputs: Vec<Vec<Id>>,
    /// Per function input, what it is and its length.
    inputs: Vec<InputKind>,
}

/// Which of `nodes` (each reading only earlier ones) an entry of `outputs`
/// needs: [`Program::live`], for a program still in parts.
pub(super) fn live(nodes: &NodeMap<Node>, outputs: &[Vec<Id>]) -> NodeMap<bool> {
    let mut live = nodes.map(|_| false);
    for &id in outputs.iter().flatten() {
        live[id] = true;
    }
    // Operands come strictly earlier, so one backward sweep suffices.
    for (id, node) in nodes.iter_enumerated().rev() {
        if live[id] {
            for operand in node.operands() {
                live[operand] = true;
            }
        }
    }
    live
}

/// Why a [`Program`] is not well formed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ProgramError {
    /// Node `node` reads `operand`, which is not an earlier node.
    ForwardOperand {
        /// The reading node.
        node: Id,
        /// The operand it names.
        operand: Id,
    },
    /// Node `node` reads an input or an entry that does not exist.
    BadInput {
        /// The reading node.
        node: Id,
    },
    /// Node `node` is a call of an op of the wrong kind.
    BadCall {
        /// The call node.
        node: Id,
    },
    /// Entry `entry` of output `output` names a node that does not exist.
    BadOutput {
        /// The output.
        output: usize,
        /// The entry.
        entry: usize,
    },
}

impl fmt::Display for ProgramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProgramError::ForwardOperand { node, operand } => {
                write!(f, "node {node} reads node {operand}, which is not earlier")
            }
            ProgramError::BadInput { node } => {
                write!(f, "node {node} reads an input entry that does not exist")
            }
            ProgramError::BadCall { node } => {
                write!(f, "node {node} calls an op of the wrong kind")
            }
            ProgramError::BadOutput { output, entry } => {
                write!(f, "output {output} entry {entry} names no node")
            }
        }
    }
}

impl std::error::Error for ProgramError {}

impl Program {
    /// The program of these nodes, outputs and inputs, checked
    /// ([`Program::check`]): after this, every id it holds names one of its
    /// nodes.
    ///
    /// # Errors
    ///
    /// The first violation [`Program::check`] finds.
    pub fn new(
        nodes: NodeMap<Node>,
        outputs: Vec<Vec<Id>>,
        inputs: Vec<InputKind>,
    ) -> Result<Program, ProgramError> {
        let program = Program {
            nodes,
            outputs,
            inputs,
        };
        program.check()?;
        Ok(program)
    }

    /// The program of these parts, not checked: for a test that needs a
    /// program that is not well formed (to show what rejects it, or how a
    /// pass or the evaluator stops on it).
    #[cfg(test)]
    pub(crate) fn unchecked(
        nodes: NodeMap<Node>,
        outputs: Vec<Vec<Id>>,
        inputs: Vec<InputKind>,
    ) -> Program {
        Program {
            nodes,
            outputs,
            inputs,
        }
    }

    /// The program of these parts, which `pass` built valid by
    /// construction (a [`super::builder::Builder`], a renumbering): debug
    /// builds check it, naming the pass.
    pub(super) fn built(
        pass: &str,
        nodes: NodeMap<Node>,
        outputs: Vec<Vec<Id>>,
        inputs: Vec<InputKind>,
    ) -> Program {
        let program = Program {
            nodes,
            outputs,
            inputs,
        };
        if cfg!(debug_assertions) {
            if let Err(error) = program.check() {
                panic!("{pass}: built an invalid program: {error}");
            }
        }
        program
    }

    /// The values, each reading only earlier ones.
    #[must_use]
    pub fn nodes(&self) -> &NodeMap<Node> {
        &self.nodes
    }

    /// Per output, per structural non-zero (in IR order), the node holding
    /// it.
    #[must_use]
    pub fn outputs(&self) -> &[Vec<Id>] {
        &self.outputs
    }

    /// Per function input, what it is and its length.
    #[must_use]
    pub fn inputs(&self) -> &[InputKind] {
        &self.inputs
    }

    /// The nodes, outputs and inputs, for building another program from
    /// them ([`Program::new`] checks it again).
    #[must_use]
    pub fn into_parts(self) -> (NodeMap<Node>, Vec<Vec<Id>>, Vec<InputKind>) {
        (self.nodes, self.outputs, self.inputs)
    }

    /// Checks the invariants every program holds ([`Program::new`] runs
    /// this): operands strictly earlier, inputs and entries that exist,
    /// calls of the right kind (`Call1` of [`UNARY_CALLS`], `Call2` of
    /// [`BINARY_CALLS`]), outputs naming nodes.
    ///
    /// # Errors
    ///
    /// The first violation found, in node order, then output order.
    pub fn check(&self) -> Result<(), ProgramError> {
        for (node, value) in self.nodes.iter_enumerated() {
            for operand in value.operands() {
                if operand >= node {
                    return Err(ProgramError::ForwardOperand { node, operand });
                }
            }
            match *value {
                Node::Input { input, index }
                    if self
                        .inputs
                        .get(input)
                        .is_none_or(|kind| index >= kind.len()) =>
                {
                    return Err(ProgramError::BadInput { node });
                }
                Node::Call1(op, _) if !UNARY_CALLS.contains(&op) => {
                    return Err(ProgramError::BadCall { node });
                }
                Node::Call2(op, ..) if !BINARY_CALLS.contains(&op) => {
                    return Err(ProgramError::BadCall { node });
                }
                _ => {}
            }
        }
        for (output, entries) in self.outputs.iter().enumerate() {
            for (entry, &id) in entries.iter().enumerate() {
                if !self.nodes.contains(id) {
                    return Err(ProgramError::BadOutput { output, entry });
                }
            }
        }
        Ok(())
    }

    /// A table of one value per node, `f` of each node.
    #[must_use]
    pub fn map<T>(&self, f: impl FnMut(&Node) -> T) -> NodeMap<T> {
        self.nodes.map(f)
    }

    /// Which nodes some output needs.
    #[must_use]
    pub fn live(&self) -> NodeMap<bool> {
        live(&self.nodes, &self.outputs)
    }

    /// Which nodes depend on no [`InputKind::PerCall`] input (constants
    /// included): their values are fixed per model.
    #[must_use]
    pub fn parameter_only(&self) -> NodeMap<bool> {
        let mut fixed = NodeMap::with_capacity(self.nodes.len());
        for node in &self.nodes {
            let value = match *node {
                Node::Input { input, .. } => self.inputs[input].is_parameter(),
                Node::Const(_) => true,
                _ => node.operands().into_iter().all(|operand| fixed[operand]),
            };
            fixed.push(value);
        }
        fixed
    }

    /// How many live nodes use each node as an operand (a node using one
    /// value twice counts twice); outputs are not counted.
    #[must_use]
    pub fn use_counts(&self) -> NodeMap<usize> {
        let live = self.live();
        let mut uses = self.map(|_| 0);
        for (_, node) in self.nodes.iter_enumerated().filter(|&(id, _)| live[id]) {
            for operand in node.operands() {
                uses[operand] += 1;
            }
        }
        uses
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    /// Whether a program of these nodes and outputs (named by position) is
    /// well formed: [`Program::new`] checks it.
    fn program(nodes: Vec<Node>, outputs: Vec<Vec<usize>>) -> Result<(), ProgramError> {
        let outputs = outputs
            .into_iter()
            .map(|entries| entries.into_iter().map(Id::new).collect())
            .collect();
        let inputs = vec![InputKind::PerCall(2), InputKind::Parameter(1)];
        Program::new(nodes.into_iter().collect(), outputs, inputs).map(|_| ())
    }

    #[test]
    fn check_names_the_first_violation() {
        let x = Node::Input { input: 0, index: 0 };
        let id = Id::new;
        assert_eq!(program(vec![x, Node::Neg(id(0))], vec![vec![1]]), Ok(()));
        assert_eq!(
            program(vec![x, Node::Add(id(0), id(1))], vec![]),
            Err(ProgramError::ForwardOperand {
                node: id(1),
                operand: id(1)
            })
        );
        assert_eq!(
            program(vec![Node::Input { input: 0, index: 2 }], vec![]),
            Err(ProgramError::BadInput { node: id(0) })
        );
        assert_eq!(
            program(vec![Node::Input { input: 2, index: 0 }], vec![]),
            Err(ProgramError::BadInput { node: id(0) })
        );
        assert_eq!(
            program(vec![x, Node::Call1(Op::Sin, id(0))], vec![]),
            Err(ProgramError::BadCall { node: id(1) })
        );
        assert_eq!(
            program(vec![x, Node::Call2(Op::Add, id(0), id(0))], vec![]),
            Err(ProgramError::BadCall { node: id(1) })
        );
        assert_eq!(
            program(vec![x], vec![vec![0], vec![0, 1]]),
            Err(ProgramError::BadOutput {
                output: 1,
                entry: 1
            })
        );
        assert_eq!(
            ProgramError::ForwardOperand {
                node: id(1),
                operand: id(1)
            }
            .to_string(),
            "node 1 reads node 1, which is not earlier"
        );
    }

    #[test]
    fn liveness_parameter_dependence_and_uses() {
        let n = Notation::new("(x) (param m)");
        let p = n.program("(let (+ x (* m 2)) (sin x)) (out (+ x (* m 2)) (* (* m 2) (* m 2)))");
        assert_eq!(
            n.print_nodes(&p),
            [
                "x",
                "m",
                "2",
                "(* m 2)",
                "(+ x (* m 2))",
                "(sin x)",
                "(* (* m 2) (* m 2))"
            ]
        );
        assert_eq!(p.live(), [true, true, true, true, true, false, true]);
        assert_eq!(
            p.parameter_only(),
            [false, true, true, true, false, false, true]
        );
        assert_eq!(p.use_counts(), [1, 1, 1, 3, 0, 0, 0]);
    }
}
