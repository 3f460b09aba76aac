//! Trims checked on the generated dynamics they solve: at every trim the
//! velocity and rate derivatives vanish and the position moves at the
//! requested velocity; symmetric conditions give symmetric trims; infeasible
//! ones are errors. The closed forms of docs/model.md that hold at the
//! default airframe are pinned in `tests/tests/spec/control.rs`.

use drone_dynamics::{Quadrotor, QuadrotorParams, rotor, state};
use dronegen_control::{SteadyFlight, TrimError, TrimOptions, climb_trim, steady_trim};

fn quad(p: QuadrotorParams) -> Quadrotor {
    Quadrotor::new(p).unwrap()
}

/// Relative tolerance of a residual against the size of the terms it sums:
/// every velocity derivative balances gravity `g` against the thrust, so `g`
/// is their scale (the rate derivatives at a level trim are smaller still).
const RESIDUAL: f64 = 1e-10;

/// Checks that `(x, u)` is a steady flight at `velocity_ned`: the
/// velocity and rate derivatives of the generated dynamics vanish (relative
/// to `g`) and the position rate is the requested velocity.
fn assert_steady(
    q: &Quadrotor,
    x: &[f64; state::LEN],
    u: &[f64; rotor::COUNT],
    velocity_ned: [f64; 3],
    at: &str,
) {
    let g = q.params().g;
    let f = q.dynamics(x, u);
    for (i, v) in f.iter().enumerate().skip(state::U) {
        assert!(
            v.abs() <= RESIDUAL * g,
            "{at}: d{}/dt = {v:e} at the trim, not 0 (tolerance {:e} = {RESIDUAL:e} g)",
            state::LABELS[i],
            RESIDUAL * g
        );
    }
    let speed = velocity_ned.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    for (i, want) in velocity_ned.iter().enumerate() {
        assert!(
            (f[state::P_N + i] - want).abs() <= 1e-12 * speed,
            "{at}: d{}/dt = {} vs the requested {want}",
            state::LABELS[state::P_N + i],
            f[state::P_N + i]
        );
    }
}

fn assert_equal_speeds(u: &[f64; rotor::COUNT], at: &str) {
    for (i, n) in u.iter().enumerate() {
        assert!(
            (n - u[0]).abs() <= 1e-9 * u[0].abs(),
            "{at}: {} = {n} vs {} = {}",
            rotor::LABELS[i],
            rotor::LABELS[0],
            u[0]
        );
    }
}

#[test]
fn hover_is_an_equilibrium_and_newton_at_rest_finds_it() {
    let q = quad(QuadrotorParams::default());
    let t = q.hover_trim();
    assert_eq!(t.x, [0.0; state::LEN]);
    assert_steady(&q, &t.x, &t.u, [0.0; 3], "hover_trim");
    assert!(t.residual <= RESIDUAL * q.params().g, "{}", t.residual);
    assert_equal_speeds(&t.u, "hover_trim");
    // Newton at zero velocity agrees with it
    let t2 = climb_trim(&q, 0.0, &TrimOptions::default()).unwrap();
    for (i, (n, h)) in t2.u.iter().zip(t.u).enumerate() {
        assert!(
            (n - h).abs() <= 1e-12 * h,
            "{}: Newton {n} vs hover_trim {h}",
            rotor::LABELS[i]
        );
    }
}

#[test]
fn vertical_climb_and_descent_are_level_with_equal_speeds() {
    for m in [1.2, 2.0] {
        let p = QuadrotorParams {
            m,
            ..QuadrotorParams::default()
        };
        let q = quad(p);
        let hover = q.hover_trim().u[0];
        for w in [-3.0, -1.0, 0.5, 2.0] {
            let at = format!("m = {m} kg, w = {w} m/s");
            let t = climb_trim(&q, w, &TrimOptions::default()).unwrap();
            assert_steady(&q, &t.x, &t.u, [0.0, 0.0, w], &at);
            assert_equal_speeds(&t.u, &at);
            assert!(
                t.x[state::PHI].abs() < 1e-12 && t.x[state::THETA].abs() < 1e-12,
                "{at}: not level: {:?}",
                t.x
            );
            assert_eq!(
                t.x[state::W],
                w,
                "{at}: body w is the climb rate when level"
            );
            // climbing against the drag needs more thrust than hover, descending less
            assert!(
                (t.u[0] - hover) * -w > 0.0,
                "{at}: {} vs hover {hover}",
                t.u[0]
            );
        }
    }
}

