//! Error measures for comparing generated values with reference values, and
//! the one failure message of a disagreement with the oracle.

use crate::oracle;

/// Relative error of `actual` against `expected`, measured against the
/// largest entry of each block of `block` consecutive entries of `expected`
/// (a block is one physical quantity, such as `V_dot`, so its entries share a
/// unit and a scale): `max_i |a_i - e_i| / max_j |e_j|` over each block,
/// maximised over the blocks. `floor` is a lower bound of the scale, so a
/// block that is exactly zero measures the absolute error divided by `floor`.
pub fn block_relative_error(actual: &[f64], expected: &[f64], block: usize, floor: f64) -> f64 {
    assert_eq!(actual.len(), expected.len(), "length mismatch");
    let mut worst = 0.0_f64;
    for (a, e) in actual.chunks(block).zip(expected.chunks(block)) {
        let scale = e.iter().fold(floor, |s, v| s.max(v.abs()));
        for (ai, ei) in a.iter().zip(e) {
            let err = (ai - ei).abs() / scale;
            // NaN must not hide: it makes the result NaN.
            if err.is_nan() || err > worst {
                worst = err;
            }
        }
    }
    worst
}

/// Entry-wise relative error `|a - e| / max(|e|, floor)`, maximised.
pub fn entry_relative_error(actual: &[f64], expected: &[f64], floor: f64) -> f64 {
    assert_eq!(actual.len(), expected.len(), "length mismatch");
    actual
        .iter()
        .zip(expected)
        .map(|(a, e)| (a - e).abs() / e.abs().max(floor))
        .fold(0.0, |w: f64, v| if v.is_nan() || v > w { v } else { w })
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

    #[test]
    fn blocks_scale_separately() {
        let e = [1000.0, 0.0, 1.0, 1.0];
        let a = [1000.0, 1.0, 1.0, 1.0 + 1e-9];
        assert_eq!(block_relative_error(&a, &e, 2, 1e-300), 1e-3);
        assert!(block_relative_error(&a, &e, 4, 1e-300) <= 1e-3);
        assert!(entry_relative_error(&[f64::NAN], &[1.0], 1.0).is_nan());
        assert!(block_relative_error(&[f64::NAN], &[1.0], 1, 1.0).is_nan());
    }

    #[test]
    fn disagreement_names_the_files_to_update() {
        let source = oracle::frames::SOURCE;
        let failure = std::panic::catch_unwind(|| {
            assert_agrees_with_oracle("R_E^b", source, f64::NAN, 1e-12, || "at x".into());
        })
        .expect_err("NaN fails");
        let message = failure
            .downcast_ref::<String>()
            .expect("a formatted message");
        assert!(message.contains("tests/src/oracle/frames.rs"), "{message}");
        assert!(message.contains("codegen/tests/reference.py"), "{message}");
        assert_agrees_with_oracle("R_E^b", source, 1e-13, 1e-12, String::new);
    }
}
