//! Building programs node by node with hash-consing, and removing dead
//! values. Every pass rebuilds its program through a [`Builder`], so
//! identical nodes are merged everywhere and node order stays the order in
//! which a pass visits the old nodes (deterministic: a `BTreeMap`, never a
//! hash map's iteration order).

use std::collections::BTreeMap;

use super::ids::{Id, NodeMap};
use super::program::{InputKind, Node, Program, live};

/// A program under construction by pass `pass`: appends a node unless an
/// identical one exists (after putting the operands of `+` and `*` in id
/// order, which is exact: IEEE addition and multiplication commute).
#[derive(Debug)]
pub(crate) struct Builder {
    pass: &'static str,
    nodes: NodeMap<Node>,
    interned: BTreeMap<Node, Id>,
}

impl Builder {
    /// An empty program, built by `pass` (which its panics name).
    pub(crate) fn new(pass: &'static str) -> Builder {
        Builder {
            pass,
            nodes: NodeMap::new(),
            interned: BTreeMap::new(),
        }
    }

    /// The node `id`, built already.
    pub(crate) fn node(&self, id: Id) -> Node {
        *self
            .nodes
            .get(id)
            .unwrap_or_else(|| panic!("{}: node {id} is not built yet", self.pass))
    }

    /// The constant value of node `id` (built already), if it is a constant.
    pub(crate) fn constant_of(&self, id: Id) -> Option<f64> {
        self.node(id).as_const()
    }

    /// The id of `node`, appended if new. Operands must be existing ids.
    pub(crate) fn intern(&mut self, node: Node) -> Id {
        let node = canonical(node);
        for operand in node.operands() {
            assert!(
                self.nodes.contains(operand),
                "{}: node {operand} is not built yet (an operand of {node:?})",
                self.pass
            );
        }
        if let Some(&id) = self.interned.get(&node) {
            return id;
        }
        let id = self.nodes.push(node);
        self.interned.insert(node, id);
        id
    }

    /// The id of the constant `value` (by bits: `0.0` and `-0.0` differ).
    pub(crate) fn constant(&mut self, value: f64) -> Id {
        self.intern(Node::constant(value))
    }

    /// The program of the nodes built, with these outputs and inputs, dead
    /// values removed.
    pub(crate) fn finish(self, outputs: Vec<Vec<Id>>, inputs: Vec<InputKind>) -> Program {
        pruned(self.pass, &self.nodes, &outputs, inputs)
    }
}

/// `Add` and `Mul` with the smaller id first.
fn canonical(node: Node) -> Node {
    match node {
        Node::Add(a, b) if b < a => Node::Add(b, a),
        Node::Mul(a, b) if b < a => Node::Mul(b, a),
        _ => node,
    }
}

/// `program` without the nodes no output needs, in the same order.
#[must_use]
pub fn prune(program: Program) -> Program {
    let (nodes, outputs, inputs) = program.into_parts();
    pruned("prune", &nodes, &outputs, inputs)
}

/// The program of `nodes`, `outputs` and `inputs` without the nodes no
/// output needs, in the same order, as `pass` built it.
fn pruned(
    pass: &str,
    nodes: &NodeMap<Node>,
    outputs: &[Vec<Id>],
    inputs: Vec<InputKind>,
) -> Program {
    let live = live(nodes, outputs);
    // The new id of each live node; a live node's operands are live.
    let mut new_id: NodeMap<Option<Id>> = nodes.map(|_| None);
    let kept = |new_id: &NodeMap<Option<Id>>, id: Id| {
        new_id[id].unwrap_or_else(|| panic!("{pass}: node {id} is used but not live"))
    };
    let mut kept_nodes = NodeMap::with_capacity(nodes.len());
    for (id, node) in nodes.iter_enumerated() {
        if live[id] {
            let node = node.map_operands(|a| kept(&new_id, a));
            new_id[id] = Some(kept_nodes.push(node));
        }
    }
    let outputs = outputs
        .iter()
        .map(|entries| entries.iter().map(|&id| kept(&new_id, id)).collect())
        .collect();
    Program::built(pass, kept_nodes, outputs, inputs)
}

