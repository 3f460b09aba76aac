//! Trigonometry: `tan(a)` becomes `sin(a) / cos(a)`, so that an angle needs
//! only its sine and cosine (the division pass may then make it
//! `sin(a) * (1 / cos(a))` when `1 / cos(a)` is needed anyway), and the
//! query [`sin_cos_pairs`] tells the printer which sines and cosines share
//! an argument, to compute both with one `sin_cos` call.
//!
//! The rewrite changes rounding: with `sin` and `cos` within 1 ulp of the
//! exact values (as `std`'s and `libm`'s are), `sin(a) / cos(a)` is within
//! `~7u` of the exact tangent (`u = 2^-53`), so within 8 ulp of the `tan`
//! it replaces, relatively; near a pole `tan` is ill-conditioned either way.

use crate::ir::Op;

use super::builder::rebuild;
use super::cleanup::simplify;
use super::ids::{Id, NodeMap};
use super::program::{Node, Program};

/// `program` with every `tan(a)` written as `sin(a) / cos(a)`.
#[must_use]
pub fn tan_to_sin_cos(program: &Program) -> Program {
    rebuild("tan_to_sin_cos", program, |b, _, node, _| match node {
        Node::Call1(Op::Tan, a) => {
            let sin = simplify(b, Node::Sin(a));
            let cos = simplify(b, Node::Cos(a));
            simplify(b, Node::Div(sin, cos))
        }
        _ => simplify(b, node),
    })
}

/// A sine and a cosine of one argument, which one `sin_cos` call computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SinCosPair {
    /// The argument both read.
    pub argument: Id,
    /// The `Sin` node.
    pub sin: Id,
    /// The `Cos` node.
    pub cos: Id,
}

impl SinCosPair {
    /// Where the pair can be computed: the earlier of its two nodes (both
    /// read only `argument`, which is earlier still).
    #[must_use]
    pub fn first(&self) -> Id {
        self.sin.min(self.cos)
    }
}

/// The live `Sin` and `Cos` nodes of `program` that share an argument, in
/// the order of their arguments. After clean-up there is at most one `Sin`
/// and one `Cos` per argument; should there be more, the first of each
/// pairs up.
#[must_use]
pub fn sin_cos_pairs(program: &Program) -> Vec<SinCosPair> {
    let live = program.live();
    let mut sin: NodeMap<Option<Id>> = program.map(|_| None);
    let mut cos: NodeMap<Option<Id>> = program.map(|_| None);
    for (id, node) in program.nodes().iter_enumerated() {
        if !live[id] {
            continue;
        }
        let slot = match *node {
            Node::Sin(a) => Some(&mut sin[a]),
            Node::Cos(a) => Some(&mut cos[a]),
            _ => None,
        };
        if let Some(slot) = slot {
            slot.get_or_insert(id);
        }
    }
    sin.iter_enumerated()
        .filter_map(|(argument, &sin)| match (sin, cos[argument]) {
            (Some(sin), Some(cos)) => Some(SinCosPair { argument, sin, cos }),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    /// The pairs of `program`, each as its argument, sine and cosine.
    fn pairs(n: &Notation, program: &Program) -> Vec<[String; 3]> {
        sin_cos_pairs(program)
            .into_iter()
            .map(|pair| {
                let print = |id| n.expression(program, id);
                [print(pair.argument), print(pair.sin), print(pair.cos)]
            })
            .collect()
    }

    #[test]
    fn tan_reuses_the_sine_and_cosine_of_its_angle() {
        let n = Notation::new("(x)");
        let q = tan_to_sin_cos(&n.program("(out (sin x) (cos x) (tan x))"));
        assert_eq!(
            n.print_nodes(&q),
            ["x", "(sin x)", "(cos x)", "(/ (sin x) (cos x))"]
        );
        assert_eq!(pairs(&n, &q), [["x", "(sin x)", "(cos x)"]]);
    }

    #[test]
    fn pairs_need_both_halves_alive() {
        // cos(x) is dead: only y's sine and cosine pair.
        let n = Notation::new("(x y)");
        let p = n.program("(out (cos y) (sin x) (sin y)) (let (cos x))");
        assert_eq!(
            n.print_nodes(&p),
            ["x", "y", "(cos y)", "(sin x)", "(sin y)", "(cos x)"]
        );
        assert_eq!(pairs(&n, &p), [["y", "(sin y)", "(cos y)"]]);
        let pair = sin_cos_pairs(&p)[0];
        assert_eq!(pair.first(), pair.cos);
        assert!(pair.cos < pair.sin);
    }
}
