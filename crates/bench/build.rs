//! Compiles CasADi's own C code of the quadrotor (`casadi/quadrotor.c`,
//! written by `codegen/export_c.py`) into a static library for the FFI anchor.
//!
//! `-O3` whatever the profile, and the Rust build's target: no `-march` by
//! default (the baseline), `-march=CPU` when the Rust is built with
//! `-C target-cpu=CPU` (for example `x86-64-v3`, where the batch evaluation
//! vectorises with AVX2), so the C is never compared on a weaker target
//! than the Rust. `-ffp-contract=off` keeps the compiler from fusing
//! multiplies and adds where the target has FMA, as Rust never does, so
//! both evaluate the same IEEE operations.

use std::env;

fn main() {
    println!("cargo:rerun-if-changed=casadi/quadrotor.c");
    println!("cargo:rerun-if-changed=casadi/quadrotor.h");
    let mut build = cc::Build::new();
    build
        .file("casadi/quadrotor.c")
        .std("c99")
        .opt_level(3)
        .flag_if_supported("-ffp-contract=off")
        // CasADi's calling convention passes `iw`, `w` and `mem` to every
        // function, used or not.
        .flag_if_supported("-Wno-unused-parameter");
    if let Some(cpu) = rust_target_cpu() {
        build.flag_if_supported(format!("-march={cpu}"));
    }
    build.compile("casadi_quadrotor");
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
