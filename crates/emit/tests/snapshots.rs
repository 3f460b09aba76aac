//! Snapshots of the fixture's listing, symbolic view and emitted Rust: the review surface
//! of a change to the emitter. `cargo insta review` accepts a change; with
//! `CI=true` a mismatch fails.

mod common;

use common::example_ir;

fn settings() -> insta::Settings {
    let mut settings = insta::Settings::clone_current();
    settings.set_omit_expression(true);
    settings
}

#[test]
fn listings() {
    let ir = example_ir();
    for function in ["readme", "all_ops"] {
        let listing = dronegen_emit::listing(&ir, function).unwrap();
        settings().bind(|| insta::assert_snapshot!(format!("listing_{function}"), listing));
    }
}

#[test]
fn symbolic_views() {
    let ir = example_ir();
    for function in ["readme", "all_ops"] {
        let view = dronegen_emit::symbolic(&ir, function).unwrap();
        settings().bind(|| insta::assert_snapshot!(format!("symbolic_{function}"), view));
    }
}

#[test]
fn emitted_file() {
    let code = dronegen_emit::emit(&example_ir()).unwrap();
    settings().bind(|| insta::assert_snapshot!("example_rs", code));
}
