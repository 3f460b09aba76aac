//! Closed-loop scenarios on the generated dynamics with the hover LQR.

use drone_dynamics::{Quadrotor, QuadrotorParams};
use dronegen_sim::{Scenario, SimConfig, Trajectory, run_scenario};

fn run(m: f64, scenario: Scenario, duration: f64) -> Trajectory {
    let quad = Quadrotor::new(QuadrotorParams {
        m,
        ..QuadrotorParams::default()
    })
    .unwrap();
    let config = SimConfig {
        duration,
        ..SimConfig::default()
    };
    run_scenario(&quad, scenario, &config, &mut |_| {}).unwrap()
}

fn report(name: &str, t: &Trajectory) -> (f64, f64) {
    let last = t.last().unwrap();
    let (att, pos) = (t.attitude_error_deg(last), t.position_error(last));
    let (lo, hi) = t
        .samples
        .iter()
        .flat_map(|s| s.u)
        .fold((f64::MAX, 0.0_f64), |(l, h), n| (l.min(n), h.max(n)));
    let tilt = t
        .samples
        .iter()
        .map(|s| t.attitude_error_deg(s))
        .fold(0.0_f64, f64::max);
    println!("{name}: rotor speeds {lo:.1}..{hi:.1} rev/s, max attitude error {tilt:.1} deg");
    println!(
        "{name}: final attitude error {att:.3e} deg, position error {pos:.3e} m, settled (5 cm, 0.5 deg) at {:?} s",
        t.settling_time(0.05, 0.5)
    );
    (att, pos)
}

#[test]
fn hover_recovery_settles_default_airframe() {
    let t = run(1.2, Scenario::HoverRecovery, 10.0);
    let (att, pos) = report("hover-recovery 1.2 kg", &t);
    assert!(att < 0.5 && pos < 0.05);
    // it was really disturbed: the tilt shows at the start
    assert!(t.attitude_error_deg(&t.samples[0]) >= 20.0 - 1e-9);
}

#[test]
fn hover_recovery_settles_two_kilogram_variant() {
    let t = run(2.0, Scenario::HoverRecovery, 10.0);
    let (att, pos) = report("hover-recovery 2.0 kg", &t);
    assert!(att < 0.5 && pos < 0.05);
}

#[test]
fn step_reaches_its_target() {
    for m in [1.2, 2.0] {
        let t = run(m, Scenario::Step, 10.0);
        let (att, pos) = report(&format!("step {m} kg"), &t);
        assert!(att < 0.5 && pos < 0.05);
        let last = t.last().unwrap();
        assert!((last.x[0] - 1.0).abs() < 0.05 && (last.x[2] + 1.0).abs() < 0.05);
    }
}
