//! Trims against docs/model.md's hover formula and hand-derived steady-flight formulas.

use drone_dynamics::{Quadrotor, QuadrotorParams};
use dronegen_control::{SteadyFlight, TrimError, TrimOptions, climb_trim, steady_trim};

fn quad(p: QuadrotorParams) -> Quadrotor {
    Quadrotor::new(p).unwrap()
}

fn k(p: &QuadrotorParams) -> f64 {
    p.rho * p.d.powi(4) * p.ct0
}

/// Every derivative except the position's (which is the flight velocity).
fn max_residual(q: &Quadrotor, x: &[f64; 12], u: &[f64; 4]) -> f64 {
    q.dynamics(x, u)[3..]
        .iter()
        .fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn hover_matches_the_closed_form() {
    let p = QuadrotorParams::default();
    let t = quad(p).hover_trim();
    let n_h = (p.m * p.g / (4.0 * k(&p))).sqrt();
    for n in t.u {
        assert!((n - n_h).abs() < 1e-12 * n_h);
    }
    assert_eq!(t.x, [0.0; 12]);
    // and Newton at zero velocity agrees with it
    let t2 = climb_trim(&quad(p), 0.0, &TrimOptions::default()).unwrap();
    for n in t2.u {
        assert!((n - n_h).abs() < 1e-12 * n_h);
    }
}

#[test]
fn vertical_climb_and_descent_without_inflow_dependence() {
    // CT1 = 0: level, V = [0, 0, w]: 4 k n^2 (1 + Kc w) = m g
    for m in [1.2, 2.0] {
        let p = QuadrotorParams {
            m,
            ..QuadrotorParams::default()
        };
        let q = quad(p);
        for w in [-3.0, -1.0, 0.5, 2.0] {
            let t = climb_trim(&q, w, &TrimOptions::default()).unwrap();
            let n = (p.m * p.g / (4.0 * k(&p) * (1.0 + p.kc * w))).sqrt();
            for ni in t.u {
                assert!((ni - n).abs() < 1e-10 * n, "w = {w}: {ni} vs {n}");
            }
            assert!(t.x[3].abs() < 1e-12 && t.x[4].abs() < 1e-12);
            assert!((t.x[8] - w).abs() < 1e-12);
            assert!(max_residual(&q, &t.x, &t.u) < 1e-10);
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
        let t = climb_trim(&q, w, &TrimOptions::default()).unwrap();
        let f = q.dynamics(&t.x, &t.u);
        assert!(max_residual(&q, &t.x, &t.u) < 1e-10, "{f:?}");
        assert!((f[2] - w).abs() < 1e-12, "climbs at w");
        // four equal speeds; and the thrust balance by hand:
        // 4 rho D^4 (CT0 n^2 + CT1 n Va / D + CT2 (Va/D)^2) + 4 k n^2 Kc w = m g, Va = -w
        let n = t.u[0];
        for ni in t.u {
            assert!((ni - n).abs() < 1e-9);
        }
        let va = -w;
        let thrust = 4.0
            * p.rho
            * p.d.powi(4)
            * (p.ct0 * n * n + p.ct1 * n * va / p.d + p.ct2 * (va / p.d).powi(2));
        let drag = 4.0 * k(&p) * n * n * p.kc * w;
        assert!((thrust + drag - p.m * p.g).abs() < 1e-9);
    }
}

#[test]
fn level_forward_flight_matches_the_force_balance() {
    // CT1 = 0: drag is Kc V times the thrust, so sin(theta) = -Kc V and
    // total thrust m g / cos(theta), along the direction of flight
    let p = QuadrotorParams::default();
    let q = quad(p);
    for (v, yaw) in [(2.0, 0.0), (3.0, 0.7)] {
        let (s, c) = f64::sin_cos(yaw);
        let t = steady_trim(
            &q,
            &SteadyFlight {
                velocity_ned: [v * c, v * s, 0.0],
                yaw,
            },
            &TrimOptions::default(),
        )
        .unwrap();
        let theta = -(p.kc * v).asin();
        assert!((t.x[4] - theta).abs() < 1e-10, "{} vs {theta}", t.x[4]);
        assert!(t.x[3].abs() < 1e-10);
        let n = (p.m * p.g / theta.cos() / (4.0 * k(&p))).sqrt();
        for ni in t.u {
            assert!((ni - n).abs() < 1e-9 * n);
        }
        assert!(max_residual(&q, &t.x, &t.u) < 1e-10);
        let f = q.dynamics(&t.x, &t.u);
        assert!((f[0] - v * c).abs() < 1e-10 && (f[1] - v * s).abs() < 1e-10);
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
    // CT1 = -0.5 and climbing at 6 m/s > 1/Kc: k (1 + Kc w) < 0, so the thrust
    // balance k(1 + Kc w) n^2 + rho D^3 CT1 (-w) n = m g / 4 has only negative roots
    let p = QuadrotorParams {
        ct1: -0.5,
        ..QuadrotorParams::default()
    };
    let err = climb_trim(&quad(p), -6.0, &TrimOptions::default()).unwrap_err();
    match &err {
        TrimError::NegativeRotorSpeed { label, value, .. } => {
            assert_eq!(*label, "n1");
            // the negative root, by the quadratic formula
            let (w, kk) = (-6.0, k(&p) * (1.0 + p.kc * -6.0));
            let c = p.rho * p.d.powi(3) * p.ct1 * -w;
            let disc = c * c + 4.0 * kk * p.m * p.g / 4.0;
            let roots = [
                (-c + disc.sqrt()) / (2.0 * kk),
                (-c - disc.sqrt()) / (2.0 * kk),
            ];
            assert!(
                roots.iter().any(|r| (r - value).abs() < 1e-8),
                "{value} vs {roots:?}"
            );
        }
        other => panic!("expected NegativeRotorSpeed, got {other:?}"),
    }
    assert!(err.to_string().contains("rotor n1"), "{err}");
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
