//! A test-only notation for [`Program`]s, so that a pass test is one line:
//! `n.print(&cleanup(&n.program("(- x (neg y))")))` is `"(+ x y)"`.
//!
//! A [`Notation`] names the inputs once, in a declaration such as
//! `"(x y) (param m g)"`: one list per function input, in order, a list
//! headed by `param` an [`InputKind::Parameter`], any other an
//! [`InputKind::PerCall`], each name an entry (`x` is entry 0 of input 0,
//! `g` entry 1 of input 1).
//!
//! A program is a sequence of outputs, each `(out e ...)` with its entries,
//! or a bare expression `e`, short for `(out e)`, and of `(let e ...)`,
//! which builds its expressions' nodes but makes no output (a dead value,
//! or work the node order puts before the outputs'). An expression is a
//! declared name, a number (`2`, `-0.5`, `1e-310`, `inf`, `NaN`) or a list
//! `(op e ...)` with the ops of [`Node`]: `+ - * /`, `neg` (also `(- a)`),
//! `recip` (also `inv`), `sin`, `cos`, `sign`, the `math` calls by their IR
//! names (`sqrt`, `tan`, `pow`, `atan2`, ... as in [`UNARY_CALLS`] and
//! [`BINARY_CALLS`]), and `(call op e ...)`, a [`Node::Call1`] or
//! [`Node::Call2`] of any op (`(call cos x)`, which a well-formed program
//! does not hold, for a test of the pass that removes it). There is no
//! `sq` or `twice`: [`Node`] has none, and the printer must print what it
//! reads. For such a call the program is not checked
//! ([`Program::check`]); anything else the notation reads is well formed
//! (operands are read before the node, names are declared entries).
//!
//! Parsing hash-conses without reordering operands: the same text is the
//! same node, `(+ y x)` is not `(+ x y)`. Every declared input entry is a
//! node, first, in declaration order (as hand-built test programs start);
//! the other nodes follow in the order the text closes them, so
//! `"(* (+ x y) (cos x)) (out (sin x) (+ x y))"` builds the sum before the
//! sine. Nothing is pruned: a declared but unread input is a dead node.
//!
//! [`Notation::print`] prints the outputs back in the same notation (each
//! output's entries as trees, shared nodes repeated; no `let`, so a
//! program with dead values does not read back to itself), and
//! [`Notation::print_nodes`] every node in order, each as its tree, for a
//! test about node order or merging.

use std::collections::BTreeMap;
use std::fmt;

use super::ids::{Id, NodeMap};
use super::program::{BINARY_CALLS, InputKind, Node, Program, UNARY_CALLS};
use crate::ir::Op;

/// A parse error: what was wrong and the byte offset in the text where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ParseError {
    /// The byte offset of the offending token.
    pub(crate) offset: usize,
    /// What is wrong there.
    pub(crate) message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at byte {}: {}", self.offset, self.message)
    }
}

impl std::error::Error for ParseError {}

fn error(offset: usize, message: impl Into<String>) -> ParseError {
    ParseError {
        offset,
        message: message.into(),
    }
}

/// A read s-expression: an atom or a list, with the offset where it starts.
#[derive(Debug)]
enum Sexp<'a> {
    Atom(usize, &'a str),
    List(usize, Vec<Sexp<'a>>),
}

impl Sexp<'_> {
    fn offset(&self) -> usize {
        match self {
            Sexp::Atom(offset, _) | Sexp::List(offset, _) => *offset,
        }
    }
}

