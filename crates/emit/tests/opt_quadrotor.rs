//! The optimizer on the committed quadrotor IR, `params` (input 2) as the
//! parameter input: operation counts per call before and after each pass
//! (printed with `--nocapture`, asserted), and the optimized split within
//! the stated bound of the unoptimized program at varied states, controls
//! and airframes.

use dronegen_emit::Ir;
use dronegen_emit::opt::{
    self, Budget, Counts, Options, Program, Split, enclose, from_function, sin_cos_pairs,
};

const QUADROTOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../generated/ir/quadrotor.json"
);

fn load() -> Option<Ir> {
    let json = std::fs::read_to_string(QUADROTOR).ok()?;
    Some(dronegen_emit::parse(&json, "generated/ir/quadrotor.json").expect("the IR is valid"))
}

/// `x`, `u`, `params`: input 2 is fixed per model.
const PARAMETERS: [bool; 3] = [false, false, true];

/// The default airframe of docs/model.md, in `params` order.
const AIRFRAME: [f64; 17] = [
    1.2, 9.81, 0.0123, 0.0123, 0.0224, 0.0, 6.0e-5, 0.32, 0.254, 1.225, 0.11, 0.0, 0.0, 0.0072,
    0.0, 0.0, 0.22,
];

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
/// airframes around the default (with a product of inertia and thrust
/// coefficients that are not zero).
fn points(count: usize) -> Vec<[Vec<f64>; 3]> {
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
            let mut params: Vec<f64> = AIRFRAME
                .iter()
                .map(|&p| p * rng.uniform(0.8, 1.25))
                .collect();
            params[5] = rng.uniform(-0.001, 0.001);
            params[11] = rng.uniform(-0.1, 0.0);
            params[12] = rng.uniform(-0.1, 0.1);
            params[14] = rng.uniform(-0.01, 0.01);
            params[15] = rng.uniform(-0.01, 0.01);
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
    stages: Vec<(&'static str, Counts)>,
    split: Split,
}

fn report(ir: &Ir, name: &str) -> (Program, Report) {
    let function = ir.function(name).expect("the function exists");
    let program = from_function(function, &PARAMETERS);
    let cleaned = opt::cleanup(&program);
    let trig = opt::cleanup(&opt::tan_to_sin_cos(&cleaned));
    let divisions = opt::cleanup(&opt::reciprocals(&trig));
    let negations = opt::cleanup(&opt::negations_into_factors(&divisions));
    let products = opt::cleanup(&opt::reassociate_products(&negations));
    let distributed = opt::distribute_scales(&products);
    let factors = opt::cleanup(&opt::reassociate_products(&opt::common_factors(
        &distributed,
    )));
    let split = opt::optimize(&program, &Options::default());
    let exact = opt::optimize(&program, &Options::exact());
    let stages = vec![
        ("lowered", Counts::of(&program)),
        ("clean-up", Counts::of(&cleaned)),
        ("+ tan as sin/cos", Counts::of(&trig)),
        ("+ reciprocals", Counts::of(&divisions)),
        ("+ negations into factors", Counts::of(&negations)),
        ("+ products reassociated", Counts::of(&products)),
        ("+ scales distributed", Counts::of(&distributed)),
        ("+ common factors", Counts::of(&factors)),
        ("exact passes, per call", Counts::of(&exact.per_call)),
        ("all passes, per call", Counts::of(&split.per_call)),
        ("all passes, prepare", Counts::of(&split.prepare)),
    ];
    let report = Report {
        name: name.to_owned(),
        ir_total: function.op_counts().total,
        stages,
        split,
    };
    (program, report)
}

fn print(report: &Report) {
    println!(
        "quadrotor::{} (IR op_counts total {}):",
        report.name, report.ir_total
    );
    println!(
        "  {:<24} {:>5} {:>4} {:>5} {:>4} {:>4} {:>4}",
        "stage", "total", "div", "recip", "tan", "sin", "cos"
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
    // Per function, what the optimizer gave on the committed IR (IR op
    // counts 201, 398, 524), as upper bounds (per-call total, prepared
    // values), so a regression of the optimizer fails and an IR edit that
    // saves work does not.
    for (name, per_call_total, prepared) in [
        ("dynamics", 166, 20),
        ("jacobians", 279, 36),
        ("dynamics_and_jacobians", 383, 44),
    ] {
        let (program, report) = report(&ir, name);
        print(&report);
        let lowered = &report.stages[0].1;
        assert_eq!(
            lowered.total, report.ir_total,
            "{name}: lowering adds no work"
        );
        let per_call = Counts::of(&report.split.per_call);
        assert_eq!(per_call.get("tan"), 0, "{name}");
        assert_eq!(per_call.get("div"), 0, "{name}: {per_call}");
        // 1 / cos(theta), and in the Jacobians 1 / cos(theta)^2.
        assert!(per_call.get("recip") <= 2, "{name}: {per_call}");
        assert!(
            per_call.get("sin") <= 3 && per_call.get("cos") <= 3,
            "{name}"
        );
        assert_eq!(sin_cos_pairs(&report.split.per_call).len(), 3, "{name}");
        assert!(per_call.total <= per_call_total, "{name}: {per_call}");
        assert!(report.split.prepared_len <= prepared, "{name}");
        assert!(report.split.prepared_len > 0, "{name}");
        // Optimizing is deterministic.
        assert_eq!(opt::optimize(&program, &Options::default()), report.split);
    }
}

#[test]
fn quadrotor_lowering_is_the_printers_arithmetic_bit_for_bit() {
    let Some(ir) = load() else {
        return;
    };
    for function in ir.functions() {
        let program = from_function(function, &PARAMETERS);
        for point in points(20) {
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
    for function in ir.functions() {
        let program = from_function(function, &PARAMETERS);
        let exact = opt::optimize(&program, &Options::exact());
        let options = Options::default();
        let split = opt::optimize(&program, &options);
        let budget = Budget::of(&options);
        let (mut worst_ulps, mut worst_relative) = (0u64, 0f64);
        for point in points(500) {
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
    let exact = Options::exact();
    let reciprocals = Options {
        reciprocals: true,
        ..exact
    };
    let tangents = Options {
        tan_to_sin_cos: true,
        ..reciprocals
    };
    let products = Options {
        reassociate: true,
        ..tangents
    };
    let stages = [
        ("exact passes", exact),
        ("+ reciprocals", reciprocals),
        ("+ tan as sin/cos", tangents),
        ("+ products reassociated", products),
        ("+ common factors (all)", Options::default()),
    ];
    assert_eq!(
        Options {
            common_factors: true,
            ..products
        },
        Options::default()
    );
    println!(
        "  {:<24} {:<24} {:>10} {:>8} {:>8} {:>10}",
        "function", "passes", "same bits", "p99 ulp", "max ulp", "max u*scale"
    );
    for function in ir.functions() {
        let program = from_function(function, &PARAMETERS);
        let points = points(500);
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
            if *stage == "exact passes" {
                assert_eq!(same, differences.len(), "{}", function.name());
            }
            // Common factors (Horner form of the rotor polynomials, the
            // per-model scales multiplied into their terms) regroup the sums
            // that make the moments, which cancel: p99 24 ulp on `dynamics`,
            // 10.6u of the entries' scale at most (docs/performance.md).
            assert!(p99 <= 32, "{} {stage}: {p99}", function.name());
            assert!(
                worst_scaled < 64.0,
                "{} {stage}: {worst_scaled}",
                function.name()
            );
        }
    }
}
