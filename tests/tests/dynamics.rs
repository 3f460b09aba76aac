//! The generated `f` of both models against the independent oracle of
//! `docs/model.md` (`dronegen_tests::oracle`), at random states, inputs and
//! parameter sets, through the raw generated functions and the model types.

use drone_dynamics::{Quadrotor, QuadrotorParams, RigidBody, quadrotor, rigid_body};
use dronegen_tests::compare::{assert_agrees_with_oracle, block_relative_error};
use dronegen_tests::oracle::{self, Airframe, MassProperties};
use dronegen_tests::{SplitMix64, sampling};

/// Random points per model; each draws a new parameter set.
const SAMPLES: usize = 2000;

/// Largest error allowed, relative to the largest entry of each 3-block of
/// `x_dot` (position rate, Euler rates, `V_dot`, `omega_dot`).
const TOLERANCE: f64 = 1e-10;

/// Scale floor of [`block_relative_error`]: no reference block is this small.
const FLOOR: f64 = 1e-300;

#[test]
fn quadrotor_dynamics_matches_reference() {
    let mut rng = SplitMix64::new(0xd1_0001);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let got = quadrotor::dynamics(&x, &u, &params);
        let expected = oracle::quadrotor::dynamics(&x, &u, &Airframe::from(&airframe));
        let err = block_relative_error(&got, &expected, 3, FLOOR);
        assert_agrees_with_oracle(
            "quadrotor dynamics",
            oracle::quadrotor::SOURCE,
            err,
            TOLERANCE,
            || {
                format!(
                    "sample {k}\n x = {x:?}\n u = {u:?}\n params = {params:?}\n got      {got:?}\n expected {expected:?}"
                )
            },
        );
        worst = worst.max(err);

        let model = Quadrotor::new(airframe)
            .unwrap_or_else(|e| panic!("sample {k}: sampled parameters rejected: {e}"));
        assert_eq!(
            model.dynamics(&x, &u),
            got,
            "sample {k}: Quadrotor::dynamics differs from the raw function"
        );
    }
    eprintln!("quadrotor dynamics: worst block-relative error {worst:.2e} over {SAMPLES} samples");
}

#[test]
fn rigid_body_dynamics_matches_reference() {
    let mut rng = SplitMix64::new(0xd1_0002);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let body = sampling::mass_properties(&mut rng);
        let params = body.to_array();
        let x = sampling::state(&mut rng);
        let u = sampling::wrench(&mut rng, &body);
        let got = rigid_body::dynamics(&x, &u, &params);
        let expected = oracle::rigid_body::dynamics(&x, &u, &MassProperties::from(&body));
        let err = block_relative_error(&got, &expected, 3, FLOOR);
        assert_agrees_with_oracle(
            "rigid_body dynamics",
            oracle::rigid_body::SOURCE,
            err,
            TOLERANCE,
            || {
                format!(
                    "sample {k}\n x = {x:?}\n u = {u:?}\n params = {params:?}\n got      {got:?}\n expected {expected:?}"
                )
            },
        );
        worst = worst.max(err);

        let model = RigidBody::new(body)
            .unwrap_or_else(|e| panic!("sample {k}: sampled parameters rejected: {e}"));
        assert_eq!(
            model.dynamics(&x, &u),
            got,
            "sample {k}: RigidBody::dynamics differs from the raw function"
        );
    }
    eprintln!("rigid_body dynamics: worst block-relative error {worst:.2e} over {SAMPLES} samples");
}

/// Points the random sampler rarely or never hits: rotors stopped (the thrust
/// polynomial is multiplied out, so `n = 0` is smooth), no inflow, zero `Jp`
/// and `Kc`, a strongly coupled `Jxz`, level attitude.
#[test]
fn quadrotor_dynamics_edge_points() {
    let mut rng = SplitMix64::new(0xd1_0003);
    let mut cases: Vec<(QuadrotorParams, [f64; 12], [f64; 4])> = Vec::new();
    let base = sampling::airframe(&mut rng);
    let x = sampling::state(&mut rng);
    cases.push((base, x, [0.0; 4]));
    cases.push((base, x, [0.0, 50.0, 0.0, 10.0]));
    let mut level = x;
    level[3] = 0.0;
    level[4] = 0.0;
    level[8] = 0.0;
    cases.push((base, level, [40.0, 41.0, 42.0, 43.0]));
    let mut ideal = base;
    ideal.jp = 0.0;
    ideal.kc = 0.0;
    cases.push((ideal, x, [30.0, 60.0, 90.0, 120.0]));
    let mut coupled = base;
    coupled.jxz = 0.999 * (coupled.jx * coupled.jz).sqrt();
    cases.push((coupled, x, [30.0, 60.0, 90.0, 120.0]));
    cases.push((QuadrotorParams::default(), x, [72.0, 73.0, 71.0, 72.5]));

    for (k, (airframe, x, u)) in cases.iter().enumerate() {
        let params = airframe.to_array();
        let got = quadrotor::dynamics(x, u, &params);
        let expected = oracle::quadrotor::dynamics(x, u, &Airframe::from(airframe));
        let err = block_relative_error(&got, &expected, 3, FLOOR);
        assert_agrees_with_oracle(
            "quadrotor dynamics",
            oracle::quadrotor::SOURCE,
            err,
            TOLERANCE,
            || {
                format!(
                    "case {k}\n x = {x:?}\n u = {u:?}\n params = {params:?}\n got      {got:?}\n expected {expected:?}"
                )
            },
        );
    }
}
