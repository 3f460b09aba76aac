//! The Python package's tests (crates/python/tests/test_*.py, pytest) run
//! against the extension module this build made: `cargo test` builds the
//! `cdylib` beside this test's binary, the test puts it on `PYTHONPATH` as
//! `dronegen.so` and runs the project's venv python (`make venv`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The extension module cargo built for this profile, beside the test binary.
fn extension() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let deps = exe.parent().expect("the test binary is in a deps folder");
    let library = deps.join(format!(
        "{}dronegen{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    assert!(
        library.is_file(),
        "no extension module at {}: cargo builds it as this package's library",
        library.display()
    );
    library
}

#[test]
fn pytest_suite() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = root.join("../../.venv/bin/python");
    assert!(
        python.is_file(),
        "{} is missing: `make venv` makes the project's venv (numpy, pytest)",
        python.display()
    );
    let module_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("python-package");
    std::fs::create_dir_all(&module_dir).expect("a folder for the module");
    std::fs::copy(extension(), module_dir.join("dronegen.so")).expect("the module copied");
    let status = Command::new(&python)
        .args(["-m", "pytest", "-q", "-rf", "-p", "no:cacheprovider"])
        .arg(root.join("tests"))
        .env("PYTHONPATH", &module_dir)
        .env(
            "DRONEGEN_PACKAGE_UNDER_TEST",
            module_dir.join("dronegen.so"),
        )
        .status()
        .expect("the venv's python runs");
    assert!(
        status.success(),
        "the Python package's pytest suite failed (output above)"
    );
}