/// Rebuilds `program` through a [`Builder`] of `pass`, node by node in
/// order: `rewrite(builder, old_id, node, new)` receives each node's old
/// id, the node with its operands already renumbered and the new ids of the
/// old nodes before it (`new[old_operand]`, for a pass that rewrites from
/// the old program's structure), and returns the id standing for it.
/// Outputs follow; dead values are removed.
pub(crate) fn rebuild(
    pass: &'static str,
    program: &Program,
    mut rewrite: impl FnMut(&mut Builder, Id, Node, &NodeMap<Id>) -> Id,
) -> Program {
    let mut builder = Builder::new(pass);
    // Operands are strictly earlier ([`Program::check`]): each is renumbered
    // by the time a node reads it.
    let mut new_id: NodeMap<Id> = NodeMap::with_capacity(program.nodes().len());
    for (old, node) in program.nodes().iter_enumerated() {
        let node = node.map_operands(|a| {
            *new_id.get(a).unwrap_or_else(|| {
                panic!("{pass}: node {old} reads node {a}, which is not earlier")
            })
        });
        let id = rewrite(&mut builder, old, node, &new_id);
        new_id.push(id);
    }
    let outputs: Vec<Vec<Id>> = program
        .outputs()
        .iter()
        .map(|entries| entries.iter().map(|&id| new_id[id]).collect())
        .collect();
    builder.finish(outputs, program.inputs().to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    #[test]
    fn identical_nodes_merge_and_sums_commute() {
        let mut b = Builder::new("test");
        let x = b.intern(Node::Input { input: 0, index: 0 });
        let y = b.intern(Node::Input { input: 0, index: 1 });
        assert_eq!(b.intern(Node::Input { input: 0, index: 0 }), x);
        let s = b.intern(Node::Add(y, x));
        assert_eq!(b.intern(Node::Add(x, y)), s);
        assert_eq!(b.node(s), Node::Add(x, y));
        let m = b.intern(Node::Mul(y, x));
        assert_eq!(b.intern(Node::Mul(x, y)), m);
        // Not commutative: kept apart.
        assert_ne!(b.intern(Node::Sub(x, y)), b.intern(Node::Sub(y, x)));
        assert_ne!(b.constant(0.0), b.constant(-0.0));
        assert_eq!(b.constant(0.5), b.constant(0.5));
    }

    #[test]
    #[should_panic(expected = "test: node 1 is not built yet")]
    fn a_node_not_built_yet_panics_naming_the_pass_and_the_id() {
        let mut b = Builder::new("test");
        let x = b.intern(Node::Input { input: 0, index: 0 });
        let mut other = Builder::new("other");
        other.intern(Node::Input { input: 0, index: 0 });
        let y = other.intern(Node::Neg(x));
        let _ = b.intern(Node::Add(x, y));
    }

    /// A program that is not well formed (built by a test only) stops a
    /// pass, which names itself and the ids.
    #[test]
    #[should_panic(expected = "cleanup: node 1 reads node 5, which is not earlier")]
    fn a_forward_operand_stops_the_pass_naming_it() {
        let mut nodes = NodeMap::new();
        nodes.push(Node::Input { input: 0, index: 0 });
        let neg = nodes.push(Node::Neg(Id::new(5)));
        let inputs = vec![InputKind::PerCall(1)];
        let _ = crate::opt::cleanup(&Program::unchecked(nodes, vec![vec![neg]], inputs));
    }

    #[test]
    fn prune_keeps_order_and_drops_dead_values() {
        let n = Notation::new("(x)");
        let pruned = prune(n.program("(let (sin x)) (out (* x (cos x)) x)"));
        assert_eq!(n.print_nodes(&pruned), ["x", "(cos x)", "(* x (cos x))"]);
        assert_eq!(n.print(&pruned), "(out (* x (cos x)) x)");
    }
}
