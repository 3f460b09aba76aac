//! Operation counts of a program, for docs and reports.

use std::collections::BTreeMap;
use std::fmt;

use super::program::{Node, Program};

/// How many live nodes of each kind a program has, inputs and constants not
/// counted (as the IR's `op_counts`), by [`Node::name`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// The sum of `by_op`.
    pub total: usize,
    /// Count per name, sorted.
    pub by_op: BTreeMap<&'static str, usize>,
}

impl Counts {
    /// The counts of the live nodes of `program`.
    #[must_use]
    pub fn of(program: &Program) -> Counts {
        let mut counts = Counts::default();
        let live = program.live();
        for (_, node) in program
            .nodes()
            .iter_enumerated()
            .filter(|&(id, _)| live[id])
        {
            if matches!(node, Node::Input { .. } | Node::Const(_)) {
                continue;
            }
            *counts.by_op.entry(node.name()).or_insert(0) += 1;
            counts.total += 1;
        }
        counts
    }

    /// The count of one kind (`div`, `tan`, ...), zero if absent.
    #[must_use]
    pub fn get(&self, name: &str) -> usize {
        self.by_op.get(name).copied().unwrap_or(0)
    }
}

impl fmt::Display for Counts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "total {}", self.total)?;
        let mut separator = ": ";
        for (name, count) in &self.by_op {
            write!(f, "{separator}{name} {count}")?;
            separator = ", ";
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    #[test]
    fn live_operations_are_counted_by_name() {
        let p = Notation::new("(x)").program("(* (* x 2) (tan (* x 2))) (let (sin x))");
        let counts = Counts::of(&p);
        assert_eq!(counts.total, 3);
        assert_eq!(counts.get("mul"), 2);
        assert_eq!(counts.get("tan"), 1);
        assert_eq!(counts.get("sin"), 0);
        assert_eq!(counts.to_string(), "total 3: mul 2, tan 1");
    }
}
