//! The prediction model against central finite differences of the `f64`
//! RK4 step (an independent check of `A` and `B` and of their layout).

use drone_dynamics::{Quadrotor, QuadrotorParams, state};
use dronegen_mpc::hover_model;

/// The hover model's `f32` entries against central differences of
/// `Quadrotor::step` at the trim, `dt` = one period at 200 Hz.
#[test]
fn a_and_b_match_finite_differences_of_the_rk4_step() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let dt = 1.0 / 200.0;
    let model = hover_model(&quad, dt).unwrap();
    let (x0, u0) = (model.trim.x, model.trim.u);
    // f32 keeps 24 bits: each entry within a few of its ulps of the exact
    // value, plus what the differences themselves miss (h^2 truncation and
    // f64 rounding over h, below 1e-9 here)
    let check = |what: &str, row: usize, col: usize, got: f32, expected: f64| {
        let tolerance = 4.0 * f64::from(f32::EPSILON) * expected.abs() + 1e-9;
        let error = (f64::from(got) - expected).abs();
        assert!(
            error <= tolerance,
            "{what}[{}, {col}]: f32 model {got}, finite difference {expected}, error {error:e} > {tolerance:e}",
            state::LABELS[row]
        );
    };
    let h = 1e-6;
    for col in 0..state::LEN {
        let (mut plus, mut minus) = (x0, x0);
        plus[col] += h;
        minus[col] -= h;
        let (xp, xm) = (quad.step(&plus, &u0, dt), quad.step(&minus, &u0, dt));
        for row in 0..state::LEN {
            check(
                "A",
                row,
                col,
                model.a[col][row],
                (xp[row] - xm[row]) / (2.0 * h),
            );
        }
    }
    let h = 1e-3; // rev/s, of about 72
    for col in 0..4 {
        let (mut plus, mut minus) = (u0, u0);
        plus[col] += h;
        minus[col] -= h;
        let (xp, xm) = (quad.step(&x0, &plus, dt), quad.step(&x0, &minus, dt));
        for row in 0..state::LEN {
            check(
                "B",
                row,
                col,
                model.b[col][row],
                (xp[row] - xm[row]) / (2.0 * h),
            );
        }
    }
    // the model is not trivially right: the period couples position to tilt
    // (g dt^2 / 2 in p_n per rad of pitch) and thrust to the climb rate
    assert!(model.a[state::THETA][state::P_N].abs() > 1e-4);
    assert!(model.b[0][state::W] < 0.0);
}

#[test]
fn refuses_a_bad_step_length() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    for dt in [0.0, -1.0, f64::NAN] {
        assert!(hover_model(&quad, dt).is_err(), "dt = {dt}");
    }
}
