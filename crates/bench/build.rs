//! Compiles CasADi's own C code of the quadrotor (`casadi/quadrotor.c`,
//! written by `codegen/export_c.py`) into a static library for the FFI anchor.
//!
//! `-O3` whatever the profile, no `-march`: the C gets the same baseline
//! target as the Rust it is compared with. `-ffp-contract=off` keeps the
//! compiler from fusing multiplies and adds where the target has FMA, as Rust
//! never does, so both evaluate the same IEEE operations.

fn main() {
    println!("cargo:rerun-if-changed=casadi/quadrotor.c");
    println!("cargo:rerun-if-changed=casadi/quadrotor.h");
    cc::Build::new()
        .file("casadi/quadrotor.c")
        .std("c99")
        .opt_level(3)
        .flag_if_supported("-ffp-contract=off")
        // CasADi's calling convention passes `iw`, `w` and `mem` to every
        // function, used or not.
        .flag_if_supported("-Wno-unused-parameter")
        .compile("casadi_quadrotor");
}
