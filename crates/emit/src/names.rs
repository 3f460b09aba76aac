//! The names the emitter reserves and generates, in one place: which IR
//! names are Rust identifiers, the items the typed layer generates inside a
//! vector's module, the locals and arguments of the emitted functions, and
//! the rules an IR name must keep so as not to clash with them. The
//! validator ([`crate::validate`]) enforces the rules at parse time, so that
//! `dronegen-ir-check` rejects exactly what the build rejects; the typed
//! layer and the printers generate the names; the locals of a compiled
//! function ([`crate::compiled`]) are named here, by the output entry
//! they feed and where they stand under it, so that an edit upstream of a
//! value leaves its name as it is.

use std::collections::BTreeMap;

use proc_macro2::Ident;
use quote::format_ident;

use crate::ir::Function;
use crate::opt::{Id, Node, NodeMap, Program};

/// Rust's strict and reserved keywords (edition 2024, so `gen` too): none
/// of them can name a function, a module or a field.
const KEYWORDS: &[&str] = &[
    "Self", "abstract", "as", "async", "await", "become", "box", "break", "const", "continue",
    "crate", "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if",
    "impl", "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub",
    "ref", "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// Names the typed layer ([`crate::typed`]) generates inside each vector's
/// module, which no index constant or table may take.
pub(crate) const VECTOR_MODULE_ITEMS: &[&str] = &[
    "LEN",
    "LABELS",
    "UNITS",
    "DOCS",
    "DEFAULTS",
    "CONSTRAINTS",
    "SAMPLES",
];

/// The prepared-values argument of `F_prepared`.
pub(crate) const PREPARED: &str = "prepared";

/// The loop variable over the lanes of `F_lanes`.
pub(crate) const LANE: &str = "lane";

/// The output argument of `F_lanes`.
pub(crate) const OUT: &str = "out";

/// The number of lanes, the const generic parameter of `F_lanes`.
pub(crate) const LANES: &str = "N";

/// The names the emitted functions use besides their value locals and the
/// locals of input entries: no input may have one of them.
pub(crate) const RESERVED: [&str; 4] = [PREPARED, LANE, OUT, LANES];

/// The module of the literal round-trip test.
pub(crate) const LITERAL_TEST_MODULE: &str = "literal_round_trip";

/// Why `name` is not a plain (ASCII, non-raw) Rust identifier, if it is not.
pub(crate) fn identifier_problem(name: &str) -> Option<&'static str> {
    let mut chars = name.chars();
    let Some(first) = chars.next() else {
        return Some("it is empty");
    };
    if !(first.is_ascii_alphabetic() || first == '_') {
        return Some("it must start with an ASCII letter or `_`");
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Some("it may contain only ASCII letters, digits and `_`");
    }
    if name == "_" {
        return Some("`_` alone is not an identifier");
    }
    if KEYWORDS.contains(&name) {
        return Some("it is a Rust keyword");
    }
    None
}

/// Whether rustc's `non_snake_case` lint accepts `name`.
pub(crate) fn is_snake_case(name: &str) -> bool {
    let trimmed = name.trim_matches('_');
    !trimmed.contains("__") && !trimmed.chars().any(|c| c.is_ascii_uppercase())
}

/// Whether `name` has the shape of the emitter's value locals: `t_` (a
/// value) or `c_` (a prepared value), then `_`-separated groups, the first
/// of decimal digits, each other of hex digits, maybe then `n` and decimal
/// digits (`t_9`, `t_9_2b`, `c_8_a81_5`, `t_9_1000000n3`; see
/// [`per_call_names`] and [`Place`]). An input entry's local (`t_` and a
/// label) never has it: a label starts with a letter or `_`.
pub(crate) fn is_local_name(name: &str) -> bool {
    let digits = |part: &str, radix: u32| {
        !part.is_empty()
            && part
                .chars()
                .all(|c| c.is_digit(radix) && !c.is_ascii_uppercase())
    };
    let place = |group: &str| match group.split_once('n') {
        Some((number, ordinal)) => digits(number, 16) && digits(ordinal, 10),
        None => digits(group, 16),
    };
    ["t_", "c_"].iter().any(|prefix| {
        name.strip_prefix(prefix).is_some_and(|rest| {
            let mut groups = rest.split('_');
            groups.next().is_some_and(|first| digits(first, 10)) && groups.all(place)
        })
    })
}

