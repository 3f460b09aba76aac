//! No input makes the library panic, property-tested: arbitrary bytes, and
//! the committed `blocks.json` with numbers, op names, indices, strings and
//! array elements mutated, go through `parse` and, when accepted, through
//! `emit`, `emit_function`, `listing`, `symbolic`, `evaluate` and the optimizer
//! (`opt::from_function`, `optimize`, evaluation, the bound). Errors are
//! fine; panics are not.
//!
//! 256 cases per property by default; `PROPTEST_CASES=100000` (proptest's
//! own variable) for the long campaign.

use std::sync::OnceLock;

use proptest::prelude::*;
use serde_json::Value;

use dronegen_emit::ir::Op;
use dronegen_emit::opt::{self, Budget, Options};

const BLOCKS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../generated/ir/blocks.json"
);

/// The fixture if `blocks.json` is absent, so the test never goes empty.
const FALLBACK: &str = include_str!("../fixtures/example.json");

fn original() -> &'static Value {
    static ORIGINAL: OnceLock<Value> = OnceLock::new();
    ORIGINAL.get_or_init(|| {
        let text = std::fs::read_to_string(BLOCKS).unwrap_or_else(|_| FALLBACK.to_owned());
        serde_json::from_str(&text).expect("the IR is JSON")
    })
}

fn config() -> ProptestConfig {
    // `ProptestConfig::default()` honours `PROPTEST_CASES` (256 if unset).
    // No regression files in the source tree: a failure found here becomes
    // a named test.
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// JSON pointers of every value in `value`, depth first.
fn paths(value: &Value, path: String, out: &mut Vec<String>) {
    match value {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                paths(item, format!("{path}/{i}"), out);
            }
        }
        Value::Object(map) => {
            for (key, item) in map {
                let key = key.replace('~', "~0").replace('/', "~1");
                paths(item, format!("{path}/{key}"), out);
            }
        }
        _ => {}
    }
    out.push(path);
}

#[derive(Clone, Debug)]
struct Mutation {
    /// Which path (modulo their number); even: among instruction paths.
    target: u32,
    kind: u8,
    payload: u64,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    (any::<u32>(), 0u8..12, any::<u64>()).prop_map(|(target, kind, payload)| Mutation {
        target,
        kind,
        payload,
    })
}

fn number(payload: u64) -> Value {
    let edges = [
        serde_json::json!(0),
        serde_json::json!(1),
        serde_json::json!(2),
        serde_json::json!(3),
        serde_json::json!(-1),
        serde_json::json!(u64::MAX),
        serde_json::json!(i64::MIN),
        serde_json::json!(0.5),
        serde_json::json!(-0.0),
        serde_json::json!(1e308),
        serde_json::json!(1u64 << 40),
    ];
    match payload % 4 {
        0 | 1 => edges[(payload >> 2) as usize % edges.len()].clone(),
        2 => serde_json::json!(payload >> 2 & 0xff),
        _ => {
            serde_json::Number::from_f64(f64::from_bits(payload)).map_or(Value::Null, Value::Number)
        }
    }
}

fn string(payload: u64) -> Value {
    let choice = (payload >> 3) as usize;
    let text = match payload % 6 {
        0 | 1 => {
            let ops: Vec<&str> = Op::ALL
                .iter()
                .map(|op| op.name())
                .chain(["input", "const", "output", "OP_ADD", "Add", ""])
                .collect();
            ops[choice % ops.len()].to_owned()
        }
        2 => format!("{:016x}", payload.rotate_left(7)),
        3 => ["t0", "fn", "x", "A", "_", "1a", "a b", "é", "self", "t12"][choice % 10].to_owned(),
        4 => format!("{:X}", payload),
        _ => "\u{0}\"\\\n".to_owned(),
    };
    Value::String(text)
}

