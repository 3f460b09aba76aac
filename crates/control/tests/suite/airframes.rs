//! Trims of the rotor tables of `codegen/airframes/`, checked on the
//! generated dynamics they solve: the hover of a symmetric table is every
//! rotor at the closed form `n_h^2 = m g / (N rho D^4 CT0)`; steady flight
//! (the least-norm Newton step beyond four rotors) has vanishing velocity
//! and rate derivatives, the requested position rate and turning rotors.

use drone_dynamics::{
    HexX, HexXParams, Model, Multirotor, OctaCox, OctaCoxParams, ParameterSet, QuadX, QuadXParams,
    state,
};
use dronegen_control::{SteadyFlight, TrimOptions, hover_trim, steady_trim};

fn param<E: Model>(model: &E, name: &str) -> f64 {
    model.params().get(name).expect("a multirotor parameter")
}

/// docs/model.md: at rest each of the `NU` rotors of a layout symmetric
/// about the c.g. carries `m g / NU`, `T = rho n^2 D^4 CT0`.
fn symmetric_hover<E: Multirotor<{ state::LEN }, NU>, const NU: usize>(model: &E) {
    let (m, g, rho, d, ct0) = (
        param(model, "m"),
        param(model, "g"),
        param(model, "rho"),
        param(model, "D"),
        param(model, "CT0"),
    );
    let n_h = (m * g / (NU as f64 * rho * d.powi(4) * ct0)).sqrt();
    let trim = hover_trim(model).expect("level hover");
    for (i, n) in trim.u.iter().enumerate() {
        assert!(
            (n - n_h).abs() <= 1e-14 * n_h,
            "{}: n{} = {n} vs {n_h}",
            E::NAME,
            i + 1
        );
    }
    assert!(
        trim.residual <= 1e-12 * g,
        "{}: residual {}",
        E::NAME,
        trim.residual
    );
}

fn steady<E: Multirotor<{ state::LEN }, NU>, const NU: usize>(model: &E) {
    let g = param(model, "g");
    for (velocity_ned, yaw) in [
        ([2.0, 0.0, 0.0], 0.0),
        ([0.0, -1.5, 0.0], 0.7),
        ([0.0, 0.0, -1.0], 0.0),
        ([1.0, 1.0, 0.5], -2.0),
    ] {
        let at = format!("{} at V = {velocity_ned:?}, psi = {yaw}", E::NAME);
        let t = steady_trim(
            model,
            &SteadyFlight { velocity_ned, yaw },
            &TrimOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{at}: {e}"));
        let f = model.dynamics(&t.x, &t.u);
        for (i, v) in f.iter().enumerate().skip(state::U) {
            assert!(v.abs() <= 1e-10 * g, "{at}: xdot[{i}] = {v:e}");
        }
        for k in 0..3 {
            assert!(
                (f[state::P_N + k] - velocity_ned[k]).abs() <= 1e-9,
                "{at}: position rate {:?}",
                &f[..3]
            );
        }
        assert!(t.u.iter().all(|n| *n > 0.0), "{at}: rotors {:?}", t.u);
    }
}

#[test]
fn the_hover_of_a_symmetric_table_is_the_closed_form() {
    symmetric_hover(&QuadX::new(QuadXParams::default()).unwrap());
    symmetric_hover(&HexX::new(HexXParams::default()).unwrap());
    symmetric_hover(&OctaCox::new(OctaCoxParams::default()).unwrap());
}

#[test]
fn steady_flight_of_every_table() {
    steady(&QuadX::new(QuadXParams::default()).unwrap());
    steady(&HexX::new(HexXParams::default()).unwrap());
    steady(&OctaCox::new(OctaCoxParams::default()).unwrap());
}
