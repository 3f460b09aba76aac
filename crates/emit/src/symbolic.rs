//! The symbolic view of a function, for reviewing a model edit: every
//! structural non-zero of every output on its own line, labelled by its row
//! and column, as an infix expression in the inputs' labels.
//!
//! An entry's text depends only on its own expression: terms are compared by
//! structure, not by SSA id; a subexpression used twice or more in the entry
//! is bound to a name local to the entry (`where s1 = ...`); names are
//! numbered in order of first appearance in the printed entry. So a model
//! edit changes the text of exactly the entries whose expression it changes,
//! and a reviewer sees which outputs moved and how.
//!
//! Parentheses are the fewest that keep the tree: `+ -` bind weaker than
//! `* /`, which bind weaker than a unary minus, which binds weaker than `^`;
//! binary operators associate to the left, so `a - b - c` is `(a - b) - c`
//! and `a - (b - c)` keeps its parentheses (floating-point sums are not
//! associative, so the view never regroups). A minus that would follow an
//! operator is parenthesized (`a*(-b)`, `a + (-b*c)`).

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use crate::ir::{Function, Instruction, Ir, Op, OpCounts, Output, VectorKind};
use crate::opt;
use crate::rust::split_lines;

/// The view of one (validated) function of `ir`.
pub(crate) fn function_view(ir: &Ir, function: &Function) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}::{}", ir.model, function.name);
    if let Some(line) = function
        .doc
        .iter()
        .flat_map(|line| split_lines(line))
        .find(|line| !line.is_empty())
    {
        let _ = writeln!(text, "  {line}");
    }
    text.push_str("inputs:\n");
    for input in &function.inputs {
        let kind = match input.vector.kind {
            VectorKind::Parameter => " (parameter)",
            VectorKind::PerCall => "",
        };
        let _ = writeln!(text, "  {}{kind}: {}", input.name, input.labels().join(" "));
    }
    push_counts(&mut text, function);

    let terms = Terms::of(function);
    let prefix = binding_prefix(function);
    for output in &function.outputs {
        let _ = writeln!(
            text,
            "\n{} ({}x{}, {} non-zeros, column by column): {}",
            output.name,
            output.rows,
            output.cols,
            output.nonzeros.len(),
            output.doc
        );
        for nonzero in &output.nonzeros {
            let label = entry_label(output, nonzero.row, nonzero.col);
            let entry = terms.entry(terms.value(nonzero.value), &prefix);
            let _ = writeln!(text, "{label} = {}", entry.expression);
            for (i, binding) in entry.bindings.iter().enumerate() {
                let lead = if i == 0 { "  where" } else { "       " };
                let _ = writeln!(text, "{lead} {prefix}{} = {binding}", i + 1);
            }
        }
    }
    text
}

/// The op counts as derived and, per call and once per model, after the
/// optimizing middle end (what the printer will cost once it adopts it).
fn push_counts(text: &mut String, function: &Function) {
    let _ = writeln!(text, "ops as derived: {}", ir_counts(&function.op_counts));
    let parameters: Vec<bool> = function
        .inputs
        .iter()
        .map(|input| input.vector.kind == VectorKind::Parameter)
        .collect();
    let program = opt::from_function(function, &parameters);
    let split = opt::optimize(&program, &opt::Options::default());
    let _ = writeln!(
        text,
        "ops per call, optimized: {}",
        opt::Counts::of(&split.per_call)
    );
    let _ = writeln!(
        text,
        "ops once per model, optimized: {}; prepared values: {}",
        opt::Counts::of(&split.prepare),
        split.prepared_len
    );
}

fn ir_counts(counts: &OpCounts) -> String {
    let mut text = format!("total {}", counts.total);
    let mut separator = ": ";
    for (name, count) in &counts.by_op {
        let _ = write!(text, "{separator}{name} {count}");
        separator = ", ";
    }
    text
}