/// The top-level s-expressions of `text`.
fn read(text: &str) -> Result<Vec<Sexp<'_>>, ParseError> {
    // The lists being read, each with the offset of its `(`.
    let mut open: Vec<(usize, Vec<Sexp<'_>>)> = vec![];
    let mut top = vec![];
    let mut chars = text.char_indices().peekable();
    while let Some((offset, c)) = chars.next() {
        let item = match c {
            c if c.is_whitespace() => continue,
            '(' => {
                open.push((offset, vec![]));
                continue;
            }
            ')' => {
                let (start, items) = open
                    .pop()
                    .ok_or_else(|| error(offset, "`)` closes no list"))?;
                Sexp::List(start, items)
            }
            _ => {
                let mut end = offset + c.len_utf8();
                while let Some(&(next, c)) = chars.peek() {
                    if c.is_whitespace() || c == '(' || c == ')' {
                        break;
                    }
                    end = next + c.len_utf8();
                    chars.next();
                }
                Sexp::Atom(offset, &text[offset..end])
            }
        };
        match open.last_mut() {
            Some((_, items)) => items.push(item),
            None => top.push(item),
        }
    }
    match open.last() {
        Some((start, _)) => Err(error(*start, "`(` is never closed")),
        None => Ok(top),
    }
}

/// Names for the inputs of the programs of a test: parses and prints them.
#[derive(Clone, Debug)]
pub(crate) struct Notation {
    /// Per function input, its kind.
    inputs: Vec<InputKind>,
    /// Per function input, its entries' names.
    names: Vec<Vec<String>>,
}

impl Notation {
    /// The notation of `declaration` (`"(x y) (param m g)"`, see the module
    /// documentation).
    ///
    /// # Panics
    ///
    /// On a malformed declaration, naming the position.
    #[must_use]
    pub(crate) fn new(declaration: &str) -> Notation {
        Notation::try_new(declaration)
            .unwrap_or_else(|e| panic!("declaration {declaration:?}: {e}"))
    }

    /// The notation of `declaration`.
    ///
    /// # Errors
    ///
    /// A top-level atom, an entry that is no plain name (a list, a number,
    /// an op's name), or a name declared twice.
    pub(crate) fn try_new(declaration: &str) -> Result<Notation, ParseError> {
        let mut notation = Notation {
            inputs: vec![],
            names: vec![],
        };
        let mut seen = BTreeMap::new();
        for item in read(declaration)? {
            let Sexp::List(_, entries) = item else {
                return Err(error(
                    item.offset(),
                    "an input is a list of names, `(x y)` or `(param m g)`",
                ));
            };
            let (parameter, entries) = match entries.first() {
                Some(Sexp::Atom(_, "param")) => (true, &entries[1..]),
                _ => (false, &entries[..]),
            };
            let mut names = vec![];
            for entry in entries {
                let Sexp::Atom(offset, name) = *entry else {
                    return Err(error(entry.offset(), "an input entry is a name"));
                };
                if name.parse::<f64>().is_ok() || is_op(name) || name == "param" {
                    return Err(error(
                        offset,
                        format!("`{name}` is a number or an op, not a name"),
                    ));
                }
                if seen.insert(name, offset).is_some() {
                    return Err(error(offset, format!("`{name}` is declared twice")));
                }
                names.push(name.to_string());
            }
            notation.inputs.push(if parameter {
                InputKind::Parameter(names.len())
            } else {
                InputKind::PerCall(names.len())
            });
            notation.names.push(names);
        }
        Ok(notation)
    }

    /// The program of `text`.
    ///
    /// # Panics
    ///
    /// On a malformed program, with the error and a caret under its
    /// position.
    #[must_use]
    pub(crate) fn program(&self, text: &str) -> Program {
        self.parse(text).unwrap_or_else(|e| {
            let caret = " ".repeat(text[..e.offset].chars().count());
            panic!("{e}\n  {text}\n  {caret}^")
        })
    }

    /// The program of `text`.
    ///
    /// # Errors
    ///
    /// Unbalanced parentheses, an unknown name or op, an op with the wrong
    /// number of operands, `out` inside an expression, an empty list.
    pub(crate) fn parse(&self, text: &str) -> Result<Program, ParseError> {
        let mut parser = Parser {
            notation: self,
            nodes: NodeMap::new(),
            interned: BTreeMap::new(),
        };
        for (input, names) in self.names.iter().enumerate() {
            for index in 0..names.len() {
                parser.intern(Node::Input { input, index });
            }
        }
        let mut outputs = vec![];
        for item in read(text)? {
            match &item {
                Sexp::List(_, items) if matches!(items.first(), Some(Sexp::Atom(_, "out"))) => {
                    let entries = items[1..]
                        .iter()
                        .map(|entry| parser.expression(entry))
                        .collect::<Result<_, _>>()?;
                    outputs.push(entries);
                }
                Sexp::List(_, items) if matches!(items.first(), Some(Sexp::Atom(_, "let"))) => {
                    for value in &items[1..] {
                        parser.expression(value)?;
                    }
                }
                _ => outputs.push(vec![parser.expression(&item)?]),
            }
        }
        Ok(Program::unchecked(
            parser.nodes,
            outputs,
            self.inputs.clone(),
        ))
    }

