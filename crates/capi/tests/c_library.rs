//! The C library from C: `tests/c/test_capi.c`, compiled by gcc with
//! `-std=c11 -Wall -Wextra -Werror -pedantic` against `include/dronegen.h`
//! and the static library cargo built for this test
//! (`libdronegen_capi.a`), evaluates every model in both precisions at the
//! points this test writes and compares each result bit for bit with the
//! Rust API's (`drone_dynamics`'s registry directly, not through the capi); it
//! also checks that bad input returns its status and message.
//!
//! The reference file, native endianness, one section per model and
//! precision in `MODELS` order (double, then float):
//! `name[32]` (NUL padded), `u32` scalar size (8 or 4), points, `nx`,
//! `nu`, `np`; the `np` parameters (`f64`); then per point, in the
//! section's scalar: `x`, `u`, `dt`, `f`, `A`, `B` (dense, column-major),
//! `x_next`, `F`, `G`.

use std::path::{Path, PathBuf};
use std::process::Command;

use drone_dynamics::{MODELS, Model, Multirotor, ParameterSet, TypeVisitor, visit_model_type};
use dronegen_tests::rng::SplitMix64;

/// Points per model and precision.
const POINTS: u32 = 100;

/// How a model's inputs are drawn: about hover for a rotor-speed model.
enum Inputs {
    /// Rotor speeds within 20 % of the hover speed `n_h` (rev/s).
    Rotors { hover_speed: f64 },
    /// Body forces and moments, each in `[-2, 2)` (N, N m).
    Wrench,
}

/// One model's sections, appended to `out`.
struct Reference<'a> {
    out: &'a mut Vec<u8>,
    rng: &'a mut SplitMix64,
}

fn put_u32(out: &mut Vec<u8>, value: usize) {
    out.extend_from_slice(&u32::try_from(value).expect("a small count").to_ne_bytes());
}

fn put_f64(out: &mut Vec<u8>, values: &[f64]) {
    for v in values {
        out.extend_from_slice(&v.to_ne_bytes());
    }
}

fn put_f32(out: &mut Vec<u8>, values: &[f32]) {
    for v in values {
        out.extend_from_slice(&v.to_ne_bytes());
    }
}

fn header(out: &mut Vec<u8>, name: &str, size: usize, nx: usize, nu: usize, params: &[f64]) {
    let mut field = [0u8; 32];
    field[..name.len()].copy_from_slice(name.as_bytes());
    out.extend_from_slice(&field);
    for value in [size, POINTS as usize, nx, nu, params.len()] {
        put_u32(out, value);
    }
    put_f64(out, params);
}

/// The parameter array of `params`, in its order.
fn values<P: ParameterSet>(params: &P) -> Vec<f64> {
    P::NAMES
        .iter()
        .map(|n| params.get(n).expect("its own name"))
        .collect()
}

/// `values` named by `P`'s parameter names.
fn named<P: ParameterSet>(values: &[f64]) -> Vec<(&'static str, f64)> {
    P::NAMES
        .iter()
        .copied()
        .zip(values.iter().copied())
        .collect()
}

/// The model `name` in both precisions from the named parameters: the
/// registry's `AnyModel`s (the typed models' results bit for bit,
/// `tests/tests/suite/registry.rs`), so that this test does not compile
/// every model's functions once more.
fn any_models(
    name: &str,
    params: &[(&'static str, f64)],
) -> Option<(drone_dynamics::AnyModel, drone_dynamics::f32::AnyModel)> {
    Some((
        drone_dynamics::AnyModel::new(name, params).ok()?,
        drone_dynamics::f32::AnyModel::new(name, params).ok()?,
    ))
}

impl Reference<'_> {
    fn model<M: Model>(self, inputs: impl Fn(&M, &mut SplitMix64) -> Inputs) {
        // The defaults, each moved by up to 1 %, or the defaults themselves
        // when the moved set breaks a rule in either precision.
        let defaults = values(&M::Params::default());
        let moved: Vec<f64> = defaults
            .iter()
            .map(|v| v * (1.0 + self.rng.symmetric(0.01)))
            .collect();
        let (params, (wide, narrow)) = match any_models(M::NAME, &named::<M::Params>(&moved)) {
            Some(models) => (moved, models),
            None => (
                defaults.clone(),
                any_models(M::NAME, &named::<M::Params>(&defaults))
                    .expect("the defaults are valid"),
            ),
        };
        let inputs = inputs(
            &M::new(M::Params::default()).expect("the defaults are valid"),
            self.rng,
        );
        let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
        let mut points = Vec::new();
        for _ in 0..POINTS {
            // About hover: a metre, 0.3 rad, 1 m/s and 0.5 rad/s of noise.
            let scales = [1.0, 1.0, 1.0, 0.3, 0.3, 0.3, 1.0, 1.0, 1.0, 0.5, 0.5, 0.5];
            let euler: [f64; 12] = scales.map(|s| self.rng.symmetric(s));
            let x = M::from_euler_state(&euler).as_ref().to_vec();
            let u: Vec<f64> = (0..nu)
                .map(|_| match inputs {
                    Inputs::Rotors { hover_speed } => hover_speed * (1.0 + self.rng.symmetric(0.2)),
                    Inputs::Wrench => self.rng.symmetric(2.0),
                })
                .collect();
            let dt = 0.01 * (1.0 + self.rng.symmetric(0.5));
            points.push((x, u, dt));
        }
        let (mut f, mut a, mut b) = (vec![0.0; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]);
        let (mut x_next, mut ff, mut g) = (vec![0.0; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]);
        header(self.out, M::NAME, 8, nx, nu, &params);
        for (x, u, dt) in &points {
            wide.dynamics(x, u, &mut f).expect("the lengths");
            wide.jacobians(x, u, &mut a, &mut b).expect("the lengths");
            wide.step_and_jacobians(x, u, *dt, &mut x_next, &mut ff, &mut g)
                .expect("a valid step");
            for part in [x, u, &vec![*dt], &f, &a, &b, &x_next, &ff, &g] {
                put_f64(self.out, part);
            }
        }
        let (mut f, mut a, mut b) = (vec![0.0_f32; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]);
        let (mut x_next, mut ff, mut g) =
            (vec![0.0_f32; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]);
        header(self.out, M::NAME, 4, nx, nu, &params);
        for (x, u, dt) in &points {
            #[allow(
                clippy::cast_possible_truncation,
                reason = "rounded once to f32, as a C caller does"
            )]
            let narrow_of = |v: &[f64]| -> Vec<f32> { v.iter().map(|&v| v as f32).collect() };
            let (xs, us, dts) = (narrow_of(x), narrow_of(u), narrow_of(&[*dt]));
            narrow.dynamics(&xs, &us, &mut f).expect("the lengths");
            narrow
                .jacobians(&xs, &us, &mut a, &mut b)
                .expect("the lengths");
            narrow
                .step_and_jacobians(&xs, &us, dts[0], &mut x_next, &mut ff, &mut g)
                .expect("a valid step");
            for part in [&xs, &us, &dts, &f, &a, &b, &x_next, &ff, &g] {
                put_f32(self.out, part);
            }
        }
    }
}

