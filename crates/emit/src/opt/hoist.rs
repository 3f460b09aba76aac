//! Parameter hoisting: a program splits into a prepare part, run once per
//! model on the parameter inputs, and a per-call part reading the prepared
//! values. Nothing is recomputed differently, so composing the two gives the
//! unsplit program's bits.
//!
//! A value is prepared when it is not a constant, depends on no per-call
//! input (only on parameters and constants), and a per-call value or an
//! output reads it. A parameter entry read by per-call code is itself a
//! prepared value (a copy): per-call code then reads no parameter input at
//! all, so a model type holding only the prepared vector has everything the
//! per-call functions need, and the per-call signature is
//! `(per-call inputs..., prepared)`. Constants stay literals in the per-call
//! code (a literal is cheaper than a load).

use super::builder::Builder;
use super::eval::eval;
use super::ids::{Id, NodeMap};
use super::program::{InputKind, Node, Program};

/// A program split into the work done once per model and the work done per
/// call.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Split {
    /// Inputs: the parameter inputs of the unsplit program, in order
    /// (`parameter_inputs` names them). One output: the prepared values.
    pub prepare: Program,
    /// Inputs: the unsplit program's inputs (its parameter inputs are read
    /// by no node), then one more, the prepared values, as
    /// [`InputKind::Parameter`]`(prepared_len)`. Outputs: the unsplit
    /// program's.
    pub per_call: Program,
    /// The number of prepared values (possibly zero).
    pub prepared_len: usize,
    /// For each input of `prepare`, the index of that input in the unsplit
    /// program (and in `per_call`).
    pub parameter_inputs: Vec<usize>,
}

impl Split {
    /// The index of the prepared input in [`Split::per_call`].
    #[must_use]
    pub fn prepared_input(&self) -> usize {
        self.per_call.inputs().len().saturating_sub(1)
    }

    /// Runs `prepare` on the parameter inputs among `inputs` (the unsplit
    /// program's inputs), then `per_call`; the outputs, as [`eval`] gives
    /// them for the unsplit program.
    #[must_use]
    pub fn eval(&self, inputs: &[&[f64]]) -> Vec<Vec<f64>> {
        let parameters: Vec<&[f64]> = self
            .parameter_inputs
            .iter()
            .map(|&i| {
                *inputs.get(i).unwrap_or_else(|| {
                    panic!(
                        "Split::eval: parameter input {i} is not given ({} inputs)",
                        inputs.len()
                    )
                })
            })
            .collect();
        let prepared = self.prepare_values(&parameters);
        let mut all: Vec<&[f64]> = inputs.to_vec();
        all.resize(self.prepared_input(), &[]);
        all.push(&prepared);
        eval(&self.per_call, &all)
    }

    /// The prepared values for these parameter inputs (one slice per
    /// `prepare` input).
    #[must_use]
    pub fn prepare_values(&self, parameters: &[&[f64]]) -> Vec<f64> {
        eval(&self.prepare, parameters)
            .into_iter()
            .next()
            .expect("split: the prepare part has one output, the prepared values")
    }
}

