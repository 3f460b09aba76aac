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

/// A bad input: exit status 2, nothing on stdout, one line `error: ...` on
/// stderr containing every needle, and no panic.
pub fn assert_error(args: &[&str], needles: &[&str]) {
    let out = dronegen(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "dronegen {args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "dronegen {args:?} printed to stdout");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "dronegen {args:?}: not one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    for needle in needles {
        assert!(
            lines[0].contains(needle),
            "dronegen {args:?}: `{needle}` not in {stderr}"
        );
    }
    assert!(!stderr.contains("panicked") && !stderr.contains("backtrace"));
}

/// The rows of a JSON matrix (an array of arrays).
pub fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("an array").iter().map(vector).collect()
}

/// `v0,v1,...`, each printed so that it parses back to the same bits.
pub fn csv(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// The bound of a central difference of row `row` of a Jacobian: `tolerance`
/// relative to the largest entry of the row (the size of the terms its
/// derivative sums), so that a cancelling entry is not judged against itself.
pub fn row_bound(jacobian: &[Vec<f64>], row: usize, tolerance: f64) -> f64 {
    tolerance * jacobian[row].iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}
