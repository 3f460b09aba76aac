//! The generated `f` of both models against the independent oracle of
//! `docs/model.md` (`dronegen_tests::oracle`), at random states, inputs and
//! parameter sets, through the raw generated functions and the model types;
//! each entry within a few `eps` of the size of the terms it is summed from
//! (`dronegen_tests::scale`).

use drone_dynamics::{Quadrotor, QuadrotorParams, RigidBody, quadrotor, rigid_body, rotor};
use dronegen_tests::compare::{Reference, assert_output_agrees};
use dronegen_tests::oracle::{self, Airframe, MassProperties};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};

/// Random points per model; each draws a new parameter set.
const SAMPLES: usize = 2000;

/// Compares the generated `xdot` with the oracle's at one point, within the
/// term-scale allowance; returns the worst fraction of it used.
fn check(
    function: &ScaledFunction,
    source: &str,
    inputs: [&[f64]; 3],
    got: &[f64],
    expected: &[f64],
    point: impl FnOnce() -> String,
) -> f64 {
    let scale = function.scales(&inputs);
    assert_output_agrees(
        &function.name(),
        Reference::Oracle(source),
        function.output(0),
        got,
        expected,
        &scale[0],
        point,
    )
}

#[test]
fn quadrotor_dynamics_matches_reference() {
    let function = ScaledFunction::load("quadrotor", "dynamics");
    let mut rng = SplitMix64::new(0xd1_0001);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let got = quadrotor::dynamics(&x, &u, &params);
        let expected = oracle::quadrotor::dynamics(&x, &u, &Airframe::from(&airframe));
        let used = check(
            &function,
            oracle::quadrotor::SOURCE,
            [&x, &u, &params],
            &got,
            &expected,
            || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {airframe:?}"),
        );
        worst = worst.max(used);

        let model = Quadrotor::new(airframe)
            .unwrap_or_else(|e| panic!("sample {k}: sampled parameters rejected: {e}"));
        assert_eq!(
            model.dynamics(&x, &u),
            got,
            "sample {k}: Quadrotor::dynamics differs from the raw function"
        );
    }
    eprintln!(
        "quadrotor dynamics: worst {worst:.2e} of the term-scale allowance over {SAMPLES} samples"
    );
}

#[test]
fn rigid_body_dynamics_matches_reference() {
    let function = ScaledFunction::load("rigid_body", "dynamics");
    let mut rng = SplitMix64::new(0xd1_0002);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let body = sampling::mass_properties(&mut rng);
        let params = body.to_array();
        let x = sampling::state(&mut rng);
        let u = sampling::wrench(&mut rng);
        let got = rigid_body::dynamics(&x, &u, &params);
        let expected = oracle::rigid_body::dynamics(&x, &u, &MassProperties::from(&body));
        let used = check(
            &function,
            oracle::rigid_body::SOURCE,
            [&x, &u, &params],
            &got,
            &expected,
            || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {body:?}"),
        );
        worst = worst.max(used);

        let model = RigidBody::new(body)
            .unwrap_or_else(|e| panic!("sample {k}: sampled parameters rejected: {e}"));
        assert_eq!(
            model.dynamics(&x, &u),
            got,
            "sample {k}: RigidBody::dynamics differs from the raw function"
        );
    }
    eprintln!(
        "rigid_body dynamics: worst {worst:.2e} of the term-scale allowance over {SAMPLES} samples"
    );
}

/// Points the random sampler rarely or never hits: rotors stopped (the thrust
/// polynomial is multiplied out, so `n = 0` is smooth), no inflow, zero `Jp`
/// and `Kc`, a strongly coupled `Jxz`, level attitude.
#[test]
fn quadrotor_dynamics_edge_points() {
    let function = ScaledFunction::load("quadrotor", "dynamics");
    let mut rng = SplitMix64::new(0xd1_0003);
    let mut cases: Vec<(QuadrotorParams, [f64; 12], [f64; rotor::COUNT])> = Vec::new();
    let base = sampling::airframe(&mut rng);
    let n_h = base.hover_rotor_speed();
    let x = sampling::state(&mut rng);
    cases.push((base, x, [0.0; 4]));
    cases.push((base, x, [0.0, 0.7 * n_h, 0.0, 0.1 * n_h]));
    let mut level = x;
    level[3] = 0.0;
    level[4] = 0.0;
    level[8] = 0.0;
    cases.push((base, level, [0.95, 0.98, 1.02, 1.05].map(|r| r * n_h)));
    let mut ideal = base;
    ideal.jp = 0.0;
    ideal.kc = 0.0;
    let spread = [0.4, 0.8, 1.2, 1.6].map(|r| r * n_h);
    cases.push((ideal, x, spread));
    let mut coupled = base;
    coupled.jxz = 0.999 * (coupled.jx * coupled.jz).sqrt();
    cases.push((coupled, x, spread));
    let default = QuadrotorParams::default();
    let n_default = default.hover_rotor_speed();
    cases.push((default, x, [1.0, 1.01, 0.99, 1.005].map(|r| r * n_default)));

    for (k, (airframe, x, u)) in cases.iter().enumerate() {
        let params = airframe.to_array();
        let got = quadrotor::dynamics(x, u, &params);
        let expected = oracle::quadrotor::dynamics(x, u, &Airframe::from(airframe));
        check(
            &function,
            oracle::quadrotor::SOURCE,
            [x, u, &params],
            &got,
            &expected,
            || format!("case {k}\n x = {x:?}\n u = {u:?}\n params = {airframe:?}"),
        );
    }
}
