//! The single-precision build of CasADi's C (`casadi_real` as `float`,
//! `build.rs`) computes the `f64` build's numbers to single-precision
//! rounding, and so does the generated `drone_dynamics::f32` it is timed
//! against: a check that the wrapper hands the `f32` library the right
//! data and reads back the right outputs.
//!
//! Per entry, `|c32 - c64| <= 1e-4 max(|c64|, s)`, where `s` is the largest
//! `|c64|` of the same output (`xdot`, `A` or `B`) and at least 1 (SI
//! units: at hover `xdot` is zero, a difference of thrust and weight, terms
//! of the size of `g`). The `f32` inputs are the `f64` ones rounded.

use drone_dynamics::{quadrotor, rotor, state};
use dronegen_bench::operating_point::{OperatingPoint, Ring};
use dronegen_bench::{CasadiQuadrotor, CasadiQuadrotorF32};

const TOLERANCE: f64 = 1e-4;

/// Largest `|actual - expected| / max(|expected|, s)`; fails naming the
/// entry when it exceeds [`TOLERANCE`].
fn assert_close(what: &str, actual: &[f32], expected: &[f64]) -> f64 {
    assert_eq!(actual.len(), expected.len(), "{what}: lengths");
    let scale = expected.iter().fold(1.0_f64, |s, e| s.max(e.abs()));
    let mut worst = 0.0_f64;
    for (k, (&a, &e)) in actual.iter().zip(expected).enumerate() {
        let error = (f64::from(a) - e).abs() / e.abs().max(scale);
        assert!(
            error.is_finite() && error <= TOLERANCE,
            "{what}[{k}]: f32 {a:e} vs f64 {e:e} (error {error:e} > {TOLERANCE:e})"
        );
        worst = worst.max(error);
    }
    worst
}

#[allow(
    clippy::cast_possible_truncation,
    reason = "rounding to f32 is the point"
)]
fn round<const N: usize>(x: &[f64; N]) -> [f32; N] {
    x.map(|v| v as f32)
}

/// Compares both builds, and the generated `f32` model, at `(x, u)`.
fn check(what: &str, x: &[f64; state::LEN], u: &[f64; rotor::COUNT]) {
    let point = OperatingPoint::new();
    let mut c64 = CasadiQuadrotor::new(point.model.params()).expect("CasADi C metadata");
    let model32 = point.model_f32();
    let mut c32 =
        CasadiQuadrotorF32::from_array(&model32.params().to_array()).expect("CasADi C metadata");
    assert_eq!(c32.a_pattern(), c64.a_pattern());
    assert_eq!(c32.b_pattern(), c64.b_pattern());
    let (x32, u32) = (round(x), round(u));

    let f64_xdot = c64.dynamics(x, u).expect("f64 call");
    let f32_xdot = c32.dynamics(&x32, &u32).expect("f32 call");
    let mut worst = assert_close(&format!("{what}: xdot"), &f32_xdot, &f64_xdot);
    let rust_xdot = model32.dynamics(&x32, &u32);
    worst = worst.max(assert_close(
        &format!("{what}: generated f32 xdot"),
        &rust_xdot,
        &f64_xdot,
    ));

    let (xdot, a, b) = c64.dynamics_and_jacobians(x, u).expect("f64 call");
    let (xdot32, a32, b32) = c32.dynamics_and_jacobians(&x32, &u32).expect("f32 call");
    assert_eq!(xdot32, f32_xdot, "{what}: the fused call's xdot");
    assert_eq!(xdot, f64_xdot, "{what}: the fused call's xdot (f64)");
    worst = worst.max(assert_close(&format!("{what}: A"), &a32, &a));
    worst = worst.max(assert_close(&format!("{what}: B"), &b32, &b));
    let (ja32, jb32) = c32.jacobians(&x32, &u32).expect("f32 call");
    assert_eq!(
        (ja32, jb32),
        (a32, b32),
        "{what}: jacobians and the fused call"
    );
    let (_, ra32, rb32) = model32.dynamics_and_jacobians(&x32, &u32);
    worst = worst.max(assert_close(&format!("{what}: generated f32 A"), &ra32, &a));
    worst = worst.max(assert_close(&format!("{what}: generated f32 B"), &rb32, &b));
    println!("{what}: largest error {worst:.2e}");
}

#[test]
fn f32_build_agrees_with_f64_at_hover() {
    let point = OperatingPoint::new();
    let n_h = point.model.params().hover_rotor_speed();
    check("hover", &[0.0; state::LEN], &[n_h; rotor::COUNT]);
}

#[test]
fn f32_build_agrees_with_f64_at_varied_points() {
    let point = OperatingPoint::new();
    check("operating point", &point.x, &point.u);
    // A pseudo-random point of the benchmarks' ring.
    let ring = Ring::new();
    let (x, u) = ring.points().nth(17).expect("64 points");
    check("ring point 17", x, u);
}

#[test]
fn the_f32_entry_points_are_the_f32_librarys() {
    // A call with the wrong number of inputs names the f32 library's function.
    let point = OperatingPoint::new();
    let model32 = point.model_f32();
    let c32 =
        CasadiQuadrotorF32::from_array(&model32.params().to_array()).expect("CasADi C metadata");
    // The f32 library's `A` has the IR's structural non-zeros (the
    // generated crate's count, from generated/ir/quadrotor.json).
    assert_eq!(
        c32.a_pattern().nnz(),
        quadrotor::JACOBIANS_A_NONZEROS,
        "quadrotor_f32_jacobians: A's non-zeros against the IR's; if the IR moved, run `make generate`"
    );
    let mut dynamics =
        dronegen_bench::casadi::Function::new(dronegen_bench::casadi::QUADROTOR_F32_DYNAMICS)
            .expect("CasADi C metadata");
    assert_eq!(dynamics.name(), "quadrotor_f32_dynamics");
    let error = dynamics.call(&[], &mut []).unwrap_err();
    assert!(
        error.to_string().starts_with("quadrotor_f32_dynamics:"),
        "{error}"
    );
}