fn mutate(value: &mut Value, m: &Mutation) {
    let mut all = Vec::new();
    paths(value, String::new(), &mut all);
    let in_instructions: Vec<&String> = all
        .iter()
        .filter(|p| p.contains("/instructions/"))
        .collect();
    let path = if m.target % 2 == 0 && !in_instructions.is_empty() {
        in_instructions[(m.target as usize / 2) % in_instructions.len()].clone()
    } else {
        all[(m.target as usize / 2) % all.len()].clone()
    };
    // The parent array, for deletions, duplications and swaps.
    let (parent, last) = match path.rfind('/') {
        Some(at) => (path[..at].to_owned(), path[at + 1..].to_owned()),
        None => (String::new(), String::new()),
    };
    match m.kind {
        0..=3 => {
            if let Some(slot) = value.pointer_mut(&path) {
                *slot = match slot {
                    Value::String(_) => string(m.payload),
                    _ => number(m.payload),
                };
            }
        }
        4 | 5 => {
            if let Some(slot) = value.pointer_mut(&path) {
                *slot = string(m.payload);
            }
        }
        6 => {
            if let (Some(Value::Array(items)), Ok(i)) =
                (value.pointer_mut(&parent), last.parse::<usize>())
            {
                if i < items.len() {
                    items.remove(i);
                }
            }
        }
        7 => {
            if let (Some(Value::Array(items)), Ok(i)) =
                (value.pointer_mut(&parent), last.parse::<usize>())
            {
                if let Some(item) = items.get(i).cloned() {
                    items.insert(i, item);
                }
            }
        }
        8 => {
            if let (Some(Value::Array(items)), Ok(i)) =
                (value.pointer_mut(&parent), last.parse::<usize>())
            {
                let j = m.payload as usize % items.len().max(1);
                if i < items.len() && j < items.len() {
                    items.swap(i, j);
                }
            }
        }
        9 => {
            if let Some(Value::Object(map)) = value.pointer_mut(&parent) {
                map.remove(&last);
            }
        }
        10 => {
            if let Some(slot) = value.pointer_mut(&path) {
                *slot = [
                    Value::Null,
                    Value::Bool(true),
                    serde_json::json!([]),
                    serde_json::json!({}),
                ][m.payload as usize % 4]
                    .clone();
            }
        }
        _ => {
            // An instruction's args or index pointing anywhere.
            if let Some(slot) = value.pointer_mut(&path) {
                if slot.is_number() {
                    *slot = serde_json::json!(m.payload % 64);
                }
            }
        }
    }
}

/// Everything the library does with an IR, none of which may panic.
fn exercise(text: &str) -> bool {
    let Ok(ir) = dronegen_emit::parse(text, "mutated.json") else {
        return false;
    };
    let _ = dronegen_emit::emit(&ir);
    for function in ir.functions() {
        let _ = dronegen_emit::emit_function(&ir, function.name());
        let _ = dronegen_emit::listing(&ir, function.name());
        let _ = dronegen_emit::symbolic(&ir, function.name());
        let inputs: Vec<Vec<f64>> = function
            .inputs()
            .iter()
            .map(|input| vec![0.5; input.len()])
            .collect();
        let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
        let _ = dronegen_emit::evaluate(function, &slices);
        let _ = dronegen_emit::evaluate(function, &slices[..slices.len().saturating_sub(1)]);
        // Every other input a parameter, whatever the IR declares.
        let (nodes, outputs, mut kinds) = opt::from_function(function).into_parts();
        for (i, kind) in kinds.iter_mut().enumerate() {
            *kind = if i % 2 == 1 {
                opt::InputKind::Parameter(kind.len())
            } else {
                opt::InputKind::PerCall(kind.len())
            };
        }
        let program = opt::Program::new(nodes, outputs, kinds).expect("the same lengths");
        let options = Options::default();
        let split = opt::optimize(&program, &options);
        let _ = split.eval(&slices);
        let _ = opt::enclose(&program, &slices, &Budget::of(&options));
        let _ = opt::sin_cos_pairs(&split.per_call);
    }
    true
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = dronegen_emit::parse(&text, "bytes.json");
        // And the same bytes inside a plausible header.
        let wrapped = format!(
            r#"{{"format": "dronegen-ir", "version": 3, "generator": "g", "casadi_version": "3", "model": "m", "doc": [], "vectors": [{{"name": "v", "doc": "", "kind": "per_call", "labels": ["a"], "units": ["-"], "entry_docs": [""], "constraints": ["free"], "samples": [{{"uniform": [-1.0, 1.0]}}]}}], "constants": [], "functions": [{text}]}}"#
        );
        let _ = exercise(&wrapped);
    }

    #[test]
    fn mutated_ir_never_panics(mutations in prop::collection::vec(mutation(), 1..5)) {
        let mut value = original().clone();
        for m in &mutations {
            mutate(&mut value, m);
        }
        let _ = exercise(&value.to_string());
    }
}

/// The mutations are not all rejected: some mutated files are valid IR and
/// go all the way through.
#[test]
fn some_mutations_stay_valid() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    assert!(exercise(&original().to_string()));
    let mut runner = TestRunner::deterministic();
    let (mut accepted, mut total) = (0, 0);
    for _ in 0..64 {
        let Ok(tree) = mutation().new_tree(&mut runner) else {
            continue;
        };
        let mut value = original().clone();
        mutate(&mut value, &tree.current());
        total += 1;
        accepted += usize::from(exercise(&value.to_string()));
    }
    assert!(
        accepted > 0 && accepted < total,
        "{accepted} of {total} accepted"
    );
}