/// The local an input entry is read into: `x_theta`, `params_jx` (snake
/// case: rustc's lint applies to locals; a clash is resolved by `_2`).
pub(crate) fn entry_name(input: &str, label: &str) -> String {
    format!("{input}_{}", label.to_ascii_lowercase())
}

/// Why an input named `name` would clash with the emitted function's own
/// names, if it would: a value local, a reserved name, or the local of an
/// input entry (`entries`, every [`entry_name`] of the function).
pub(crate) fn input_clash(name: &str, entries: &[String]) -> Option<String> {
    let clashes = is_local_name(name)
        || RESERVED.contains(&name)
        || entries.iter().any(|entry| entry == name);
    clashes.then(|| {
        format!(
            "`{name}` clashes with the emitter's local names (`t_` or `c_` and digits, `INPUT_LABEL`), {}",
            RESERVED.map(|name| format!("`{name}`")).join(", ")
        )
    })
}

/// Why an output named `name` of function `function` would clash with the
/// other arguments of its `F_into` form, if it would: an input's name
/// (`inputs`), a value local, or [`PREPARED`]. Only a function with
/// structural zeros has an `_into` form.
pub(crate) fn output_clash(name: &str, function: &str, inputs: &[&str]) -> Option<String> {
    let clashes = inputs.contains(&name) || is_local_name(name) || name == PREPARED;
    clashes.then(|| {
        format!(
            "output `{name}` clashes with an input name or the emitter's local names \
             (`t_` or `c_` and digits, `prepared`), as an argument of `{function}_into`"
        )
    })
}

/// The locals the entries of the function's inputs are read into:
/// `INPUT_LABEL` (`x_theta`), per input, per entry.
pub(crate) fn input_entries(function: &Function) -> Vec<Vec<String>> {
    function
        .inputs
        .iter()
        .map(|input| {
            input
                .labels()
                .iter()
                .map(|label| entry_name(&input.name, label))
                .collect()
        })
        .collect()
}

/// The position of each structural non-zero of each output of `function`,
/// what names the values that feed it: its flat column-major index
/// (`row + col*rows`) after the entries of every earlier output (`xdot`
/// 0 to 11, then `A` from 12). A structural non-zero that appears or goes
/// moves no other entry's position.
pub(crate) fn output_positions(function: &Function) -> Vec<Vec<usize>> {
    let mut offset = 0;
    function
        .outputs
        .iter()
        .map(|output| {
            let positions = output
                .nonzeros
                .iter()
                .map(|nonzero| offset + nonzero.row + nonzero.col * output.rows)
                .collect();
            offset += output.len();
            positions
        })
        .collect()
}

/// An output entry a walk of [`walk_names`] starts from, and the names it
/// gives.
struct Root {
    id: Id,
    /// The name of `id` itself (a computed value).
    name: String,
    /// The prefix of the values found under it.
    values: String,
    /// The prefix of the entries of the named input found under it.
    inputs: String,
}

