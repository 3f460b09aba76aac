//! The scenarios on the airframes of `codegen/airframes/` (PX4's quad-X,
//! hexa-X, coaxial octocopter): the hover LQR designed on each airframe's
//! Euler-angle model brings it back from the tilted, tumbling start within
//! 5 cm and 0.5 deg, the step settles with every rotor speed non-negative,
//! and the quaternion models fly the flip around once and back.

use core::f64::consts::FRAC_PI_2;
use drone_dynamics::{
    HexX, HexXQuat, Model, Multirotor, OctaCox, OctaCoxQuat, QuadX, QuadXQuat, state,
};
use dronegen_control::hover_trim;
use dronegen_sim::{
    QUATERNION_NORM_BOUND, Scenario, SimConfig, Trajectory, run_scenario, run_scenario_quaternion,
};

/// Settling bounds of docs/model.md's scenarios: 5 cm, 0.5 deg.
const POSITION: f64 = 0.05;
const ATTITUDE_DEG: f64 = 0.5;

fn settled<const N: usize, const NU: usize>(name: &str, t: &Trajectory<N, NU>) -> f64
where
    [f64; N]: dronegen_sim::FlightState,
{
    let at = t.settling_time(POSITION, ATTITUDE_DEG).unwrap_or_else(|| {
        panic!("{name}: not within {POSITION} m and {ATTITUDE_DEG} deg at the end")
    });
    let last = t.last().expect("a run has samples");
    assert!(
        at < last.t - 1.0,
        "{name}: settles only at {at} s of {} s",
        last.t
    );
    for s in &t.samples {
        assert!(
            s.u.iter().all(|n| n.is_finite() && *n >= 0.0),
            "{name}: rotor speeds {:?} at t = {}",
            s.u,
            s.t
        );
    }
    at
}

/// Hover recovery and step on the Euler-angle model `M`.
fn euler_scenarios<M: Multirotor<{ state::LEN }, NU>, const NU: usize>(name: &str) {
    let model = M::new(<M as Model>::Params::default()).expect("default airframe");
    let config = SimConfig::<NU>::default();
    for scenario in [Scenario::HoverRecovery, Scenario::Step] {
        let run = run_scenario(&model, scenario, &config, &mut |_| {}).expect("the run");
        let at = settled(&format!("{name} {scenario}"), &run);
        eprintln!("{name} {scenario}: settled at {at:.3} s");
    }
    // the trim the controller regulates about is a hover of the generated
    // dynamics: every velocity and rate derivative zero to rounding
    let trim = hover_trim(&model).expect("level hover");
    let xdot = model.dynamics(&trim.x, &trim.u);
    let scale = model.weight() / model.params().get("m").expect("mass");
    for (i, v) in xdot.iter().enumerate() {
        assert!(
            v.abs() <= 1e-12 * scale,
            "{name}: xdot[{i}] = {v:e} at the hover trim"
        );
    }
}

/// Hover recovery and the flip on the quaternion model `Q` (controller
/// designed on its Euler-angle twin `E`).
fn quaternion_scenarios<Q, E, const NU: usize>(name: &str)
where
    Q: Multirotor<13, NU>,
    E: Multirotor<{ state::LEN }, NU> + Model<Params = Q::Params>,
{
    let p = Q::Params::default();
    let (quat, design) = (Q::new(p).expect("default"), E::new(p).expect("default"));
    let config = SimConfig::<NU>::default();
    for scenario in [Scenario::HoverRecovery, Scenario::Flip] {
        let run = run_scenario_quaternion(&quat, &design, scenario, &config, &mut |_| {})
            .expect("the run");
        let at = settled(&format!("{name} {scenario}"), &run);
        let norm = run.max_quaternion_norm_error();
        assert!(
            norm <= QUATERNION_NORM_BOUND,
            "{name}: | |q| - 1 | = {norm:e}"
        );
        if scenario == Scenario::Flip {
            let max = run
                .unwrapped_pitch()
                .into_iter()
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                max > 4.0 * FRAC_PI_2 - 0.2,
                "{name}: the flip turned {} deg, not once around",
                max.to_degrees()
            );
        }
        eprintln!("{name} {scenario}: settled at {at:.3} s");
    }
}

use drone_dynamics::ParameterSet;

#[test]
fn quad_x_flies_the_scenarios() {
    euler_scenarios::<QuadX, _>("quad_x");
    quaternion_scenarios::<QuadXQuat, QuadX, _>("quad_x_quat");
}

#[test]
fn hex_x_flies_the_scenarios() {
    euler_scenarios::<HexX, _>("hex_x");
    quaternion_scenarios::<HexXQuat, HexX, _>("hex_x_quat");
}

#[test]
fn octa_cox_flies_the_scenarios() {
    euler_scenarios::<OctaCox, _>("octa_cox");
    quaternion_scenarios::<OctaCoxQuat, OctaCox, _>("octa_cox_quat");
}
