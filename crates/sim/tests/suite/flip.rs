//! The `flip` scenario on the quaternion model: through theta = 90 deg,
//! upside down, around once and back to hover, finite and of unit norm
//! throughout; refused on the Euler-angle model.

use core::f64::consts::{FRAC_PI_2, PI};
use drone_dynamics::{
    Quadrotor, QuadrotorParams, QuadrotorQuat, blocks, quadrotor_quat, rotor, state,
};
use dronegen_control::{HoverLqr, HoverReference, LqrWeights};
use dronegen_sim::flip::FLIP_BOOST_THRUST;
use dronegen_sim::{
    Controller, FlightState, FlipManeuver, FlipSchedule, QUATERNION_NORM_BOUND, Scenario,
    SimConfig, SimError, Trajectory, run_scenario, run_scenario_quaternion, run_scenario_with,
};
use quadrotor_quat::state as qs;

fn models(p: QuadrotorParams) -> (QuadrotorQuat, Quadrotor) {
    (QuadrotorQuat::new(p).unwrap(), Quadrotor::new(p).unwrap())
}

fn flip(p: QuadrotorParams, config: &SimConfig) -> Trajectory<13> {
    let (quat, quad) = models(p);
    run_scenario_quaternion(&quat, &quad, Scenario::Flip, config, &mut |_| {}).unwrap()
}

fn schedule(p: QuadrotorParams, rate: f64) -> FlipSchedule {
    let quad = Quadrotor::new(p).unwrap();
    *FlipManeuver::new(HoverLqr::new(&quad, &LqrWeights::default(), rate).unwrap()).schedule()
}

/// What one exact turn at the end of the script (`alpha T^2 = 2 pi`, 360 deg
/// to rounding) assumes of the model, with where docs/model.md specifies it.
const ONE_TURN_ASSUMES: &str = "one exact turn assumes that the script's rotor speeds give the \
    angular acceleration [0, +-alpha, 0] at every state of the flip: thrust independent of the \
    inflow V_a = -w (CT1 = 0, docs/model.md \"Thrust and torque of one propeller\", default in \
    \"Parameters\"); from the front/rear differential a pitch moment and no roll or yaw moment \
    (\"Forces and moments of the rotors\"); no aerodynamic moment (\"Lumped drag\"); no rotor \
    momentum, n1 - n2 + n3 - n4 = 0 (\"Angular momentum of the rotors\"); so q_dot = M/Jy \
    (\"Momentum balance in body axes\"; the same forces and moments in \"Quaternion model \
    `quadrotor_quat`\")";

/// One checked flip run.
struct FlipRun {
    name: String,
    params: QuadrotorParams,
    trajectory: Trajectory<13>,
    schedule: FlipSchedule,
    /// The largest unwrapped pitch, degrees.
    max_pitch: f64,
    /// The unwrapped pitch at the end of the script, degrees.
    pitch_at_end: f64,
}

impl FlipRun {
    /// Asserts one exact turn at the end of the script: first its premise,
    /// the model's angular acceleration under the script at every sample
    /// (the numbers a model edit would move), then the turn itself.
    fn assert_one_turn(&self) {
        let (name, s) = (&self.name, &self.schedule);
        let quat = QuadrotorQuat::new(self.params).unwrap();
        let alpha = s.pitch_acceleration;
        // the samples and the phase boundaries fall on whole controller periods
        let period = |t: f64| (t * s.rate).round();
        for sample in &self.trajectory.samples {
            let k = period(sample.t);
            let sign = if (period(s.pitch_up)..period(s.pitch_down)).contains(&k) {
                1.0
            } else if (period(s.pitch_down)..period(s.end)).contains(&k) {
                -1.0
            } else {
                continue;
            };
            let x_dot = quat.dynamics(&sample.x, &sample.u);
            let omega_dot = [qs::P, qs::Q, qs::R].map(|i| x_dot[i]);
            let expected = [0.0, sign * alpha, 0.0];
            assert!(
                omega_dot
                    .iter()
                    .zip(expected)
                    .all(|(got, want)| (got - want).abs() <= 1e-9 * alpha),
                "{name}: at t = {:.3} s the model's [p_dot, q_dot, r_dot] = {omega_dot:?}, \
                 the script's {expected:?} rad/s^2; {ONE_TURN_ASSUMES}",
                sample.t
            );
        }
        let at_end = self.pitch_at_end;
        assert!(
            (at_end - 360.0).abs() < 1e-6,
            "{name}: pitch {at_end} deg at the end of the script, not one turn (360 deg); \
             {ONE_TURN_ASSUMES}"
        );
    }
}

