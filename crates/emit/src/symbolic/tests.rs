//! The printer's rules (parentheses, negation, constants), naming
//! (repeats, names from the structure, depth), and the view's layout, on
//! small hand-written IRs.

use std::collections::BTreeMap;

use super::entry::Entry;
use super::infix::{MAX_DEPTH, constant};
use super::terms::{MIN_NAMED_OPS, Terms};
use super::*;

/// An IR with one function `f` of inputs `x: [a, b, c]` and `k: [s1]` (a
/// parameter, whose label looks like a local name, so names are `s_...`)
/// and one output entry per root in `roots`; `instructions` continue after
/// the four inputs (values 0..4 are `a`, `b`, `c`, `s1`).
fn ir(instructions: &[String], roots: &[usize]) -> Ir {
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for instruction in instructions {
        let value: serde_json::Value =
            serde_json::from_str(instruction).expect("an instruction is JSON");
        let op = value["op"].as_str().unwrap_or_default().to_owned();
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
  "format": "dronegen-ir", "version": 3, "generator": "test", "casadi_version": "0",
  "model": "m", "doc": ["A model."],
  "vectors": [
    {{"name": "x", "doc": "x", "kind": "per_call", "labels": ["a", "b", "c"],
      "units": ["-", "-", "-"], "entry_docs": ["a", "b", "c"],
      "constraints": ["free", "free", "free"],
      "samples": [{{"uniform": [-1.0, 1.0]}}, {{"uniform": [-1.0, 1.0]}}, {{"uniform": [-1.0, 1.0]}}]}},
    {{"name": "k", "doc": "k", "kind": "parameter", "labels": ["s1"],
      "units": ["-"], "entry_docs": ["s1"], "defaults": [1.0],
      "constraints": ["free"], "samples": [{{"uniform": [-1.0, 1.0]}}]}}
  ],
  "constants": [],
  "functions": [{{
    "name": "f", "doc": ["", "The function.", "More."],
    "inputs": [{{"name": "x", "vector": "x"}}, {{"name": "k", "vector": "k"}}],
    "outputs": [{{"name": "y", "doc": "out", "rows": {rows}, "cols": 1,
                 "nonzeros": [{nonzeros}]}}],
    "instructions": [
      {{"op": "input", "input": 0, "index": 0}}, {{"op": "input", "input": 0, "index": 1}},
      {{"op": "input", "input": 0, "index": 2}}, {{"op": "input", "input": 1, "index": 0}}
      {more}],
    "op_counts": {{"total": {total}, "by_op": {counts}}}
  }}]
}}"#,
        rows = roots.len(),
        nonzeros = nonzeros.join(", "),
        more = instructions
            .iter()
            .map(|i| format!(", {i}"))
            .collect::<String>(),
        counts = serde_json::to_string(&counts).expect("counts serialize"),
    );
    crate::parse(&json, "test.json").unwrap_or_else(|e| panic!("{e}"))
}

/// The printed entries `roots` of `f`.
fn entries(instructions: &[String], roots: &[usize]) -> Vec<Entry> {
    let ir = ir(instructions, roots);
    let function = &ir.functions[0];
    let terms = Terms::of(function);
    let prefix = name_prefix(function);
    roots
        .iter()
        .map(|&root| terms.entry(terms.value(root), &prefix))
        .collect()
}

/// The expression of entry `root`, which must name nothing.
fn expression(instructions: &[String], root: usize) -> String {
    let entry = entries(instructions, &[root]).remove(0);
    assert!(entry.bindings.is_empty(), "{entry:?}");
    entry.expression
}

/// The entry with its names replaced by `S1`, `S2`, ... in the order of its
/// definitions: the names' spelling is tested on its own.
fn normalized(entry: &Entry) -> (String, Vec<String>) {
    let mut expression = entry.expression.clone();
    let mut definitions: Vec<String> = entry.bindings.iter().map(|(_, d)| d.clone()).collect();
    // Longest names first, so that no name is replaced inside a longer one.
    let mut names: Vec<(usize, &String)> = entry
        .bindings
        .iter()
        .enumerate()
        .map(|(i, (name, _))| (i, name))
        .collect();
    names.sort_by_key(|(_, name)| std::cmp::Reverse(name.len()));
    for (i, name) in names {
        let placeholder = format!("S{}", i + 1);
        expression = expression.replace(name.as_str(), &placeholder);
        for definition in &mut definitions {
            *definition = definition.replace(name.as_str(), &placeholder);
        }
    }
    (expression, definitions)
}

