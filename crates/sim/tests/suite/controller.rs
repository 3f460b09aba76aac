//! The controller trait: a user's own controller (a PD on altitude) in the
//! built-in scenarios with the same CSV and plot, on both state layouts; the
//! hover LQR through the trait; commands the model refuses.

use crate::common;

use common::header;
use drone_dynamics::{Quadrotor, QuadrotorParams, QuadrotorQuat, quadrotor_quat, rotor, state};
use dronegen_control::{HoverLqr, HoverReference};
use dronegen_sim::{
    Controller, FlightState, Scenario, SimConfig, SimError, csv_header, plot_svg, run_scenario,
    run_scenario_quaternion, run_scenario_with, write_csv,
};

/// Altitude hold by PD on the height error, all four rotors alike: the
/// thrust, in units of the hover thrust `4 k n_h^2`, is
/// `1 + kp (h_ref - h) - kd h_dot` with `h = -p_d`; level flight keeps
/// `h_dot = -w`. Generic over the layout: it reads the Euler-angle state.
struct AltitudePd {
    hover_speed: f64,
    kp: f64,
    kd: f64,
    calls: usize,
}

impl<const N: usize> Controller<N> for AltitudePd
where
    [f64; N]: FlightState,
{
    fn command(
        &mut self,
        _t: f64,
        x: &[f64; N],
        reference: &HoverReference,
    ) -> [f64; rotor::COUNT] {
        self.calls += 1;
        let x = x.to_euler_state();
        let height_error = x[state::P_D] - reference.position[2]; // > 0: too low
        let climb_rate = -x[state::W];
        let thrust = 1.0 + self.kp * height_error - self.kd * climb_rate;
        [self.hover_speed * thrust.max(0.0).sqrt(); rotor::COUNT]
    }
}

fn pd(quad: &Quadrotor) -> AltitudePd {
    AltitudePd {
        hover_speed: quad.params().hover_rotor_speed(),
        kp: 1.5,
        kd: 1.0,
        calls: 0,
    }
}

#[test]
fn a_users_pd_flies_the_step_scenario_on_both_models() {
    let p = QuadrotorParams::default();
    let (quad, quat) = (Quadrotor::new(p).unwrap(), QuadrotorQuat::new(p).unwrap());
    let config = SimConfig {
        duration: 8.0,
        ..SimConfig::default()
    };
    let mut controller = pd(&quad);
    let euler =
        run_scenario_with(&quad, &mut controller, Scenario::Step, &config, &mut |_| {}).unwrap();
    // called once per 5 ms period (at t = 0 too), as the config says
    assert_eq!(controller.calls, 1601);
    assert_eq!(euler.samples.len(), 1601);
    let last = euler.last().unwrap();
    // the PD holds the height of the reference (1 m up); it does not steer,
    // so it stays level over the origin, 1 m short of the reference's north
    assert!((last.x[state::P_D] + 1.0).abs() < 0.01, "{:?}", last.x);
    assert!(
        euler
            .samples
            .iter()
            .all(|s| s.x[state::PHI..=state::PSI] == [0.0; 3])
    );
    assert!(last.x[state::P_N].abs() < 1e-12);
    assert!((euler.position_error(last) - 1.0).abs() < 0.01);

    // the same controller on the quaternion model: the same flight
    let quaternion =
        run_scenario_with(&quat, &mut pd(&quad), Scenario::Step, &config, &mut |_| {}).unwrap();
    assert_eq!(quaternion.samples.len(), euler.samples.len());
    for (a, b) in euler.samples.iter().zip(&quaternion.samples) {
        for (i, (va, vb)) in a.x.iter().zip(b.x.to_euler_state()).enumerate() {
            assert!((va - vb).abs() < 1e-12, "t = {}: x[{i}]", a.t);
        }
    }

    // and the same outputs as a built-in run: CSV rows and the plot
    let mut out = Vec::new();
    write_csv(&quaternion, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        header(&quadrotor_quat::state::LABELS)
    );
    assert_eq!(
        csv_header::<{ quadrotor_quat::state::LEN }>(&rotor::LABELS),
        text.lines().next().unwrap()
    );
    assert_eq!(lines.count(), quaternion.samples.len());
    let path = format!("{}/pd-step.svg", env!("CARGO_TARGET_TMPDIR"));
    plot_svg(&euler, &path).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("rotor speeds") && svg.contains("p_d"));
}

/// The built-in run is the hover LQR through the trait.
#[test]
fn hover_lqr_through_the_trait_is_the_built_in_run() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let config = SimConfig {
        duration: 2.0,
        ..SimConfig::default()
    };
    let built_in = run_scenario(&quad, Scenario::HoverRecovery, &config, &mut |_| {}).unwrap();
    let mut lqr = HoverLqr::new(&quad, &config.weights, config.controller_rate).unwrap();
    assert_eq!(Controller::<{ state::LEN }>::design_rate(&lqr), Some(200.0));
    let own = run_scenario_with(
        &quad,
        &mut lqr,
        Scenario::HoverRecovery,
        &config,
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(built_in, own);
}

/// The hover LQR flies the quaternion model like the Euler one: same physics,
/// the state converted for the gain; the two RK4 runs differ by the
/// integration error in different coordinates only.
#[test]
fn hover_lqr_on_the_quaternion_model_matches_the_euler_model() {
    let p = QuadrotorParams::default();
    let (quad, quat) = (Quadrotor::new(p).unwrap(), QuadrotorQuat::new(p).unwrap());
    let config = SimConfig {
        duration: 5.0,
        ..SimConfig::default()
    };
    for scenario in [Scenario::HoverRecovery, Scenario::Step] {
        let euler = run_scenario(&quad, scenario, &config, &mut |_| {}).unwrap();
        let quaternion =
            run_scenario_quaternion(&quat, &quad, scenario, &config, &mut |_| {}).unwrap();
        let mut worst = 0.0_f64;
        for (a, b) in euler.samples.iter().zip(&quaternion.samples) {
            for (va, vb) in a.x.iter().zip(b.x.to_euler_state()) {
                worst = worst.max((va - vb).abs());
            }
        }
        eprintln!("{scenario}: Euler and quaternion runs within {worst:.1e}");
        assert!(worst < 1e-9, "{scenario}: {worst:e}");
    }
}

#[test]
fn a_refused_command_stops_the_run_with_its_time() {
    struct Reverse;
    impl Controller<{ state::LEN }> for Reverse {
        fn command(
            &mut self,
            t: f64,
            _: &[f64; state::LEN],
            _: &HoverReference,
        ) -> [f64; rotor::COUNT] {
            let n = if t < 0.1 { 72.0 } else { -1.0 };
            [n, 72.0, 72.0, 72.0]
        }
    }
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let err = run_scenario_with(
        &quad,
        &mut Reverse,
        Scenario::Step,
        &SimConfig::default(),
        &mut |_| {},
    )
    .unwrap_err();
    match err {
        SimError::Command { t, .. } => assert!((t - 0.101).abs() < 1e-9, "{t}"),
        other => panic!("{other}"),
    }
    // a controller without a design rate is called at the configured one,
    // which must be valid
    let err = run_scenario_with(
        &quad,
        &mut Reverse,
        Scenario::Step,
        &SimConfig {
            controller_rate: f64::NAN,
            ..SimConfig::default()
        },
        &mut |_| {},
    )
    .unwrap_err();
    assert!(matches!(err, SimError::InvalidConfig(_)), "{err}");
}
