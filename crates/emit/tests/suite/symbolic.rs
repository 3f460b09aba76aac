//! The symbolic view's promise: an entry's text depends only on its own
//! expression, so an edit of one subexpression changes exactly the entries
//! that use it, however far the edit shifts the SSA value ids.
//!
//! Two fixtures built here differ in one subexpression, as a model edit
//! would make them (a term added to a rotor-thrust-like polynomial, written
//! early in the instruction list so that every later value id moves); a
//! property test does the same on random programs.

use std::collections::{BTreeMap, BTreeSet};

use proptest::prelude::*;
use serde_json::{Value, json};

/// An expression over named inputs, lowered to SSA in depth-first order
/// without deduplication (the IR need not deduplicate).
#[derive(Clone, Debug)]
enum E {
    /// `(input, index)`
    In(usize, usize),
    Const(f64),
    Op(&'static str, Vec<E>),
}

fn op(name: &'static str, args: &[E]) -> E {
    E::Op(name, args.to_vec())
}

fn unary(name: &'static str, a: &E) -> E {
    E::Op(name, vec![a.clone()])
}

fn add(a: &E, b: &E) -> E {
    op("add", &[a.clone(), b.clone()])
}
fn sub(a: &E, b: &E) -> E {
    op("sub", &[a.clone(), b.clone()])
}
fn mul(a: &E, b: &E) -> E {
    op("mul", &[a.clone(), b.clone()])
}
fn div(a: &E, b: &E) -> E {
    op("div", &[a.clone(), b.clone()])
}

struct Lowering {
    instructions: Vec<Value>,
    counts: BTreeMap<String, usize>,
}

impl Lowering {
    fn lower(&mut self, e: &E) -> usize {
        let instruction = match e {
            E::In(input, index) => json!({"op": "input", "input": input, "index": index}),
            E::Const(value) => {
                json!({"op": "const", "value": value, "bits": format!("{:016x}", value.to_bits())})
            }
            E::Op(name, args) => {
                let args: Vec<usize> = args.iter().map(|a| self.lower(a)).collect();
                *self.counts.entry((*name).to_owned()).or_insert(0) += 1;
                json!({"op": name, "args": args})
            }
        };
        self.instructions.push(instruction);
        self.instructions.len() - 1
    }
}

/// One output: name, row labels, column labels (none for a column) and the
/// entries `(row, col, expression)` in column-major order.
type Output = (
    &'static str,
    Vec<&'static str>,
    Vec<&'static str>,
    Vec<(usize, usize, E)>,
);

/// An IR of one function `f` of `x: [u, v, w, phi]`, `n: [n1, n2]` and the
/// parameter `params: [m, k, c]`.
fn model(outputs: &[Output]) -> dronegen_emit::Ir {
    let mut lowering = Lowering {
        instructions: Vec::new(),
        counts: BTreeMap::new(),
    };
    let mut outputs_json = Vec::new();
    for (name, rows, cols, entries) in outputs {
        let nonzeros: Vec<Value> = entries
            .iter()
            .map(|(row, col, e)| json!({"row": row, "col": col, "value": lowering.lower(e)}))
            .collect();
        let mut output = json!({
            "name": name, "doc": format!("output {name}"), "rows": rows.len(),
            "cols": cols.len().max(1), "row_labels": rows, "nonzeros": nonzeros,
        });
        if !cols.is_empty() {
            output["col_labels"] = json!(cols);
        }
        outputs_json.push(output);
    }
    let vector = |name: &str, kind: &str, labels: &[&str]| {
        let mut v = json!({
            "name": name, "doc": name, "kind": kind, "labels": labels,
            "units": vec!["-"; labels.len()], "entry_docs": labels,
            "constraints": vec!["free"; labels.len()],
            "samples": vec![json!({"uniform": [-1.0, 1.0]}); labels.len()],
        });
        if kind == "parameter" {
            v["defaults"] = json!(vec![1.0; labels.len()]);
        }
        v
    };
    let ir = json!({
        "format": "dronegen-ir", "version": 3, "generator": "test", "casadi_version": "0",
        "model": "toy", "doc": ["A toy model."],
        "vectors": [
            vector("state", "per_call", &["u", "v", "w", "phi"]),
            vector("speeds", "per_call", &["n1", "n2"]),
            vector("params", "parameter", &["m", "k", "c"]),
        ],
        "constants": [],
        "functions": [{
            "name": "f", "doc": ["A toy function."],
            "inputs": [
                {"name": "x", "vector": "state"},
                {"name": "n", "vector": "speeds"},
                {"name": "params", "vector": "params"},
            ],
            "outputs": outputs_json,
            "instructions": lowering.instructions,
            "op_counts": {"total": lowering.counts.values().sum::<usize>(), "by_op": lowering.counts},
        }],
    });
    dronegen_emit::parse(&ir.to_string(), "toy.json").unwrap_or_else(|e| panic!("{e}"))
}

/// The toy model; with `edited`, each thrust has one more term (`c*w^3`),
/// as the edit adds `CT2*a^3` to the rotor thrust.
fn toy(edited: bool) -> dronegen_emit::Ir {
    let [u, v, w, phi] = [0, 1, 2, 3].map(|i| E::In(0, i));
    let [n1, n2] = [0, 1].map(|i| E::In(1, i));
    let [m, k, c] = [0, 1, 2].map(|i| E::In(2, i));
    let thrust = |n: &E| {
        let polynomial = add(&unary("sq", n), &mul(&mul(&c, n), &w));
        let polynomial = if edited {
            add(
                &polynomial,
                &mul(&c, &op("constpow", &[w.clone(), E::Const(3.0)])),
            )
        } else {
            polynomial
        };
        mul(&k, &polynomial)
    };
    // d thrust / d n: the edit's term does not depend on n.
    let slope = |n: &E| mul(&k, &add(&unary("twice", n), &mul(&c, &w)));
    let rotation = mul(&unary("cos", &phi), &unary("sin", &phi));
    let attitude = add(&mul(&u, &v), &rotation);
    let lever = sub(&thrust(&n1), &thrust(&n2));
    let xdot = vec![
        (0, 0, sub(&mul(&v, &rotation), &div(&u, &m))),
        (
            1,
            0,
            sub(
                &div(&add(&thrust(&n1), &thrust(&n2)), &m),
                &mul(&w, &rotation),
            ),
        ),
        (2, 0, add(&mul(&lever, &lever), &div(&lever, &m))),
        (
            3,
            0,
            mul(&mul(&attitude, &attitude), &unary("neg", &attitude)),
        ),
    ];
    let a = vec![
        (1, 0, div(&slope(&n1), &m)),
        (
            2,
            0,
            add(
                &mul(&unary("twice", &lever), &slope(&n1)),
                &div(&slope(&n1), &m),
            ),
        ),
        (3, 0, unary("neg", &n1)),
        (1, 1, div(&slope(&n2), &m)),
        (
            2,
            1,
            op(
                "neg",
                &[add(
                    &mul(&unary("twice", &lever), &slope(&n2)),
                    &div(&slope(&n2), &m),
                )],
            ),
        ),
        (3, 1, E::Const(0.5)),
    ];
    model(&[
        ("xdot", vec!["u", "v", "w", "phi"], vec![], xdot),
        ("A", vec!["u", "v", "w", "phi"], vec!["n1", "n2"], a),
    ])
}

/// The view's entries by label: each entry line with the indented lines of
/// its definitions.
fn entries(view: &str) -> BTreeMap<String, Vec<String>> {
    let mut entries: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut current: Option<String> = None;
    let mut in_outputs = false;
    for line in view.lines() {
        if line.is_empty() {
            in_outputs = true;
            current = None;
            continue;
        }
        if !in_outputs {
            continue;
        }
        if line.starts_with("    ") {
            let label = current.clone().expect("a definition follows an entry");
            entries.entry(label).or_default().push(line.to_owned());
        } else if let Some((label, _)) = line.split_once(" = ") {
            current = Some(label.to_owned());
            entries.insert(label.to_owned(), vec![line.to_owned()]);
        }
    }
    entries
}

#[test]
fn an_edit_changes_exactly_the_entries_that_use_it() {
    let before = dronegen_emit::symbolic(&toy(false), "f").expect("f exists");
    let after = dronegen_emit::symbolic(&toy(true), "f").expect("f exists");
    let (before, after) = (entries(&before), entries(&after));
    assert_eq!(
        before.keys().collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>()
    );
    let changed: BTreeSet<&str> = before
        .iter()
        .filter(|(label, lines)| after.get(*label) != Some(lines))
        .map(|(label, _)| label.as_str())
        .collect();
    // The thrusts enter xdot[v] and, through the lever, xdot[w] and A[w, *];
    // A[v, *] is the derivative by the speeds, which the new term does not
    // have; xdot[u], xdot[phi] and A[phi, *] never see a thrust.
    let expected: BTreeSet<&str> = ["xdot[v]", "xdot[w]", "A[w, n1]", "A[w, n2]"].into();
    assert_eq!(changed, expected, "before: {before:#?}\nafter: {after:#?}");
    // Each changed entry changes by a few lines: its own and the definitions
    // that hold the edit, never a renaming of the rest.
    for label in changed {
        let (old, new) = (&before[label], &after[label]);
        let removed = old.iter().filter(|line| !new.contains(line)).count();
        let added = new.iter().filter(|line| !old.contains(line)).count();
        assert!(removed + added <= 4, "{label}: {old:#?} -> {new:#?}");
    }
    // The repeated lever is named in the entries that repeat it.
    assert!(before["xdot[w]"].len() > 1, "{:#?}", before["xdot[w]"]);
    assert!(before["xdot[phi]"].len() > 1, "{:#?}", before["xdot[phi]"]);
}

#[test]
fn the_view_header_names_the_function_inputs_and_counts() {
    let view = dronegen_emit::symbolic(&toy(false), "f").expect("f exists");
    let head: Vec<&str> = view.lines().take(5).collect();
    assert_eq!(
        head,
        [
            "toy::f",
            "  A toy function.",
            "inputs:",
            "  x: u v w phi",
            "  n: n1 n2",
        ]
    );
    assert!(view.contains("\n  params (parameter): m k c\n"), "{view}");
    assert!(view.contains("\nops as derived: total "), "{view}");
    assert!(view.contains("\nops per call, optimized: total "), "{view}");
    assert!(view.contains("\nA[phi, n2] = 0.5\n"), "{view}");
    assert!(view.contains("\nA[phi, n1] = -n1\n"), "{view}");
    let err = dronegen_emit::symbolic(&toy(false), "g").expect_err("no function g");
    assert_eq!(err.kind(), dronegen_emit::ErrorKind::UnknownFunction);
}

/// A random program over `x: [u, v, w, phi]` as nodes `(op, operands)`,
/// operands earlier nodes or inputs (`None` operands are inputs, by index).
#[derive(Clone, Debug)]
struct Program {
    nodes: Vec<(&'static str, Vec<usize>)>,
    outputs: Vec<usize>,
}

const UNARY: &[&str] = &["sin", "cos", "neg", "sq", "twice", "sqrt"];
const BINARY: &[&str] = &["add", "sub", "mul", "div"];

/// Node ids: 0..4 are the inputs, then the program's nodes.
fn program() -> impl Strategy<Value = Program> {
    let node = (0usize..10, any::<u32>(), any::<u32>());
    (
        prop::collection::vec(node, 4..40),
        prop::collection::vec(any::<u32>(), 1..8),
    )
        .prop_map(|(raw, outputs)| {
            let mut nodes = Vec::new();
            for (kind, a, b) in raw {
                let available = 4 + nodes.len();
                // Operands lean to recent nodes, so expressions nest.
                let pick = |r: u32| available - 1 - (r as usize % available.min(6));
                let far = |r: u32| r as usize % available;
                let node = if kind < UNARY.len() {
                    (UNARY[kind], vec![pick(a)])
                } else {
                    (BINARY[kind % BINARY.len()], vec![pick(a), far(b)])
                };
                nodes.push(node);
            }
            let total = 4 + nodes.len();
            let outputs = outputs
                .iter()
                .map(|&r| 4 + r as usize % (total - 4))
                .collect();
            Program { nodes, outputs }
        })
}

/// The IR of `program`, with node `wrapped` (if any) replaced by
/// `sin(node)` for all its users: inserted right after it, so every later
/// value id moves.
fn program_ir(program: &Program, wrapped: Option<usize>) -> dronegen_emit::Ir {
    let mut instructions: Vec<Value> = (0..4)
        .map(|i| json!({"op": "input", "input": 0, "index": i}))
        .collect();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    // The instruction id of each node as its users see it.
    let mut ids: Vec<usize> = (0..4).collect();
    for (offset, (name, args)) in program.nodes.iter().enumerate() {
        let args: Vec<usize> = args.iter().map(|&a| ids[a]).collect();
        instructions.push(json!({"op": name, "args": args}));
        *counts.entry((*name).to_owned()).or_insert(0) += 1;
        let mut id = instructions.len() - 1;
        if wrapped == Some(4 + offset) {
            instructions.push(json!({"op": "sin", "args": [id]}));
            *counts.entry("sin".to_owned()).or_insert(0) += 1;
            id += 1;
        }
        ids.push(id);
    }
    let nonzeros: Vec<Value> = program
        .outputs
        .iter()
        .enumerate()
        .map(|(row, &node)| json!({"row": row, "col": 0, "value": ids[node]}))
        .collect();
    let ir = json!({
        "format": "dronegen-ir", "version": 3, "generator": "test", "casadi_version": "0",
        "model": "random", "doc": ["Random."],
        "vectors": [{"name": "state", "doc": "x", "kind": "per_call",
                     "labels": ["u", "v", "w", "phi"], "units": ["-", "-", "-", "-"],
                     "entry_docs": ["u", "v", "w", "phi"],
                     "constraints": ["free", "free", "free", "free"],
                     "samples": [{"uniform": [-1.0, 1.0]}, {"uniform": [-1.0, 1.0]},
                                 {"uniform": [-1.0, 1.0]}, {"uniform": [-1.0, 1.0]}]}],
        "constants": [],
        "functions": [{
            "name": "f", "doc": ["Random."],
            "inputs": [{"name": "x", "vector": "state"}],
            "outputs": [{"name": "y", "doc": "y", "rows": nonzeros.len(), "cols": 1, "nonzeros": nonzeros}],
            "instructions": instructions,
            "op_counts": {"total": counts.values().sum::<usize>(), "by_op": counts},
        }],
    });
    dronegen_emit::parse(&ir.to_string(), "random.json").unwrap_or_else(|e| panic!("{e}"))
}

/// Whether `node` is in the expression of `root`.
fn uses(program: &Program, root: usize, node: usize) -> bool {
    let mut stack = vec![root];
    let mut seen = BTreeSet::new();
    while let Some(id) = stack.pop() {
        if id == node {
            return true;
        }
        if id >= 4 && seen.insert(id) {
            stack.extend(program.nodes[id - 4].1.iter().copied());
        }
    }
    false
}

proptest! {
    /// Wrapping one subexpression in `sin` changes the entries that use it
    /// and leaves the text of every other entry as it was.
    #[test]
    fn only_the_entries_using_an_edited_subexpression_change(
        program in program(),
        pick in any::<u32>(),
    ) {
        let node = 4 + pick as usize % program.nodes.len();
        let before = entries(&dronegen_emit::symbolic(&program_ir(&program, None), "f").expect("f"));
        let after = entries(&dronegen_emit::symbolic(&program_ir(&program, Some(node)), "f").expect("f"));
        for (row, &root) in program.outputs.iter().enumerate() {
            let label = format!("y[{row}]");
            let (old, new) = (&before[&label], &after[&label]);
            if uses(&program, root, node) {
                prop_assert_ne!(old, new, "{} uses node {}", label, node);
            } else {
                prop_assert_eq!(old, new, "{} does not use node {}", label, node);
            }
        }
    }
}