/// Checks one flip run: finite, unit quaternion, through 90 deg, upside
/// down, recovered.
fn check_flip(name: &str, p: QuadrotorParams, config: &SimConfig) -> FlipRun {
    let t = flip(p, config);
    let s = schedule(p, config.controller_rate);
    for sample in &t.samples {
        assert!(
            sample.x.iter().chain(&sample.u).all(|v| v.is_finite()),
            "{name}: not finite at t = {}: {sample:?}",
            sample.t
        );
        QuadrotorQuat::check(&sample.x, &sample.u).expect("every sample passes the checked API");
    }
    let norm = t.max_quaternion_norm_error();
    assert!(
        norm <= QUATERNION_NORM_BOUND,
        "{name}: | |q| - 1 | = {norm:e} beyond the bound"
    );
    let pitch = t.unwrapped_pitch();
    let max = pitch.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(max > FRAC_PI_2, "{name}: pitch never passed 90 deg");
    // past 90 deg and on: at some sample the vehicle is upside down, the body
    // z axis pointing up (R33 = cos(pitch) at zero roll)
    let inverted = pitch.iter().any(|p| (p - PI).abs() < 10f64.to_radians());
    assert!(inverted, "{name}: never upside down");
    // the Euler pitch of the quaternion came near the singular 90 deg itself
    // (samples are 5 ms apart, about 6 deg at the peak rate)
    let theta_max = t
        .samples
        .iter()
        .map(|s| s.x.to_euler_state()[state::THETA])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(theta_max > 80f64.to_radians(), "{name}: theta {theta_max}");
    let end = t
        .samples
        .iter()
        .position(|sample| (sample.t - s.end).abs() < 1e-9)
        .expect("a sample at the end of the script");
    let last = t.last().unwrap();
    let (pos, att) = (t.position_error(last), t.attitude_error_deg(last));
    eprintln!(
        "{name}: max pitch {:.2} deg, {:.3} deg when the script ends at {:.3} s; | |q| - 1 | <= {norm:.1e}; final position error {pos:.1e} m, attitude {att:.1e} deg; rotors {:.1}..{:.1} rev/s",
        max.to_degrees(),
        pitch[end].to_degrees(),
        s.end,
        s.mean_speed - s.differential,
        s.mean_speed + s.differential,
    );
    assert!(pos < 0.05 && att < 0.5, "{name}: not recovered");
    FlipRun {
        name: name.to_owned(),
        params: p,
        max_pitch: max.to_degrees(),
        pitch_at_end: pitch[end].to_degrees(),
        trajectory: t,
        schedule: s,
    }
}

#[test]
fn flip_passes_90_degrees_turns_over_and_recovers() {
    let config = SimConfig {
        duration: 6.0,
        ..SimConfig::default()
    };
    let run = check_flip("default airframe", QuadrotorParams::default(), &config);
    // the scripted turn is exact, alpha T^2 = 2 pi at the end of the script,
    // for the model properties of ONE_TURN_ASSUMES (docs/model.md sections
    // "Thrust and torque of one propeller", "Forces and moments of the
    // rotors", "Lumped drag", "Angular momentum of the rotors", "Momentum
    // balance in body axes")
    run.assert_one_turn();
    let max = run.max_pitch;
    assert!(
        max < 362.0,
        "the recovery overshoots by {} deg",
        max - 360.0
    );
}

