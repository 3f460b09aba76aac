//! The optimizer on the committed quadrotor IR, the inputs the IR declares
//! parameters as the parameter input: operation counts per call as the
//! emitter's passes are added (printed with `--nocapture`, asserted relative
//! to the IR's own counts), and the optimized split within the stated bound
//! of the unoptimized program at varied states, controls and airframes.

use dronegen_emit::Ir;
use dronegen_emit::ir::{Sample, VectorKind};
use dronegen_emit::opt::{
    self, Budget, Counts, Node, Options, PASSES, Program, Split, enclose, from_function,
    sin_cos_pairs,
};

const QUADROTOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../generated/ir/quadrotor.json"
);

fn load() -> Option<Ir> {
    let json = std::fs::read_to_string(QUADROTOR).ok()?;
    Some(dronegen_emit::parse(&json, "generated/ir/quadrotor.json").expect("the IR is valid"))
}

/// The default airframe: the defaults and sampling ranges the IR declares
/// for the quadrotor's parameter vector.
fn airframe(ir: &Ir) -> (Vec<f64>, Vec<Sample>) {
    let function = ir.function("dynamics").expect("the function exists");
    let params = function
        .inputs()
        .iter()
        .map(|input| input.vector())
        .find(|vector| vector.kind() == VectorKind::Parameter)
        .expect("a parameter input");
    let defaults = params.defaults().expect("parameters have defaults");
    (defaults.to_vec(), params.samples().to_vec())
}

struct Xorshift(u64);

