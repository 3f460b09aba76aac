//! Comparisons of generated values with reference values, entry by entry,
//! each within an allowance proportional to the size of the terms the entry
//! is summed from ([`crate::scale`]), and the failure message that names
//! what disagrees: the reference file to update, the function, the entry
//! by its label (`A[w, q]`, `xdot[p_d]`) and both values.

use dronegen_emit::ir::Output;

use crate::oracle;

/// Allowed disagreement of two evaluations of the same terms, in units of
/// `f64::EPSILON` times the entry's term scale `S` from the IR
/// ([`crate::scale`]). The generated code's error is at most about
/// `depth * eps/2 * S`, and the deepest IR entry is 12 operations deep. The
/// oracle evaluates the same terms grouped its own way (a rotation as
/// quaternion products, derivatives by Dual arithmetic), a few operations
/// deeper, and where its grouping has larger intermediate terms than the
/// IR's its own scale exceeds `S` by a small factor: 64 covers both
/// (observed: at most about half of it, on a quaternion model's rotation
/// entry; most comparisons use below 5 %).
pub const TERM_ROUNDING: f64 = 64.0;

/// The allowance `TERM_ROUNDING * eps * S` of each entry of term scale `S`.
#[must_use]
pub fn allowance(scale: &[f64]) -> Vec<f64> {
    scale
        .iter()
        .map(|s| TERM_ROUNDING * f64::EPSILON * s)
        .collect()
}

/// The label of entry `flat` (column-major) of `output`: `xdot[p_d]` for a
/// column vector, `A[w, q]` for a matrix (row, column), from the IR's labels.
#[must_use]
pub fn entry_label(output: &Output, flat: usize) -> String {
    let (row, col) = (flat % output.rows(), flat / output.rows());
    let name = |labels: Option<&[String]>, i: usize| {
        labels
            .and_then(|l| l.get(i))
            .cloned()
            .unwrap_or_else(|| i.to_string())
    };
    if output.cols() == 1 {
        format!("{}[{}]", output.name(), name(output.row_labels(), row))
    } else {
        format!(
            "{}[{}, {}]",
            output.name(),
            name(output.row_labels(), row),
            name(output.col_labels(), col)
        )
    }
}

/// The entry that exceeds its allowance most: `(index, |a - e| / allowed)`.
/// Equal values are `0` whatever the allowance; a NaN on either side is
/// `NaN`, which no comparison passes.
#[must_use]
pub fn worst_entry(actual: &[f64], expected: &[f64], allowed: &[f64]) -> (usize, f64) {
    assert!(
        actual.len() == expected.len() && actual.len() == allowed.len(),
        "length mismatch: {} actual, {} expected, {} allowances",
        actual.len(),
        expected.len(),
        allowed.len()
    );
    let mut worst = (0, 0.0_f64);
    for (i, ((a, e), t)) in actual.iter().zip(expected).zip(allowed).enumerate() {
        let ratio = if a == e { 0.0 } else { (a - e).abs() / t };
        if ratio.is_nan() || ratio > worst.1 {
            worst = (i, ratio);
            if ratio.is_nan() {
                break;
            }
        }
    }
    worst
}