#[test]
fn flip_at_another_rate_and_mass() {
    let heavy = QuadrotorParams {
        m: 2.0,
        ..QuadrotorParams::default()
    };
    let config = SimConfig {
        duration: 6.0,
        controller_rate: 250.0,
        ..SimConfig::default()
    };
    // exact for the model properties of ONE_TURN_ASSUMES, at any mass and rate
    check_flip("2 kg at 250 Hz", heavy, &config).assert_one_turn();
    // an inflow-dependent propeller (CT1 != 0: against the first property)
    // turns a little off one turn, and the LQR takes up the rest
    let inflow = QuadrotorParams {
        ct1: -0.05,
        ..QuadrotorParams::default()
    };
    check_flip(
        "CT1 = -0.05",
        inflow,
        &SimConfig {
            duration: 6.0,
            ..SimConfig::default()
        },
    );
}

/// The schedule on the generated dynamics at hover: the differential on
/// front and rear rotors gives the scheduled pitch acceleration, one turn in
/// `2 T` (`alpha T^2 = 2 pi`); the mean speed is the hover trim's and the
/// boost multiplies its thrust by `FLIP_BOOST_THRUST` (the generated rotor wrench at rest). The closed
/// form `dn = alpha Jy / (4 l k n_h)` is pinned in tests/tests/spec/control.rs.
#[test]
fn schedule_is_one_turn_on_the_generated_dynamics() {
    for (m, rate) in [(1.2, 200.0), (2.0, 250.0), (1.2, 30.0)] {
        let p = QuadrotorParams {
            m,
            ..QuadrotorParams::default()
        };
        let at = format!("m = {m} kg at {rate} Hz");
        let quad = Quadrotor::new(p).unwrap();
        let s = schedule(p, rate);
        let half = s.pitch_down - s.pitch_up;
        assert!((s.end - s.pitch_down - half).abs() < 1e-12, "{at}");
        let alpha = 2.0 * PI / (half * half);
        assert!(
            (s.pitch_acceleration - alpha).abs() <= 1e-9 * alpha,
            "{at}: scheduled {} vs one turn's {alpha}",
            s.pitch_acceleration
        );
        let hover = quad.hover_trim();
        for (i, n) in hover.u.iter().enumerate() {
            assert!(
                (s.mean_speed - n).abs() <= 1e-12 * n,
                "{at}: mean speed {} vs the hover trim's {} = {n}",
                s.mean_speed,
                rotor::LABELS[i]
            );
        }
        // pitching up at hover: front rotors + dn, rear - dn
        let table = <drone_dynamics::Quadrotor as drone_dynamics::Rotorcraft>::ROTORS;
        let u: [f64; 4] = core::array::from_fn(|i| {
            s.mean_speed + table[i].position[0].scale.signum() * s.differential
        });
        let q_dot = quad.dynamics(&hover.x, &u)[state::Q];
        assert!(
            (q_dot - s.pitch_acceleration).abs() <= 1e-9 * s.pitch_acceleration,
            "{at}: the differential gives q_dot = {q_dot} vs the scheduled {}",
            s.pitch_acceleration
        );
        let thrust = |n: f64| {
            -blocks::rotor_forces_moments(&[n; rotor::COUNT], &[0.0; 3], &p.to_array()).0[2]
        };
        let (boost, mean) = (thrust(s.boost_speed), thrust(s.mean_speed));
        assert!(
            (boost - FLIP_BOOST_THRUST * mean).abs() <= 1e-12 * boost,
            "{at}: boost thrust {boost} N vs {FLIP_BOOST_THRUST} times the hover thrust {mean} N"
        );
        // every boundary is a whole number of controller periods
        for b in [s.start, s.pitch_up, s.pitch_down, s.end] {
            let periods = b * rate;
            assert!(
                (periods - periods.round()).abs() < 1e-9,
                "{b} s at {rate} Hz"
            );
        }
        // the half turn takes about 0.3 s, rounded to periods
        assert!((half - 0.3).abs() <= 0.5 / rate + 1e-12);
    }
}

