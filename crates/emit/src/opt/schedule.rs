//! Scheduling: the per-call values reordered so that each output is
//! computed close to where it is needed, which is the order the printer
//! writes and, for a large straight-line function, the order the machine
//! code keeps (LLVM's x86 backend schedules a basic block close to source
//! order). Exact: the same nodes, renumbered.
//!
//! The order is a depth-first post-order over the outputs' entries, in
//! output order, a node's larger operand subtree first (the Sethi-Ullman
//! heuristic: the bigger subexpression is done while fewer of the other's
//! values are live), in two sweeps: first every value that needs no sine
//! or cosine, then the rest. The sines and cosines of the attitude angles
//! are the longest dependency chain of a call (range reduction and a
//! polynomial, about 60 cycles); the work that does not wait for them
//! (rotor forces and moments, the angular-rate rows, most of `B`) then
//! runs while they compute, instead of sitting after a hundred
//! instructions that wait. The inputs come first, in their old order, and
//! a sine and a cosine of one argument stay adjacent (the printer computes
//! them in one call). The printers store each entry right after computing
//! it (the `_into` functions into the caller's array, the others into
//! their zeroed result), so the order also decides when each store runs.
//! What it buys is in docs/performance.md.

use super::ids::{Id, NodeMap};
use super::program::{Node, Program};
use super::trig::sin_cos_pairs;

/// `program` with its nodes in the order described in the module docs;
/// dead nodes dropped (inputs kept). Evaluates to the same bits.
#[must_use]
pub fn schedule(program: &Program) -> Program {
    depth_first(program, &[false, true])
}

/// [`schedule`] in one sweep, without putting the work that needs no sine
/// or cosine first: for the lane-wise functions, which take the sines and
/// cosines of their input angles for all lanes before their loop, so that
/// inside it they wait for nothing and the split only keeps values live
/// longer. The scalar functions keep the two sweeps, which are faster for
/// them (docs/performance.md). Evaluates to the same bits.
#[must_use]
pub fn schedule_for_lanes(program: &Program) -> Program {
    depth_first(program, &[true])
}

