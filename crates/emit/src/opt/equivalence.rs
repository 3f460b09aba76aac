//! Property tests: random programs (every node kind, parameter and per-call
//! inputs, shared subexpressions, patterns the clean-up rewrites, divisions
//! by values near zero, awkward constants and inputs) optimized and split
//! evaluate to the unoptimized values: bit for bit with the exact passes,
//! within [`enclose`]'s bound with all of them.
//!
//! 256 cases per property by default; `PROPTEST_CASES=100000` (proptest's
//! own variable) for the long campaign, best with `--release`.

use proptest::prelude::*;

use super::*;
use crate::ir::Op;

/// Constants the generator draws: signed zeros, units, powers of two (some
/// whose reciprocal is not a number), tiny and huge values, non-finite ones.
const CONSTANTS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    2.0,
    -2.0,
    0.5,
    0.25,
    4.0,
    -0.125,
    3.0,
    0.1,
    -7.5,
    1e-300,
    1e300,
    5e-324,
    8.98846567431158e307, // 2^1023
    2.2250738585072014e-308,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    std::f64::consts::FRAC_PI_2,
];

/// Input values beside the uniform ones.
const SPECIAL_INPUTS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    2.0,
    0.5,
    1e-310,
    -1e-320,
    1e-300,
    -1e-17,
    1e300,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    std::f64::consts::FRAC_PI_2,
    -std::f64::consts::PI,
];

/// How a recipe picks an operand among `n` earlier nodes: mostly recent
/// ones, so that chains form, sometimes any.
fn pick(choice: u32, n: usize) -> Id {
    let n = n.max(1);
    Id::new(if choice & 1 == 0 {
        let window = n.min(6);
        n - 1 - (choice as usize >> 1) % window
    } else {
        (choice as usize >> 1) % n
    })
}

#[derive(Clone, Debug)]
struct Recipe {
    kind: u8,
    a: u32,
    b: u32,
    c: u8,
}

fn recipe() -> impl Strategy<Value = Recipe> {
    (0u8..21, any::<u32>(), any::<u32>(), any::<u8>()).prop_map(|(kind, a, b, c)| Recipe {
        kind,
        a,
        b,
        c,
    })
}

/// A random well-formed program.
fn program() -> impl Strategy<Value = Program> {
    let inputs = prop::collection::vec((any::<bool>(), 1usize..4), 1..4);
    let recipes = prop::collection::vec(recipe(), 1..48);
    let outputs = prop::collection::vec(prop::collection::vec(any::<u32>(), 1..5), 1..4);
    (inputs, recipes, outputs)
        .prop_map(|(inputs, recipes, outputs)| build(&inputs, &recipes, &outputs))
}

fn build(inputs: &[(bool, usize)], recipes: &[Recipe], outputs: &[Vec<u32>]) -> Program {
    let kinds: Vec<InputKind> = inputs
        .iter()
        .map(|&(parameter, len)| {
            if parameter {
                InputKind::Parameter(len)
            } else {
                InputKind::PerCall(len)
            }
        })
        .collect();
    let mut nodes = NodeMap::new();
    nodes.push(Node::Input { input: 0, index: 0 });
    let input_node = |a: u32, b: u32| {
        let input = a as usize % kinds.len();
        let len = kinds.get(input).map_or(1, |k| k.len());
        Node::Input {
            input,
            index: b as usize % len,
        }
    };
    for r in recipes {
        let n = nodes.len();
        let (x, y) = (pick(r.a, n), pick(r.b, n));
        let constant = CONSTANTS[r.c as usize % CONSTANTS.len()];
        let mut push = |node: Node| nodes.push(node);
        match r.kind {
            0 => {
                push(input_node(r.a, r.b));
            }
            1 => {
                push(Node::constant(constant));
            }
            2 => {
                push(Node::Add(x, y));
            }
            3 => {
                push(Node::Sub(x, y));
            }
            4 => {
                push(Node::Mul(x, y));
            }
            5 => {
                push(Node::Div(x, y));
            }
            6 => {
                push(Node::Neg(x));
            }
            7 => {
                push(Node::Recip(x));
            }
            8 => {
                push(Node::Sin(x));
            }
            9 => {
                push(Node::Cos(x));
            }
            10 => {
                push(Node::Sign(x));
            }
            11 => {
                push(Node::Call1(
                    UNARY_CALLS[r.c as usize % UNARY_CALLS.len()],
                    x,
                ));
            }
            12 => {
                push(Node::Call2(
                    BINARY_CALLS[r.c as usize % BINARY_CALLS.len()],
                    x,
                    y,
                ));
            }
            13 => {
                // A copy of an earlier node: a shared subexpression to merge.
                let copy = nodes[x];
                nodes.push(copy);
            }
            14 => {
                // Division by a power of two or a unit.
                let k = [2.0, 0.5, -4.0, 1.0, -1.0, 2f64.powi(1023), 5e-324][r.c as usize % 7];
                let k = push(Node::constant(k));
                push(Node::Div(x, k));
            }
            15 => {
                // a - (-b), a + (-b), (-a) * (-b), -(-a).
                let minus_y = push(Node::Neg(y));
                match r.c % 4 {
                    0 => push(Node::Sub(x, minus_y)),
                    1 => push(Node::Add(x, minus_y)),
                    2 => {
                        let minus_x = push(Node::Neg(x));
                        push(Node::Mul(minus_x, minus_y))
                    }
                    _ => push(Node::Neg(minus_y)),
                };
            }
            16 => {
                // Units and constants on either side.
                let k = push(Node::constant([1.0, -1.0, 3.0][r.c as usize % 3]));
                if r.b & 1 == 0 {
                    push(Node::Mul(x, k));
                } else {
                    push(Node::Mul(k, x));
                }
            }
            17 => {
                // A tangent beside the sine or cosine of its angle.
                push(Node::Call1(Op::Tan, x));
                if r.c & 1 == 0 {
                    push(Node::Sin(x));
                } else {
                    push(Node::Cos(x));
                }
            }
            18 => {
                // A divisor near zero, shared by two divisions.
                let tiny = push(Node::constant([1e-300, 1e-310, 1e-17][r.c as usize % 3]));
                let d = push(Node::Mul(y, tiny));
                push(Node::Div(x, d));
                push(Node::Div(y, d));
            }
            19 => {
                // A negated product, to fold into a factor.
                let product = push(Node::Mul(x, y));
                push(Node::Neg(product));
            }
            _ => {
                // The same divisor twice.
                push(Node::Div(x, y));
                push(Node::Div(y, y));
            }
        }
    }
    let n = nodes.len();
    let outputs = outputs
        .iter()
        .map(|entries| {
            entries
                .iter()
                .map(|&choice| {
                    // Mostly the last values, which use the most.
                    Id::new(if choice % 3 == 0 {
                        choice as usize / 3 % n
                    } else {
                        n - 1 - (choice as usize / 3) % n.min(4)
                    })
                })
                .collect()
        })
        .collect();
    Program::new(nodes, outputs, kinds).expect("the generator builds valid programs")
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -3.0..3.0f64,
        1 => prop::sample::select(SPECIAL_INPUTS),
    ]
}

