//! Adversarial but valid IR: deep chains, values shared by exponentially
//! many paths, wide sums, many outputs of one value, extreme constants and
//! every op, each through `parse`, `emit` (every optimization level),
//! `emit_function`, `listing`, `symbolic`, `evaluate` and the optimizer.
//! None may panic, overflow the stack or take super-linear time; where it
//! is cheap, the optimized program is checked against the bound of
//! `opt::enclose` at one point.
//!
//! Each case takes well under two seconds in the test profile.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use dronegen_emit::opt::{self, Budget, Options};
use dronegen_emit::{EmitOptions, Optimization};

/// One function's instructions, built value by value.
#[derive(Default)]
struct Builder {
    instructions: Vec<Value>,
    /// The labels of each input vector, and whether it is a parameter.
    inputs: Vec<(usize, bool)>,
    outputs: Vec<Vec<usize>>,
}

impl Builder {
    fn push(&mut self, instruction: Value) -> usize {
        self.instructions.push(instruction);
        self.instructions.len() - 1
    }

    /// A new input vector of `len` entries (a parameter vector if
    /// `parameter`); returns its number.
    fn vector(&mut self, len: usize, parameter: bool) -> usize {
        self.inputs.push((len, parameter));
        self.inputs.len() - 1
    }

    fn input(&mut self, input: usize, index: usize) -> usize {
        self.push(json!({"op": "input", "input": input, "index": index}))
    }

    fn constant(&mut self, value: f64) -> usize {
        let bits = format!("{:016x}", value.to_bits());
        let value = serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number);
        self.push(json!({"op": "const", "value": value, "bits": bits}))
    }

    fn op(&mut self, op: &str, args: &[usize]) -> usize {
        self.push(json!({"op": op, "args": args}))
    }

    /// An output column reading `values`, one non-zero each.
    fn output(&mut self, values: Vec<usize>) {
        self.outputs.push(values);
    }

    /// The IR file of this one function, `f`.
    fn json(&self) -> Value {
        let mut by_op: BTreeMap<String, usize> = BTreeMap::new();
        for instruction in &self.instructions {
            let op = instruction["op"].as_str().unwrap_or_default();
            if op != "input" && op != "const" {
                *by_op.entry(op.to_owned()).or_insert(0) += 1;
            }
        }
        let total: usize = by_op.values().sum();
        let vectors: Vec<Value> = self
            .inputs
            .iter()
            .enumerate()
            .map(|(i, &(len, parameter))| {
                let labels: Vec<String> = (0..len).map(|k| format!("v{i}_{k}")).collect();
                let mut vector = json!({
                    "name": format!("vector{i}"),
                    "doc": "a vector",
                    "kind": if parameter { "parameter" } else { "per_call" },
                    "labels": labels,
                    "units": vec!["-"; len],
                    "entry_docs": vec!["An entry."; len],
                    "constraints": vec!["free"; len],
                    "samples": vec![json!({"uniform": [-1.0, 1.0]}); len],
                });
                if parameter {
                    vector["defaults"] = json!(vec![0.75; len]);
                }
                vector
            })
            .collect();
        let inputs: Vec<Value> = (0..self.inputs.len())
            .map(|i| json!({"name": format!("in{i}"), "vector": format!("vector{i}")}))
            .collect();
        let outputs: Vec<Value> = self
            .outputs
            .iter()
            .enumerate()
            .map(|(o, values)| {
                let nonzeros: Vec<Value> = values
                    .iter()
                    .enumerate()
                    .map(|(row, value)| json!({"row": row, "col": 0, "value": value}))
                    .collect();
                json!({
                    "name": format!("out{o}"), "doc": "an output",
                    "rows": values.len(), "cols": 1, "nonzeros": nonzeros,
                })
            })
            .collect();
        json!({
            "format": "dronegen-ir", "version": 3, "generator": "stress",
            "casadi_version": "3.8.2", "model": "stress", "doc": ["Stress."],
            "vectors": vectors, "constants": [],
            "functions": [{
                "name": "f", "doc": ["Stress."],
                "inputs": inputs, "outputs": outputs,
                "instructions": self.instructions,
                "op_counts": {"total": total, "by_op": by_op},
            }],
        })
    }
}