fn op(name: &str, args: &[usize]) -> String {
    format!(r#"{{"op": "{name}", "args": {args:?}}}"#)
}

fn number(value: f64) -> String {
    format!(
        r#"{{"op": "const", "value": {value:?}, "bits": "{:016x}"}}"#,
        value.to_bits()
    )
}

#[test]
fn parentheses_follow_precedence_and_left_associativity() {
    // 4: a - b, 5: (a - b) - c, 6: b - c, 7: a - (b - c)
    let program = [
        op("sub", &[0, 1]),
        op("sub", &[4, 2]),
        op("sub", &[1, 2]),
        op("sub", &[0, 6]),
    ];
    assert_eq!(expression(&program, 5), "a - b - c");
    assert_eq!(expression(&program, 7), "a - (b - c)");

    // 4: a + b, 5: (a + b)*c, 6: a*b, 7: a*b + c, 8: c + a*b, 9: a/(a*b),
    // 10: (a*b)/c, 11: c*(a*b), 12: c + (a + b)
    let program = [
        op("add", &[0, 1]),
        op("mul", &[4, 2]),
        op("mul", &[0, 1]),
        op("add", &[6, 2]),
        op("add", &[2, 6]),
        op("div", &[0, 6]),
        op("div", &[6, 2]),
        op("mul", &[2, 6]),
        op("add", &[2, 4]),
    ];
    assert_eq!(expression(&program, 5), "(a + b)*c");
    assert_eq!(expression(&program, 7), "a*b + c");
    assert_eq!(expression(&program, 8), "c + a*b");
    assert_eq!(expression(&program, 9), "a/(a*b)");
    assert_eq!(expression(&program, 10), "a*b/c");
    assert_eq!(expression(&program, 11), "c*(a*b)");
    assert_eq!(expression(&program, 12), "c + (a + b)");

    // 4: a + b, then powers (which take atoms), twice, inv and calls.
    let program = [
        op("add", &[0, 1]),
        op("sq", &[4]),
        op("sq", &[0]),
        op("sq", &[6]),
        op("twice", &[4]),
        op("inv", &[6]),
        op("sin", &[4]),
        op("atan2", &[0, 4]),
        op("pow", &[0, 4]),
        op("mul", &[6, 1]),
    ];
    assert_eq!(expression(&program, 5), "(a + b)^2");
    assert_eq!(expression(&program, 7), "(a^2)^2");
    assert_eq!(expression(&program, 8), "2*(a + b)");
    assert_eq!(expression(&program, 9), "1/a^2");
    assert_eq!(expression(&program, 10), "sin(a + b)");
    assert_eq!(expression(&program, 11), "atan2(a, a + b)");
    assert_eq!(expression(&program, 12), "a^(a + b)");
    assert_eq!(expression(&program, 13), "a^2*b");
}

#[test]
fn negation_reads_as_written() {
    // 4: -a, 5: -a*b, 6: a*b, 7: -(a*b), 8: b*(-a), 9: c - (-a),
    // 10: -(-a), 11: (-a)^2, 12: a^2, 13: -(a^2), 14: c + (-a*b), 15: -a - b,
    // 16: c/(-a)
    let program = [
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
        op("div", &[2, 4]),
    ];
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
    assert_eq!(expression(&program, 16), "c/(-a)");
}

#[test]
fn constants_are_shortest_and_whole_numbers_bare() {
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
    for value in [0.1, 1.0 / 3.0, 1e-300, 6.0e-5, 1.225, -2.5e17, 12.0] {
        assert_eq!(constant(value).parse::<f64>().ok(), Some(value));
    }

    // 4: -0.5, 5: 3, 6: a*(-0.5), 7: -0.5*a, 8: a^3, 9: a^(-0.5),
    // 10: b - (-0.5)
    let program = [
        number(-0.5),
        number(3.0),
        op("mul", &[0, 4]),
        op("mul", &[4, 0]),
        op("constpow", &[0, 5]),
        op("constpow", &[0, 4]),
        op("sub", &[1, 4]),
    ];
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

/// 4: sin(a), 5: cos(b), 6: sin(a)*cos(b), 7: P = sin(a)*cos(b) + c (four
/// operations), 8: Q = P - b, 9: Q*P, 10: P*(Q*P), 11: 10 + Q, 12: P alone.
fn shared_program() -> Vec<String> {
    vec![
        op("sin", &[0]),
        op("cos", &[1]),
        op("mul", &[4, 5]),
        op("add", &[6, 2]),
        op("sub", &[7, 1]),
        op("mul", &[8, 7]),
        op("mul", &[7, 9]),
        op("add", &[10, 8]),
    ]
}

#[test]
fn a_repeated_subexpression_is_defined_once_under_the_entry() {
    let entries = entries(&shared_program(), &[9, 10, 11, 7]);
    // 9 = (P - b)*P: P is used twice (by Q and by the product), so named.
    assert_eq!(
        normalized(&entries[0]),
        (
            "(S1 - b)*S1".to_owned(),
            vec!["sin(a)*cos(b) + c".to_owned()]
        )
    );
    // 10 = P*((P - b)*P): P is still the only repeat.
    assert_eq!(
        normalized(&entries[1]),
        (
            "S1*((S1 - b)*S1)".to_owned(),
            vec!["sin(a)*cos(b) + c".to_owned()]
        )
    );
    // 11 = 10 + Q: now Q repeats too, and is defined in terms of P; the
    // definitions follow the first appearance.
    assert_eq!(
        normalized(&entries[2]),
        (
            "S1*(S2*S1) + S2".to_owned(),
            vec!["sin(a)*cos(b) + c".to_owned(), "S1 - b".to_owned()]
        )
    );
    // A subexpression used once is written out.
    assert_eq!(entries[3].expression, "sin(a)*cos(b) + c");
    assert!(entries[3].bindings.is_empty());
}

#[test]
fn a_name_is_the_subexpressions_own_in_every_entry() {
    let entries = entries(&shared_program(), &[9, 10, 11]);
    let name_of_p = |entry: &Entry| {
        entry
            .bindings
            .iter()
            .find(|(_, definition)| definition == "sin(a)*cos(b) + c")
            .map(|(name, _)| name.clone())
            .expect("P is named")
    };
    let name = name_of_p(&entries[0]);
    assert_eq!(name_of_p(&entries[1]), name);
    assert_eq!(name_of_p(&entries[2]), name);
    // `s`, then hex digits; here `s_` because an input is labelled `s1`.
    let digits = name.strip_prefix("s_").expect("the prefix");
    assert_eq!(digits.len(), 3, "{name}");
    assert!(digits.bytes().all(|b| b.is_ascii_hexdigit()), "{name}");
    // Adding the repeat Q to entry 11 left P's name alone.
    assert_ne!(entries[2].bindings[1].0, name);
}

#[test]
fn small_repeats_are_written_again() {
    // 4: cos(a), 5: cos(a)*cos(a), 6: a*b, 7: a*b + a*b, 8: 7 + cos(a),
    // 9: (a*b)^2 (two operations), 10: 9*9, 11: 10 + 9.
    let program = [
        op("cos", &[0]),
        op("mul", &[4, 4]),
        op("mul", &[0, 1]),
        op("add", &[6, 6]),
        op("add", &[7, 4]),
        op("sq", &[6]),
        op("mul", &[9, 9]),
        op("add", &[10, 9]),
    ];
    assert_eq!(expression(&program, 5), "cos(a)*cos(a)");
    assert_eq!(expression(&program, 8), "a*b + a*b + cos(a)");
    assert_eq!(expression(&program, 11), "(a*b)^2*(a*b)^2 + (a*b)^2");
    assert_eq!(MIN_NAMED_OPS, 4, "the cases above are below the threshold");
}

#[test]
fn equal_structure_is_one_term_whatever_its_value_ids() {
    // 4 and 5 are both sin(a) (the IR need not deduplicate), so 7 and 8,
    // 9 and 10 are equal too, and the product uses one term twice.
    let program = [
        op("sin", &[0]),
        op("sin", &[0]),
        op("cos", &[1]),
        op("mul", &[4, 6]),
        op("mul", &[5, 6]),
        op("add", &[7, 2]),
        op("add", &[8, 2]),
        op("mul", &[9, 10]),
    ];
    let entry = entries(&program, &[11]).remove(0);
    assert_eq!(
        normalized(&entry),
        ("S1*S1".to_owned(), vec!["sin(a)*cos(b) + c".to_owned()])
    );
}

#[test]
fn deep_nesting_is_named_not_recursed() {
    // A chain of 200 sums ((a + b) + b) + ... is cut into pieces of at most
    // MAX_DEPTH + 1 levels, each named once.
    let mut program = vec![op("add", &[0, 1])];
    for i in 0..199 {
        program.push(op("add", &[4 + i, 1]));
    }
    let entry = entries(&program, &[203]).remove(0);
    assert_eq!(entry.bindings.len(), 200 / (MAX_DEPTH + 1));
    let sums = entry.expression.matches(" + b").count()
        + entry
            .bindings
            .iter()
            .map(|(_, definition)| definition.matches(" + b").count())
            .sum::<usize>();
    assert_eq!(sums, 200);
}

#[test]
fn the_view_has_header_inputs_counts_and_labelled_entries() {
    let program = [op("sin", &[0]), op("mul", &[4, 3])];
    let ir = ir(&program, &[5, 2]);
    let compiled = Compiled::new(&ir.functions[0], crate::Optimization::Full);
    let view = function_view(&ir, &compiled);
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
