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

/// Every rotor table with a thrust axis off `-z_b` (the registry's, so a
/// new file is checked too): its hover solves the whole wrench
/// (docs/model.md "Static allocation and PX4's effectiveness matrix"), so
/// at the trim the generated dynamics have no velocity or rate derivative,
/// the rotors turn, and each carries its share of the weight along its
/// axis: `sum_i k n_i^2 (-a_i,z) = m g`. Steady flight trims as well.
#[test]
fn tilted_tables_hover_on_the_whole_wrench_and_fly_steady() {
    struct Tilted(usize);
    impl drone_dynamics::TypeVisitor for Tilted {
        type Output = usize;
        fn visit<M: Model>(self) -> usize {
            self.0
        }
        fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
            self,
        ) -> usize {
            use drone_dynamics::Attitude;
            if M::ATTITUDE != Attitude::Euler || M::AXIS.iter().all(|a| *a == [0.0, 0.0, -1.0]) {
                return self.0;
            }
            let model = M::Euler::new(Default::default()).unwrap();
            let trim = hover_trim(&model).unwrap_or_else(|e| panic!("{}: {e}", M::NAME));
            let g = param(&model, "g");
            let f = model.dynamics(&trim.x, &trim.u);
            for (i, v) in f.iter().enumerate().skip(state::U) {
                assert!(v.abs() <= 1e-12 * g, "{}: xdot[{i}] = {v:e}", M::NAME);
            }
            let k = param(&model, "rho") * param(&model, "D").powi(4) * param(&model, "CT0");
            let up: f64 = trim
                .u
                .iter()
                .zip(M::AXIS)
                .map(|(n, a)| k * n * n * -a[2])
                .sum();
            let weight = param(&model, "m") * g;
            assert!(
                (up - weight).abs() <= 1e-12 * weight,
                "{}: {up} N up vs m g = {weight} N",
                M::NAME
            );
            assert!(trim.u.iter().all(|n| *n > 0.0), "{}: {:?}", M::NAME, trim.u);
            steady(&model);
            self.0 + 1
        }
    }
    let mut tilted = 0;
    for name in drone_dynamics::MODELS {
        tilted = drone_dynamics::visit_model_type(name, Tilted(tilted)).unwrap();
    }
    assert!(tilted > 0, "no shipped table has a tilted axis");
}