/// What to run on a case.
#[derive(Clone, Copy)]
struct Run {
    /// Also emit without optimization and with the exact passes only.
    all_levels: bool,
    /// Check the optimized values against the bound at one point.
    check_values: bool,
}

const EVERYTHING: Run = Run {
    all_levels: true,
    check_values: true,
};

/// Everything the library does with the case, timed.
fn exercise(name: &str, builder: &Builder, run: Run) {
    exercise_value(name, &builder.json(), run);
}

/// [`exercise`] on an IR file (function `f`), perhaps edited.
fn exercise_value(name: &str, value: &Value, run: Run) {
    let start = Instant::now();
    let text = value.to_string();
    let ir = dronegen_emit::parse(&text, "stress.json")
        .unwrap_or_else(|e| panic!("{name}: the case is not valid IR: {e}"));
    let mut times = vec![("parse", start.elapsed())];
    let lap = |what: &'static str, times: &mut Vec<(&str, Duration)>| {
        let total: Duration = times.iter().map(|(_, t)| *t).sum();
        times.push((what, start.elapsed().saturating_sub(total)));
    };
    let levels: &[Optimization] = if run.all_levels {
        &[Optimization::Full, Optimization::Exact, Optimization::None]
    } else {
        &[Optimization::Full]
    };
    for &optimization in levels {
        let options = EmitOptions {
            optimization,
            ..EmitOptions::default()
        };
        dronegen_emit::emit_with(&ir, &options)
            .unwrap_or_else(|e| panic!("{name}: emit ({optimization:?}): {e}"));
        lap("emit", &mut times);
    }
    dronegen_emit::symbolic(&ir, "f").unwrap_or_else(|e| panic!("{name}: symbolic: {e}"));
    lap("symbolic", &mut times);
    dronegen_emit::listing(&ir, "f").unwrap_or_else(|e| panic!("{name}: listing: {e}"));
    lap("listing", &mut times);

    let function = &ir.functions()[0];
    let inputs: Vec<Vec<f64>> = function
        .inputs()
        .iter()
        .map(|input| (0..input.len()).map(|k| 0.5 + 0.001 * k as f64).collect())
        .collect();
    let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
    let evaluated = dronegen_emit::evaluate(function, &slices)
        .unwrap_or_else(|e| panic!("{name}: evaluate: {e}"));
    lap("evaluate", &mut times);
    if run.check_values {
        let program = opt::from_function(function);
        let reference = opt::eval(&program, &slices);
        assert_eq!(reference.len(), evaluated.len(), "{name}");
        let options = Options::default();
        let split = opt::optimize(&program, &options);
        let optimized = split.eval(&slices);
        let bounds = opt::enclose(&program, &slices, &Budget::of(&options));
        for (o, (values, bounds)) in optimized.iter().zip(&bounds).enumerate() {
            for (k, (value, bound)) in values.iter().zip(bounds).enumerate() {
                assert!(
                    bound.contains(*value),
                    "{name}: out{o}[{k}]: optimized {value:e}, reference {:e}, bound {bound:?}",
                    reference[o][k]
                );
            }
        }
        lap("optimize and check", &mut times);
    }
    let total = start.elapsed();
    eprintln!("{name}: {total:?} {times:?}");
    // A guard against super-linear passes, not a speed claim (criterion
    // measures speed): generous for a loaded 2-core machine running the
    // debug-assertion build beside other test binaries; quadratic or
    // exponential time at these sizes is minutes to hours, far above.
    assert!(total < Duration::from_secs(90), "{name}: took {total:?}");
}

/// `x0 op x1 op ... ` as a left-leaning chain `n` deep, the inputs cycling.
fn chain(b: &mut Builder, op: &str, n: usize, inputs: usize) -> usize {
    let x = b.vector(inputs, false);
    let leaves: Vec<usize> = (0..inputs).map(|k| b.input(x, k)).collect();
    let mut last = leaves[0];
    for k in 1..n {
        last = b.op(op, &[last, leaves[k % inputs]]);
    }
    last
}