#[test]
fn the_euler_model_cannot_fly_the_flip() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let err = run_scenario(&quad, Scenario::Flip, &SimConfig::default(), &mut |_| {}).unwrap_err();
    assert!(
        matches!(
            err,
            SimError::SingularScenario {
                scenario: Scenario::Flip
            }
        ),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("theta = 90 deg") && text.contains("quadrotor_quat"),
        "{text}"
    );

    // nor with a controller of one's own: refused before the run
    struct Hold;
    impl Controller<{ state::LEN }> for Hold {
        fn command(
            &mut self,
            _: f64,
            _: &[f64; state::LEN],
            _: &HoverReference,
        ) -> [f64; rotor::COUNT] {
            [72.0; rotor::COUNT]
        }
    }
    let err = run_scenario_with(
        &quad,
        &mut Hold,
        Scenario::Flip,
        &SimConfig::default(),
        &mut |_| {},
    )
    .unwrap_err();
    assert!(matches!(err, SimError::SingularScenario { .. }), "{err}");
    assert!(Scenario::Flip.passes_gimbal_lock());
    assert!(!Scenario::Step.passes_gimbal_lock() && !Scenario::HoverRecovery.passes_gimbal_lock());
    assert_eq!(Scenario::Flip.initial_state(), [0.0; state::LEN]);
    assert_eq!("flip".parse::<Scenario>().unwrap(), Scenario::Flip);
}

/// `flip_pitch` against the attitudes it names: theta at zero roll, and past
/// 90 deg where the Z-Y-X angles of the same attitude are (180, 180 - p, 180) deg.
#[test]
fn flip_pitch_is_continuous_through_the_vertical() {
    use dronegen_sim::{flip_pitch, unwrapped_pitch};
    for deg in [-80.0_f64, -10.0, 0.0, 45.0, 89.0] {
        let mut x = [0.0; state::LEN];
        x[state::THETA] = deg.to_radians();
        assert!((flip_pitch(&x).to_degrees() - deg).abs() < 1e-12);
    }
    let over = |p: f64| {
        let mut x = [0.0; state::LEN];
        x[state::PHI] = PI;
        x[state::THETA] = (180.0 - p).to_radians();
        x[state::PSI] = PI;
        x
    };
    assert!((flip_pitch(&over(120.0)).to_degrees() - 120.0).abs() < 1e-9);
    // a full turn in 10 deg steps, each attitude through the quaternion
    let states: Vec<[f64; quadrotor_quat::state::LEN]> = (0..=36)
        .map(|k| {
            let p = f64::from(k) * 10.0;
            let mut x = [0.0; state::LEN];
            if p <= 90.0 || p >= 270.0 {
                x[state::THETA] = p.to_radians();
            } else {
                x = over(p);
            }
            <[f64; quadrotor_quat::state::LEN]>::from_euler_state(&x)
        })
        .collect();
    let pitch = unwrapped_pitch(states);
    for (k, p) in pitch.iter().enumerate() {
        assert!((p.to_degrees() - 10.0 * k as f64).abs() < 1e-9, "{k}: {p}");
    }
}

#[test]
fn the_flip_plot_shows_the_unwrapped_pitch() {
    let config = SimConfig {
        duration: 2.0,
        ..SimConfig::default()
    };
    let t = flip(QuadrotorParams::default(), &config);
    let path = format!("{}/flip.svg", env!("CARGO_TARGET_TMPDIR"));
    dronegen_sim::plot_svg(&t, &path).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for needle in ["attitude", "theta", "pitch (unwrapped)", "rotor speeds"] {
        assert!(svg.contains(needle), "{needle}");
    }
}
