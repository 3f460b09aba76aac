//! The hover trim (docs/model.md "Hover equilibrium of `quadrotor`") as a
//! property of the generated model: its rotor speed is the oracle's, every
//! entry of `x_dot` vanishes there (within the size of the terms that
//! cancel) at any position and yaw, and `A`, `B` there are the oracle's,
//! every entry, zeros included. The closed forms of those entries are spec
//! pins (`spec.rs`, module `hover`).

use drone_dynamics::{Quadrotor, QuadrotorParams, quadrotor, state};
use dronegen_tests::compare::{Reference, TERM_ROUNDING, allowance, assert_entries_agree};
use dronegen_tests::oracle::{self, Airframe};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};

fn model_of(params: &QuadrotorParams) -> Quadrotor {
    Quadrotor::new(*params).expect("valid parameters")
}

/// The default airframe and `count` random ones.
fn airframes(rng: &mut SplitMix64, count: usize) -> Vec<QuadrotorParams> {
    let mut airframes = vec![QuadrotorParams::default()];
    airframes.extend((0..count).map(|_| sampling::airframe(rng)));
    airframes
}

/// Fails unless every `x_dot` entry at `x`, `u` is zero within the
/// term-scale allowance (the terms cancel at an equilibrium); returns the
/// worst fraction of the allowance used.
fn assert_equilibrium(
    dynamics: &ScaledFunction,
    params: &QuadrotorParams,
    x: &[f64; state::LEN],
    u: &[f64; 4],
) -> f64 {
    let p = params.to_array();
    let scales = dynamics.scales(&[x, u, &p]);
    let xdot = quadrotor::dynamics(x, u, &p);
    assert_entries_agree(
        &dynamics.name(),
        Reference::Other("x_dot = 0 at the hover trim"),
        |i| dronegen_tests::compare::entry_label(dynamics.output(0), i),
        &xdot,
        &[0.0; state::LEN],
        &allowance(&scales[0]),
        || format!("x = {x:?}\n u = {u:?}\n params = {params:?}"),
    )
}

#[test]
fn trim_speed_is_the_oracles_and_the_trim_is_an_equilibrium() {
    let dynamics = ScaledFunction::load("quadrotor", "dynamics");
    let mut rng = SplitMix64::new(0x40_0001);
    for params in &airframes(&mut rng, 200) {
        let expected = Airframe::from(params).hover_rotor_speed();
        let model = model_of(params);
        let trim = model.hover_trim();
        let n_h = trim.u[0];
        // A square root of a product and a quotient: no sums, so its terms
        // are its value.
        assert_entries_agree(
            "Quadrotor::hover_trim",
            Reference::Oracle(oracle::params::SOURCE),
            |_| "n_h".into(),
            &[n_h],
            &[expected],
            &[TERM_ROUNDING * f64::EPSILON * expected],
            || format!("params = {params:?}"),
        );
        assert_eq!(trim.u, [n_h; 4]);
        assert_eq!(
            trim.x,
            [0.0; state::LEN],
            "trim state is the origin, level, psi = 0, at rest"
        );
        // closed form: no iterations; the residual is that of the dynamics there
        assert_eq!(trim.iterations, 0);
        let xdot = model.dynamics(&trim.x, &trim.u);
        let residual = xdot[state::U..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(trim.residual, residual);
        assert_equilibrium(&dynamics, params, &trim.x, &trim.u);
    }
}

/// The hover trim moved to a random position (from the state's declared
/// ranges) and yawed by a random `psi`.
fn moved_trim(rng: &mut SplitMix64, trim_x: &[f64; state::LEN]) -> [f64; state::LEN] {
    let drawn = sampling::state(rng);
    let mut x = *trim_x;
    for i in [state::P_N, state::P_E, state::P_D, state::PSI] {
        x[i] = drawn[i];
    }
    x
}

#[test]
fn trim_is_equilibrium_at_any_yaw_and_position() {
    let dynamics = ScaledFunction::load("quadrotor", "dynamics");
    let mut rng = SplitMix64::new(0x40_0002);
    let mut worst = 0.0_f64;
    for params in &airframes(&mut rng, 500) {
        let trim = model_of(params).hover_trim();
        for _ in 0..4 {
            let x = moved_trim(&mut rng, &trim.x);
            worst = worst.max(assert_equilibrium(&dynamics, params, &x, &trim.u));
        }
    }
    eprintln!("hover trim: worst |x_dot| {worst:.2e} of the term-scale allowance");
}

/// Compares the generated `A`, `B` at the hover trim of `params`, at `x`,
/// with the oracle's, every entry, within the term-scale allowance; returns
/// the worst fraction of it used.
fn check_hover(jacobians: &ScaledFunction, params: &QuadrotorParams, x: &[f64; 12]) -> f64 {
    let trim = model_of(params).hover_trim();
    let p = params.to_array();
    let (a, b) = quadrotor::jacobians(x, &trim.u, &p);
    let (_, a_oracle, b_oracle) =
        oracle::quadrotor::linearization(x, &trim.u, &Airframe::from(params));
    let scales = jacobians.scales(&[x, &trim.u, &p]);
    let context = || format!("hover at x = {x:?}\n params = {params:?}");
    let used_a = dronegen_tests::compare::assert_output_agrees(
        &jacobians.name(),
        Reference::Oracle(oracle::quadrotor::SOURCE),
        jacobians.output(0),
        &a,
        a_oracle.as_slice(),
        &scales[0],
        context,
    );
    let used_b = dronegen_tests::compare::assert_output_agrees(
        &jacobians.name(),
        Reference::Oracle(oracle::quadrotor::SOURCE),
        jacobians.output(1),
        &b,
        b_oracle.as_slice(),
        &scales[1],
        context,
    );
    used_a.max(used_b)
}

#[test]
fn hover_linearization_is_the_oracles() {
    let jacobians = ScaledFunction::load("quadrotor", "jacobians");
    let mut rng = SplitMix64::new(0x40_0003);
    let mut worst = 0.0_f64;
    for p in airframes(&mut rng, 300) {
        let trim = model_of(&p).hover_trim();
        worst = worst.max(check_hover(&jacobians, &p, &trim.x));
        let x = moved_trim(&mut rng, &trim.x);
        worst = worst.max(check_hover(&jacobians, &p, &x));
    }
    eprintln!("hover A, B against the oracle: worst {worst:.2e} of the term-scale allowance");
}
