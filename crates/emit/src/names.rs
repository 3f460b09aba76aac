//! The names the emitter reserves and generates, in one place: which IR
//! names are Rust identifiers, the items the typed layer generates inside a
//! vector's module, the locals and arguments of the emitted functions, and
//! the rules an IR name must keep so as not to clash with them. The
//! validator ([`crate::validate`]) enforces the rules at parse time, so that
//! `dronegen-ir-check` rejects exactly what the build rejects; the typed
//! layer and the printers generate the names; the locals of a compiled
//! function ([`crate::compiled`]) are named here, by a hash of what they
//! compute.

use std::collections::BTreeMap;

use proc_macro2::Ident;
use quote::format_ident;

use crate::hash;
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
/// value, named by six hex digits of its expression's hash) or `c_` (a
/// sine/cosine lane array), then hex digits, then maybe `_2`, `_3`, ... for
/// a second value with the same digits.
pub(crate) fn is_local_name(name: &str) -> bool {
    ["t_", "c_"].iter().any(|prefix| {
        name.strip_prefix(prefix).is_some_and(|rest| {
            let digits = rest.split('_').next().unwrap_or_default();
            !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_hexdigit())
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
            "`{name}` clashes with the emitter's local names (`t_` or `c_` and hex digits, `INPUT_LABEL`), {}",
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
             (`t_` or `c_` and hex digits, `prepared`), as an argument of `{function}_into`"
        )
    })
}

/// An entry of a program input: the local it is read into, and the hash
/// that names the values computed from it.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    name: String,
    hash: u64,
}

/// The entries of the function's inputs: read into `INPUT_LABEL` (`x_theta`),
/// hashed by that name.
pub(crate) fn input_entries(function: &Function) -> Vec<Vec<Entry>> {
    function
        .inputs
        .iter()
        .map(|input| {
            input
                .labels()
                .iter()
                .map(|label| {
                    let name = entry_name(&input.name, label);
                    Entry {
                        hash: hash::fnv(hash::OFFSET, name.as_bytes()),
                        name,
                    }
                })
                .collect()
        })
        .collect()
}

/// A hash of each node's expression: of its kind and its operands' hashes,
/// inputs by their entries' hashes, constants by their bits. Equal
/// expressions hash alike wherever they stand, so a name made from the hash
/// survives edits elsewhere in the model.
fn node_hashes(program: &Program, entries: &[Vec<Entry>]) -> NodeMap<u64> {
    let mut hashes: NodeMap<u64> = NodeMap::with_capacity(program.nodes().len());
    for node in program.nodes() {
        let operand = |id: Id| hashes[id].to_le_bytes();
        let hash = match *node {
            Node::Input { input, index } => {
                entries.get(input).and_then(|e| e.get(index)).map_or_else(
                    || hash::fnv(hash::OFFSET, format!("input {input} {index}").as_bytes()),
                    |e| e.hash,
                )
            }
            Node::Const(bits) => hash::fnv(hash::fnv(hash::OFFSET, b"const"), &bits.to_le_bytes()),
            _ => {
                let mut state = hash::fnv(hash::OFFSET, node.name().as_bytes());
                if let Node::Call1(op, _) | Node::Call2(op, _, _) = node {
                    state = hash::fnv(state, op.name().as_bytes());
                }
                for id in node.operands() {
                    state = hash::fnv(state, &operand(id));
                }
                state
            }
        };
        hashes.push(hash);
    }
    hashes
}

/// The local name of each live node: an input entry by its entry's name,
/// any other value `t_` and six hex digits of its expression's hash (a second
/// value with the same digits gets `_2`, and so on, in node order).
pub(crate) fn local_names(
    program: &Program,
    entries: &[Vec<Entry>],
    live: &NodeMap<bool>,
) -> NodeMap<Ident> {
    let hashes = node_hashes(program, entries);
    let mut taken: BTreeMap<String, usize> = BTreeMap::new();
    program
        .nodes()
        .iter_enumerated()
        .map(|(id, node)| {
            let base = match *node {
                Node::Input { input, index } => entries
                    .get(input)
                    .and_then(|e| e.get(index))
                    .map_or_else(|| format!("in{input}_{index}"), |e| e.name.clone()),
                _ => format!("t_{:06x}", hashes[id] >> 40),
            };
            if !live[id] {
                return format_ident!("{}", base);
            }
            let count = taken.entry(base.clone()).or_insert(0);
            *count += 1;
            if *count == 1 {
                format_ident!("{}", base)
            } else {
                format_ident!("{}_{}", base, *count)
            }
        })
        .collect()
}

/// The entries of the prepared values, the outputs of `prepare` (whose
/// inputs have `entries`): each named `c_` and six hex digits of its
/// expression's hash, and hashed so.
pub(crate) fn prepared_entries(prepare: &Program, entries: &[Vec<Entry>]) -> Vec<Entry> {
    let hashes = node_hashes(prepare, entries);
    prepare
        .outputs()
        .first()
        .map(|ids| {
            ids.iter()
                .map(|&id| {
                    let hash = hashes[id];
                    Entry {
                        name: format!("c_{:06x}", hash >> 40),
                        hash,
                    }
                })
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_names_are_recognised() {
        assert!(is_local_name("t_0a12ff"));
        assert!(is_local_name("c_123abc"));
        assert!(is_local_name("t_0a12ff_2"));
        assert!(!is_local_name("t_"));
        assert!(!is_local_name("theta"));
        assert!(!is_local_name("t_x"));
        assert!(!is_local_name("t1"));
    }
}