    /// The outputs of `program` in this notation: an output of one entry as
    /// its expression, any other as `(out e ...)`, separated by spaces.
    #[must_use]
    pub(crate) fn print(&self, program: &Program) -> String {
        program
            .outputs()
            .iter()
            .map(|entries| match entries[..] {
                [id] => self.expression(program, id),
                _ => {
                    let mut text = String::from("(out");
                    for &id in entries {
                        text.push(' ');
                        text.push_str(&self.expression(program, id));
                    }
                    text.push(')');
                    text
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Every node of `program`, in order, each as its expression.
    #[must_use]
    pub(crate) fn print_nodes(&self, program: &Program) -> Vec<String> {
        program
            .nodes()
            .ids()
            .map(|id| self.expression(program, id))
            .collect()
    }

    /// Node `id` of `program` as an expression.
    #[must_use]
    pub(crate) fn expression(&self, program: &Program, id: Id) -> String {
        let mut text = String::new();
        self.write(program, id, &mut text);
        text
    }

    fn write(&self, program: &Program, id: Id, text: &mut String) {
        let node = program.nodes()[id];
        let head = match node {
            Node::Input { input, index } => {
                match self.names.get(input).and_then(|names| names.get(index)) {
                    Some(name) => text.push_str(name),
                    // Not declared (a pass added an input): its place.
                    None => text.push_str(&format!("(input {input} {index})")),
                }
                return;
            }
            Node::Const(bits) => {
                text.push_str(&number(f64::from_bits(bits)));
                return;
            }
            Node::Add(..) => "+",
            Node::Sub(..) => "-",
            Node::Mul(..) => "*",
            Node::Div(..) => "/",
            Node::Neg(_) => "neg",
            Node::Recip(_) => "recip",
            Node::Sin(_) => "sin",
            Node::Cos(_) => "cos",
            Node::Sign(_) => "sign",
            Node::Call1(op, _) | Node::Call2(op, ..) => {
                if UNARY_CALLS.contains(&op) || BINARY_CALLS.contains(&op) {
                    op.name()
                } else {
                    text.push_str("(call ");
                    text.push_str(op.name());
                    for operand in node.operands() {
                        text.push(' ');
                        self.write(program, operand, text);
                    }
                    text.push(')');
                    return;
                }
            }
        };
        text.push('(');
        text.push_str(head);
        for operand in node.operands() {
            text.push(' ');
            self.write(program, operand, text);
        }
        text.push(')');
    }
}

/// `value` as the shortest text that reads back to its bits, without a
/// trailing `.0` (`2`, `-0`, `0.5`, `1e-310`, `inf`, `NaN`).
fn number(value: f64) -> String {
    let text = format!("{value:?}");
    match text.strip_suffix(".0") {
        Some(integer) => integer.to_string(),
        None => text,
    }
}

/// Whether `name` heads an expression.
fn is_op(name: &str) -> bool {
    matches!(
        name,
        "+" | "-"
            | "*"
            | "/"
            | "neg"
            | "recip"
            | "inv"
            | "sin"
            | "cos"
            | "sign"
            | "call"
            | "out"
            | "let"
    ) || call_op(name).is_some()
}

/// The `math` call named `name`, one of [`UNARY_CALLS`] or [`BINARY_CALLS`].
fn call_op(name: &str) -> Option<Op> {
    Op::from_name(name).filter(|op| UNARY_CALLS.contains(op) || BINARY_CALLS.contains(op))
}

/// A program being read: its nodes, hash-consed exactly.
struct Parser<'n> {
    notation: &'n Notation,
    nodes: NodeMap<Node>,
    interned: BTreeMap<Node, Id>,
}

impl Parser<'_> {
    fn intern(&mut self, node: Node) -> Id {
        *self
            .interned
            .entry(node)
            .or_insert_with(|| self.nodes.push(node))
    }

    fn expression(&mut self, sexp: &Sexp<'_>) -> Result<Id, ParseError> {
        match *sexp {
            Sexp::Atom(offset, atom) => self.atom(offset, atom),
            Sexp::List(offset, ref items) => {
                let Some((head, operands)) = items.split_first() else {
                    return Err(error(offset, "`()` is no expression"));
                };
                let Sexp::Atom(head_offset, op) = *head else {
                    return Err(error(head.offset(), "an op is a name, not a list"));
                };
                if op == "call" {
                    return self.call(head_offset, operands);
                }
                let ids = operands
                    .iter()
                    .map(|operand| self.expression(operand))
                    .collect::<Result<Vec<_>, _>>()?;
                let node = match (op, ids.as_slice()) {
                    ("+", &[a, b]) => Node::Add(a, b),
                    ("-", &[a, b]) => Node::Sub(a, b),
                    ("*", &[a, b]) => Node::Mul(a, b),
                    ("/", &[a, b]) => Node::Div(a, b),
                    ("neg" | "-", &[a]) => Node::Neg(a),
                    ("recip" | "inv", &[a]) => Node::Recip(a),
                    ("sin", &[a]) => Node::Sin(a),
                    ("cos", &[a]) => Node::Cos(a),
                    ("sign", &[a]) => Node::Sign(a),
                    ("out" | "let", _) => {
                        return Err(error(head_offset, format!("`{op}` only at the top level")));
                    }
                    _ => match call_op(op) {
                        Some(op) => self.call_node(head_offset, op, &ids)?,
                        None if is_op(op) => {
                            return Err(error(
                                head_offset,
                                format!("`{op}` does not take {} operands", ids.len()),
                            ));
                        }
                        None => return Err(error(head_offset, format!("unknown op `{op}`"))),
                    },
                };
                Ok(self.intern(node))
            }
        }
    }

    fn atom(&mut self, offset: usize, atom: &str) -> Result<Id, ParseError> {
        let declared = self
            .notation
            .names
            .iter()
            .enumerate()
            .find_map(|(input, names)| {
                let index = names.iter().position(|name| name == atom)?;
                Some(Node::Input { input, index })
            });
        if let Some(node) = declared {
            return Ok(self.intern(node));
        }
        match atom.parse::<f64>() {
            Ok(value) => Ok(self.intern(Node::constant(value))),
            Err(_) if is_op(atom) => {
                Err(error(offset, format!("`{atom}` is an op: `({atom} ...)`")))
            }
            Err(_) => Err(error(offset, format!("unknown name `{atom}`"))),
        }
    }

    /// `(call op e ...)`: a call of any op, by its IR name.
    fn call(&mut self, offset: usize, items: &[Sexp<'_>]) -> Result<Id, ParseError> {
        let Some((Sexp::Atom(name_offset, name), operands)) = items.split_first() else {
            return Err(error(offset, "`call` needs an op's name: `(call cos x)`"));
        };
        let op = Op::from_name(name)
            .ok_or_else(|| error(*name_offset, format!("unknown op `{name}`")))?;
        let ids = operands
            .iter()
            .map(|operand| self.expression(operand))
            .collect::<Result<Vec<_>, _>>()?;
        let node = self.call_node(*name_offset, op, &ids)?;
        Ok(self.intern(node))
    }

    fn call_node(&self, offset: usize, op: Op, ids: &[Id]) -> Result<Node, ParseError> {
        match (op.arity(), ids) {
            (1, &[a]) => Ok(Node::Call1(op, a)),
            (2, &[a, b]) => Ok(Node::Call2(op, a, b)),
            (arity, _) => Err(error(
                offset,
                format!(
                    "`{}` takes {arity} operands, found {}",
                    op.name(),
                    ids.len()
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn notation() -> Notation {
        Notation::new("(a b c) (param m g)")
    }

    /// The ids at these positions.
    fn ids(positions: &[usize]) -> Vec<Id> {
        positions.iter().copied().map(Id::new).collect()
    }

    /// The nodes of `program` from position `from` on.
    fn nodes_from(program: &Program, from: usize) -> Vec<Node> {
        program.nodes().iter().skip(from).copied().collect()
    }

    #[test]
    fn a_declaration_names_input_entries() {
        let n = notation();
        assert_eq!(n.inputs, [InputKind::PerCall(3), InputKind::Parameter(2)]);
        let p = n.program("g");
        assert_eq!(
            *p.nodes(),
            [
                Node::Input { input: 0, index: 0 },
                Node::Input { input: 0, index: 1 },
                Node::Input { input: 0, index: 2 },
                Node::Input { input: 1, index: 0 },
                Node::Input { input: 1, index: 1 },
            ]
        );
        assert_eq!(p.outputs(), [ids(&[4])]);
        assert_eq!(p.inputs(), n.inputs);
        assert_eq!(Notation::new("").inputs, []);
        assert_eq!(
            Notation::new("() (param)").inputs,
            [InputKind::PerCall(0), InputKind::Parameter(0)]
        );
    }

    #[test]
    fn every_node_kind_is_read() {
        let n = notation();
        let p = n.program(
            "(out (+ a b) (- a b) (* a b) (/ a b) (neg a) (- a) (recip a) (inv a) \
             (sin a) (cos a) (sign a) (sqrt a) (tan a) (pow a b) (atan2 a b) (call cos a) 2.5)",
        );
        let [a, b, call] = [0, 1, 18].map(Id::new);
        assert_eq!(
            p.check(),
            Err(crate::opt::ProgramError::BadCall { node: call })
        );
        assert_eq!(
            nodes_from(&p, 5),
            [
                Node::Add(a, b),
                Node::Sub(a, b),
                Node::Mul(a, b),
                Node::Div(a, b),
                Node::Neg(a),
                Node::Recip(a),
                Node::Sin(a),
                Node::Cos(a),
                Node::Sign(a),
                Node::Call1(Op::Sqrt, a),
                Node::Call1(Op::Tan, a),
                Node::Call2(Op::Pow, a, b),
                Node::Call2(Op::Atan2, a, b),
                Node::Call1(Op::Cos, a),
                Node::constant(2.5),
            ]
        );
        // `(- a)` is `(neg a)`, `(inv a)` is `(recip a)`: the same nodes.
        assert_eq!(
            p.outputs(),
            [ids(&[
                5, 6, 7, 8, 9, 9, 10, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19
            ])]
        );
    }

    #[test]
    fn the_same_text_is_the_same_node_and_operands_keep_their_order() {
        let n = notation();
        let p = n.program("(+ (* a b) (* a b)) (* b a)");
        let [a, b, ab] = [0, 1, 5].map(Id::new);
        assert_eq!(
            nodes_from(&p, 5),
            [Node::Mul(a, b), Node::Add(ab, ab), Node::Mul(b, a)]
        );
        assert_eq!(p.outputs(), [ids(&[6]), ids(&[7])]);
        // Constants by their bits: 0 and -0 differ, 2 and 2.0 do not.
        let p = n.program("(out 2 2.0 0 -0)");
        assert_eq!(p.outputs(), [ids(&[5, 5, 6, 7])]);
    }

    #[test]
    fn nodes_are_built_in_the_order_the_text_closes_them() {
        let n = Notation::new("(x y)");
        let p = n.program("(* (+ x y) (cos x)) (out (sin x) (+ x y))");
        assert_eq!(
            n.print_nodes(&p),
            [
                "x",
                "y",
                "(+ x y)",
                "(cos x)",
                "(* (+ x y) (cos x))",
                "(sin x)"
            ]
        );
        assert_eq!(p.outputs(), [ids(&[4]), ids(&[5, 2])]);
        // `let` builds nodes, here one no output reads, and no output.
        let p =
            n.program("(let (* (+ x y) (cos x))) (out (sin x) (* (+ x y) (cos x))) (let (neg y))");
        assert_eq!(
            n.print_nodes(&p),
            [
                "x",
                "y",
                "(+ x y)",
                "(cos x)",
                "(* (+ x y) (cos x))",
                "(sin x)",
                "(neg y)"
            ]
        );
        assert_eq!(p.outputs(), [ids(&[5, 4])]);
        assert_eq!(n.print(&p), "(out (sin x) (* (+ x y) (cos x)))");
    }

    #[test]
    fn printing_reads_back_to_the_same_program() {
        let n = notation();
        for text in [
            "(+ (* a b) (* a c))",
            "(out (+ a m) (* a g)) (neg (recip (sin (cos (sign a)))))",
            "(out) a (/ (- b c) (pow (hypot a b) (sqrt c)))",
            "(out (call sin a) (fmin 0 -0) inf -inf NaN 1e-310 0.5 -3 8.98846567431158e307)",
            "",
        ] {
            let p = n.program(text);
            assert_eq!(n.print(&p), text);
            assert_eq!(n.program(&n.print(&p)), p);
        }
        // Aliases print as the ops they are; undeclared inputs by place.
        assert_eq!(
            n.print(&n.program("(out (- a) (inv 2.0))")),
            "(out (neg a) (recip 2))"
        );
        let p = n.program("a");
        let (mut nodes, _, mut inputs) = p.into_parts();
        let undeclared = nodes.push(Node::Input { input: 2, index: 1 });
        inputs.push(InputKind::PerCall(2));
        let p = Program::new(nodes, vec![vec![undeclared]], inputs).expect("valid");
        assert_eq!(n.print(&p), "(input 2 1)");
    }

    #[test]
    fn errors_name_the_position() {
        let n = notation();
        let at = |text: &str| {
            let e = n.parse(text).unwrap_err();
            (e.offset, e.message)
        };
        assert_eq!(at("(+ a (* b c)"), (0, "`(` is never closed".into()));
        assert_eq!(at("(+ a b))"), (7, "`)` closes no list".into()));
        assert_eq!(at("(+ a z)"), (5, "unknown name `z`".into()));
        assert_eq!(at("(+ a (frob b))"), (6, "unknown op `frob`".into()));
        assert_eq!(
            at("(* a (sin a b))"),
            (6, "`sin` does not take 2 operands".into())
        );
        assert_eq!(at("(pow a)"), (1, "`pow` takes 2 operands, found 1".into()));
        assert_eq!(at("(+ a ())"), (5, "`()` is no expression".into()));
        assert_eq!(
            at("(+ (out a) b)"),
            (4, "`out` only at the top level".into())
        );
        assert_eq!(
            at("(neg (let a))"),
            (6, "`let` only at the top level".into())
        );
        assert_eq!(at("(+ a sin)"), (5, "`sin` is an op: `(sin ...)`".into()));
        assert_eq!(at("((a) b)"), (1, "an op is a name, not a list".into()));
        assert_eq!(at("(call frob a)"), (6, "unknown op `frob`".into()));
        assert_eq!(
            n.parse("(+ a z)").unwrap_err().to_string(),
            "at byte 5: unknown name `z`"
        );
        let declared = |text: &str| Notation::try_new(text).unwrap_err().offset;
        assert_eq!(declared("x"), 0);
        assert_eq!(declared("(x (y))"), 3);
        assert_eq!(declared("(x y) (param x)"), 13);
        assert_eq!(declared("(x 2)"), 3);
        assert_eq!(declared("(x sin)"), 3);
    }

    #[test]
    #[should_panic(expected = "at byte 5: unknown name `z`\n  (+ a z)\n       ^")]
    fn a_bad_test_program_panics_with_a_caret() {
        let _ = notation().program("(+ a z)");
    }
}
