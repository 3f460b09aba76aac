//! Every benchmark anchor computes the generated code's numbers at the
//! benchmark's operating point, so `make bench` compares like with like.
//!
//! Tolerances, per entry, against the generated Rust `g`: CasADi's C runs the
//! same algorithm, `|c - g| <= 1e-12 |g|`; forward AD through the hand-written
//! model (the workspace's independent oracle) differs by rounding only,
//! `|ad - g| <= 1e-10 max(|g|, s)`; central differences have truncation
//! error, `|fd - g| <= 1e-5 max(|g|, s)`, where `s` is the largest `|g|` of
//! the entry's row: the size of the terms a cancelling entry is summed from.

use drone_dynamics::{quadrotor, rotor, state};
use dronegen_bench::operating_point::Ring;
use dronegen_bench::{
    CasadiQuadrotor, CasadiStep, OperatingPoint, finite_difference, forward_ad, reference,
};
use dronegen_tests::compare::assert_agrees_with_oracle;
use dronegen_tests::{ir, oracle};

/// What an entry's error is measured against, besides the entry itself.
#[derive(Clone, Copy)]
enum Floor {
    /// Nothing: strictly relative (exact where the entry is 0).
    None,
    /// The largest `|expected|` of the entry's row.
    Row,
}

/// The floor of each entry of the column-major `expected` with `rows` rows.
fn floors(rows: usize, expected: &[f64], floor: Floor) -> Vec<f64> {
    let row_scale: Vec<f64> = (0..rows)
        .map(|row| {
            expected[row..]
                .iter()
                .step_by(rows)
                .fold(0.0_f64, |scale, e| scale.max(e.abs()))
        })
        .collect();
    (0..expected.len())
        .map(|k| match floor {
            Floor::None => f64::MIN_POSITIVE,
            Floor::Row => row_scale[k % rows].max(f64::MIN_POSITIVE),
        })
        .collect()
}

/// Largest `|actual - expected| / max(|expected|, floor)` over the entries;
/// fails naming the entry when it exceeds `tolerance`.
fn assert_close(
    what: &str,
    rows: usize,
    actual: &[f64],
    expected: &[f64],
    tolerance: f64,
    floor: Floor,
) -> f64 {
    assert_eq!(actual.len(), expected.len(), "{what}: lengths");
    let floors = floors(rows, expected, floor);
    let mut worst = 0.0_f64;
    for (k, (&a, &e)) in actual.iter().zip(expected).enumerate() {
        let error = (a - e).abs() / e.abs().max(floors[k]);
        assert!(
            error.is_finite() && error <= tolerance,
            "{what}[{}, {}]: {a:e} vs generated {e:e} (relative error {error:e} > {tolerance:e})",
            k % rows,
            k / rows
        );
        worst = worst.max(error);
    }
    worst
}

/// [`assert_close`] for a value of the independent oracle (`oracle`) against
/// the generated `expected`: a failure names the oracle file to update and
/// the entry by its labels (`columns` labels the columns, empty for a vector).
fn assert_close_to_oracle(
    what: &str,
    columns: &[&str],
    oracle: &[f64],
    generated: &[f64],
    tolerance: f64,
    floor: Floor,
) -> f64 {
    let rows = state::LEN;
    assert_eq!(oracle.len(), generated.len(), "{what}: lengths");
    let floors = floors(rows, generated, floor);
    let mut worst = (0.0_f64, 0);
    for (k, (&a, &e)) in oracle.iter().zip(generated).enumerate() {
        let error = (a - e).abs() / e.abs().max(floors[k]);
        if error.is_nan() || error > worst.0 {
            worst = (error, k);
        }
    }
    let (error, k) = worst;
    let entry = match columns.get(k / rows) {
        Some(column) => format!("{}, {column}", state::LABELS[k % rows]),
        None => state::LABELS[k % rows].to_owned(),
    };
    assert_agrees_with_oracle(what, oracle::quadrotor::SOURCE, error, tolerance, || {
        format!(
            "at the benchmark's operating point, entry [{entry}]: oracle {:e} vs generated {:e}",
            oracle[k], generated[k]
        )
    });
    error
}

/// Strictly relative, and exact where the generated value is 0.
fn assert_relative(
    what: &str,
    rows: usize,
    actual: &[f64],
    expected: &[f64],
    tolerance: f64,
) -> f64 {
    assert_close(what, rows, actual, expected, tolerance, Floor::None)
}

