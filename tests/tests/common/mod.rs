//! Shared by the two snapshot families (`suite/symbolic.rs`,
//! `suite/snapshots.rs`): the committed IR files, the loop that compares one
//! snapshot per generated function, and the orphan check.
//!
//! Snapshots are named `FAMILY__MODEL__FUNCTION.snap` in
//! `tests/tests/snapshots/`. After a model edit, `make snapshots` accepts
//! them all; with `CI=true` a mismatch fails and nothing is written.

use std::collections::BTreeSet;
use std::fs;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use dronegen_emit::Ir;

/// The committed IR files.
pub const IR_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/ir");

/// Where the snapshots live: next to the test folders, named by family, not
/// by the module path of the test (set in [`assert_snapshots`]).
pub const SNAPSHOT_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots");

/// Every snapshot family: the prefix of its files. A `.snap` file of
/// another prefix is an orphan.
pub const FAMILIES: [&str; 2] = ["symbolic", "rust"];

/// `generated/ir/*.json`, sorted by name.
pub fn ir_files() -> Vec<PathBuf> {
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

/// An IR file, parsed and validated.
pub fn parse(path: &Path) -> Ir {
    let json = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    dronegen_emit::parse(&json, &display_name(path))
        .unwrap_or_else(|e| panic!("{e}; run `make generate`"))
}

/// A snapshot's page: which function, from which IR file, then `text` in a
/// code block of language `lang`.
pub fn page(ir: &Ir, function: &str, lang: &str, text: &str) -> String {
    format!(
        "# `{model}::{function}`\n\nFrom `{file}`.\n\n```{lang}\n{text}\n```\n",
        model = ir.model(),
        file = ir.file(),
        text = text.trim_end(),
    )
}

/// Compares snapshot `FAMILY__MODEL__FUNCTION` with `body(ir, function)`
/// for every function of every IR file, through `assert(name, body)`, the
/// family's own `insta::assert_snapshot!` (so the snapshot's `source` names
/// the family's test file). Every function is compared even after a
/// mismatch (as `insta::glob!` does), so one run lists all the snapshots a
/// model edit changed.
pub fn assert_snapshots(
    family: &str,
    body: impl Fn(&Ir, &str) -> String,
    assert: impl Fn(&str, String),
) {
    let mut settings = insta::Settings::clone_current();
    settings.set_omit_expression(true);
    settings.set_prepend_module_to_snapshot(false);
    settings.set_snapshot_path(SNAPSHOT_DIR);
    let mut mismatched = Vec::new();
    for path in ir_files() {
        let ir = parse(&path);
        for function in ir.functions() {
            let name = format!("{family}__{}__{}", ir.model(), function.name());
            let body = body(&ir, function.name());
            let outcome = panic::catch_unwind(AssertUnwindSafe(|| {
                settings.bind(|| assert(&name, body));
            }));
            if outcome.is_err() {
                mismatched.push(name);
            }
        }
    }
    assert!(
        mismatched.is_empty(),
        "snapshots differ: {}\nreview the diffs above; accept them all with `make snapshots`",
        mismatched.join(", ")
    );
}

/// Every committed snapshot of `family` belongs to a function that exists,
/// and every snapshot belongs to a family, so removing or renaming a
/// function cannot leave a stale snapshot behind.
pub fn assert_no_orphans(family: &str) {
    let expected: BTreeSet<String> = ir_files()
        .iter()
        .flat_map(|path| {
            let ir = parse(path);
            ir.functions()
                .iter()
                .map(|f| format!("{family}__{}__{}.snap", ir.model(), f.name()))
                .collect::<Vec<_>>()
        })
        .collect();
    let Ok(entries) = fs::read_dir(SNAPSHOT_DIR) else {
        return; // nothing committed yet: the snapshot test reports each one
    };
    for entry in entries {
        let name = entry
            .expect("readable directory entry")
            .file_name()
            .to_string_lossy()
            .into_owned();
        let Some(stem) = name.strip_suffix(".snap") else {
            continue;
        };
        let prefix = stem.split("__").next().unwrap_or_default();
        assert!(
            FAMILIES.contains(&prefix),
            "tests/tests/snapshots/{name} is of no snapshot family ({}): delete it",
            FAMILIES.join(", ")
        );
        if prefix == family {
            assert!(
                expected.contains(&name),
                "tests/tests/snapshots/{name} belongs to no function of generated/ir/*.json: delete it"
            );
        }
    }
}
