//! The spec pins: the hand-derived closed forms of `docs/model.md`, checked
//! against the generated crate. This file (with its modules in `spec/`) is
//! the one place outside the derivation that restates the model; every
//! failure names the docs/model.md section and formula it checks. Other
//! tests check properties, or compare with the independent oracle or with
//! the generated model itself, so that a model edit breaks only these pins
//! and the references.

mod control;
mod errata;
mod hover;
mod vectors;

/// Fails unless `got` is within `allowed` of `expected`, the value
/// docs/model.md section `section` gives by `formula`.
#[track_caller]
pub fn assert_pin(
    section: &str,
    formula: &str,
    got: f64,
    expected: f64,
    allowed: f64,
    context: impl FnOnce() -> String,
) {
    assert!(
        got == expected || (got - expected).abs() <= allowed,
        "docs/model.md, section \"{section}\": {formula}: generated {got:e}, the formula gives \
         {expected:e} (difference {:e} > allowed {allowed:e})\n{}",
        (got - expected).abs(),
        context()
    );
}

/// Fails unless `value` rounds to `printed`, a number docs/model.md section
/// `section` prints for `quantity`: within half a unit of its last digit.
#[track_caller]
pub fn assert_printed(section: &str, quantity: &str, value: f64, printed: &str) {
    let (mantissa, exponent) = printed.split_once('e').unwrap_or((printed, "0"));
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len());
    let exponent: i32 = exponent.parse().expect("a printed exponent");
    let half_unit = 0.5 * 10f64.powi(exponent - decimals as i32);
    let expected: f64 = printed.parse().expect("a printed number");
    assert!(
        (value - expected).abs() <= half_unit * (1.0 + 1e-9),
        "docs/model.md, section \"{section}\": {quantity} is printed as {printed}, \
         the generated crate gives {value}"
    );
}