/// Names the nodes of `program` by where they stand, never by what they
/// compute, so that a value whose operands change keeps its name: the
/// entries of inputs by `entries` (a second node of one entry gets `_2`,
/// and so on, in node order), except those of input `named`; then the
/// value of each root by the root's own name; then, root by root in
/// order, every value and every entry of input `named` below it that has
/// no name yet, depth first (operands in order), by the root's prefix and
/// the place below the root where the walk first meets it ([`Place`]).
/// Each name is distinct by construction, and a value's name depends only
/// on the roots before its own and on the operations above it, not on
/// what its operands compute nor on node numbering: the same values in
/// another order (the lane-wise schedule) get the same names. Constants
/// are named alike, though printed as literals; nodes no root reaches
/// (dead values) get `dead_` and their index, and no statement prints
/// them. Also the nodes of input `named`, in the order they were named.
fn walk_names(
    program: &Program,
    entries: &[Vec<String>],
    named: Option<usize>,
    roots: &[Root],
) -> (NodeMap<String>, Vec<Id>) {
    let nodes = program.nodes();
    let mut names: NodeMap<Option<String>> = program.map(|_| None);
    let mut taken: BTreeMap<String, usize> = BTreeMap::new();
    for (id, node) in nodes.iter_enumerated() {
        if let Node::Input { input, index } = *node {
            if Some(input) == named {
                continue;
            }
            let base = entries
                .get(input)
                .and_then(|e| e.get(index))
                .map_or_else(|| format!("in{input}_{index}"), Clone::clone);
            let count = taken.entry(base.clone()).or_insert(0);
            *count += 1;
            names[id] = Some(if *count == 1 {
                base
            } else {
                format!("{base}_{count}")
            });
        }
    }
    let is_value = |id: Id| !matches!(nodes[id], Node::Input { .. } | Node::Const(_));
    for root in roots {
        if is_value(root.id) && names[root.id].is_none() {
            names[root.id] = Some(root.name.clone());
        }
    }
    let mut found = Vec::new();
    let mut visited = program.map(|_| false);
    let mut stack: Vec<(Id, Place)> = Vec::new();
    for root in roots {
        // Per anchor (a place `MAX_DEPTH` steps down), the nodes named
        // below it so far.
        let mut below: BTreeMap<u64, usize> = BTreeMap::new();
        stack.push((root.id, Place::ROOT));
        while let Some((id, place)) = stack.pop() {
            if visited[id] {
                continue;
            }
            visited[id] = true;
            if names[id].is_none() {
                let prefix = if is_value(id) || matches!(nodes[id], Node::Const(_)) {
                    Some(&root.values)
                } else if matches!(nodes[id], Node::Input { input, .. } if Some(input) == named) {
                    found.push(id);
                    Some(&root.inputs)
                } else {
                    None
                };
                if let Some(prefix) = prefix {
                    names[id] = Some(match place {
                        Place::Path(number) => format!("{prefix}{number:x}"),
                        Place::Below(anchor) => {
                            let count = below.entry(anchor).or_insert(0);
                            *count += 1;
                            format!("{prefix}{anchor:x}n{count}")
                        }
                    });
                }
            }
            // Pushed last to first, so that the first operand is walked first.
            let operands: Vec<Id> = nodes[id].operands().into_iter().collect();
            for (k, &operand) in operands.iter().enumerate().rev() {
                if !visited[operand] {
                    stack.push((operand, place.operand(k)));
                }
            }
        }
    }
    let names = names
        .iter_enumerated()
        .map(|(id, name)| {
            name.clone()
                .unwrap_or_else(|| format!("dead_{}", id.index()))
        })
        .collect();
    (names, found)
}

/// How deep below a root a value is still named by its path.
const MAX_DEPTH: u32 = 24;

/// Where the walk of [`walk_names`] first meets a node below a root.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Place {
    /// At most [`MAX_DEPTH`] steps down: the path as a binary number, `1`
    /// then one bit per step (the operand index, 0 or 1, at each node from
    /// the root down), written in hex: the root `1`, its first operand `2`,
    /// its second `3`, the second operand of the first `5`; a value's
    /// number is its parent's doubled, plus its operand index.
    Path(u64),
    /// Deeper: below the place of that number [`MAX_DEPTH`] steps down,
    /// written as it, `n` and an ordinal in the walk's order from 1 (so
    /// that a chain thousands deep has short names).
    Below(u64),
}

impl Place {
    const ROOT: Place = Place::Path(1);

    /// The place of operand `k` of the node at `self`.
    fn operand(self, k: usize) -> Place {
        match self {
            Place::Path(number) if number >> MAX_DEPTH == 0 => {
                Place::Path(number * 2 + u64::from(k == 1))
            }
            Place::Path(number) | Place::Below(number) => Place::Below(number),
        }
    }
}

/// The names of the prepared values, the entries of the per-call
/// program's last input and the outputs of `prepare`.
pub(crate) struct PreparedNames {
    /// By index.
    names: Vec<String>,
    /// The indices in the order the per-call program's walk named them,
    /// then those no output reads.
    order: Vec<usize>,
}