#[test]
fn casadi_c_matches_generated_rust() {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let (x, u) = (&point.x, &point.u);
    let mut casadi = CasadiQuadrotor::new(point.model.params()).expect("CasADi C metadata");

    let f = quadrotor::dynamics(x, u, &params);
    let mut worst = assert_relative("f", state::LEN, &casadi.dynamics(x, u).unwrap(), &f, 1e-12);

    let (a, b) = quadrotor::jacobians(x, u, &params);
    let (ca, cb) = casadi.jacobians(x, u).unwrap();
    worst = worst.max(assert_relative("A", state::LEN, &ca, &a, 1e-12));
    worst = worst.max(assert_relative("B", state::LEN, &cb, &b, 1e-12));

    let (cf, ca, cb) = casadi.dynamics_and_jacobians(x, u).unwrap();
    let (f2, a2, b2) = quadrotor::dynamics_and_jacobians(x, u, &params);
    worst = worst.max(assert_relative("f of f_A_B", state::LEN, &cf, &f2, 1e-12));
    worst = worst.max(assert_relative("A of f_A_B", state::LEN, &ca, &a2, 1e-12));
    worst = worst.max(assert_relative("B of f_A_B", state::LEN, &cb, &b2, 1e-12));
    println!("CasADi C: worst relative error {worst:e}");

    // CasADi's patterns are the IR's (generated/ir/quadrotor.json): every
    // entry outside them is 0 in the generated Rust, and those inside are
    // structurally non-zero here.
    let ir = ir::load("quadrotor");
    let ir_a = ir::nonzero_positions(&ir, "jacobians", "A");
    let ir_b = ir::nonzero_positions(&ir, "jacobians", "B");
    assert_eq!(
        casadi.a_pattern().positions().collect::<Vec<_>>(),
        ir_a,
        "A: CasADi's C and the IR have different non-zeros; run `make generate`"
    );
    assert_eq!(
        casadi.b_pattern().positions().collect::<Vec<_>>(),
        ir_b,
        "B: CasADi's C and the IR have different non-zeros; run `make generate`"
    );
    for (row, col) in casadi.a_pattern().positions() {
        assert_ne!(
            a[row + state::LEN * col],
            0.0,
            "A[{row}, {col}] is structural"
        );
    }
    let (a_nz, b_nz) = casadi.jacobian_nonzeros(x, u).unwrap();
    assert_eq!(a_nz.len() + b_nz.len(), ir_a.len() + ir_b.len());
}

/// CasADi's step (the four stages composed and differentiated by CasADi)
/// against the generated step (the chain rule at run time): two derivations
/// of the same RK4, equal to rounding, at every point of the benchmarks'
/// ring and at three step lengths.
#[test]
fn casadi_c_step_matches_generated_step() {
    let point = OperatingPoint::new();
    let model = &point.model;
    let mut casadi = CasadiStep::new(model.params()).expect("CasADi C metadata");
    let ring = Ring::new();
    let mut worst = 0.0_f64;
    for (x, u) in ring.points() {
        for dt in [1e-3, 0.01, 0.05] {
            let (x_next, f, g) = model.step_and_jacobians(x, u, dt);
            let (cx, cf, cg) = casadi.step_and_jacobians(x, u, dt).unwrap();
            worst = worst.max(assert_close(
                "x_next",
                state::LEN,
                &cx,
                &x_next,
                1e-12,
                Floor::Row,
            ));
            worst = worst.max(assert_close("F", state::LEN, &cf, &f, 1e-12, Floor::Row));
            worst = worst.max(assert_close("G", state::LEN, &cg, &g, 1e-12, Floor::Row));
            assert_eq!(
                casadi.step(x, u, dt).unwrap(),
                cx,
                "quadrotor_step is the x_next of quadrotor_step_and_jacobians"
            );
        }
    }
    println!("CasADi C step: worst relative error {worst:e}");
}

#[test]
fn forward_ad_of_the_handwritten_model_matches_generated_jacobians() {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let (f, a, b) = quadrotor::dynamics_and_jacobians(&point.x, &point.u, &params);
    let (ad_f, ad_a, ad_b) =
        forward_ad::dynamics_and_jacobians(&point.x, &point.u, point.model.params());
    let worst = [
        assert_close_to_oracle("f (forward AD)", &[], &ad_f, &f, 1e-10, Floor::Row),
        assert_close_to_oracle(
            "A (forward AD)",
            &state::LABELS,
            &ad_a,
            &a,
            1e-10,
            Floor::Row,
        ),
        assert_close_to_oracle(
            "B (forward AD)",
            &rotor::LABELS,
            &ad_b,
            &b,
            1e-10,
            Floor::Row,
        ),
    ];
    println!(
        "forward AD: worst scaled error f {:e}, A {:e}, B {:e}",
        worst[0], worst[1], worst[2]
    );
    let (ja, jb) = forward_ad::jacobians(&point.x, &point.u, point.model.params());
    assert_eq!((ja, jb), (ad_a, ad_b));
}

#[test]
fn handwritten_model_matches_generated_dynamics() {
    let point = OperatingPoint::new();
    let f = point.model.dynamics(&point.x, &point.u);
    let hand = reference::dynamics(&point.x, &point.u, point.model.params());
    assert_close_to_oracle("f (hand-written)", &[], &hand, &f, 1e-12, Floor::Row);
}

#[test]
fn finite_differences_match_generated_jacobians() {
    let point = OperatingPoint::new();
    let (a, b) = point.model.jacobians(&point.x, &point.u);
    let (fd_a, fd_b) = finite_difference::jacobians(&point.model, &point.x, &point.u);
    let worst = [
        assert_close("FD A", state::LEN, &fd_a, &a, 1e-5, Floor::Row),
        assert_close("FD B", state::LEN, &fd_b, &b, 1e-5, Floor::Row),
    ];
    println!(
        "finite differences: worst scaled error A {:e}, B {:e}",
        worst[0], worst[1]
    );
}
