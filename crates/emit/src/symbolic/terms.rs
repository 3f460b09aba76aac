//! The function's SSA values as terms compared by structure (two values
//! computing the same thing from the same operands are one term, whatever
//! their ids), and which subexpressions of an entry get a local name, and
//! which name; [`super::entry`] prints an entry with them.

use std::collections::{HashMap, HashSet};

use crate::ir::{Function, Instruction, Op};

/// An index into [`Terms::terms`].
pub(super) type TermId = usize;

/// One node of an expression, its operands by structure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Term {
    Input { input: usize, index: usize },
    Const(u64),
    Unary(Op, TermId),
    Binary(Op, TermId, TermId),
}

impl Term {
    pub(super) fn operands(self) -> impl Iterator<Item = TermId> {
        let (a, b) = match self {
            Term::Input { .. } | Term::Const(_) => (None, None),
            Term::Unary(_, a) => (Some(a), None),
            Term::Binary(_, a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    pub(super) fn is_leaf(self) -> bool {
        matches!(self, Term::Input { .. } | Term::Const(_))
    }
}

/// A subexpression used twice or more in an entry is named when written out
/// it has at least this many operations; a smaller one is written again.
pub(crate) const MIN_NAMED_OPS: u64 = 4;

/// Hex digits of a name's hash, unless two names of one entry would agree
/// in them (then both take more).
const NAME_DIGITS: usize = 3;

/// The distinct terms of a function, and the term of each SSA value.
pub(super) struct Terms<'a> {
    function: &'a Function,
    terms: Vec<Term>,
    /// Operations of each term written out (repeats counted), saturating.
    ops: Vec<u64>,
    /// A hash of each term's structure (op names, input labels, constant
    /// bits): the same expression has the same hash in any function, in any
    /// version of the model.
    hashes: Vec<u64>,
    values: Vec<TermId>,
}

impl<'a> Terms<'a> {
    pub(super) fn of(function: &'a Function) -> Terms<'a> {
        let mut terms = Terms {
            function,
            terms: Vec::with_capacity(function.instructions.len()),
            ops: Vec::with_capacity(function.instructions.len()),
            hashes: Vec::with_capacity(function.instructions.len()),
            values: Vec::with_capacity(function.instructions.len()),
        };
        let mut index: HashMap<Term, TermId> = HashMap::new();
        for instruction in &function.instructions {
            // Validation guarantees earlier operands and the op's arity.
            let operand = |id: &usize| terms.values[*id];
            let term = match instruction {
                Instruction::Input { input, index } => Term::Input {
                    input: *input,
                    index: *index,
                },
                Instruction::Const { bits } => Term::Const(*bits),
                Instruction::Apply { op, args } => match args.as_slice() {
                    [a] => Term::Unary(*op, operand(a)),
                    [a, b] => Term::Binary(*op, operand(a), operand(b)),
                    _ => panic!("symbolic: `{}` with {} operands", op.name(), args.len()),
                },
            };
            let id = terms.intern(&mut index, term);
            terms.values.push(id);
        }
        terms
    }

    fn intern(&mut self, index: &mut HashMap<Term, TermId>, term: Term) -> TermId {
        if let Some(&id) = index.get(&term) {
            return id;
        }
        let operand = |id: TermId| (self.ops[id], self.hashes[id]);
        let (ops, hash) = match term {
            Term::Input { input, index } => {
                let label = self.label(input, index);
                (0, Hasher::new(1).bytes(label.as_bytes()).finish())
            }
            Term::Const(bits) => (0, Hasher::new(2).word(bits).finish()),
            Term::Unary(op, a) => {
                let (ops, hash) = operand(a);
                let hash = Hasher::new(3).bytes(op.name().as_bytes()).word(hash);
                (ops.saturating_add(1), hash.finish())
            }
            Term::Binary(op, a, b) => {
                let ((ops_a, hash_a), (ops_b, hash_b)) = (operand(a), operand(b));
                let hash = Hasher::new(4)
                    .bytes(op.name().as_bytes())
                    .word(hash_a)
                    .word(hash_b);
                (ops_a.saturating_add(ops_b).saturating_add(1), hash.finish())
            }
        };
        self.terms.push(term);
        self.ops.push(ops);
        self.hashes.push(hash);
        let id = self.terms.len() - 1;
        index.insert(term, id);
        id
    }

    /// The term of SSA value `id`.
    pub(super) fn value(&self, id: usize) -> TermId {
        self.values[id]
    }

    pub(super) fn term(&self, id: TermId) -> Term {
        self.terms[id]
    }

    /// The label of an input entry, as the view writes it.
    pub(super) fn label(&self, input: usize, index: usize) -> String {
        self.function
            .inputs
            .get(input)
            .and_then(|input| input.labels().get(index))
            .cloned()
            .unwrap_or_else(|| format!("input{input}[{index}]"))
    }

    /// The terms the entry `root` names because it uses them twice or more:
    /// as an operand of two distinct terms, or twice of one (`s*s`).
    pub(super) fn shared(&self, root: TermId) -> HashSet<TermId> {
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
        uses.into_iter()
            .filter(|&(id, count)| count >= 2 && self.ops[id] >= MIN_NAMED_OPS)
            .map(|(id, _)| id)
            .collect()
    }

    /// The names of the named terms `order`: `prefix` and the first
    /// [`NAME_DIGITS`] hex digits of the term's hash, more where two terms
    /// of the entry agree in those (a suffix `_2`, `_3`, ... if two distinct
    /// terms ever had one hash).
    pub(super) fn names(&self, order: &[TermId], prefix: &str) -> HashMap<TermId, String> {
        let digits: Vec<String> = order
            .iter()
            .map(|&id| format!("{:016x}", self.hashes[id]))
            .collect();
        // The fewest digits (at least NAME_DIGITS) that tell each hash from
        // every other of the entry: the longest common prefix with another
        // hash is with a neighbour in sorted order (comparing each with
        // every other was quadratic in the names of an entry).
        let mut sorted: Vec<&str> = digits.iter().map(String::as_str).collect();
        sorted.sort_unstable();
        sorted.dedup();
        let lengths: HashMap<&str, usize> = sorted
            .iter()
            .enumerate()
            .map(|(k, &own)| {
                let before = k.checked_sub(1).and_then(|k| sorted.get(k));
                let longest = before
                    .into_iter()
                    .chain(sorted.get(k + 1))
                    .map(|other| common_prefix(own, other) + 1)
                    .max()
                    .unwrap_or(0);
                (own, longest.clamp(NAME_DIGITS, own.len().max(NAME_DIGITS)))
            })
            .collect();
        let mut names = HashMap::new();
        let mut taken: HashSet<String> = HashSet::new();
        for (i, &id) in order.iter().enumerate() {
            let own = digits[i].as_str();
            let length = lengths[own];
            let base = format!("{prefix}{}", own.get(..length).unwrap_or(own));
            let mut name = base.clone();
            let mut suffix = 2;
            while !taken.insert(name.clone()) {
                name = format!("{base}_{suffix}");
                suffix += 1;
            }
            names.insert(id, name);
        }
        names
    }
}

fn common_prefix(a: &str, b: &str) -> usize {
    a.bytes().zip(b.bytes()).take_while(|(x, y)| x == y).count()
}

/// The structural hash ([`crate::hash`]) over tagged words and byte
/// strings, each followed by `0xff`, with a final mix so that the leading
/// hex digits (the names) depend on every input bit.
struct Hasher(u64);

impl Hasher {
    fn new(tag: u8) -> Hasher {
        Hasher(crate::hash::OFFSET).bytes(&[tag])
    }

    fn bytes(self, bytes: &[u8]) -> Hasher {
        Hasher(crate::hash::fnv(crate::hash::fnv(self.0, bytes), &[0xff]))
    }

    fn word(self, word: u64) -> Hasher {
        self.bytes(&word.to_le_bytes())
    }

    fn finish(self) -> u64 {
        crate::hash::finish(self.0)
    }
}
