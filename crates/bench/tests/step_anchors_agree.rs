//! Every anchor of the `step` benchmark group computes the model's step at
//! the benchmark's operating point, so `make bench` compares like with like.
//!
//! Per column of `F` and `G` (`max_i |a_ij - e_ij| / max_i |e_ij|`) against
//! `Quadrotor::step_and_jacobians`: the CasADi-derived step (its generated
//! Rust and CasADi's C) and forward AD through the oracle's step are exact to
//! rounding, `1e-12`; central differences of the step have truncation and
//! round-off error, `1e-6`.

use drone_dynamics::quadrotor;
use dronegen_bench::{CasadiStep, OperatingPoint, finite_difference, forward_ad};
use dronegen_tests::compare::block_relative_error;

const DT: f64 = 0.01;

/// Worst per-column error of `(x_next, F, G)` against the model's.
fn error(
    actual: &([f64; 12], [f64; 144], [f64; 48]),
    expected: &([f64; 12], [f64; 144], [f64; 48]),
) -> f64 {
    block_relative_error(&actual.0, &expected.0, 3, 1.0)
        .max(block_relative_error(&actual.1, &expected.1, 12, 1e-300))
        .max(block_relative_error(&actual.2, &expected.2, 12, 1e-300))
}

#[test]
fn step_anchors_compute_the_models_step() {
    let point = OperatingPoint::new();
    let (x, u) = (&point.x, &point.u);
    let params = point.param_array();
    let ours = point.model.step_and_jacobians(x, u, DT);
    let derived = quadrotor::step_and_jacobians_prepared(
        x,
        u,
        &[DT],
        &quadrotor::prepare_step_and_jacobians(&params),
    );
    let casadi = CasadiStep::new(point.model.params())
        .expect("CasADi C metadata")
        .step_and_jacobians(x, u, DT)
        .expect("CasADi C call");
    let ad = forward_ad::step_and_jacobians(x, u, point.model.params(), DT);
    let fd = finite_difference::step_jacobians(&point.model, x, u, DT);
    let errors = [
        error(&derived, &ours),
        error(&casadi, &ours),
        error(&ad, &ours),
        error(&fd, &ours),
    ];
    println!(
        "step anchors against Quadrotor::step_and_jacobians: CasADi-derived Rust {:e}, CasADi C {:e}, forward AD {:e}, finite differences {:e}",
        errors[0], errors[1], errors[2], errors[3]
    );
    for (name, error, tolerance) in [
        ("CasADi-derived Rust", errors[0], 1e-12),
        ("CasADi C", errors[1], 1e-12),
        ("forward AD through the oracle", errors[2], 1e-12),
        ("central differences", errors[3], 1e-6),
    ] {
        assert!(
            error <= tolerance,
            "{name}: error {error:e} > {tolerance:e}"
        );
    }
    // The step alone, both ways: the model's is the finite differences' centre.
    assert_eq!(fd.0, point.model.step(x, u, DT));
    let derived_x = quadrotor::step_prepared(x, u, &[DT], &quadrotor::prepare_step(&params));
    assert!(block_relative_error(&derived_x, &ours.0, 3, 1.0) <= 1e-15);
}