/// What the generated values are compared with, for the failure message.
#[derive(Clone, Copy, Debug)]
pub enum Reference<'a> {
    /// The independent oracle: `source` is the file that computed the
    /// expectation (one of the `SOURCE` constants of [`oracle`]), the file
    /// to update when the model changed on purpose.
    Oracle(&'a str),
    /// Anything else: another way of computing the same quantity (a
    /// separate generated function, a finite difference), described.
    Other(&'a str),
}

/// Fails unless every entry of `actual` is within `allowed` of `expected`
/// (a NaN fails), naming the worst entry by `label(index)`, both values,
/// the difference and the allowance; for the [`Reference::Oracle`] the file
/// to update. `what` names the generated quantity (`quadrotor::dynamics`),
/// `context` the point. Returns the worst `|a - e| / allowed`.
#[track_caller]
pub fn assert_entries_agree(
    what: &str,
    reference: Reference<'_>,
    label: impl Fn(usize) -> String,
    actual: &[f64],
    expected: &[f64],
    allowed: &[f64],
    context: impl FnOnce() -> String,
) -> f64 {
    let (i, ratio) = worst_entry(actual, expected, allowed);
    if ratio <= 1.0 {
        return ratio;
    }
    let (a, e, t) = (actual[i], expected[i], allowed[i]);
    let detail = format!(
        "{what} {}: generated {a:e}, expected {e:e}, difference {:e} > allowed {t:e}",
        label(i),
        (a - e).abs()
    );
    match reference {
        Reference::Oracle(source) => panic!(
            "{source}: the independent oracle disagrees with the generated {detail}\n{}\n\
             If the derivation changed on purpose, update the oracle ({}, here {source}) \
             and the Python tests' reference codegen/tests/reference.py.",
            context(),
            oracle::SOURCE,
        ),
        Reference::Other(against) => {
            panic!("{detail} (against {against})\n{}", context())
        }
    }
}

/// [`assert_entries_agree`] for output `output` of an IR function, its
/// entries labelled from the IR, within [`allowance`] of their term scales.
#[track_caller]
pub fn assert_output_agrees(
    what: &str,
    reference: Reference<'_>,
    output: &Output,
    actual: &[f64],
    expected: &[f64],
    scale: &[f64],
    context: impl FnOnce() -> String,
) -> f64 {
    assert_entries_agree(
        what,
        reference,
        |i| entry_label(output, i),
        actual,
        expected,
        &allowance(scale),
        context,
    )
}

/// Fails unless `error <= tolerance` (a NaN error fails), with a message
/// that says what disagrees with which oracle file and what to update:
/// `what` names the generated quantity, `source` the oracle file that
/// computed the expectation (one of the `SOURCE` constants of
/// [`oracle`]), `context` the point and the values.
#[track_caller]
pub fn assert_agrees_with_oracle(
    what: &str,
    source: &str,
    error: f64,
    tolerance: f64,
    context: impl FnOnce() -> String,
) {
    assert!(
        error <= tolerance,
        "generated {what} disagrees with the independent oracle {source}: \
         error {error:e} > {tolerance:e}\n{}\n\
         If the derivation changed on purpose, update the oracle ({}, here {source}) \
         and the Python tests' reference codegen/tests/reference.py.",
        context(),
        oracle::SOURCE,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir;

    #[test]
    fn the_worst_entry_is_measured_against_its_own_allowance() {
        let (i, r) = worst_entry(&[1.0, 2.0, 3.5], &[1.0, 2.5, 3.0], &[0.0, 1.0, 0.25]);
        assert_eq!((i, r), (2, 2.0));
        assert!(worst_entry(&[f64::NAN], &[1.0], &[1.0]).1.is_nan());
        assert_eq!(worst_entry(&[0.0], &[0.0], &[0.0]), (0, 0.0));
    }

    #[test]
    fn entries_are_labelled_from_the_ir() {
        let model = ir::load("quadrotor");
        let f = ir::function(&model, "dynamics_and_jacobians");
        let [xdot, a, _] = f.outputs() else {
            panic!("three outputs")
        };
        assert_eq!(entry_label(xdot, 2), "xdot[p_d]");
        // Row w (8), column q (10).
        assert_eq!(entry_label(a, 8 + 12 * 10), "A[w, q]");
    }

    #[test]
    fn disagreement_names_the_file_the_entry_and_both_values() {
        let model = ir::load("quadrotor");
        let f = ir::function(&model, "dynamics");
        let source = oracle::quadrotor::SOURCE;
        let failure = std::panic::catch_unwind(|| {
            assert_output_agrees(
                "quadrotor::dynamics",
                Reference::Oracle(source),
                &f.outputs()[0],
                &[0.0, 0.0, 1.5],
                &[0.0, 0.0, 1.25],
                &[1.0, 1.0, 1.0],
                || "at x".into(),
            );
        })
        .expect_err("0.25 is far beyond 64 eps");
        let message = failure
            .downcast_ref::<String>()
            .expect("a formatted message");
        for part in [
            "tests/src/oracle/quadrotor.rs",
            "codegen/tests/reference.py",
            "quadrotor::dynamics xdot[p_d]",
            "1.5e0",
            "1.25e0",
        ] {
            assert!(message.contains(part), "{part}: {message}");
        }
        assert_agrees_with_oracle("R_E^b", source, 1e-13, 1e-12, String::new);
    }
}
