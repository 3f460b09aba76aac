//! Shared by the CLI's integration tests: running the built binary and
//! reading its JSON.

#![allow(dead_code, reason = "each test file uses a part")]

use serde_json::Value;
use std::process::{Command, Output};

/// Runs the built `dronegen` with `args`.
pub fn dronegen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dronegen"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs a command that must succeed; returns its stdout.
pub fn ok(args: &[&str]) -> String {
    let out = dronegen(args);
    assert!(
        out.status.success(),
        "dronegen {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The JSON printed by a command that must succeed.
pub fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("valid JSON")
}

/// A JSON array of numbers.
pub fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}
