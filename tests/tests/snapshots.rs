//! insta snapshots of every generated function: the symbolic listing
//! (`dronegen_emit::listing`) and the emitted Rust
//! (`dronegen_emit::emit_function`), one Markdown snapshot per function, named
//! `MODEL__FUNCTION`, in `tests/tests/snapshots/`.
//!
//! These are the review surface of a model edit. After changing the IR,
//! accept the new snapshots with
//! `INSTA_UPDATE=always cargo test -p dronegen-tests --test snapshots`
//! (or `cargo insta test -p dronegen-tests --review`), then read the diff. With
//! `CI=true` a mismatch fails and nothing is written.

use std::collections::BTreeSet;
use std::fs;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use dronegen_emit::ErrorKind;

/// The committed IR files.
const IR_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/ir");

/// Where the snapshots live (insta's default, next to this file).
const SNAPSHOT_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots");

/// `generated/ir/*.json`, sorted by name.
fn ir_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(IR_DIR)
        .unwrap_or_else(|e| panic!("{IR_DIR}: {e}"))
        .map(|entry| entry.expect("readable directory entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "json"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no IR files in {IR_DIR}");
    files
}

/// The display name of an IR file, as the build step uses it.
fn display_name(path: &Path) -> String {
    let name = path.file_name().expect("file name").to_string_lossy();
    format!("generated/ir/{name}")
}

fn parse(path: &Path) -> dronegen_emit::Ir {
    let json = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    dronegen_emit::parse(&json, &display_name(path)).unwrap_or_else(|e| panic!("{e}"))
}

/// The snapshot body of one function: listing and Rust, as Markdown.
fn snapshot_body(ir: &dronegen_emit::Ir, function: &str) -> String {
    let listing = dronegen_emit::listing(ir, function).unwrap_or_else(|e| panic!("{e}"));
    let rust = dronegen_emit::emit_function(ir, function).unwrap_or_else(|e| panic!("{e}"));
    format!(
        "# `{model}::{function}`\n\nFrom `{file}`.\n\n## Listing\n\n```text\n{listing}\n```\n\n## Rust\n\n```rust\n{rust}\n```\n",
        model = ir.model(),
        file = ir.file(),
        listing = listing.trim_end(),
        rust = rust.trim_end(),
    )
}

#[test]
fn generated_functions() {
    let mut settings = insta::Settings::clone_current();
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    settings.set_snapshot_path(SNAPSHOT_DIR);
    // Every function is compared even after a mismatch (as `insta::glob!`
    // does), so one run lists all the snapshots a model edit changed.
    let mut mismatched = Vec::new();
    for path in ir_files() {
        let ir = parse(&path);
        for function in ir.functions() {
            let name = format!("{}__{}", ir.model(), function.name());
            let body = snapshot_body(&ir, function.name());
            let outcome = panic::catch_unwind(AssertUnwindSafe(|| {
                settings.bind(|| insta::assert_snapshot!(name.as_str(), body));
            }));
            if outcome.is_err() {
                mismatched.push(name);
            }
        }
    }
    assert!(
        mismatched.is_empty(),
        "snapshots differ: {}\nreview the diffs above; accept with `INSTA_UPDATE=always cargo test -p dronegen-tests --test snapshots`",
        mismatched.join(", ")
    );
}

/// Every committed snapshot belongs to a function that exists, so removing
/// or renaming a function cannot leave a stale snapshot behind.
#[test]
fn no_orphaned_snapshots() {
    let expected: BTreeSet<String> = ir_files()
        .iter()
        .flat_map(|path| {
            let ir = parse(path);
            ir.functions()
                .iter()
                .map(|f| format!("{}__{}.snap", ir.model(), f.name()))
                .collect::<Vec<_>>()
        })
        .collect();
    let Ok(entries) = fs::read_dir(SNAPSHOT_DIR) else {
        return; // nothing committed yet: `generated_functions` reports each one
    };
    for entry in entries {
        let name = entry
            .expect("readable directory entry")
            .file_name()
            .to_string_lossy()
            .into_owned();
        if name.ends_with(".snap") {
            assert!(
                expected.contains(&name),
                "tests/tests/snapshots/{name} belongs to no function of generated/ir/*.json: delete it"
            );
        }
    }
}

/// The quadrotor IR as JSON, with `edit` applied to instruction `index` of
/// function `function`.
fn broken_quadrotor(
    function: &str,
    index: usize,
    edit: impl FnOnce(&mut serde_json::Value),
) -> String {
    let json =
        fs::read_to_string(Path::new(IR_DIR).join("quadrotor.json")).expect("quadrotor.json");
    let mut value: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
    let functions = value["functions"].as_array_mut().expect("functions array");
    let f = functions
        .iter_mut()
        .find(|f| f["name"] == function)
        .expect("function exists");
    edit(&mut f["instructions"][index]);
    serde_json::to_string_pretty(&value).expect("serialises")
}

/// Index of the first instruction of `function` with two operands.
fn first_binary(function: &str) -> usize {
    let ir = parse(&Path::new(IR_DIR).join("quadrotor.json"));
    let f = ir.function(function).expect("function exists");
    f.instructions()
        .iter()
        .position(|i| i.args().len() == 2)
        .expect("a binary instruction")
}

#[test]
fn malformed_ir_errors_name_file_function_instruction() {
    let file = "broken/quadrotor.json";

    let index = first_binary("jacobians");
    let json = broken_quadrotor("jacobians", index, |i| i["op"] = "frobnicate".into());
    let err = dronegen_emit::parse(&json, file).expect_err("unknown op must be rejected");
    assert_eq!(err.kind(), ErrorKind::UnknownOp, "{err:?}");
    let message = err.to_string();
    for part in [
        file,
        "jacobians",
        &format!("instruction {index}"),
        "frobnicate",
    ] {
        assert!(
            message.contains(part),
            "message {message:?} does not name {part:?}"
        );
    }

    let index = first_binary("dynamics");
    let json = broken_quadrotor("dynamics", index, |i| i["args"][1] = (index as u64).into());
    let err = dronegen_emit::parse(&json, file)
        .expect_err("an operand not defined before use must be rejected");
    assert_eq!(err.kind(), ErrorKind::Undefined, "{err:?}");
    assert_eq!(err.location().instruction, Some(index), "{err:?}");
    let message = err.to_string();
    for part in [
        file,
        "dynamics",
        &format!("instruction {index}"),
        &index.to_string(),
    ] {
        assert!(
            message.contains(part),
            "message {message:?} does not name {part:?}"
        );
    }

    let json = broken_quadrotor("dynamics", index, |i| i["args"][0] = 1_000_000_u64.into());
    let err =
        dronegen_emit::parse(&json, file).expect_err("an operand out of range must be rejected");
    assert_eq!(err.kind(), ErrorKind::Undefined, "{err:?}");
    assert!(err.message().contains("operand 1000000"), "{err:?}");
    assert!(err.to_string().contains(&format!("instruction {index}")));
}