/// The depth of the deep chains (`STRESS_SCALE` multiplies the sizes, to
/// see how the time grows).
fn scale(n: usize) -> usize {
    let factor: f64 = std::env::var("STRESS_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    (n as f64 * factor) as usize
}

const BINARY: &[&str] = &[
    "add", "sub", "mul", "div", "pow", "atan2", "fmin", "fmax", "copysign", "hypot",
];
const UNARY: &[&str] = &[
    "neg", "sq", "twice", "inv", "sqrt", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan",
    "sinh", "cosh", "tanh", "fabs", "sign", "floor", "ceil",
];

#[test]
fn a_deep_chain_of_sums() {
    let mut b = Builder::default();
    let last = chain(&mut b, "add", scale(30_000), 4);
    b.output(vec![last]);
    exercise("sums", &b, EVERYTHING);
}

#[test]
fn a_chain_one_hundred_thousand_deep() {
    let mut b = Builder::default();
    let last = chain(&mut b, "mul", scale(100_000), 3);
    b.output(vec![last]);
    let run = Run {
        all_levels: false,
        check_values: false,
    };
    exercise("100,000 deep", &b, run);
}

#[test]
fn deep_chains_of_every_binary_op() {
    for op in BINARY {
        let mut b = Builder::default();
        let last = chain(&mut b, op, scale(5_000), 3);
        b.output(vec![last]);
        exercise(op, &b, EVERYTHING);
    }
}

#[test]
fn deep_chains_of_every_unary_op() {
    for op in UNARY {
        let mut b = Builder::default();
        let x = b.vector(1, false);
        let mut last = b.input(x, 0);
        for _ in 0..scale(4_000) {
            last = b.op(op, &[last]);
        }
        b.output(vec![last]);
        exercise(op, &b, EVERYTHING);
    }
}

#[test]
fn a_deep_chain_of_mixed_ops_and_constants() {
    let mut b = Builder::default();
    let x = b.vector(3, false);
    let p = b.vector(2, true);
    let leaves = [
        b.input(x, 0),
        b.input(x, 1),
        b.input(x, 2),
        b.input(p, 0),
        b.input(p, 1),
    ];
    let constants = [2.0, 0.5, -1.0, 3.0, 1e-3];
    let mut last = leaves[0];
    for k in 0..scale(15_000) {
        let other = if k % 3 == 0 {
            b.constant(constants[k % constants.len()])
        } else {
            leaves[k % leaves.len()]
        };
        last = match k % 7 {
            0 => b.op("mul", &[last, other]),
            1 => b.op("add", &[other, last]),
            2 => b.op("div", &[last, other]),
            3 => b.op("neg", &[last]),
            4 => b.op("sub", &[last, other]),
            5 => b.op("sin", &[last]),
            _ => {
                let exponent = b.constant([2.0, 3.0, 0.5, -1.0, 4.0][k % 5]);
                b.op("constpow", &[last, exponent])
            }
        };
    }
    b.output(vec![last]);
    exercise("mixed", &b, EVERYTHING);
}

/// `t_{k+1} = t_k op t_k` from `start`, `depth` deep: 2^depth paths from
/// the last value to the first.
fn doubling(b: &mut Builder, op: &str, start: usize, depth: usize) -> usize {
    let mut last = start;
    for _ in 0..depth {
        last = b.op(op, &[last, last]);
    }
    last
}

#[test]
fn shared_chains_with_exponentially_many_paths() {
    for op in BINARY {
        for below in ["sin", "cos", "tan", "neg", "sqrt"] {
            let mut b = Builder::default();
            let x = b.vector(1, false);
            let p = b.vector(1, true);
            let (x, p) = (b.input(x, 0), b.input(p, 0));
            let start = b.op("mul", &[x, p]);
            let start = b.op(below, &[start]);
            let last = doubling(&mut b, op, start, 200);
            let again = b.op(below, &[last]);
            let mixed = b.op("add", &[again, p]);
            b.output(vec![last, mixed]);
            exercise(&format!("{op} below {below}"), &b, EVERYTHING);
        }
    }
}

#[test]
fn a_fibonacci_dag() {
    // t_{k+2} = t_{k+1} op t_k: every value read twice, paths growing like
    // the Fibonacci numbers.
    for op in ["add", "mul", "sub", "div"] {
        let mut b = Builder::default();
        let x = b.vector(2, false);
        let p = b.vector(1, true);
        let (mut a, mut c) = (b.input(x, 0), b.input(x, 1));
        let p = b.input(p, 0);
        for k in 0..scale(5_000) {
            let next = b.op(op, &[c, a]);
            let next = if k % 10 == 0 {
                b.op("mul", &[next, p])
            } else {
                next
            };
            (a, c) = (c, next);
        }
        b.output(vec![c, a]);
        exercise(&format!("fibonacci {op}"), &b, EVERYTHING);
    }
}

#[test]
fn shared_chains_through_factors_and_parameters() {
    // t_{k+1} = t_k*x + t_k*y (a common factor), (t_k*p)*(t_k*q) (per-model
    // factors to gather), t_k/p + t_k/p (a shared divisor).
    for shape in 0..3 {
        let mut b = Builder::default();
        let x = b.vector(2, false);
        let p = b.vector(2, true);
        let (x, y) = (b.input(x, 0), b.input(x, 1));
        let (p, q) = (b.input(p, 0), b.input(p, 1));
        let mut last = b.op("sin", &[x]);
        for _ in 0..scale(200) {
            last = match shape {
                0 => {
                    let (a, c) = (b.op("mul", &[last, x]), b.op("mul", &[last, y]));
                    b.op("add", &[a, c])
                }
                1 => {
                    let (a, c) = (b.op("mul", &[last, p]), b.op("mul", &[last, q]));
                    b.op("mul", &[a, c])
                }
                _ => {
                    let (a, c) = (b.op("div", &[last, p]), b.op("div", &[last, q]));
                    let s = b.op("add", &[a, c]);
                    b.op("mul", &[s, y])
                }
            };
        }
        b.output(vec![last]);
        exercise(&format!("shared shape {shape}"), &b, EVERYTHING);
    }
}

/// `sum_k c_k * x_{k % n} * y`: `terms` products sharing the factor `y`.
fn wide_sum(b: &mut Builder, terms: usize, n: usize, parameter_factors: bool) -> usize {
    let x = b.vector(n + 1, false);
    let p = b.vector(n, true);
    let y = b.input(x, n);
    let xs: Vec<usize> = (0..n).map(|k| b.input(x, k)).collect();
    let ps: Vec<usize> = (0..n).map(|k| b.input(p, k)).collect();
    let mut sum = None;
    for k in 0..terms {
        let c = if parameter_factors {
            ps[(k * 7) % n]
        } else {
            b.constant(1.0 + k as f64 / 8.0)
        };
        let term = b.op("mul", &[c, xs[k % n]]);
        let term = b.op("mul", &[term, y]);
        sum = Some(match sum {
            None => term,
            Some(s) => b.op(if k % 5 == 0 { "sub" } else { "add" }, &[s, term]),
        });
    }
    sum.unwrap_or(y)
}

#[test]
fn a_sum_of_many_terms_with_a_common_factor() {
    // The common factors are taken out eight terms at a time, near the
    // bottom of the chain, one sweep after another up to the sweep limit
    // (linear, but 128 sweeps of the whole program): 1,000 terms, not more.
    for (n, parameter_factors) in [(1, false), (100, false), (1000, true), (7, true)] {
        let mut b = Builder::default();
        let terms = if parameter_factors { 10_000 } else { 1_000 };
        let sum = wide_sum(&mut b, scale(terms), n, parameter_factors);
        b.output(vec![sum]);
        exercise(&format!("wide sum {n} {parameter_factors}"), &b, EVERYTHING);
    }
}

#[test]
fn a_balanced_sum_of_many_terms() {
    let mut b = Builder::default();
    let n = scale(5_000);
    let x = b.vector(n, false);
    let p = b.vector(1, true);
    let p = b.input(p, 0);
    let y = b.input(x, 0);
    let mut level: Vec<usize> = (0..n)
        .map(|k| {
            let xk = b.input(x, k);
            let t = b.op("mul", &[xk, y]);
            b.op("div", &[t, p])
        })
        .collect();
    while level.len() > 1 {
        level = level
            .chunks(2)
            .map(|pair| match *pair {
                [a, c] => b.op("add", &[a, c]),
                [a] => a,
                _ => unreachable!(),
            })
            .collect();
    }
    b.output(vec![level[0]]);
    exercise("balanced sum", &b, EVERYTHING);
}

#[test]
fn many_outputs_reading_one_value() {
    let mut b = Builder::default();
    let x = b.vector(2, false);
    let p = b.vector(1, true);
    let (x0, x1) = (b.input(x, 0), b.input(x, 1));
    let p = b.input(p, 0);
    let s = b.op("sin", &[x0]);
    let c = b.op("cos", &[x0]);
    let t = b.op("mul", &[s, c]);
    let t = b.op("div", &[t, p]);
    let t = b.op("add", &[t, x1]);
    let n = scale(50_000);
    b.output(vec![t; n]);
    b.output(vec![p; n]);
    b.output(vec![x0; n]);
    exercise("one value, many outputs", &b, EVERYTHING);
}

#[test]
fn many_outputs_reading_distinct_values() {
    let mut b = Builder::default();
    let n = scale(3_000);
    let x = b.vector(3, false);
    let p = b.vector(2, true);
    let (x0, x1, x2) = (b.input(x, 0), b.input(x, 1), b.input(x, 2));
    let (p0, p1) = (b.input(p, 0), b.input(p, 1));
    let mut values = Vec::new();
    for k in 0..n {
        let c = b.constant(k as f64);
        let a = b.op("mul", &[x0, c]);
        let a = b.op(["sin", "cos", "tan"][k % 3], &[a]);
        let d = b.op("div", &[a, if k % 2 == 0 { p0 } else { p1 }]);
        let e = b.op("mul", &[d, x1]);
        values.push(b.op("add", &[e, x2]));
    }
    b.output(values.clone());
    values.reverse();
    b.output(values);
    exercise("distinct values, many outputs", &b, EVERYTHING);
}

#[test]
fn sines_and_cosines_of_many_inputs() {
    let mut b = Builder::default();
    let n = scale(10_000);
    let x = b.vector(n, false);
    let mut values = Vec::new();
    for k in 0..n {
        let xk = b.input(x, k);
        let s = b.op("sin", &[xk]);
        let c = b.op("cos", &[xk]);
        let t = b.op("tan", &[xk]);
        let u = b.op("mul", &[s, c]);
        values.push(b.op("add", &[u, t]));
    }
    b.output(values);
    exercise("sines and cosines of inputs", &b, EVERYTHING);
}

#[test]
fn sines_and_cosines_of_many_values() {
    let mut b = Builder::default();
    let n = scale(5_000);
    let x = b.vector(1, false);
    let x = b.input(x, 0);
    let mut values = Vec::new();
    for k in 0..n {
        let c = b.constant(1.0 + k as f64);
        let a = b.op("mul", &[x, c]);
        let s = b.op("sin", &[a]);
        let c = b.op("cos", &[a]);
        values.push(b.op("div", &[s, c]));
    }
    b.output(values);
    exercise("sines and cosines of values", &b, EVERYTHING);
}

#[test]
fn many_input_vectors() {
    let mut b = Builder::default();
    let n = scale(1_500);
    let mut sum = None;
    for k in 0..n {
        let v = b.vector(2, k % 2 == 1);
        let (a, c) = (b.input(v, 0), b.input(v, 1));
        let s = b.op("sin", &[a]);
        let t = b.op("mul", &[s, c]);
        sum = Some(match sum {
            None => t,
            Some(s) => b.op("add", &[s, t]),
        });
    }
    b.output(vec![sum.unwrap_or(0)]);
    exercise("many input vectors", &b, EVERYTHING);
}

#[test]
fn long_vectors_with_distinct_defaults_and_tables() {
    let mut b = Builder::default();
    let n = scale(5_000);
    let x = b.vector(n, false);
    let p = b.vector(n, true);
    let mut values = Vec::new();
    for k in 0..n {
        let (a, c) = (b.input(x, k), b.input(p, k));
        let d = b.constant(k as f64 + 0.25);
        let t = b.op("mul", &[a, c]);
        values.push(b.op("add", &[t, d]));
    }
    b.output(values);
    let mut value = b.json();
    let defaults: Vec<f64> = (0..n).map(|k| 1.0 + k as f64 / 3.0).collect();
    value["vectors"][1]["defaults"] = json!(defaults);
    let rows: Vec<Vec<f64>> = (0..n).map(|k| vec![k as f64 / 7.0, -(k as f64)]).collect();
    value["constants"] = json!([
        {"name": "table", "doc": "A table.", "vector": "vector1",
         "col_labels": ["a", "b"], "values": rows},
        {"name": "column", "doc": "A column.", "vector": "vector0",
         "col_labels": ["c"], "values": defaults.iter().map(|d| vec![d + 0.5]).collect::<Vec<_>>()},
    ]);
    exercise_value("distinct defaults and tables", &value, EVERYTHING);
}

#[test]
fn large_sparse_and_dense_matrices() {
    let mut b = Builder::default();
    let x = b.vector(2, false);
    let p = b.vector(1, true);
    let (x0, x1, p) = (b.input(x, 0), b.input(x, 1), b.input(p, 0));
    let s = b.op("mul", &[x0, p]);
    let s = b.op("sin", &[s]);
    let t = b.op("add", &[s, x1]);
    b.output(vec![t]);
    b.output(vec![t]);
    let mut value = b.json();
    // 1024 x 256, two non-zeros (every zero is written out: a 2^20-entry
    // output, the format's largest, takes seconds); 128 x 128 with every
    // entry.
    let outputs = &mut value["functions"][0]["outputs"];
    outputs[0]["rows"] = json!(1024);
    outputs[0]["cols"] = json!(256);
    outputs[0]["nonzeros"] = json!([
        {"row": 3, "col": 0, "value": t},
        {"row": 1023, "col": 255, "value": s},
    ]);
    let n = scale(128);
    outputs[1]["rows"] = json!(n);
    outputs[1]["cols"] = json!(n);
    let dense: Vec<Value> = (0..n * n)
        .map(|k| {
            let value = [t, s, p, x0][k % 4];
            json!({"row": k % n, "col": k / n, "value": value})
        })
        .collect();
    outputs[1]["nonzeros"] = json!(dense);
    exercise_value("large matrices", &value, EVERYTHING);
}

/// Constants at the edges of `f64`, and special values.
const EDGES: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    2.0,
    0.5,
    3.0,
    4.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e300,
    1e-300,
    0.1,
    9007199254740993.0,
];