/// `xdot[w]` for a column, `A[q, p]` for a matrix; an index where the output
/// has no labels.
fn entry_label(output: &Output, row: usize, col: usize) -> String {
    let label = |labels: Option<&Vec<String>>, index: usize| {
        labels
            .and_then(|labels| labels.get(index))
            .cloned()
            .unwrap_or_else(|| index.to_string())
    };
    let row = label(output.row_labels.as_ref(), row);
    if output.cols == 1 {
        format!("{}[{row}]", output.name)
    } else {
        let col = label(output.col_labels.as_ref(), col);
        format!("{}[{row}, {col}]", output.name)
    }
}

/// The prefix of the local names, `s` unless an input label already looks
/// like a local name (`s1`), then `s_`, `s__`, ...
fn binding_prefix(function: &Function) -> String {
    let mut prefix = String::from("s");
    let clashes = |prefix: &str| {
        function
            .inputs
            .iter()
            .flat_map(|input| input.labels())
            .any(|label| {
                label.strip_prefix(prefix).is_some_and(|rest| {
                    !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit())
                })
            })
    };
    while clashes(&prefix) {
        prefix.push('_');
    }
    prefix
}

/// An index into [`Terms::terms`].
type TermId = usize;

/// One node of an expression, its operands by structure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Term {
    Input { input: usize, index: usize },
    Const(u64),
    Unary(Op, TermId),
    Binary(Op, TermId, TermId),
}