/// Input points: a pool of values per point, spread over the inputs.
fn points() -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(prop::collection::vec(value(), 12), 1..4)
}

fn inputs_at(program: &Program, pool: &[f64]) -> Vec<Vec<f64>> {
    let mut k = 0;
    program
        .inputs()
        .iter()
        .map(|kind| {
            (0..kind.len())
                .map(|_| {
                    k += 1;
                    pool.get((k - 1) % pool.len().max(1))
                        .copied()
                        .unwrap_or(0.0)
                })
                .collect()
        })
        .collect()
}

/// Checks the well-formedness and hoisting invariants of a split.
fn check_split(program: &Program, split: &Split) -> Result<(), TestCaseError> {
    prop_assert_eq!(split.prepare.check(), Ok(()));
    prop_assert_eq!(split.per_call.check(), Ok(()));
    prop_assert_eq!(split.prepare.outputs().len(), 1);
    prop_assert_eq!(split.prepare.outputs()[0].len(), split.prepared_len);
    prop_assert_eq!(split.per_call.outputs().len(), program.outputs().len());
    prop_assert!(split.prepare.inputs().iter().all(|k| k.is_parameter()));
    let prepared = split.prepared_input();
    for node in split.per_call.nodes() {
        if let Node::Input { input, .. } = *node {
            // Per-call code reads per-call inputs and prepared values only.
            prop_assert!(
                input == prepared || !program.inputs()[input].is_parameter(),
                "per-call code reads parameter input {}",
                input
            );
        }
    }
    // Everything per call depends on a per-call input or is a constant or a
    // prepared value.
    let fixed = split.per_call.parameter_only();
    for (id, node) in split.per_call.nodes().iter_enumerated() {
        let leaf = matches!(node, Node::Const(_) | Node::Input { .. });
        prop_assert!(
            leaf || !fixed[id],
            "per-call node {} ({:?}) is fixed per model",
            id,
            node
        );
    }
    Ok(())
}

fn check_within(
    program: &Program,
    split: &Split,
    pools: &[Vec<f64>],
    budget: &Budget,
) -> Result<usize, TestCaseError> {
    let mut exact = 0;
    for pool in pools {
        let inputs = inputs_at(program, pool);
        let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
        let reference = eval(program, &slices);
        let enclosures = enclose(program, &slices, budget);
        let optimized = split.eval(&slices);
        prop_assert_eq!(optimized.len(), reference.len());
        for (o, (got, bounds)) in optimized.iter().zip(&enclosures).enumerate() {
            prop_assert_eq!(got.len(), bounds.len());
            for (k, (value, bound)) in got.iter().zip(bounds).enumerate() {
                let want = reference[o][k];
                // The bound is sound for the reference itself.
                prop_assert!(
                    bound.contains(want),
                    "reference {} outside {:?}",
                    want,
                    bound
                );
                prop_assert!(
                    bound.contains(*value),
                    "output {}[{}] at {:?}: optimized {:e}, reference {:e}, bound {:?}\n{:?}\n{:?}",
                    o,
                    k,
                    inputs,
                    value,
                    want,
                    bound,
                    program.nodes(),
                    split.per_call.nodes()
                );
                exact += usize::from(bound.is_exact());
            }
        }
    }
    Ok(exact)
}