/// The depth-first order, one sweep per entry of `sweeps`: a `false`
/// sweep places only what needs no sine or cosine, a `true` one the rest.
fn depth_first(program: &Program, sweeps: &[bool]) -> Program {
    let n = program.nodes().len();
    // Subtree sizes (shared nodes counted per use: a heuristic only).
    let mut size = program.map(|_| 1usize);
    for (id, node) in program.nodes().iter_enumerated() {
        let below: usize = node
            .operands()
            .into_iter()
            .map(|operand| size[operand])
            .fold(0, usize::saturating_add);
        size[id] = size[id].saturating_add(below);
    }
    // The partner of each sine or cosine: the other one of the same argument.
    let mut partner: NodeMap<Option<Id>> = program.map(|_| None);
    for pair in sin_cos_pairs(program) {
        for (one, other) in [(pair.sin, pair.cos), (pair.cos, pair.sin)] {
            partner[one] = Some(other);
        }
    }

    let mut new_id: NodeMap<Option<Id>> = program.map(|_| None);
    // The old id of each new node.
    let mut order: NodeMap<Id> = NodeMap::with_capacity(n);
    for (id, node) in program.nodes().iter_enumerated() {
        if matches!(node, Node::Input { .. }) {
            new_id[id] = Some(order.push(id));
        }
    }
    // Which values wait for a sine or cosine.
    let mut after_trig = program.map(|_| false);
    for (id, node) in program.nodes().iter_enumerated() {
        let waits = matches!(node, Node::Sin(_) | Node::Cos(_))
            || node
                .operands()
                .into_iter()
                .any(|operand| after_trig[operand]);
        after_trig[id] = waits;
    }
    // Iterative post-order (a deep chain must not overflow the stack):
    // first every value that needs no sine or cosine, then the rest.
    let mut stack: Vec<(Id, bool)> = Vec::new();
    for &trig_pass in sweeps {
        // Nodes whose operands this sweep has already pushed: a value the
        // first sweep leaves for the second is walked through once, not
        // once per path to it (which could be exponentially many).
        let mut seen = program.map(|_| false);
        for &root in program.outputs().iter().flatten() {
            stack.push((root, false));
            while let Some((id, expanded)) = stack.pop() {
                if new_id[id].is_some() {
                    continue;
                }
                let node = &program.nodes()[id];
                if expanded {
                    if !trig_pass && after_trig[id] {
                        continue;
                    }
                    new_id[id] = Some(order.push(id));
                    if let Some(other) = partner[id] {
                        // The partner reads the same (already placed) argument.
                        if new_id[other].is_none() {
                            new_id[other] = Some(order.push(other));
                        }
                    }
                    continue;
                }
                if seen[id] {
                    continue;
                }
                seen[id] = true;
                stack.push((id, true));
                let mut operands: Vec<Id> = node.operands().into_iter().collect();
                // Larger subtree first: pushed last, so popped first.
                operands.sort_by_key(|&operand| size[operand]);
                for operand in operands {
                    if new_id[operand].is_none() {
                        stack.push((operand, false));
                    }
                }
            }
        }
    }
    // The last sweep places everything the outputs need.
    let remap = |id: Id| {
        new_id[id].unwrap_or_else(|| panic!("schedule: node {id} is needed but not placed"))
    };
    Program::built(
        "schedule",
        order
            .iter()
            .map(|&id| program.nodes()[id].map_operands(remap))
            .collect(),
        program
            .outputs()
            .iter()
            .map(|entries| entries.iter().map(|&id| remap(id)).collect())
            .collect(),
        program.inputs().to_vec(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;
    use crate::opt::{InputKind, eval};

    /// The per-call inputs `x`, `y`.
    fn notation() -> Notation {
        Notation::new("(x y)")
    }

    /// Outputs `[sin(x) * y, (x + y) * cos(x)]`, the second output's work
    /// first, and a dead negation.
    fn sine_and_sum() -> Program {
        notation().program(
            "(let (* (+ x y) (cos x))) (out (* (sin x) y) (* (+ x y) (cos x))) (let (neg x))",
        )
    }

    /// `a` and `b` give the same bits at a few points.
    fn assert_same_bits(a: &Program, b: &Program) {
        for x in [0.5, -2.0, 3.0e10] {
            let inputs: [&[f64]; 1] = [&[x, 0.25]];
            let bits = |program: &Program| -> Vec<u64> {
                eval(program, &inputs)[0]
                    .iter()
                    .map(|v| v.to_bits())
                    .collect()
            };
            assert_eq!(bits(a), bits(b), "at x = {x}");
        }
    }

    #[test]
    fn scheduling_keeps_the_values_and_the_invariants() {
        let program = sine_and_sum();
        let scheduled = schedule(&program);
        assert_same_bits(&program, &scheduled);
        // Inputs first; the dead negation dropped; what needs no sine or
        // cosine (x + y) before what does; sine and cosine adjacent; then
        // the outputs' work in output order.
        let n = notation();
        assert_eq!(
            n.print_nodes(&scheduled),
            [
                "x",
                "y",
                "(+ x y)",
                "(sin x)",
                "(cos x)",
                "(* (sin x) y)",
                "(* (+ x y) (cos x))",
            ]
        );
        assert_eq!(
            n.print(&scheduled),
            "(out (* (sin x) y) (* (+ x y) (cos x)))"
        );
    }

    #[test]
    fn a_deep_shared_chain_waiting_for_a_sine_is_walked_once() {
        // t_{k+1} = t_k * t_k from sin(x), 200 deep: 2^200 paths from the
        // output to the sine, which the first sweep must not walk one by
        // one. Built by hand: a loop, and a text 2^200 long.
        let mut nodes = NodeMap::new();
        let x = nodes.push(Node::Input { input: 0, index: 0 });
        let mut last = nodes.push(Node::Sin(x));
        for _ in 1..=200 {
            last = nodes.push(Node::Mul(last, last));
        }
        let inputs = vec![InputKind::PerCall(1)];
        let program = Program::new(nodes, vec![vec![last]], inputs).expect("a valid chain");
        let scheduled = schedule(&program);
        assert_eq!(scheduled, program);
    }

    #[test]
    fn the_lanes_schedule_is_one_sweep() {
        // In one sweep, the first output's work (the sine and `sin(x) * y`)
        // comes before `x + y`.
        let program = sine_and_sum();
        let scheduled = schedule_for_lanes(&program);
        assert_eq!(
            notation().print_nodes(&scheduled),
            [
                "x",
                "y",
                "(sin x)",
                "(cos x)",
                "(* (sin x) y)",
                "(+ x y)",
                "(* (+ x y) (cos x))",
            ]
        );
        assert_eq!(
            notation().print(&scheduled),
            "(out (* (sin x) y) (* (+ x y) (cos x)))"
        );
        assert_same_bits(&program, &scheduled);
        assert_eq!(schedule_for_lanes(&scheduled), scheduled);
    }

    #[test]
    fn scheduling_is_idempotent() {
        let program =
            notation().program("(out (* (- (* (+ x y) (+ x y)) x) y) (* (+ x y) (+ x y)))");
        let once = schedule(&program);
        assert_eq!(schedule(&once), once);
    }
}
