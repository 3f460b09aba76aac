//! insta snapshots of the symbolic view of every generated function
//! (`dronegen_emit::symbolic`), one per function, named
//! `symbolic__MODEL__FUNCTION`, in `tests/tests/snapshots/`.
//!
//! This is the review surface of a model edit: each output entry on its own
//! line, as an expression in the inputs' labels, so the diff names the
//! entries that moved and how, and the op counts show what the edit costs.
//! Accept new snapshots with `make snapshots`; with `CI=true` a mismatch
//! fails and nothing is written.

use crate::common;

/// The family of these snapshots: their files' prefix.
const FAMILY: &str = "symbolic";

fn body(ir: &dronegen_emit::Ir, function: &str) -> String {
    let view = dronegen_emit::symbolic(ir, function).unwrap_or_else(|e| panic!("{e}"));
    common::page(ir, function, "text", &view)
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