fn config() -> ProptestConfig {
    // `ProptestConfig::default()` honours `PROPTEST_CASES` (256 if unset).
    // No regression files in the source tree: a failure found here becomes
    // a named unit test of the pass or of the bound.
    ProptestConfig {
        max_shrink_iters: 4096,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// The exact passes and hoisting: the split computes the program's bits.
    #[test]
    fn exact_passes_preserve_every_bit(program in program(), pools in points()) {
        prop_assert_eq!(program.check(), Ok(()));
        let split = optimize(&program, &Options::exact());
        check_split(&program, &split)?;
        check_within(&program, &split, &pools, &Budget::EXACT)?;
    }

    /// All passes: within the stated bound.
    #[test]
    fn all_passes_stay_within_the_bound(program in program(), pools in points()) {
        let options = Options::default();
        let split = optimize(&program, &options);
        check_split(&program, &split)?;
        check_within(&program, &split, &pools, &Budget::of(&options))?;
        // Nothing left to rewrite.
        let counts = Counts::of(&split.per_call);
        prop_assert_eq!(counts.get("tan"), 0);
        prop_assert_eq!(optimize(&program, &options), split);
    }

    /// Each pass on its own, unsplit, and the split of the raw program.
    #[test]
    fn each_pass_alone(program in program(), pools in points()) {
        let unsplit = |p: Program| split(&p);
        let exact = Budget::EXACT;
        check_within(&program, &unsplit(cleanup(&program)), &pools, &exact)?;
        check_within(&program, &unsplit(prune(program.clone())), &pools, &exact)?;
        check_within(&program, &split(&program), &pools, &exact)?;
        let tan = Budget { tangent: TANGENT_BUDGET, ..exact };
        check_within(&program, &unsplit(negations_into_factors(&program)), &pools, &exact)?;
        check_within(&program, &unsplit(tan_to_sin_cos(&program)), &pools, &tan)?;
        let div = Budget { division: DIVISION_BUDGET, ..exact };
        check_within(&program, &unsplit(reciprocals(&program)), &pools, &div)?;
        let products = Budget { product: PRODUCT_BUDGET, ..exact };
        check_within(&program, &unsplit(reassociate_products(&program)), &pools, &products)?;
        let sums = Budget { sum: SUM_BUDGET, ..products };
        check_within(&program, &unsplit(common_factors(&program)), &pools, &sums)?;
    }
}

/// The generator reaches what the properties are about: every node kind,
/// merged duplicates, exact outputs and sites.
#[test]
fn the_generator_covers_every_node_kind() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let mut names = std::collections::BTreeSet::new();
    let (mut merged, mut nodes) = (0, 0);
    for _ in 0..200 {
        let Ok(tree) = program().new_tree(&mut runner) else {
            continue;
        };
        let p = tree.current();
        for node in p.nodes() {
            names.insert(node.name());
        }
        nodes += p.nodes().len();
        merged += p.nodes().len() - cleanup(&p).nodes().len();
    }
    for name in [
        "input", "const", "add", "sub", "mul", "div", "neg", "recip", "sin", "cos", "sign", "tan",
        "sqrt", "exp", "log", "pow", "atan2", "hypot", "copysign", "fmin", "floor",
    ] {
        assert!(names.contains(name), "{name} never generated");
    }
    assert!(merged * 10 > nodes, "{merged} of {nodes} removed");
}

/// The bound is no blanket: with every pass, most outputs that are not
/// exact have a finite, narrow enclosure that the check can fail.
#[test]
fn the_bound_is_mostly_narrow() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let budget = Budget::of(&Options::default());
    let (mut exact, mut narrow, mut wide) = (0, 0, 0);
    for _ in 0..500 {
        let (Ok(p), Ok(pools)) = (
            program().new_tree(&mut runner),
            points().new_tree(&mut runner),
        ) else {
            continue;
        };
        let (p, pools) = (p.current(), pools.current());
        for pool in &pools {
            let inputs = inputs_at(&p, pool);
            let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
            for e in enclose(&p, &slices, &budget).iter().flatten() {
                match *e {
                    Enclosure::Exact(_) => exact += 1,
                    Enclosure::Range { lo, hi, nan: false }
                        if lo.is_finite()
                            && hi.is_finite()
                            && hi - lo <= 1e-9 * lo.abs().max(hi.abs()).max(1e-300) =>
                    {
                        narrow += 1;
                    }
                    Enclosure::Range { .. } => wide += 1,
                }
            }
        }
    }
    eprintln!("exact {exact}, narrow {narrow}, wide or NaN {wide}");
    assert!(narrow > wide, "exact {exact}, narrow {narrow}, wide {wide}");
}