/// The locals of a per-call program (or of a whole one, with nothing
/// prepared), whose outputs are the function's and stand at `positions`
/// ([`output_positions`]), as [`walk_names`] gives them: the entries of
/// inputs by `entries`; the value of the entry at position `P` `t_P`; a
/// value first met below it, at place `H` ([`Place`]), `t_P_H`; a prepared
/// value (an entry of input `prepared`) so met `c_P_H` (`c_`, its index
/// and `_0` for one no output reads). `t_9_5` is the second operand of the
/// first operand of `t_9`, the value of `xdot[9]`.
pub(crate) fn per_call_names(
    program: &Program,
    entries: &[Vec<String>],
    positions: &[Vec<usize>],
    prepared: Option<usize>,
) -> (NodeMap<Ident>, PreparedNames) {
    let roots: Vec<Root> = program
        .outputs()
        .iter()
        .zip(positions)
        .flat_map(|(ids, positions)| ids.iter().zip(positions))
        .map(|(&id, position)| Root {
            id,
            name: format!("t_{position}"),
            values: format!("t_{position}_"),
            inputs: format!("c_{position}_"),
        })
        .collect();
    let (names, found) = walk_names(program, entries, prepared, &roots);
    let len = prepared
        .and_then(|input| program.inputs().get(input))
        .map_or(0, |kind| kind.len());
    let mut by_index: Vec<Option<String>> = vec![None; len];
    let mut order = Vec::with_capacity(len);
    for id in found {
        if let Node::Input { index, .. } = program.nodes()[id] {
            if by_index[index].is_none() {
                by_index[index] = Some(names[id].clone());
                order.push(index);
            }
        }
    }
    order.extend((0..len).filter(|&index| by_index[index].is_none()));
    let prepared = PreparedNames {
        names: by_index
            .into_iter()
            .enumerate()
            .map(|(index, name)| name.unwrap_or_else(|| format!("c_{index}_0")))
            .collect(),
        order,
    };
    (idents(&names), prepared)
}

/// The locals of `prepare`, whose outputs are the prepared values
/// (`prepared`, from [`per_call_names`]): the entries of its inputs by
/// `entries`; each prepared value by its name in the per-call program, so
/// that both functions call it alike; a value first met below prepared
/// value `c_P_H`, at place `G`, `c_P_H_G` (the prepared values walked in the
/// order the per-call walk met them). The prepared values' names have two
/// groups of digits after `c_` and the others three, so none is taken
/// twice.
pub(crate) fn prepare_names(
    prepare: &Program,
    entries: &[Vec<String>],
    prepared: &PreparedNames,
) -> NodeMap<Ident> {
    let outputs = prepare.outputs().first().map_or(&[][..], Vec::as_slice);
    let roots: Vec<Root> = prepared
        .order
        .iter()
        .filter_map(|&index| {
            let (&id, name) = (outputs.get(index)?, prepared.names.get(index)?);
            Some(Root {
                id,
                name: name.clone(),
                values: format!("{name}_"),
                inputs: String::new(),
            })
        })
        .collect();
    idents(&walk_names(prepare, entries, None, &roots).0)
}

fn idents(names: &NodeMap<String>) -> NodeMap<Ident> {
    names.map(|name| format_ident!("{}", name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_names_are_recognised() {
        for name in ["t_9", "t_12_2b", "c_8_a81", "c_8_a81_5", "c_3"] {
            assert!(is_local_name(name), "{name}");
        }
        for name in [
            "t_", "t_x", "t1", "t_a1", "t_9_", "t_9_g", "c__1", "theta", "x_t_1",
        ] {
            assert!(!is_local_name(name), "{name}");
        }
    }

    #[test]
    fn a_place_is_its_path_then_its_anchor() {
        let at = |steps: &[usize]| steps.iter().fold(Place::ROOT, |place, &k| place.operand(k));
        assert_eq!(at(&[]), Place::Path(1));
        assert_eq!(at(&[0]), Place::Path(2));
        assert_eq!(at(&[1]), Place::Path(3));
        assert_eq!(at(&[0, 1]), Place::Path(5));
        let deepest = at(&[1; MAX_DEPTH as usize]);
        assert_eq!(deepest, Place::Path((1 << (MAX_DEPTH + 1)) - 1));
        assert_eq!(deepest.operand(0), Place::Below((1 << (MAX_DEPTH + 1)) - 1));
        assert_eq!(deepest.operand(0).operand(1), deepest.operand(0));
    }
}