#[test]
fn every_op_on_extreme_constants() {
    // Each op on every pair of edge constants (folded away), and on an
    // input with each constant (kept), the results summed into outputs.
    let mut b = Builder::default();
    let x = b.vector(1, false);
    let p = b.vector(1, true);
    let (x, p) = (b.input(x, 0), b.input(p, 0));
    let constants: Vec<usize> = EDGES.iter().map(|&c| b.constant(c)).collect();
    let mut folded = Vec::new();
    let mut kept = Vec::new();
    for op in UNARY {
        for &c in &constants {
            folded.push(b.op(op, &[c]));
        }
        kept.push(b.op(op, &[x]));
        kept.push(b.op(op, &[p]));
    }
    for op in BINARY.iter().chain(&["constpow"]) {
        for &c in &constants {
            if *op != "constpow" {
                for &d in &constants {
                    folded.push(b.op(op, &[c, d]));
                }
                kept.push(b.op(op, &[c, x]));
                kept.push(b.op(op, &[p, c]));
            }
            kept.push(b.op(op, &[x, c]));
            let scaled = b.op("mul", &[x, p]);
            kept.push(b.op(op, &[scaled, c]));
        }
    }
    b.output(folded);
    b.output(kept);
    exercise("extreme constants", &b, EVERYTHING);
}

#[test]
fn deep_chains_of_constants_fold() {
    // A chain that folds to one constant, another that overflows to
    // infinity and then NaN, and a parameter-only chain (all prepared).
    let mut b = Builder::default();
    let x = b.vector(1, false);
    let p = b.vector(1, true);
    let (x, p) = (b.input(x, 0), b.input(p, 0));
    let (mut c, mut big, mut q) = (b.constant(1.0), b.constant(1.5), p);
    let two = b.constant(2.0);
    for k in 0..scale(15_000) {
        let other = b.constant((k % 7) as f64 + 0.5);
        c = b.op(["add", "mul", "sub", "div"][k % 4], &[c, other]);
        big = match k % 3 {
            0 => b.op("mul", &[big, big]),
            1 => b.op("sq", &[big]),
            _ => b.op("add", &[big, big]),
        };
        q = match k % 4 {
            3 => b.op("sin", &[q]),
            r => b.op(["mul", "add", "div"][r], &[q, two]),
        };
    }
    let y = b.op("mul", &[q, x]);
    b.output(vec![c, big, q, y]);
    exercise("constant chains", &b, EVERYTHING);
}
