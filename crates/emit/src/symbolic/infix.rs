//! An entry as infix text with the fewest parentheses that keep its tree.
//!
//! `+ -` bind weaker than `* /`, which bind weaker than a unary minus, which
//! binds weaker than `^`; binary operators associate to the left, so
//! `a - b - c` is `(a - b) - c` and `a - (b - c)` keeps its parentheses
//! (floating-point arithmetic is not associative, so the view never
//! regroups). A minus that would follow an operator is parenthesized
//! (`a*(-b)`, `a + (-b*c)`, `x^(-1)`). `sq(a)` is `a^2`, `twice(a)` is
//! `2*a`, `inv(a)` is `1/a`, `pow` and `constpow` are `a^b`, the other ops
//! are calls by their IR name (`sin(x)`, `atan2(y, x)`). Constants are in
//! shortest round-trip form, whole numbers without `.0` (`2`, `0.5`, `-0`).

use std::collections::{HashMap, HashSet};

use crate::ir::Op;

use super::terms::{Term, TermId, Terms};

/// Past this nesting depth a subexpression is named even if it is used
/// once, so the printer's recursion stays shallow on any input.
pub(super) const MAX_DEPTH: usize = 32;

/// How tightly a printed expression binds, weakest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    /// `a + b`, `a - b`
    Sum,
    /// `a*b`, `a/b`
    Product,
    /// `-a`, a negative constant
    Unary,
    /// `a^b`
    Power,
    /// A label, a name, a constant, a call, a parenthesized expression.
    Atom,
}

struct Printed {
    text: String,
    prec: Prec,
}

impl Printed {
    fn atom(text: String) -> Printed {
        Printed {
            text,
            prec: Prec::Atom,
        }
    }

    /// The text as an operand that must bind at least as tightly as `min`;
    /// `after_operator` when the operand follows an operator (where a
    /// leading minus would read as `a*-b`).
    fn operand(&self, min: Prec, after_operator: bool) -> String {
        if self.prec < min || (after_operator && self.text.starts_with('-')) {
            format!("({})", self.text)
        } else {
            self.text.clone()
        }
    }
}

/// Prints one entry: its expression, then the definition of each term it
/// names, in order of first appearance.
pub(super) struct Printer<'t, 'a> {
    terms: &'t Terms<'a>,
    /// Terms the entry uses twice or more, printed by name.
    shared: &'t HashSet<TermId>,
    /// The name of each named term; `None` while the names are not known
    /// (the first printing, which finds which terms are named).
    names: Option<&'t HashMap<TermId, String>>,
    /// The named terms in order of first appearance.
    order: Vec<TermId>,
    seen: HashSet<TermId>,
}

impl<'t, 'a> Printer<'t, 'a> {
    pub(super) fn new(
        terms: &'t Terms<'a>,
        shared: &'t HashSet<TermId>,
        names: Option<&'t HashMap<TermId, String>>,
    ) -> Printer<'t, 'a> {
        Printer {
            terms,
            shared,
            names,
            order: Vec::new(),
            seen: HashSet::new(),
        }
    }

    /// The expression of `root` and the definitions of the terms it names
    /// (in the order of [`Printer::named`]).
    pub(super) fn entry(&mut self, root: TermId) -> (String, Vec<String>) {
        let expression = self.structure(root, 0).text;
        let mut definitions = Vec::new();
        // Defining a name can name further terms: they join the queue.
        while let Some(&id) = self.order.get(definitions.len()) {
            definitions.push(self.structure(id, 0).text);
        }
        (expression, definitions)
    }

    /// The terms named so far, in order of first appearance.
    pub(super) fn named(&self) -> &[TermId] {
        &self.order
    }

    /// Term `id` as an operand at nesting depth `depth`: by name if it is
    /// shared or nested too deep, else written out.
    fn operand(&mut self, id: TermId, depth: usize) -> Printed {
        let term = self.terms.term(id);
        if self.shared.contains(&id) || (depth > MAX_DEPTH && !term.is_leaf()) {
            if self.seen.insert(id) {
                self.order.push(id);
            }
            let name = match self.names {
                Some(names) => names
                    .get(&id)
                    .unwrap_or_else(|| panic!("symbolic: named term {id:?} has no name"))
                    .clone(),
                None => String::new(),
            };
            return Printed::atom(name);
        }
        self.structure(id, depth)
    }

    /// Term `id` written out (its operands by name where they have one).
    fn structure(&mut self, id: TermId, depth: usize) -> Printed {
        let next = depth + 1;
        match self.terms.term(id) {
            Term::Input { input, index } => Printed::atom(self.terms.label(input, index)),
            Term::Const(bits) => {
                let text = constant(f64::from_bits(bits));
                let prec = if text.starts_with('-') {
                    Prec::Unary
                } else {
                    Prec::Atom
                };
                Printed { text, prec }
            }
            Term::Unary(op, a) => {
                let a = self.operand(a, next);
                match op {
                    Op::Neg => Printed {
                        text: format!("-{}", a.operand(Prec::Unary, true)),
                        prec: Prec::Unary,
                    },
                    Op::Sq => Printed {
                        text: format!("{}^2", a.operand(Prec::Atom, false)),
                        prec: Prec::Power,
                    },
                    Op::Twice => Printed {
                        text: format!("2*{}", a.operand(Prec::Unary, true)),
                        prec: Prec::Product,
                    },
                    Op::Inv => Printed {
                        text: format!("1/{}", a.operand(Prec::Unary, true)),
                        prec: Prec::Product,
                    },
                    _ => Printed::atom(format!("{}({})", op.name(), a.text)),
                }
            }
            Term::Binary(op, a, b) => {
                let a = self.operand(a, next);
                let b = self.operand(b, next);
                let infix = |symbol: &str, prec: Prec, right: Prec| Printed {
                    text: format!(
                        "{}{symbol}{}",
                        a.operand(prec, false),
                        b.operand(right, true)
                    ),
                    prec,
                };
                match op {
                    Op::Add => infix(" + ", Prec::Sum, Prec::Product),
                    Op::Sub => infix(" - ", Prec::Sum, Prec::Product),
                    Op::Mul => infix("*", Prec::Product, Prec::Unary),
                    Op::Div => infix("/", Prec::Product, Prec::Unary),
                    Op::Pow | Op::Constpow => Printed {
                        text: format!(
                            "{}^{}",
                            a.operand(Prec::Atom, false),
                            b.operand(Prec::Atom, true)
                        ),
                        prec: Prec::Power,
                    },
                    _ => Printed::atom(format!("{}({}, {})", op.name(), a.text, b.text)),
                }
            }
        }
    }
}

/// The shortest text that reads back as `value`, without a `.0` on whole
/// numbers (`2`, `0.5`, `-0`, `1e-300`, `NaN`, `inf`).
pub(super) fn constant(value: f64) -> String {
    let text = format!("{value:?}");
    match text.strip_suffix(".0") {
        Some(whole) => whole.to_owned(),
        None => text,
    }
}