impl Term {
    fn operands(self) -> impl Iterator<Item = TermId> {
        let (a, b) = match self {
            Term::Input { .. } | Term::Const(_) => (None, None),
            Term::Unary(_, a) => (Some(a), None),
            Term::Binary(_, a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    fn is_leaf(self) -> bool {
        matches!(self, Term::Input { .. } | Term::Const(_))
    }
}

/// Past this nesting depth a subexpression is bound to a name even if it is
/// used once, so the printer's recursion stays shallow on any input.
const MAX_DEPTH: usize = 32;

/// The distinct terms of a function (equal structure, one term), and the
/// term of each SSA value.
struct Terms<'a> {
    function: &'a Function,
    terms: Vec<Term>,
    values: Vec<TermId>,
    /// The NaN constant standing for a value that does not exist.
    nan: TermId,
}

/// One printed entry: the expression and the definitions of its local names
/// (`bindings[i]` defines name `i + 1`).
#[derive(Debug, PartialEq, Eq)]
struct Entry {
    expression: String,
    bindings: Vec<String>,
}

impl<'a> Terms<'a> {
    fn of(function: &'a Function) -> Terms<'a> {
        let mut terms = Vec::with_capacity(function.instructions.len());
        let mut index: HashMap<Term, TermId> = HashMap::new();
        let mut values: Vec<TermId> = Vec::with_capacity(function.instructions.len());
        let mut intern = |term: Term| {
            *index.entry(term).or_insert_with(|| {
                terms.push(term);
                terms.len() - 1
            })
        };
        for instruction in &function.instructions {
            // Validation guarantees earlier operands and the op's arity; an
            // operand that is not there reads as NaN rather than panicking.
            let operand = |id: &usize| values.get(*id).copied();
            let term = match instruction {
                Instruction::Input { input, index } => Some(Term::Input {
                    input: *input,
                    index: *index,
                }),
                Instruction::Const { bits } => Some(Term::Const(*bits)),
                Instruction::Apply { op, args } => match args.as_slice() {
                    [a] => operand(a).map(|a| Term::Unary(*op, a)),
                    [a, b] => operand(a)
                        .zip(operand(b))
                        .map(|(a, b)| Term::Binary(*op, a, b)),
                    _ => None,
                },
            };
            let id = intern(term.unwrap_or(Term::Const(f64::NAN.to_bits())));
            values.push(id);
        }
        let nan = intern(Term::Const(f64::NAN.to_bits()));
        Terms {
            function,
            terms,
            values,
            nan,
        }
    }

    /// The term of SSA value `id` (the NaN stand-in if there is no such
    /// value, which validation rules out).
    fn value(&self, id: usize) -> TermId {
        self.values.get(id).copied().unwrap_or(self.nan)
    }

    fn term(&self, id: TermId) -> Term {
        self.terms
            .get(id)
            .copied()
            .unwrap_or(Term::Const(f64::NAN.to_bits()))
    }

    /// The entry whose expression is term `root`.
    fn entry(&self, root: TermId, prefix: &str) -> Entry {
        // How often each term is an operand in the entry's expression, each
        // distinct term counted once as a user.
        let mut uses: HashMap<TermId, usize> = HashMap::new();
        let mut seen: HashSet<TermId> = HashSet::from([root]);
        let mut stack = vec![root];
        while let Some(id) = stack.pop() {
            for operand in self.term(id).operands() {
                *uses.entry(operand).or_insert(0) += 1;
                if seen.insert(operand) {
                    stack.push(operand);
                }
            }
        }
        let shared = uses
            .into_iter()
            .filter(|&(id, count)| count >= 2 && self.named_when_repeated(id))
            .map(|(id, _)| id)
            .collect();
        let mut printer = Printer {
            terms: self,
            prefix,
            shared,
            names: HashMap::new(),
            order: Vec::new(),
        };
        let expression = printer.structure(root, 0).text;
        let mut bindings = Vec::new();
        // Defining a name can name further terms: they join the queue.
        while let Some(&id) = printer.order.get(bindings.len()) {
            bindings.push(printer.structure(id, 0).text);
        }
        Entry {
            expression,
            bindings,
        }
    }

    /// Whether a repeated term gets a name: not a leaf, and not one
    /// operation on leaves (`cos(theta)`, `w^2`, `-w`, `m*g`), which is
    /// easier to read again than to look up.
    fn named_when_repeated(&self, id: TermId) -> bool {
        self.term(id)
            .operands()
            .any(|operand| !self.term(operand).is_leaf())
    }

    fn label(&self, input: usize, index: usize) -> String {
        self.function
            .inputs
            .get(input)
            .and_then(|input| input.labels().get(index))
            .cloned()
            .unwrap_or_else(|| format!("input{input}[{index}]"))
    }
}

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

struct Printer<'t, 'a> {
    terms: &'t Terms<'a>,
    prefix: &'t str,
    /// Terms used twice or more, printed by name.
    shared: HashSet<TermId>,
    /// The number of each named term.
    names: HashMap<TermId, usize>,
    /// The named terms in order of their numbers (number `i + 1` at `i`).
    order: Vec<TermId>,
}

impl Printer<'_, '_> {
    /// Term `id` as an operand at nesting depth `depth`: by name if it is
    /// shared or nested too deep, else written out.
    fn operand(&mut self, id: TermId, depth: usize) -> Printed {
        let term = self.terms.term(id);
        if self.shared.contains(&id) || (depth > MAX_DEPTH && !term.is_leaf()) {
            let number = match self.names.get(&id) {
                Some(&number) => number,
                None => {
                    self.order.push(id);
                    self.names.insert(id, self.order.len());
                    self.order.len()
                }
            };
            return Printed::atom(format!("{}{number}", self.prefix));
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
fn constant(value: f64) -> String {
    let text = format!("{value:?}");
    match text.strip_suffix(".0") {
        Some(whole) => whole.to_owned(),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An IR with one function `f` of inputs `x: [a, b, c]` and `k: [s1]`
    /// (a parameter, whose label looks like a local name) and one output
    /// entry per root in `roots`; `instructions` continue after the four
    /// inputs (values 0..4 are `a`, `b`, `c`, `s1`).
    fn ir(instructions: &str, roots: &[usize]) -> Ir {
        let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
        let parsed: Vec<serde_json::Value> =
            serde_json::from_str(&format!("[{instructions}]")).expect("instructions are JSON");
        for instruction in &parsed {
            let op = instruction["op"].as_str().unwrap_or("").to_owned();
            if op != "const" && op != "input" {
                *counts.entry(op).or_insert(0) += 1;
            }
        }
        let total: usize = counts.values().sum();
        let nonzeros: Vec<String> = roots
            .iter()
            .enumerate()
            .map(|(row, value)| format!(r#"{{"row": {row}, "col": 0, "value": {value}}}"#))
            .collect();
        let json = format!(
            r#"{{
  "format": "dronegen-ir", "version": 2, "generator": "test", "casadi_version": "0",
  "model": "m", "doc": ["A model."],
  "vectors": [
    {{"name": "x", "doc": "x", "kind": "per_call", "labels": ["a", "b", "c"],
      "units": ["-", "-", "-"], "entry_docs": ["a", "b", "c"]}},
    {{"name": "k", "doc": "k", "kind": "parameter", "labels": ["s1"],
      "units": ["-"], "entry_docs": ["s1"], "defaults": [1.0]}}
  ],
  "constants": [],
  "functions": [{{
    "name": "f", "doc": ["The function.", "More."],
    "inputs": [{{"name": "x", "vector": "x"}}, {{"name": "k", "vector": "k"}}],
    "outputs": [{{"name": "y", "doc": "out", "rows": {rows}, "cols": 1,
                 "nonzeros": [{nonzeros}]}}],
    "instructions": [
      {{"op": "input", "input": 0, "index": 0}}, {{"op": "input", "input": 0, "index": 1}},
      {{"op": "input", "input": 0, "index": 2}}, {{"op": "input", "input": 1, "index": 0}},
      {instructions}],
    "op_counts": {{"total": {total}, "by_op": {counts}}}
  }}]
}}"#,
            rows = roots.len(),
            nonzeros = nonzeros.join(", "),
            counts = serde_json::to_string(&counts).expect("counts serialize"),
        );
        crate::parse(&json, "test.json").unwrap_or_else(|e| panic!("{e}"))
    }

    /// The printed entries of `f` (expression, then bindings).
    fn entries(instructions: &str, roots: &[usize]) -> Vec<Entry> {
        let ir = ir(instructions, roots);
        let function = &ir.functions[0];
        let terms = Terms::of(function);
        let prefix = binding_prefix(function);
        roots
            .iter()
            .map(|&root| terms.entry(terms.value(root), &prefix))
            .collect()
    }

    /// The expression of the single entry `root`, which has no bindings.
    fn expression(instructions: &str, root: usize) -> String {
        let mut entries = entries(instructions, &[root]);
        let entry = entries.remove(0);
        assert!(entry.bindings.is_empty(), "{entry:?}");
        entry.expression
    }

    fn op(name: &str, args: &[usize]) -> String {
        format!(r#"{{"op": "{name}", "args": {args:?}}}"#)
    }

    fn constant_instruction(value: f64) -> String {
        format!(
            r#"{{"op": "const", "value": {value:?}, "bits": "{:016x}"}}"#,
            value.to_bits()
        )
    }

    fn join(parts: &[String]) -> String {
        parts.join(", ")
    }

    #[test]
    fn parentheses_follow_precedence_and_left_associativity() {
        // 4: a - b, 5: (a - b) - c, 6: b - c, 7: a - (b - c)
        let program = join(&[
            op("sub", &[0, 1]),
            op("sub", &[4, 2]),
            op("sub", &[1, 2]),
            op("sub", &[0, 6]),
        ]);
        assert_eq!(expression(&program, 5), "a - b - c");
        assert_eq!(expression(&program, 7), "a - (b - c)");

        // 4: a + b, 5: (a + b)*c, 6: a*b, 7: a*b + c, 8: c + a*b, 9: a/(a*b)
        // 10: (a*b)/c, 11: c*(a*b)
        let program = join(&[
            op("add", &[0, 1]),
            op("mul", &[4, 2]),
            op("mul", &[0, 1]),
            op("add", &[6, 2]),
            op("add", &[2, 6]),
            op("div", &[0, 6]),
            op("div", &[6, 2]),
            op("mul", &[2, 6]),
        ]);
        assert_eq!(expression(&program, 5), "(a + b)*c");
        assert_eq!(expression(&program, 7), "a*b + c");
        assert_eq!(expression(&program, 8), "c + a*b");
        assert_eq!(expression(&program, 9), "a/(a*b)");
        assert_eq!(expression(&program, 10), "a*b/c");
        assert_eq!(expression(&program, 11), "c*(a*b)");

        // 4: a + b, 5: (a + b)^2, 6: a^2 ... powers take atoms.
        let program = join(&[
            op("add", &[0, 1]),
            op("sq", &[4]),
            op("sq", &[0]),
            op("sq", &[6]),
            op("twice", &[4]),
            op("inv", &[6]),
            op("sin", &[4]),
            op("atan2", &[0, 4]),
        ]);
        assert_eq!(expression(&program, 5), "(a + b)^2");
        assert_eq!(expression(&program, 7), "(a^2)^2");
        assert_eq!(expression(&program, 8), "2*(a + b)");
        assert_eq!(expression(&program, 9), "1/a^2");
        assert_eq!(expression(&program, 10), "sin(a + b)");
        assert_eq!(expression(&program, 11), "atan2(a, a + b)");
    }

    #[test]
    fn negation_reads_as_written() {
        // 4: -a, 5: -a*b, 6: a*b, 7: -(a*b), 8: b*(-a), 9: c - (-a),
        // 10: -(-a), 11: (-a)^2, 12: -(a^2), 13: c + (-a*b), 14: -a - b
        let program = join(&[
            op("neg", &[0]),
            op("mul", &[4, 1]),
            op("mul", &[0, 1]),
            op("neg", &[6]),
            op("mul", &[1, 4]),
            op("sub", &[2, 4]),
            op("neg", &[4]),
            op("sq", &[4]),
            op("sq", &[0]),
            op("neg", &[12]),
            op("add", &[2, 5]),
            op("sub", &[4, 1]),
        ]);
        assert_eq!(expression(&program, 4), "-a");
        assert_eq!(expression(&program, 5), "-a*b");
        assert_eq!(expression(&program, 7), "-(a*b)");
        assert_eq!(expression(&program, 8), "b*(-a)");
        assert_eq!(expression(&program, 9), "c - (-a)");
        assert_eq!(expression(&program, 10), "-(-a)");
        assert_eq!(expression(&program, 11), "(-a)^2");
        assert_eq!(expression(&program, 13), "-a^2");
        assert_eq!(expression(&program, 14), "c + (-a*b)");
        assert_eq!(expression(&program, 15), "-a - b");
    }

    #[test]
    fn constants_print_shortest_and_whole_numbers_bare() {
        assert_eq!(constant(2.0), "2");
        assert_eq!(constant(0.5), "0.5");
        assert_eq!(constant(-1.5), "-1.5");
        assert_eq!(constant(-0.0), "-0");
        assert_eq!(constant(0.1), "0.1");
        assert_eq!(constant(1.0 / 3.0), "0.3333333333333333");
        assert_eq!(constant(1e-300), "1e-300");
        assert_eq!(constant(1e300), "1e300");
        assert_eq!(constant(f64::NAN), "NaN");
        assert_eq!(constant(f64::NEG_INFINITY), "-inf");
        for value in [0.1, 1.0 / 3.0, 1e-300, 6.0e-5, 1.225, -2.5e17] {
            assert_eq!(constant(value).parse::<f64>().ok(), Some(value));
        }

        // 4: -0.5, 5: 3, 6: a*(-0.5), 7: -0.5*a, 8: a^3, 9: a^(-0.5), 10: b - (-0.5)
        let program = join(&[
            constant_instruction(-0.5),
            constant_instruction(3.0),
            op("mul", &[0, 4]),
            op("mul", &[4, 0]),
            op("constpow", &[0, 5]),
            op("constpow", &[0, 4]),
            op("sub", &[1, 4]),
        ]);
        assert_eq!(expression(&program, 4), "-0.5");
        assert_eq!(expression(&program, 5), "3");
        assert_eq!(expression(&program, 6), "a*(-0.5)");
        assert_eq!(expression(&program, 7), "-0.5*a");
        assert_eq!(expression(&program, 8), "a^3");
        assert_eq!(expression(&program, 9), "a^(-0.5)");
        assert_eq!(expression(&program, 10), "b - (-0.5)");
        // An entry that is an input is its label.
        assert_eq!(expression(&program, 1), "b");
    }

    #[test]
    fn repeated_subexpressions_are_bound_in_order_of_appearance() {
        // 4: sin(a), 5: cos(b), 6: s = sin(a)*cos(b), 7: s + c, 8: s - b,
        // 9: (s - b)*(s + c), 10: (s + c)*9, 11: 10 + (s - b)
        let program = join(&[
            op("sin", &[0]),
            op("cos", &[1]),
            op("mul", &[4, 5]),
            op("add", &[6, 2]),
            op("sub", &[6, 1]),
            op("mul", &[8, 7]),
            op("mul", &[7, 9]),
            op("add", &[10, 8]),
        ]);
        // 9 = (sin(a)*cos(b) - b)*(sin(a)*cos(b) + c): the product is shared
        // and bound, its factors are not (each is used once, by the product).
        let entries = entries(&program, &[9, 10, 11, 6]);
        assert_eq!(entries[0].expression, "(s_1 - b)*(s_1 + c)");
        assert_eq!(entries[0].bindings, ["sin(a)*cos(b)"]);
        // 10 = (s + c)*((s - b)*(s + c)): `s + c` is shared; names follow
        // the first appearance, the inner product is named inside it.
        assert_eq!(entries[1].expression, "s_1*((s_2 - b)*s_1)");
        assert_eq!(entries[1].bindings, ["s_2 + c", "sin(a)*cos(b)"]);
        // 11 = 10 + (s - b): now `s - b` is shared too, and the names are
        // this entry's own.
        assert_eq!(entries[2].expression, "s_1*(s_2*s_1) + s_2");
        assert_eq!(entries[2].bindings, ["s_3 + c", "s_3 - b", "sin(a)*cos(b)"]);
        // A subexpression used once is never named.
        assert_eq!(entries[3].expression, "sin(a)*cos(b)");
        assert!(entries[3].bindings.is_empty());
    }

    #[test]
    fn one_operation_on_leaves_is_repeated_not_named() {
        // 4: cos(a), 5: cos(a)*cos(a), 6: a*b, 7: a*b + a*b, 8: 4 + cos(a)
        let program = join(&[
            op("cos", &[0]),
            op("mul", &[4, 4]),
            op("mul", &[0, 1]),
            op("add", &[6, 6]),
            op("add", &[7, 4]),
        ]);
        assert_eq!(expression(&program, 5), "cos(a)*cos(a)");
        assert_eq!(expression(&program, 8), "a*b + a*b + cos(a)");
    }

    #[test]
    fn equal_structure_is_one_term_whatever_its_value_ids() {
        // 4 and 5 are both sin(a) (the IR need not deduplicate): the product
        // uses one term twice and the entry names it.
        let program = join(&[
            op("sin", &[0]),
            op("sin", &[0]),
            op("add", &[4, 1]),
            op("add", &[5, 1]),
            op("mul", &[6, 7]),
        ]);
        let entries = entries(&program, &[8]);
        assert_eq!(entries[0].expression, "s_1*s_1");
        assert_eq!(entries[0].bindings, ["sin(a) + b"]);
    }

    #[test]
    fn deep_nesting_is_named_not_recursed() {
        // A chain of 200 sums: ((a + b) + b) + ... stays within the depth
        // bound by naming every MAX_DEPTH-th level.
        let mut parts = vec![op("add", &[0, 1])];
        for i in 0..199 {
            parts.push(op("add", &[4 + i, 1]));
        }
        let entries = entries(&join(&parts), &[203]);
        let entry = &entries[0];
        assert!(!entry.bindings.is_empty());
        assert!(entry.bindings.len() <= 200 / MAX_DEPTH + 1, "{entry:?}");
        let bs = entry.expression.matches(" + b").count()
            + entry
                .bindings
                .iter()
                .map(|b| b.matches(" + b").count())
                .sum::<usize>();
        assert_eq!(bs, 200);
    }

    #[test]
    fn the_view_has_header_inputs_counts_and_labelled_entries() {
        let program = join(&[op("sin", &[0]), op("mul", &[4, 3])]);
        let ir = ir(&program, &[5, 2]);
        let view = function_view(&ir, &ir.functions[0]);
        let expected = "\
m::f
  The function.
inputs:
  x: a b c
  k (parameter): s1
ops as derived: total 2: mul 1, sin 1
ops per call, optimized: total 2: mul 1, sin 1
ops once per model, optimized: total 0; prepared values: 1

y (2x1, 2 non-zeros, column by column): out
y[0] = sin(a)*s1
y[1] = c
";
        assert_eq!(view, expected);
    }
}
