//! Compiles CasADi's own C code of the quadrotor (`casadi/quadrotor.c`,
//! written by `codegen/export_c.py`) into two static libraries for the FFI
//! anchors: as written (`casadi_real` is `double`), and in single precision,
//! the same text with `casadi_real` defined as `float` and every exported
//! symbol's prefix `quadrotor_` renamed to `quadrotor_f32_`, so that both
//! link into one binary. The quadrotor's RK4 step derived in CasADi
//! (`casadi/quadrotor_step.c`) is a third library, in `double` only.
//!
//! `-O3` whatever the profile, and the Rust build's target: no `-march` by
//! default (the baseline), `-march=CPU` when the Rust is built with
//! `-C target-cpu=CPU` (for example `x86-64-v3`, where the batch evaluation
//! vectorises with AVX2), so the C is never compared on a weaker target
//! than the Rust. `-ffp-contract=off` keeps the compiler from fusing
//! multiplies and adds where the target has FMA, as Rust never does, so
//! both evaluate the same IEEE operations.
//!
//! The single-precision build also includes `<tgmath.h>` first, so that
//! the file's `sin`, `cos` and `tan` of a `float` are `sinf`, `cosf` and
//! `tanf`, as on an FPU without `double`, rather than `double` calls whose
//! results are rounded to `float`.

use std::env;
use std::fs;
use std::path::PathBuf;

/// The prefix of every symbol the C file exports.
const PREFIX: &str = "quadrotor_";
/// The single-precision copy's prefix (`src/casadi.rs` links these names).
const PREFIX_F32: &str = "quadrotor_f32_";

fn main() {
    println!("cargo:rerun-if-changed=casadi/quadrotor.c");
    println!("cargo:rerun-if-changed=casadi/quadrotor.h");
    let source = fs::read_to_string("casadi/quadrotor.c").expect("casadi/quadrotor.c");
    check_exports(&source);
    assert!(
        source.contains("#ifndef casadi_real"),
        "casadi/quadrotor.c no longer lets the build define casadi_real"
    );
    build()
        .file("casadi/quadrotor.c")
        .compile("casadi_quadrotor");

    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    let copy = out.join("quadrotor_f32.c");
    fs::write(&copy, source.replace(PREFIX, PREFIX_F32)).expect("write quadrotor_f32.c");
    build()
        .file(&copy)
        .define("casadi_real", "float")
        .flag("-include")
        .flag("tgmath.h")
        .compile("casadi_quadrotor_f32");

    // The RK4 step derived in CasADi, in `double` only.
    println!("cargo:rerun-if-changed=casadi/quadrotor_step.c");
    build()
        .file("casadi/quadrotor_step.c")
        .compile("casadi_quadrotor_step");
}

/// The flags both libraries are compiled with.
fn build() -> cc::Build {
    let mut build = cc::Build::new();
    build
        .std("c99")
        .opt_level(3)
        .flag_if_supported("-ffp-contract=off")
        // CasADi's calling convention passes `iw`, `w` and `mem` to every
        // function, used or not.
        .flag_if_supported("-Wno-unused-parameter");
    if let Some(cpu) = rust_target_cpu() {
        build.flag_if_supported(format!("-march={cpu}"));
    }
    build
}

/// Fails the build unless every definition at file scope is `static` or
/// named with [`PREFIX`]: the renamed copy then exports no name the
/// original does.
fn check_exports(source: &str) {
    for (number, line) in source.lines().enumerate() {
        let first = line.chars().next();
        let skip = first.is_none_or(|c| c.is_whitespace() || "#/*{}".contains(c))
            || line.starts_with("static ")
            || line.starts_with("extern \"C\"");
        if skip {
            continue;
        }
        let head = line.split('(').next().unwrap_or(line);
        let name = head
            .split(|c: char| c.is_whitespace() || c == '*')
            .rfind(|token| !token.is_empty())
            .unwrap_or("");
        assert!(
            name.starts_with(PREFIX),
            "casadi/quadrotor.c:{}: `{name}` is exported without the prefix {PREFIX} \
             (the single-precision copy would clash): {line}",
            number + 1
        );
    }
}

/// The last `-C target-cpu=CPU` of the Rust build's flags, if any.
fn rust_target_cpu() -> Option<String> {
    let flags = env::var("CARGO_ENCODED_RUSTFLAGS").ok()?;
    let mut args = flags.split('\u{1f}');
    let mut cpu = None;
    while let Some(arg) = args.next() {
        let codegen = match arg {
            "-C" | "--codegen" => args.next(),
            _ => arg
                .strip_prefix("-C")
                .or_else(|| arg.strip_prefix("--codegen=")),
        };
        if let Some(value) = codegen.and_then(|option| option.strip_prefix("target-cpu=")) {
            cpu = Some(value.to_owned());
        }
    }
    cpu
}
