//! For the image (a `thumb*` target): the memory layout for `cortex-m-rt`
//! (`memory.x`), and CasADi's C of the anchors (`crates/bench/casadi`,
//! written by `codegen/export_c.py`) compiled in single precision by
//! `arm-none-eabi-gcc`, with newlib's `libm` for `sinf` and `cosf`.
//! Nothing for the host check.
//!
//! The C is compiled as a C user of CasADi on a Cortex-M4F would build it:
//! `casadi_real` defined as `float`, [`SINGLE`] included first so that the
//! file's `sin`, `cos` and `tan` are `sinf`, `cosf` and `tanf` (the FPU has
//! no `double`; newlib's `<tgmath.h>` does not compile here), `-O2 -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16
//! -mfloat-abi=hard`, and `-ffp-contract=off`, as Rust fuses no multiply
//! and add, so both evaluate the same IEEE operations.

use std::env;
use std::fs;
use std::path::PathBuf;
use std::process::Command;

/// The CasADi anchors, one C file each (`crates/bench/casadi/NAME.c`).
const ANCHORS: &[&str] = &["quadrotor", "hex_x"];

/// The C compiler and its flags for the Cortex-M4F.
const CC: &str = "arm-none-eabi-gcc";
const CFLAGS: &[&str] = &[
    "-O2",
    "-mcpu=cortex-m4",
    "-mthumb",
    "-mfpu=fpv4-sp-d16",
    "-mfloat-abi=hard",
    "-ffp-contract=off",
    "-ffunction-sections",
    "-std=c99",
];

/// Included before the C file: newlib's `<math.h>`, then its `double`
/// functions as their `float` twins (the file's own `#include <math.h>` is
/// then a no-op).
const SINGLE: &str = "#include <math.h>\n\
#define sin(x) sinf(x)\n\
#define cos(x) cosf(x)\n\
#define tan(x) tanf(x)\n";

fn main() {
    // The hover MPC's design and runs (`src/lib.rs`, `mod mpc`), written by
    // `make embedded`.
    println!("cargo:rerun-if-env-changed=DRONEGEN_MPC_DESIGN");
    match env::var("DRONEGEN_MPC_DESIGN") {
        Ok(path) => println!("cargo:rerun-if-changed={path}"),
        Err(_) => panic!(
            "DRONEGEN_MPC_DESIGN is not set: build the firmware with `make embedded`, \
             which writes the MPC's design with crates/mpc/examples/firmware_design.rs"
        ),
    }
    let target = env::var("TARGET").expect("TARGET");
    if !target.starts_with("thumb") {
        return;
    }
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    fs::copy("memory.x", out.join("memory.x")).expect("copy memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rustc-link-arg-bins=-Tlink.x");

    let single = out.join("casadi_single.h");
    fs::write(&single, SINGLE).expect("write casadi_single.h");

    let mut build = cc::Build::new();
    build.compiler(CC).no_default_flags(true).warnings(false);
    for flag in CFLAGS {
        build.flag(flag);
    }
    for name in ANCHORS {
        let path = format!("../bench/casadi/{name}.c");
        println!("cargo:rerun-if-changed={path}");
        build.file(path);
    }
    build
        .define("casadi_real", "float")
        .flag("-include")
        .flag(single.to_str().expect("a UTF-8 path"))
        .compile("casadi_f32");

    // newlib's libm of the same multilib (`sinf`, `cosf`; `__errno` from its libc).
    for library in ["libm.a", "libc.a"] {
        let file = Command::new(CC)
            .args(CFLAGS)
            .arg(format!("-print-file-name={library}"))
            .output()
            .expect("arm-none-eabi-gcc -print-file-name");
        let path = PathBuf::from(String::from_utf8_lossy(&file.stdout).trim());
        let dir = path.parent().expect("a library directory");
        println!("cargo:rustc-link-search=native={}", dir.display());
    }
    println!("cargo:rustc-link-lib=static=m");
    println!("cargo:rustc-link-lib=static=c");
}
