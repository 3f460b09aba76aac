//! The emitted code compiles warning-free with `rustc -D warnings`, its
//! literal test passes, and it computes exactly (bit for bit) what the
//! reference evaluator computes: both use the same lowering and, here, the
//! same `std` functions. The lane-wise variants (`F_lanes`) compute, lane
//! by lane, the bits of the same evaluator.
//!
//! Runs for the fixture and for each of the real IR files present in
//! `generated/ir/`.

use crate::common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use dronegen_emit::ir::VectorKind;
use dronegen_emit::opt;
use dronegen_emit::{EmitOptions, Ir, Optimization};

/// A `math` module with the libm names over `std`.
const MATH: &str = r#"
#[allow(dead_code)]
mod math {
    pub fn sqrt(x: f64) -> f64 { x.sqrt() }
    pub fn exp(x: f64) -> f64 { x.exp() }
    pub fn log(x: f64) -> f64 { x.ln() }
    pub fn sin(x: f64) -> f64 { x.sin() }
    pub fn cos(x: f64) -> f64 { x.cos() }
    pub fn tan(x: f64) -> f64 { x.tan() }
    pub fn asin(x: f64) -> f64 { x.asin() }
    pub fn acos(x: f64) -> f64 { x.acos() }
    pub fn atan(x: f64) -> f64 { x.atan() }
    pub fn sinh(x: f64) -> f64 { x.sinh() }
    pub fn cosh(x: f64) -> f64 { x.cosh() }
    pub fn tanh(x: f64) -> f64 { x.tanh() }
    pub fn fabs(x: f64) -> f64 { x.abs() }
    pub fn floor(x: f64) -> f64 { x.floor() }
    pub fn ceil(x: f64) -> f64 { x.ceil() }
    pub fn pow(x: f64, y: f64) -> f64 { x.powf(y) }
    pub fn atan2(y: f64, x: f64) -> f64 { y.atan2(x) }
    pub fn fmin(x: f64, y: f64) -> f64 { x.min(y) }
    pub fn fmax(x: f64, y: f64) -> f64 { x.max(y) }
    pub fn copysign(x: f64, y: f64) -> f64 { x.copysign(y) }
    pub fn hypot(x: f64, y: f64) -> f64 { x.hypot(y) }
    pub fn sin_cos(x: f64) -> (f64, f64) { x.sin_cos() }
    pub fn sin_cos_lanes<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
        (x.map(f64::sin), x.map(f64::cos))
    }
    pub fn sin_cos_lanes_inlined<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
        sin_cos_lanes(x)
    }
    pub trait Lanes<const M: usize, const N: usize> {
        fn lane(&self, lane: usize) -> [f64; M];
        fn set_lane(&mut self, lane: usize, values: [f64; M]);
    }
    impl<const M: usize, const N: usize> Lanes<M, N> for [[f64; M]; N] {
        fn lane(&self, lane: usize) -> [f64; M] { self[lane] }
        fn set_lane(&mut self, lane: usize, values: [f64; M]) { self[lane] = values; }
    }
}
"#;

/// The driver's output: one line of bit patterns per output.
const PRINT: &str = r#"
fn print(values: &[f64]) {
    let bits: Vec<String> = values.iter().map(|v| format!("{:016x}", v.to_bits())).collect();
    println!("{}", bits.join(" "));
}
"#;

/// What `F_into` must leave at the entries that are not structural
/// non-zeros: the value the driver fills its arrays with.
const UNTOUCHED: u64 = 0xc01e_0000_0000_0000; // -7.5

/// Whether the emitter writes an `F_into` beside `F`: some output has
/// structural zeros.
fn has_structural_zeros(function: &dronegen_emit::ir::Function) -> bool {
    function
        .outputs()
        .iter()
        .any(|output| output.nonzeros().len() < output.len())
}

/// Deterministic inputs in [0.5, 1.5): positive, away from the singular
/// points of the usual functions.
fn inputs_for(function: &dronegen_emit::ir::Function, seed: u64) -> Vec<Vec<f64>> {
    common::uniform_inputs(
        function,
        seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1,
        0.5,
        1.0,
    )
}

/// The lanes each emitted `F_lanes` is called with: not a power of two.
const LANES: usize = 3;