#[test]
fn climb_with_inflow_dependent_thrust_solves_the_dynamics() {
    let p = QuadrotorParams {
        ct1: -0.08,
        ct2: -0.02,
        cq1: -0.004,
        ..QuadrotorParams::default()
    };
    let q = quad(p);
    for w in [-2.0, -0.5, 1.0] {
        let at = format!("CT1 = {}, w = {w} m/s", p.ct1);
        let t = climb_trim(&q, w, &TrimOptions::default()).unwrap();
        assert_steady(&q, &t.x, &t.u, [0.0, 0.0, w], &at);
        assert_equal_speeds(&t.u, &at);
    }
}

#[test]
fn level_forward_flight_tilts_into_the_velocity() {
    let p = QuadrotorParams::default();
    let q = quad(p);
    for (v, yaw) in [(2.0, 0.0), (3.0, 0.7)] {
        let at = format!("V = {v} m/s at yaw {yaw}");
        let (s, c) = f64::sin_cos(yaw);
        let velocity_ned = [v * c, v * s, 0.0];
        let t = steady_trim(
            &q,
            &SteadyFlight { velocity_ned, yaw },
            &TrimOptions::default(),
        )
        .unwrap();
        assert_steady(&q, &t.x, &t.u, velocity_ned, &at);
        assert_eq!(t.x[state::PSI], yaw, "{at}: heading");
        // flying along the heading: nose down, no bank, symmetric left and right
        assert!(
            t.x[state::THETA] < 0.0,
            "{at}: theta = {}",
            t.x[state::THETA]
        );
        assert!(
            t.x[state::PHI].abs() < 1e-10,
            "{at}: phi = {}",
            t.x[state::PHI]
        );
        assert!(
            t.x[state::V].abs() <= 1e-12 * v,
            "{at}: sideslip v = {}",
            t.x[state::V]
        );
        // the same flight as seen from the other side of the heading
        // (mirror y): the trim tilts by the same angle
        let mirrored = steady_trim(
            &q,
            &SteadyFlight {
                velocity_ned: [v * c, -v * s, 0.0],
                yaw: -yaw,
            },
            &TrimOptions::default(),
        )
        .unwrap();
        assert!(
            (mirrored.x[state::THETA] - t.x[state::THETA]).abs() <= 1e-12,
            "{at}: theta {} vs mirrored {}",
            t.x[state::THETA],
            mirrored.x[state::THETA]
        );
    }
}

#[test]
fn infeasible_conditions_are_errors() {
    let q = quad(QuadrotorParams::default());
    // climbing at 1/Kc or faster: the drag grows with the thrust
    let err = climb_trim(&q, -5.0, &TrimOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            TrimError::NotConverged { .. } | TrimError::Singular { .. }
        ),
        "{err:?}"
    );
    let err = climb_trim(&q, f64::NAN, &TrimOptions::default()).unwrap_err();
    assert!(matches!(err, TrimError::InvalidCondition { .. }));
    // finite but so large that the drag overflows: NaN residuals are not convergence
    for w in [1e308, -1e308, 1e200] {
        let err = climb_trim(&q, w, &TrimOptions::default()).unwrap_err();
        assert!(
            matches!(err, TrimError::NotFinite { .. }),
            "w = {w}: {err:?}"
        );
    }
}

#[test]
fn a_solution_with_reversed_rotors_is_infeasible() {
    // CT1 = -0.5 and climbing at 6 m/s: the thrust balance has only negative roots
    let p = QuadrotorParams {
        ct1: -0.5,
        ..QuadrotorParams::default()
    };
    let q = quad(p);
    let w = -6.0;
    let err = climb_trim(&q, w, &TrimOptions::default()).unwrap_err();
    match &err {
        TrimError::NegativeRotorSpeed { label, value, .. } => {
            assert_eq!(*label, rotor::LABELS[0]);
            assert!(*value < 0.0, "{value}");
            // the reported speed on every rotor is a steady climb of the
            // generated dynamics: a root of the thrust balance, only negative
            let mut x = [0.0; state::LEN];
            x[state::W] = w;
            assert_steady(
                &q,
                &x,
                &[*value; rotor::COUNT],
                [0.0, 0.0, w],
                "reversed rotors",
            );
        }
        other => panic!("expected NegativeRotorSpeed, got {other:?}"),
    }
    assert!(
        err.to_string()
            .contains(&format!("rotor {}", rotor::LABELS[0])),
        "{err}"
    );
}

/// A NaN tolerance once made `norm > tolerance` false at once: the hover
/// speeds came back as the "trim" of any condition.
#[test]
fn a_nan_or_negative_tolerance_is_rejected() {
    let q = quad(QuadrotorParams::default());
    for tolerance in [f64::NAN, -1.0] {
        let options = TrimOptions {
            tolerance,
            ..TrimOptions::default()
        };
        assert!(matches!(
            climb_trim(&q, -5.0, &options),
            Err(TrimError::InvalidTolerance { .. })
        ));
    }
}
