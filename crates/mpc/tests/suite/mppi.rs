//! MPPI in the simulator's scenarios: it settles `hover-recovery` (5 cm,
//! 0.5 deg, as the LQR's and TinyMPC's tests measure it) for the
//! quadrotor and the hexacopter, and flies `step` with the rotor speeds in
//! their box; a model it cannot step leaves the plan shifted.

use drone_dynamics::{HexX, HexXParams, Multirotor, Quadrotor, QuadrotorParams};
use dronegen_mpc::{Mppi, MppiError, MppiSettings};
use dronegen_sim::{Scenario, SimConfig, Trajectory, run_scenario_with};

const POSITION: f64 = 0.05; // m
const ATTITUDE_DEG: f64 = 0.5;

/// Half the default's samples, so that the test profile's build flies
/// each scenario in about a second; the default's run is `dronegen simulate
/// --controller mppi` (docs/mpc.md).
fn settings() -> MppiSettings {
    MppiSettings {
        samples: 512,
        ..MppiSettings::default()
    }
}

fn fly<M: Multirotor<12, NU>, const NU: usize>(
    model: &M,
    scenario: Scenario,
    duration: f64,
) -> (Trajectory<12, NU>, Mppi<M, NU>) {
    let mut mppi = Mppi::new(model, &settings()).unwrap();
    let config = SimConfig {
        duration,
        ..SimConfig::default()
    };
    let run = run_scenario_with(model, &mut mppi, scenario, &config, &mut |_| {}).unwrap();
    (run, mppi)
}

fn check_recovery<M: Multirotor<12, NU>, const NU: usize>(model: &M) {
    let (run, mppi) = fly(model, Scenario::HoverRecovery, 4.0);
    let last = run.last().unwrap();
    let at = run
        .settling_time(POSITION, ATTITUDE_DEG)
        .unwrap_or_else(|| {
            panic!(
                "{}: not settled: position error {:.3e} m, attitude error {:.3e} deg",
                M::NAME,
                run.position_error(last),
                run.attitude_error_deg(last)
            )
        });
    assert!(at < 3.0, "{}: settled only at {at} s", M::NAME);
    let speeds = run.samples.iter().flat_map(|s| s.u);
    assert!(
        speeds
            .clone()
            .all(|n| (0.0..=mppi.max_rotor_speed()).contains(&n))
    );
    assert_eq!(mppi.stats().refused, 0);
    // it starts tilted: this is a recovery, not a hover
    assert!(run.attitude_error_deg(&run.samples[0]) > 10.0);
}

#[test]
fn quadrotor_recovers() {
    check_recovery(&Quadrotor::new(QuadrotorParams::default()).unwrap());
}

#[test]
fn hexacopter_recovers() {
    check_recovery(&HexX::new(HexXParams::default()).unwrap());
}

#[test]
fn step_stays_in_the_box() {
    let model = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let (run, mppi) = fly(&model, Scenario::Step, 4.0);
    let top = run.samples.iter().flat_map(|s| s.u).fold(0.0, f64::max);
    assert!(top <= mppi.max_rotor_speed(), "{top}");
    let last = run.last().unwrap();
    assert!(
        run.position_error(last) < 0.1,
        "{}",
        run.position_error(last)
    );
}

#[test]
fn refuses_bad_settings() {
    let model = Quadrotor::new(QuadrotorParams::default()).unwrap();
    for bad in [
        MppiSettings {
            samples: 1,
            ..MppiSettings::default()
        },
        MppiSettings {
            horizon: 0,
            ..MppiSettings::default()
        },
        MppiSettings {
            rate: f64::NAN,
            ..MppiSettings::default()
        },
        MppiSettings {
            noise: 0.0,
            ..MppiSettings::default()
        },
        MppiSettings {
            temperature: -1.0,
            ..MppiSettings::default()
        },
        MppiSettings {
            thrust_to_weight: 0.9,
            ..MppiSettings::default()
        },
    ] {
        let error = Mppi::new(&model, &bad).unwrap_err();
        assert!(matches!(error, MppiError::Setting { .. }), "{error:?}");
        assert!(error.to_string().starts_with("MPPI: "), "{error}");
    }
}
