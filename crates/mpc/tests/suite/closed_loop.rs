//! The MPC in the simulator's scenarios, against the hover LQR with the same
//! weights at the same rate.

use drone_dynamics::{HexX, HexXParams, Multirotor, Quadrotor, QuadrotorParams};
use dronegen_mpc::{HoverMpc, MpcSettings};
use dronegen_sim::{Scenario, SimConfig, Trajectory, run_scenario, run_scenario_with};

/// Settling, as the LQR's closed-loop tests measure it.
const POSITION: f64 = 0.05; // m
const ATTITUDE_DEG: f64 = 0.5;

fn max_speed<const NU: usize>(t: &Trajectory<12, NU>) -> f64 {
    t.samples.iter().flat_map(|s| s.u).fold(0.0, f64::max)
}

fn fly<M, const NU: usize>(model: &M, scenario: Scenario) -> (Trajectory<12, NU>, HoverMpc<NU>)
where
    M: Multirotor<12, NU>,
{
    let mut mpc = HoverMpc::new(model, &MpcSettings::default()).unwrap();
    let run = run_scenario_with(
        model,
        &mut mpc,
        scenario,
        &SimConfig::default(),
        &mut |_| {},
    )
    .unwrap();
    (run, mpc)
}

fn settled<const NU: usize>(name: &str, t: &Trajectory<12, NU>) -> f64 {
    let last = t.last().unwrap();
    let at = t.settling_time(POSITION, ATTITUDE_DEG).unwrap_or_else(|| {
        panic!(
            "{name}: not settled at {} s: position error {:.3e} m, attitude error {:.3e} deg",
            last.t,
            t.position_error(last),
            t.attitude_error_deg(last)
        )
    });
    println!(
        "{name}: within {POSITION} m and {ATTITUDE_DEG} deg from {at:.3} s; final position error {:.3e} m, attitude error {:.3e} deg",
        t.position_error(last),
        t.attitude_error_deg(last)
    );
    at
}

#[test]
fn hover_recovery_settles_like_the_lqr() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let (run, mpc) = fly(&quad, Scenario::HoverRecovery);
    assert!(run.attitude_error_deg(&run.samples[0]) >= 20.0 - 1e-9);
    let at = settled("tinympc hover-recovery", &run);
    let lqr = run_scenario(
        &quad,
        Scenario::HoverRecovery,
        &SimConfig::default(),
        &mut |_| {},
    )
    .unwrap();
    let lqr_at = settled("lqr hover-recovery", &lqr);
    // the same costs: the same settling, within a few periods' worth
    assert!((at - lqr_at).abs() < 0.2, "tinympc {at} s, lqr {lqr_at} s");
    assert_eq!(mpc.stats().unconverged, 0, "{:?}", mpc.stats());
}

#[test]
fn step_keeps_the_rotor_speeds_within_the_bound_it_meets() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let (run, mpc) = fly(&quad, Scenario::Step);
    let n_max = mpc.max_rotor_speed();
    // thrust-to-weight 1.4: n_max = sqrt(1.4) n_h
    let n_h = quad.params().hover_rotor_speed();
    assert!((n_max - 1.4_f64.sqrt() * n_h).abs() < 1e-9 * n_h);
    for s in &run.samples {
        assert!(
            s.u.iter().all(|n| (0.0..=n_max).contains(n)),
            "t = {} s: rotor speeds {:?} outside [0, {n_max}]",
            s.t,
            s.u
        );
    }
    // the constraint is active: the LQR (unbounded) goes beyond it, the MPC
    // reaches it
    let lqr = run_scenario(&quad, Scenario::Step, &SimConfig::default(), &mut |_| {}).unwrap();
    let (peak, lqr_peak) = (max_speed(&run), max_speed(&lqr));
    println!(
        "step: n_max {n_max:.3} rev/s, tinympc peak {peak:.3}, lqr peak {lqr_peak:.3}, {:?}",
        mpc.stats()
    );
    assert!(lqr_peak > n_max + 0.5, "lqr peak {lqr_peak}, n_max {n_max}");
    assert!(peak > n_max - 1e-3, "tinympc peak {peak}, n_max {n_max}");
    assert!(mpc.stats().on_bound > 0);
    // ADMM's iterate meets the box to its tolerance before the clamp
    assert!(mpc.stats().max_violation < 1e-2, "{:?}", mpc.stats());
    settled("tinympc step", &run);
    let last = run.last().unwrap();
    assert!((last.x[0] - 1.0).abs() < POSITION && (last.x[2] + 1.0).abs() < POSITION);
}

#[test]
fn hexacopter_recovers_with_six_rotors() {
    let hex = HexX::new(HexXParams::default()).unwrap();
    let (run, _) = fly(&hex, Scenario::HoverRecovery);
    settled("tinympc hex_x hover-recovery", &run);
}

#[test]
fn refuses_bad_settings() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    for settings in [
        MpcSettings {
            rate: 0.0,
            ..MpcSettings::default()
        },
        MpcSettings {
            thrust_to_weight: 1.0,
            ..MpcSettings::default()
        },
        MpcSettings {
            rho: -1.0,
            ..MpcSettings::default()
        },
        MpcSettings {
            max_iterations: 0,
            ..MpcSettings::default()
        },
    ] {
        let error = HoverMpc::new(&quad, &settings).unwrap_err();
        assert!(error.to_string().starts_with("MPC: "), "{error}");
    }
}