/// The inputs of lane `lane` of a call of `F_lanes`: per-call inputs of
/// their own, the parameters of lane 0 (the lanes share the prepared values).
fn lane_inputs(function: &dronegen_emit::ir::Function, seed: u64, lane: usize) -> Vec<Vec<f64>> {
    let lane_seed = |lane: usize| seed.wrapping_add(1000 * (lane as u64 + 1));
    let first = inputs_for(function, lane_seed(0));
    inputs_for(function, lane_seed(lane))
        .into_iter()
        .zip(first)
        .zip(function.inputs())
        .map(|((own, first), input)| {
            if input.vector().kind() == VectorKind::Parameter {
                first
            } else {
                own
            }
        })
        .collect()
}

/// An array expression of `values`, bit for bit.
fn array_literal(values: &[f64]) -> String {
    let entries: Vec<String> = values
        .iter()
        .map(|v| format!("f64::from_bits({:#x})", v.to_bits()))
        .collect();
    format!("[{}]", entries.join(", "))
}

/// Whether `code` has the lane-wise variant of `function`.
fn has_lanes(code: &str, function: &dronegen_emit::ir::Function) -> bool {
    code.contains(&format!("pub fn {}_lanes<", function.name()))
}

/// The driver lines calling `F_lanes::<LANES>` at the inputs of
/// [`lane_inputs`] and printing every output of every lane.
fn lanes_call(model: &str, function: &dronegen_emit::ir::Function, seed: u64) -> String {
    let name = function.name();
    let lanes: Vec<Vec<Vec<f64>>> = (0..LANES)
        .map(|lane| lane_inputs(function, seed, lane))
        .collect();
    let mut per_call = Vec::new();
    let mut parameters = Vec::new();
    for (position, input) in function.inputs().iter().enumerate() {
        if input.vector().kind() == VectorKind::Parameter {
            parameters.push(format!("&{}", array_literal(&lanes[0][position])));
        } else {
            let rows: Vec<String> = lanes.iter().map(|l| array_literal(&l[position])).collect();
            per_call.push(format!("&[{}]", rows.join(", ")));
        }
    }
    let mut text = format!(
        "    let prepared = {model}::prepare_{name}({});\n",
        parameters.join(", ")
    );
    let mut outs = Vec::new();
    for (index, output) in function.outputs().iter().enumerate() {
        let _ = writeln!(
            text,
            "    let mut out{index} = [[0.0; {}]; {LANES}];",
            output.len()
        );
        outs.push(format!("&mut out{index}"));
    }
    let out = if outs.len() == 1 {
        outs.remove(0)
    } else {
        format!("({})", outs.join(", "))
    };
    let _ = writeln!(
        text,
        "    {model}::{name}_lanes::<{LANES}>({}, &prepared, {out});",
        per_call.join(", ")
    );
    let _ = writeln!(text, "    for lane in 0..{LANES} {{");
    for index in 0..function.outputs().len() {
        let _ = writeln!(text, "        print(&out{index}[lane]);");
    }
    text.push_str("    }\n");
    text
}

/// A `main.rs` that includes the emitted module and prints every output of
/// every function at the inputs of [`inputs_for`], as bit patterns; then,
/// for every function with a lane-wise variant, every output of every lane
/// at the inputs of [`lane_inputs`].
fn driver(ir: &Ir, module_file: &Path, code: &str) -> String {
    let mut main = format!(
        "#![forbid(unsafe_code)]\n{MATH}{PRINT}\n#[allow(dead_code, reason = \"the driver calls the functions only; the library build checks the rest\")]\nmod {} {{ include!({:?}); }}\n\nfn main() {{\n",
        ir.model(),
        module_file.display().to_string()
    );
    for (seed, function) in ir.functions().iter().enumerate() {
        let args: Vec<String> = inputs_for(function, seed as u64)
            .iter()
            .map(|values| {
                let entries: Vec<String> = values
                    .iter()
                    .map(|v| format!("f64::from_bits({:#x})", v.to_bits()))
                    .collect();
                format!("&[{}]", entries.join(", "))
            })
            .collect();
        let _ = writeln!(
            main,
            "    let r = {}::{}({});",
            ir.model(),
            function.name(),
            args.join(", ")
        );
        if function.outputs().len() == 1 {
            main.push_str("    print(&r);\n");
        } else {
            for index in 0..function.outputs().len() {
                let _ = writeln!(main, "    print(&r.{index});");
            }
        }
        if has_structural_zeros(function) {
            // `F_into` into arrays holding a marker: it must write the
            // non-zeros and leave every other entry alone.
            let mut arrays = Vec::new();
            for (index, output) in function.outputs().iter().enumerate() {
                let _ = writeln!(
                    main,
                    "    let mut o{index} = [f64::from_bits({UNTOUCHED:#x}); {}];",
                    output.len()
                );
                arrays.push(format!("&mut o{index}"));
            }
            let _ = writeln!(
                main,
                "    {}::{}_into({}, {});",
                ir.model(),
                function.name(),
                args.join(", "),
                arrays.join(", ")
            );
            for index in 0..function.outputs().len() {
                let _ = writeln!(main, "    print(&o{index});");
            }
        }
    }
    for (seed, function) in ir.functions().iter().enumerate() {
        if has_lanes(code, function) {
            main.push_str(&lanes_call(ir.model(), function, seed as u64));
        }
    }
    main.push_str("}\n");
    main
}