impl Xorshift {
    /// Uniform in `[low, high)`.
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        low + (high - low) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Varied points: attitudes within +-1.4 rad of level (away from the
/// pitch singularity of Euler angles), speeds, rates, rotor speeds, and
/// airframes around the default: each parameter scaled by 0.8 to 1.25, and
/// one whose default is 0 (a product of inertia, the inflow terms of the
/// rotor polynomials) drawn from its declared sampling range, so that no
/// term is zero.
fn points(ir: &Ir, count: usize) -> Vec<[Vec<f64>; 3]> {
    let (defaults, samples) = airframe(ir);
    let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15);
    (0..count)
        .map(|_| {
            let mut x = Vec::with_capacity(12);
            for _ in 0..3 {
                x.push(rng.uniform(-50.0, 50.0));
            }
            for _ in 0..3 {
                x.push(rng.uniform(-1.4, 1.4));
            }
            for _ in 0..3 {
                x.push(rng.uniform(-15.0, 15.0));
            }
            for _ in 0..3 {
                x.push(rng.uniform(-6.0, 6.0));
            }
            let u: Vec<f64> = (0..4).map(|_| rng.uniform(20.0, 180.0)).collect();
            let params: Vec<f64> = defaults
                .iter()
                .zip(&samples)
                .map(|(&p, sample)| {
                    if p == 0.0 {
                        let [low, high] = sample.bounds();
                        rng.uniform(low, high)
                    } else {
                        p * rng.uniform(0.8, 1.25)
                    }
                })
                .collect();
            [x, u, params]
        })
        .collect()
}

/// Distance in units in the last place (0 for equal bits).
fn ulps(a: f64, b: f64) -> u64 {
    let ordered = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    ordered(a).abs_diff(ordered(b))
}

struct Report {
    name: String,
    ir_total: usize,
    stages: Vec<(String, Counts)>,
    split: Split,
}

/// The rounding-changing passes of [`opt::optimize`] ([`PASSES`]), added
/// one after the other to the exact ones (which always run): the emitter's
/// own pipeline, in its own order, with more of it switched on at each
/// stage.
fn stages() -> Vec<(String, Options)> {
    let mut options = Options::exact();
    let mut stages = vec![("exact passes".to_owned(), options)];
    for (k, pass) in PASSES.iter().enumerate() {
        options = options.with(*pass);
        let all = if k + 1 == PASSES.len() { " (all)" } else { "" };
        stages.push((format!("+ {}{all}", pass.label()), options));
    }
    assert_eq!(options, Options::default(), "every pass is in a stage");
    stages
}

fn report(ir: &Ir, name: &str) -> (Program, Report) {
    let function = ir.function(name).expect("the function exists");
    let program = from_function(function);
    let split = opt::optimize(&program, &Options::default());
    let mut stages = vec![("lowered".to_owned(), Counts::of(&program))];
    for (stage, options) in stages_of(&program) {
        stages.push((stage, options));
    }
    stages.push(("all passes, prepare".to_owned(), Counts::of(&split.prepare)));
    let report = Report {
        name: name.to_owned(),
        ir_total: function.op_counts().total,
        stages,
        split,
    };
    (program, report)
}

/// Per-call counts of `program` after each of [`stages`].
fn stages_of(program: &Program) -> Vec<(String, Counts)> {
    stages()
        .into_iter()
        .map(|(stage, options)| {
            let counts = Counts::of(&opt::optimize(program, &options).per_call);
            (stage, counts)
        })
        .collect()
}

/// The distinct divisors of `program` and the distinct arguments of its
/// sines, cosines and tangents, after clean-up (so that a value computed
/// twice counts once).
fn divisors_and_angles(program: &Program) -> (usize, usize) {
    let cleaned = opt::cleanup(program);
    let (mut divisors, mut angles) = (Vec::new(), Vec::new());
    for node in cleaned.nodes() {
        match *node {
            Node::Div(_, d) | Node::Recip(d) => divisors.push(d),
            Node::Sin(a) | Node::Cos(a) => angles.push(a),
            Node::Call1(op, a) if op.name() == "tan" => angles.push(a),
            _ => {}
        }
    }
    for list in [&mut divisors, &mut angles] {
        list.sort_unstable();
        list.dedup();
    }
    (divisors.len(), angles.len())
}

fn print(report: &Report) {
    println!(
        "quadrotor::{} (IR op_counts total {}):",
        report.name, report.ir_total
    );
    println!(
        "  {:<24} {:>5} {:>4} {:>5} {:>4} {:>4} {:>4}",
        "stage (per call)", "total", "div", "recip", "tan", "sin", "cos"
    );
    for (stage, counts) in &report.stages {
        println!(
            "  {:<24} {:>5} {:>4} {:>5} {:>4} {:>4} {:>4}",
            stage,
            counts.total,
            counts.get("div"),
            counts.get("recip"),
            counts.get("tan"),
            counts.get("sin"),
            counts.get("cos")
        );
    }
    println!(
        "  prepared values: {}; sin/cos pairs per call: {}",
        report.split.prepared_len,
        sin_cos_pairs(&report.split.per_call).len()
    );
    println!("  per call: {}", Counts::of(&report.split.per_call));
}

#[test]
fn quadrotor_operation_counts_before_and_after() {
    let Some(ir) = load() else {
        eprintln!("{QUADROTOR} not present; skipped");
        return;
    };
    // Per function, bounds relative to the IR's own work, so that a model
    // edit moves them with it: lowering adds nothing; the exact passes never
    // add work; all passes save at least a tenth of what was derived
    // (they save 17 to 30 % on the quadrotor) and never do worse than the
    // exact ones; no division, no tangent per call; at most one reciprocal
    // per distinct divisor; every sine shares its angle with a cosine.
    for function in ir.functions().iter().filter(|f| f.inputs().len() == 3) {
        let name = function.name();
        let (program, report) = report(&ir, name);
        print(&report);
        let lowered = &report.stages[0].1;
        assert_eq!(
            lowered.total, report.ir_total,
            "{name}: lowering adds no work"
        );
        let exact = Counts::of(&opt::optimize(&program, &Options::exact()).per_call);
        let per_call = Counts::of(&report.split.per_call);
        assert!(
            exact.total <= report.ir_total,
            "{name}: exact passes per call {} > IR total {}",
            exact.total,
            report.ir_total
        );
        assert!(
            per_call.total <= exact.total,
            "{name}: all passes per call {} > exact passes {}",
            per_call.total,
            exact.total
        );
        assert!(
            10 * per_call.total <= 9 * report.ir_total,
            "{name}: all passes per call {per_call} is more than 90 % of the IR's {}",
            report.ir_total
        );
        assert_eq!(per_call.get("tan"), 0, "{name}");
        assert_eq!(per_call.get("div"), 0, "{name}: {per_call}");
        let (divisors, angles) = divisors_and_angles(&program);
        assert!(
            per_call.get("recip") <= divisors,
            "{name}: {} reciprocals per call for {divisors} distinct divisors",
            per_call.get("recip")
        );
        let pairs = sin_cos_pairs(&report.split.per_call).len();
        assert!(
            per_call.get("sin") == pairs && per_call.get("cos") == pairs && pairs <= angles,
            "{name}: sin {}, cos {}, {pairs} sin/cos pairs, {angles} angles",
            per_call.get("sin"),
            per_call.get("cos")
        );
        assert!(report.split.prepared_len > 0, "{name}: nothing prepared");
        assert!(
            report.split.prepared_len <= Counts::of(&report.split.prepare).total,
            "{name}: {} prepared values from {} operations",
            report.split.prepared_len,
            Counts::of(&report.split.prepare).total
        );
        // Optimizing is deterministic.
        assert_eq!(opt::optimize(&program, &Options::default()), report.split);
    }
}

#[test]
fn quadrotor_lowering_is_the_printers_arithmetic_bit_for_bit() {
    let Some(ir) = load() else {
        return;
    };
    for function in ir.functions().iter().filter(|f| f.inputs().len() == 3) {
        let program = from_function(function);
        for point in points(&ir, 20) {
            let slices: Vec<&[f64]> = point.iter().map(Vec::as_slice).collect();
            let dense = dronegen_emit::evaluate(function, &slices).expect("evaluates");
            let ours = opt::eval(&program, &slices);
            for (o, output) in function.outputs().iter().enumerate() {
                for (k, nonzero) in output.nonzeros().iter().enumerate() {
                    let want = dense[o][nonzero.row + nonzero.col * output.rows()];
                    assert_eq!(ours[o][k].to_bits(), want.to_bits(), "{}", function.name());
                }
            }
        }
    }
}

#[test]
fn quadrotor_optimized_split_is_within_the_bound() {
    let Some(ir) = load() else {
        return;
    };
    for function in ir.functions().iter().filter(|f| f.inputs().len() == 3) {
        let program = from_function(function);
        let exact = opt::optimize(&program, &Options::exact());
        let options = Options::default();
        let split = opt::optimize(&program, &options);
        let budget = Budget::of(&options);
        let (mut worst_ulps, mut worst_relative) = (0u64, 0f64);
        for point in points(&ir, 500) {
            let slices: Vec<&[f64]> = point.iter().map(Vec::as_slice).collect();
            let reference = opt::eval(&program, &slices);
            // Exact passes: every bit.
            assert_eq!(exact.eval(&slices), reference, "{}", function.name());
            let bounds = enclose(&program, &slices, &budget);
            let optimized = split.eval(&slices);
            for (o, (values, bounds)) in optimized.iter().zip(&bounds).enumerate() {
                // The scale of the output, for a relative error that a
                // cancelled entry does not make meaningless.
                let scale = reference[o].iter().fold(0f64, |m, v| m.max(v.abs()));
                for (k, (value, bound)) in values.iter().zip(bounds).enumerate() {
                    let want = reference[o][k];
                    assert!(
                        bound.contains(*value),
                        "{} output {o} entry {k}: {value:e} vs {want:e}, bound {bound:?}",
                        function.name()
                    );
                    worst_ulps = worst_ulps.max(ulps(*value, want));
                    if scale > 0.0 {
                        worst_relative = worst_relative.max((value - want).abs() / scale);
                    }
                }
            }
        }
        println!(
            "quadrotor::{}: at 500 points, worst difference {worst_ulps} ulp of the entry, \
             {:.2} u of the output's largest entry",
            function.name(),
            worst_relative / opt::UNIT_ROUNDOFF
        );
        // Far inside what the bound allows, as a sanity check of the bound's
        // use, not a claim: the bound is the claim.
        assert!(
            worst_relative < 64.0 * opt::UNIT_ROUNDOFF,
            "{}",
            function.name()
        );
    }
}

/// What each rounding-changing pass does to the numbers, added one after
/// the other, at 500 varied points: the share of entries with the
/// reference's bits, the 99th percentile and the largest difference in ulp
/// of the entry (large where the entry cancels: an entry far below the
/// terms it is summed from), and the largest difference in units of `u`
/// times the largest entry of its output. Printed with `--nocapture`
/// (docs/performance.md quotes it); asserted loosely, the bound is the
/// claim.
#[test]
fn rounding_effect_of_each_pass() {
    let Some(ir) = load() else {
        return;
    };
    let stages = stages();
    println!(
        "  {:<24} {:<24} {:>10} {:>8} {:>8} {:>10}",
        "function", "passes", "same bits", "p99 ulp", "max ulp", "max u*scale"
    );
    for function in ir.functions().iter().filter(|f| f.inputs().len() == 3) {
        let program = from_function(function);
        let points = points(&ir, 500);
        for (stage, options) in &stages {
            let split = opt::optimize(&program, options);
            let (mut differences, mut worst_scaled) = (Vec::new(), 0f64);
            for point in &points {
                let slices: Vec<&[f64]> = point.iter().map(Vec::as_slice).collect();
                let reference = opt::eval(&program, &slices);
                let optimized = split.eval(&slices);
                for (values, wants) in optimized.iter().zip(&reference) {
                    let scale = wants.iter().fold(0f64, |m, v| m.max(v.abs()));
                    for (value, want) in values.iter().zip(wants) {
                        differences.push(ulps(*value, *want));
                        if scale > 0.0 {
                            worst_scaled = worst_scaled.max((value - want).abs() / scale);
                        }
                    }
                }
            }
            differences.sort_unstable();
            let same = differences.iter().filter(|&&d| d == 0).count();
            let p99 = differences[differences.len() * 99 / 100];
            let max = differences.last().copied().unwrap_or(0);
            let worst_scaled = worst_scaled / opt::UNIT_ROUNDOFF;
            println!(
                "  {:<24} {:<24} {:>9.1}% {:>8} {:>8} {:>10.2}",
                function.name(),
                stage,
                100.0 * same as f64 / differences.len() as f64,
                p99,
                max,
                worst_scaled
            );
            if stage == "exact passes" {
                assert_eq!(same, differences.len(), "{}", function.name());
            }
            // Common factors (Horner form of the rotor polynomials, the
            // per-model scales multiplied into their terms) regroup the sums
            // that make the moments, which cancel: p99 26 ulp on `dynamics`,
            // 14.1u of the entries' scale at most.
            assert!(p99 <= 32, "{} {stage}: {p99}", function.name());
            assert!(
                worst_scaled < 64.0,
                "{} {stage}: {worst_scaled}",
                function.name()
            );
        }
    }
}