/// Splits `program` into its prepare and per-call parts.
#[must_use]
pub fn split(program: &Program) -> Split {
    let live = program.live();
    let fixed = program.parameter_only();
    // Prepared: fixed, not a constant, read by a per-call value or an output.
    let mut prepared = program.map(|_| false);
    for (id, node) in program.nodes().iter_enumerated() {
        if live[id] && !fixed[id] {
            for operand in node.operands() {
                prepared[operand] = true;
            }
        }
    }
    for &id in program.outputs().iter().flatten() {
        prepared[id] = true;
    }
    for id in program.nodes().ids() {
        let constant = matches!(program.nodes()[id], Node::Const(_));
        prepared[id] = prepared[id] && fixed[id] && !constant;
    }

    let parameter_inputs: Vec<usize> = program
        .inputs()
        .iter()
        .enumerate()
        .filter(|(_, kind)| kind.is_parameter())
        .map(|(i, _)| i)
        .collect();

    // The prepare part: every live fixed value, inputs renumbered.
    let mut prepare = Builder::new("split");
    let mut in_prepare: NodeMap<Option<Id>> = program.map(|_| None);
    let mut prepared_ids = Vec::new();
    for (id, node) in program.nodes().iter_enumerated() {
        if !(live[id] && fixed[id]) {
            continue;
        }
        let node = match *node {
            Node::Input { input, index } => Node::Input {
                input: parameter_inputs
                    .iter()
                    .position(|&p| p == input)
                    .unwrap_or_else(|| {
                        panic!("split: input {input} of fixed node {id} is per call")
                    }),
                index,
            },
            // A fixed node's operands are fixed, and earlier.
            _ => node.map_operands(|a| {
                in_prepare[a].unwrap_or_else(|| {
                    panic!("split: operand {a} of fixed node {id} is not prepared")
                })
            }),
        };
        let new = prepare.intern(node);
        in_prepare[id] = Some(new);
        if prepared[id] {
            prepared_ids.push(new);
        }
    }
    let prepared_len = prepared_ids.len();
    let prepare_inputs: Vec<InputKind> = parameter_inputs
        .iter()
        .map(|&i| program.inputs()[i])
        .collect();
    let prepare = prepare.finish(vec![prepared_ids], prepare_inputs);

    // The per-call part: every live value that is not fixed, prepared
    // values read from the new last input.
    let prepared_input = program.inputs().len();
    let mut per_call = Builder::new("split");
    // The per-call node of each live node the per-call part needs.
    let mut in_per_call: NodeMap<Option<Id>> = program.map(|_| None);
    let per_call_of = |in_per_call: &NodeMap<Option<Id>>, id: Id| {
        in_per_call[id].unwrap_or_else(|| panic!("split: node {id} is not in the per-call part"))
    };
    let mut next_prepared = 0;
    for (id, node) in program.nodes().iter_enumerated() {
        if !live[id] {
            continue;
        }
        let new = if prepared[id] {
            next_prepared += 1;
            per_call.intern(Node::Input {
                input: prepared_input,
                index: next_prepared - 1,
            })
        } else if let Node::Const(bits) = *node {
            per_call.intern(Node::Const(bits))
        } else if fixed[id] {
            // Needed only by the prepare part.
            continue;
        } else {
            per_call.intern(node.map_operands(|a| per_call_of(&in_per_call, a)))
        };
        in_per_call[id] = Some(new);
    }
    let outputs = program
        .outputs()
        .iter()
        .map(|entries| {
            entries
                .iter()
                .map(|&id| per_call_of(&in_per_call, id))
                .collect()
        })
        .collect();
    let mut inputs = program.inputs().to_vec();
    inputs.push(InputKind::Parameter(prepared_len));
    let per_call = per_call.finish(outputs, inputs);
    Split {
        prepare,
        per_call,
        prepared_len,
        parameter_inputs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    /// `x * (m * g) + m` and `2 * g`, `3`, and a dead `sin(2 * g)`.
    const EXAMPLE: &str = "(out (+ (* x (* m g)) m) (* 2 g) 3) (let (sin (* 2 g)))";

    /// [`EXAMPLE`] with x per call, (m, g) parameters.
    fn example() -> Program {
        Notation::new("(x) (param m g)").program(EXAMPLE)
    }

    #[test]
    fn parameter_only_work_moves_into_prepare() {
        let split = split(&example());
        // m, m*g and 2*g are prepared; x, the products with x, 3 stay.
        assert_eq!(split.prepared_len, 3);
        assert_eq!(split.parameter_inputs, [1]);
        let prepare = Notation::new("(param m g)");
        assert_eq!(
            prepare.print_nodes(&split.prepare),
            ["m", "g", "(* m g)", "2", "(* g 2)"]
        );
        assert_eq!(prepare.print(&split.prepare), "(out m (* m g) (* g 2))");
        // The prepared values `k0` (m), `k1` (m*g), `k2` (2*g).
        let per_call = Notation::new("(x) (param m g) (param k0 k1 k2)");
        assert_eq!(
            per_call.print_nodes(&split.per_call),
            ["x", "k0", "k1", "(* x k1)", "(+ k0 (* x k1))", "k2", "3"]
        );
        assert_eq!(
            per_call.print(&split.per_call),
            "(out (+ k0 (* x k1)) k2 3)"
        );
        assert_eq!(
            split.per_call.inputs(),
            [
                InputKind::PerCall(1),
                InputKind::Parameter(2),
                InputKind::Parameter(3)
            ]
        );
        assert_eq!(split.prepared_input(), 2);
    }

    #[test]
    fn composing_the_parts_gives_the_unsplit_bits() {
        let program = example();
        let split = split(&program);
        for (x, m, g) in [(0.3, 1.5, 9.81), (-0.0, 0.0, -0.0), (1e300, 1e300, 7.0)] {
            let inputs: [&[f64]; 2] = [&[x], &[m, g]];
            let want = eval(&program, &inputs);
            let got = split.eval(&inputs);
            let bits = |v: &Vec<Vec<f64>>| -> Vec<u64> {
                v.iter().flatten().map(|x| x.to_bits()).collect()
            };
            assert_eq!(bits(&got), bits(&want));
        }
    }

    #[test]
    fn without_parameters_nothing_is_prepared() {
        let program = Notation::new("(x) (m g)").program(EXAMPLE);
        let split = split(&program);
        assert_eq!(split.prepared_len, 0);
        assert_eq!(split.prepare.outputs(), [vec![]]);
        assert!(split.prepare.nodes().is_empty());
        assert_eq!(split.per_call.nodes().len(), program.nodes().len() - 1);
    }
}
