//! insta snapshots of the emitted Rust of every generated function
//! (`dronegen_emit::emit_function`), one per function, named
//! `rust__MODEL__FUNCTION`, in `tests/tests/snapshots/` (the symbolic view,
//! the review surface of a model edit, has its own: `symbolic.rs`). The
//! per-call function's statements are printed once: the lane-wise and
//! `_into` forms are checked to be them and folded to a line that says so
//! ([`derived`]). The
//! instruction listing, for debugging the emitter, is not snapshotted:
//! `cargo run -p dronegen-emit --example emit -- generated/ir/MODEL.json --listing FUNCTION`.
//!
//! Accept new snapshots with `make snapshots`; with `CI=true` a mismatch
//! fails and nothing is written.

mod derived;

use crate::common;

use std::fs;
use std::path::Path;

use common::IR_DIR;
use dronegen_emit::ErrorKind;

/// The family of these snapshots: their files' prefix.
const FAMILY: &str = "rust";

fn body(ir: &dronegen_emit::Ir, function: &str) -> String {
    let rust = dronegen_emit::emit_function(ir, function).unwrap_or_else(|e| panic!("{e}"));
    let folded = derived::fold(&rust, function);
    common::page(ir, function, "rust", &folded)
}

#[test]
fn generated_functions() {
    common::assert_snapshots(FAMILY, body, |name, body| {
        insta::assert_snapshot!(name, body);
    });
}

#[test]
fn no_orphaned_snapshots() {
    common::assert_no_orphans(FAMILY);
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
    let ir = common::parse(&Path::new(IR_DIR).join("quadrotor.json"));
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
