//! The C library from C: `tests/c/test_capi.c`, compiled by gcc with
//! `-std=c11 -Wall -Wextra -Werror -pedantic` against `include/dronegen.h`
//! and the static library cargo built for this test
//! (`libdronegen_capi.a`), evaluates every model in both precisions at the
//! points this test writes and compares each result bit for bit with the
//! typed Rust API's (`drone_dynamics` directly, not through the capi); it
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

use drone_dynamics::{
    Array, MODELS, Model, Multirotor, ParameterSet, TypeVisitor, visit_model_type,
};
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

/// The defaults, each moved by up to 1 % (the same draw for every model
/// type), or the defaults themselves when the moved set breaks a rule.
fn parameters<M: Model>(rng: &mut SplitMix64) -> M::Params {
    let mut moved = M::Params::default();
    for name in <M::Params as ParameterSet>::NAMES {
        let value = moved.get(name).expect("its own name");
        moved
            .set(name, value * (1.0 + rng.symmetric(0.01)))
            .expect("its own name");
    }
    let single_ok = drone_dynamics::f32::rounded_params::<
        _,
        <M::Single as drone_dynamics::f32::Model>::Params,
    >(&moved)
    .is_ok_and(|p| <M::Single as drone_dynamics::f32::Model>::new(p).is_ok());
    if M::new(moved).is_ok() && single_ok {
        moved
    } else {
        M::Params::default()
    }
}

impl Reference<'_> {
    fn model<M: Model>(self, inputs: impl Fn(&M, &mut SplitMix64) -> Inputs) {
        let params = parameters::<M>(self.rng);
        let wide = M::new(params).expect("valid parameters");
        let narrow_params = drone_dynamics::f32::rounded_params(&params).expect("the same names");
        let narrow =
            <M::Single as drone_dynamics::f32::Model>::new(narrow_params).expect("valid in f32");
        let inputs = inputs(&wide, self.rng);
        let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
        let mut points = Vec::new();
        for _ in 0..POINTS {
            // About hover: a metre, 0.3 rad, 1 m/s and 0.5 rad/s of noise.
            let scales = [1.0, 1.0, 1.0, 0.3, 0.3, 0.3, 1.0, 1.0, 1.0, 0.5, 0.5, 0.5];
            let euler: [f64; 12] = scales.map(|s| self.rng.symmetric(s));
            let x = M::from_euler_state(&euler);
            let mut u = M::Input::ZERO;
            for value in u.as_mut() {
                *value = match inputs {
                    Inputs::Rotors { hover_speed } => hover_speed * (1.0 + self.rng.symmetric(0.2)),
                    Inputs::Wrench => self.rng.symmetric(2.0),
                };
            }
            let dt = 0.01 * (1.0 + self.rng.symmetric(0.5));
            points.push((x, u, dt));
        }
        header(self.out, M::NAME, 8, nx, nu, &values(&params));
        for (x, u, dt) in &points {
            put_f64(self.out, x.as_ref());
            put_f64(self.out, u.as_ref());
            put_f64(self.out, &[*dt]);
            let (f, a, b) = (
                wide.dynamics(x, u),
                wide.jacobians(x, u).0,
                wide.jacobians(x, u).1,
            );
            let (x_next, ff, g) = wide.step_and_jacobians(x, u, *dt);
            for part in [
                f.as_ref(),
                a.as_ref(),
                b.as_ref(),
                x_next.as_ref(),
                ff.as_ref(),
                g.as_ref(),
            ] {
                put_f64(self.out, part);
            }
        }
        header(self.out, M::NAME, 4, nx, nu, &values(&params));
        for (x, u, dt) in &points {
            #[allow(
                clippy::cast_possible_truncation,
                reason = "rounded once to f32, as a C caller does"
            )]
            let narrow_of = |v: &[f64]| -> Vec<f32> { v.iter().map(|&v| v as f32).collect() };
            let xs = <M::Single as drone_dynamics::f32::Model>::State::try_from(
                &narrow_of(x.as_ref())[..],
            )
            .ok()
            .expect("the state's length");
            let us = <M::Single as drone_dynamics::f32::Model>::Input::try_from(
                &narrow_of(u.as_ref())[..],
            )
            .ok()
            .expect("the input's length");
            #[allow(clippy::cast_possible_truncation, reason = "rounded once to f32")]
            let dts = *dt as f32;
            use drone_dynamics::f32::Model as _;
            put_f32(self.out, xs.as_ref());
            put_f32(self.out, us.as_ref());
            put_f32(self.out, &[dts]);
            let f = narrow.dynamics(&xs, &us);
            let (a, b) = narrow.jacobians(&xs, &us);
            let (x_next, ff, g) = narrow.step_and_jacobians(&xs, &us, dts);
            for part in [
                f.as_ref(),
                a.as_ref(),
                b.as_ref(),
                x_next.as_ref(),
                ff.as_ref(),
                g.as_ref(),
            ] {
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
