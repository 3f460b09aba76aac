//! One output entry printed: its expression in infix ([`super::infix`])
//! over the terms ([`super::terms`]), with the local names of the
//! subexpressions it shares.

use super::infix::Printer;
use super::terms::{TermId, Terms};

/// One printed entry: its expression and the definitions of its local
/// names, `(name, definition)` in order of first appearance.
#[derive(Debug, PartialEq, Eq)]
pub(super) struct Entry {
    pub(super) expression: String,
    pub(super) bindings: Vec<(String, String)>,
}

impl Terms<'_> {
    /// The entry whose expression is term `root`, its local names made of
    /// `prefix` and hex digits.
    pub(super) fn entry(&self, root: TermId, prefix: &str) -> Entry {
        let shared = self.shared(root);
        // The names depend on which terms are named, which printing finds
        // (a term nested too deep is named too): print once to find them,
        // then again with the names.
        let mut printer = Printer::new(self, &shared, None);
        printer.entry(root);
        let names = self.names(printer.named(), prefix);
        let mut printer = Printer::new(self, &shared, Some(&names));
        let (expression, definitions) = printer.entry(root);
        let bindings = printer
            .named()
            .iter()
            .zip(definitions)
            .map(|(id, definition)| {
                let name = names
                    .get(id)
                    .unwrap_or_else(|| panic!("symbolic: bound term {id:?} has no name"));
                (name.clone(), definition)
            })
            .collect();
        Entry {
            expression,
            bindings,
        }
    }
}