impl TypeVisitor for Reference<'_> {
    type Output = ();
    fn visit<M: Model>(self) {
        self.model::<M>(|_, _| Inputs::Wrench);
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) {
        self.model::<M>(|model, _| {
            // Hover: the weight over the upward thrust per (rev/s)^2 of all rotors.
            let allocation = model.allocation();
            let up: f64 = (0..NU).map(|j| -allocation[(2, j)]).sum();
            Inputs::Rotors {
                hover_speed: (model.weight() / up).sqrt(),
            }
        });
    }
}

/// The reference results of every model, both precisions.
fn reference() -> Vec<u8> {
    let mut out = Vec::new();
    let mut rng = SplitMix64::new(0xc0ff_ee25);
    for name in MODELS {
        visit_model_type(
            name,
            Reference {
                out: &mut out,
                rng: &mut rng,
            },
        )
        .expect("a model of MODELS");
    }
    out
}

/// The static library cargo built for this test, beside its binary in
/// `target/PROFILE/deps/` (a dependency's artifacts are not copied up to
/// `target/PROFILE/`, which may hold an older one).
fn static_library() -> PathBuf {
    let exe = std::env::current_exe().expect("the test's path");
    let lib = exe.with_file_name("libdronegen_capi.a");
    assert!(
        lib.exists(),
        "{}: the static library is missing (cargo builds it with this test)",
        lib.display()
    );
    lib
}

/// `source` compiled by `compiler` with `flags` against the header and the
/// static library into `exe`, without a warning.
fn compile(compiler: &str, flags: &[&str], source: &Path, exe: &Path) {
    let capi = Path::new(env!("CARGO_MANIFEST_DIR"));
    let output = Command::new(compiler)
        .args(flags)
        .arg("-I")
        .arg(capi.join("include"))
        .arg(source)
        .arg(static_library())
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(exe)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {compiler}: {e}"));
    assert!(
        output.status.success(),
        "{} did not compile without a warning:\n{}",
        source.display(),
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn c_results_are_the_rust_results_bit_for_bit_and_bad_input_is_refused() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("capi");
    std::fs::create_dir_all(&dir).expect("the test's folder");
    let data = dir.join("reference.bin");
    std::fs::write(&data, reference()).expect("the reference file");
    let exe = dir.join("test_capi");
    compile(
        "gcc",
        &[
            "-std=c11",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
        ],
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/test_capi.c"),
        &exe,
    );
    let output = Command::new(&exe)
        .arg(&data)
        .output()
        .expect("the C test runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "tests/c/test_capi.c failed:\n{stdout}{stderr}"
    );
    println!("{stdout}");
    // Every model, both precisions, was compared (the C program's own count).
    let expected = format!("{} models x 2 precisions x {POINTS} points", MODELS.len());
    assert!(
        stdout.contains(&expected),
        "tests/c/test_capi.c did not report `{expected}`:\n{stdout}"
    );
}

/// The README's C++: a PX4-style class holding the handle, stepping in its
/// update (`tests/cpp/px4_module.cpp`), compiled by g++ without a warning;
/// its `main` checks a free fall and the refusals.
#[test]
fn the_px4_style_cpp_module_compiles_and_runs() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("capi");
    std::fs::create_dir_all(&dir).expect("the test's folder");
    let exe = dir.join("px4_module");
    compile(
        "g++",
        &[
            "-std=c++17",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
        ],
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cpp/px4_module.cpp"),
        &exe,
    );
    let output = Command::new(&exe).output().expect("the C++ example runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "tests/cpp/px4_module.cpp failed:\n{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    println!("{stdout}");
}