fn rustc() -> String {
    std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_owned())
}

fn run(command: &mut Command, what: &str) -> String {
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run: {e}"));
    assert!(
        output.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// The clippy driver next to `rustc`, if this toolchain has one.
fn clippy_driver() -> Option<PathBuf> {
    let output = Command::new(rustc())
        .args(["--print", "sysroot"])
        .output()
        .ok()?;
    let sysroot = String::from_utf8(output.stdout).ok()?;
    let driver = Path::new(sysroot.trim()).join("bin").join("clippy-driver");
    driver.exists().then_some(driver)
}

/// Compiles the emitted module as the public module of a library, with
/// `-D warnings` (so every generated item is checked, used or not), and
/// lints it with clippy's default set where the toolchain has clippy.
fn check_library(ir: &Ir, dir: &Path, code: &str) {
    let lib = dir.join("lib.rs");
    std::fs::write(
        &lib,
        format!(
            "#![forbid(unsafe_code)]\n{MATH}\npub mod {} {{\n{code}\n}}\n",
            ir.model()
        ),
    )
    .unwrap();
    let mut compilers = vec![(PathBuf::from(rustc()), "rustc")];
    if let Some(clippy) = clippy_driver() {
        compilers.push((clippy, "clippy"));
    }
    for (compiler, what) in compilers {
        run(
            Command::new(&compiler)
                .args(["--edition", "2024", "--crate-type", "lib", "-D", "warnings"])
                .arg("--out-dir")
                .arg(dir.join(format!("lib-{what}")))
                .arg(&lib),
            &format!("{what} on the library of {}", ir.model()),
        );
    }
}

/// What the emitted code must compute, bit for bit: the reference
/// evaluator's numbers without optimization, the optimized split's with it.
fn expected(
    function: &dronegen_emit::ir::Function,
    optimization: Optimization,
    inputs: &[&[f64]],
) -> Vec<Vec<f64>> {
    let options = match optimization {
        Optimization::None => return dronegen_emit::evaluate(function, inputs).unwrap(),
        Optimization::Exact => opt::Options::exact(),
        Optimization::Full => opt::Options::default(),
    };
    let program = opt::from_function(function);
    let values = opt::optimize(&program, &options).eval(inputs);
    // The split gives each output's structural non-zeros; the program prints dense arrays.
    function
        .outputs()
        .iter()
        .zip(values)
        .map(|(output, values)| {
            let mut dense = vec![0.0; output.len()];
            for (nonzero, value) in output.nonzeros().iter().zip(values) {
                dense[nonzero.row + nonzero.col * output.rows()] = value;
            }
            dense
        })
        .collect()
}

/// Emits `ir` unoptimized and fully optimized; for each, compiles it twice
/// as a program (program and tests), runs both, and compares the program's
/// numbers with [`expected`]. The optimized code (what the crate ships) is
/// also compiled as a library with rustc and clippy, `-D warnings`.
fn check(ir: &Ir) {
    for optimization in [Optimization::None, Optimization::Full] {
        check_with(ir, optimization);
    }
}

fn check_with(ir: &Ir, optimization: Optimization) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("compile-{}-{optimization:?}", ir.model()));
    std::fs::create_dir_all(&dir).unwrap();
    let module = dir.join(format!("{}.rs", ir.model()));
    let options = EmitOptions {
        optimization,
        ..EmitOptions::default()
    };
    let code = dronegen_emit::emit_with(ir, &options).unwrap();
    std::fs::write(&module, &code).unwrap();
    if optimization == Optimization::Full {
        check_library(ir, &dir, &code);
    }
    let main = dir.join("main.rs");
    std::fs::write(&main, driver(ir, &module, &code)).unwrap();

    let program = dir.join("program");
    run(
        Command::new(rustc())
            .args([
                "--edition",
                "2024",
                "-D",
                "warnings",
                "-C",
                "opt-level=1",
                "-o",
            ])
            .arg(&program)
            .arg(&main),
        &format!("compiling {}", ir.model()),
    );
    let tests = dir.join("tests");
    run(
        Command::new(rustc())
            .args([
                "--edition",
                "2024",
                "--test",
                "-D",
                "warnings",
                "-A",
                "dead_code",
                "-o",
            ])
            .arg(&tests)
            .arg(&main),
        &format!("compiling the tests of {}", ir.model()),
    );
    let report = run(&mut Command::new(&tests), "the literal test");
    assert!(
        report.contains("every_literal_round_trips_bit_for_bit ... ok")
            || !code.contains("literal_round_trip"),
        "{report}"
    );

    let stdout = run(&mut Command::new(&program), "the program");
    let mut lines = stdout.lines();
    for (seed, function) in ir.functions().iter().enumerate() {
        let inputs = inputs_for(function, seed as u64);
        let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
        let dense = expected(function, optimization, &slices);
        let mut expected: Vec<(Vec<f64>, &str)> = dense
            .iter()
            .cloned()
            .zip(function.outputs().iter().map(|o| o.name()))
            .collect();
        if has_structural_zeros(function) {
            // `F_into`: the same non-zeros, the marker elsewhere.
            for (output, values) in function.outputs().iter().zip(&dense) {
                let mut into = vec![f64::from_bits(UNTOUCHED); output.len()];
                for nonzero in output.nonzeros() {
                    let flat = nonzero.row + nonzero.col * output.rows();
                    into[flat] = values[flat];
                }
                expected.push((into, "(F_into)"));
            }
        }
        for (values, output) in expected {
            let line = lines.next().unwrap_or_default();
            let want: Vec<String> = values
                .iter()
                .map(|v| format!("{:016x}", v.to_bits()))
                .collect();
            assert_eq!(
                line,
                want.join(" "),
                "{}::{} output `{}` ({optimization:?}): compiled code and evaluator differ",
                ir.model(),
                function.name(),
                output
            );
        }
    }
    for (seed, function) in ir.functions().iter().enumerate() {
        if !has_lanes(&code, function) {
            continue;
        }
        for lane in 0..LANES {
            let inputs = lane_inputs(function, seed as u64, lane);
            let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
            let expected = expected(function, optimization, &slices);
            for (output, values) in function.outputs().iter().zip(expected) {
                let line = lines.next().unwrap_or_default();
                let want: Vec<String> = values
                    .iter()
                    .map(|v| format!("{:016x}", v.to_bits()))
                    .collect();
                assert_eq!(
                    line,
                    want.join(" "),
                    "{}::{}_lanes lane {lane} output `{}` ({optimization:?}): compiled code and evaluator differ",
                    ir.model(),
                    function.name(),
                    output.name()
                );
            }
        }
    }
    assert_eq!(lines.next(), None);
}

#[test]
fn fixture_compiles_and_matches_the_evaluator() {
    check(&common::example_ir());
}

#[test]
fn real_ir_files_compile_and_match_the_evaluator() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/ir");
    for model in ["rigid_body", "quadrotor", "blocks"] {
        let path = dir.join(format!("{model}.json"));
        let Ok(json) = std::fs::read_to_string(&path) else {
            eprintln!("{} not present; skipped", path.display());
            continue;
        };
        let ir = dronegen_emit::parse(&json, &format!("generated/ir/{model}.json")).unwrap();
        check(&ir);
    }
}
