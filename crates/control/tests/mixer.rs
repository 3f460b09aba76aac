//! The mixer against the rotor model of docs/model.md, written out here by hand.

use drone_dynamics::{Quadrotor, QuadrotorParams};
use dronegen_control::{Mixer, MixerError};

/// docs/model.md at `V_a = 0`: thrust, then `[L, M, N]` of rotor speeds `n`.
fn forward(p: &QuadrotorParams, n: [f64; 4]) -> (f64, [f64; 3]) {
    let t = n.map(|n| p.rho * p.d.powi(4) * p.ct0 * n * n);
    let q = n.map(|n| p.rho * p.d.powi(5) * p.cq0 * n * n);
    let half = p.l / 2.0;
    (
        t[0] + t[1] + t[2] + t[3],
        [
            half * (-t[0] - t[1] + t[2] + t[3]),
            half * (t[0] - t[1] - t[2] + t[3]),
            -q[0] + q[1] - q[2] + q[3],
        ],
    )
}

#[test]
fn mixer_inverts_the_forward_rotor_model() {
    for p in [
        QuadrotorParams::default(),
        QuadrotorParams {
            m: 2.0,
            l: 0.45,
            d: 0.3,
            cq0: 0.01,
            ..QuadrotorParams::default()
        },
    ] {
        let mixer = Mixer::new(&p).unwrap();
        for n in [[70.0, 75.0, 68.0, 73.0], [10.0, 0.0, 3.0, 120.0], [50.0; 4]] {
            let (thrust, moments) = forward(&p, n);
            let back = mixer.rotor_speeds(thrust, moments).unwrap();
            // compare squares: near a stopped rotor the square root magnifies rounding
            for i in 0..4 {
                assert!(
                    (back[i] * back[i] - n[i] * n[i]).abs() < 1e-9 * 120.0 * 120.0,
                    "{n:?} -> {back:?}"
                );
            }
            let (t2, m2) = mixer.wrench(&n);
            assert!((t2 - thrust).abs() < 1e-12 * thrust.max(1.0));
            for j in 0..3 {
                assert!((m2[j] - moments[j]).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn mixer_agrees_with_the_generated_dynamics_at_rest() {
    // level, at rest: w_dot = g - T/m and J omega_dot = [L, M, N] (Jxz = 0, omega = 0)
    let p = QuadrotorParams::default();
    let quad = Quadrotor::new(p).unwrap();
    let mixer = Mixer::new(&p).unwrap();
    let n = [71.0, 74.0, 69.5, 72.0];
    let f = quad.dynamics(&[0.0; 12], &n);
    let (thrust, [l, m, nn]) = mixer.wrench(&n);
    assert!((f[8] - (p.g - thrust / p.m)).abs() < 1e-12);
    assert!((f[9] * p.jx - l).abs() < 1e-12);
    assert!((f[10] * p.jy - m).abs() < 1e-12);
    assert!((f[11] * p.jz - nn).abs() < 1e-12);
}

#[test]
fn infeasible_commands_name_the_rotor() {
    let p = QuadrotorParams::default();
    let mixer = Mixer::new(&p).unwrap();
    // a positive roll moment with little thrust needs negative thrust on the
    // right rotors 1 and 2; a negative one on the left rotors 3 and 4
    for (moments, label) in [([2.0, 0.0, 0.0], "n1"), ([-2.0, 0.0, 0.0], "n3")] {
        let err = mixer.rotor_speeds(1.0, moments).unwrap_err();
        match &err {
            MixerError::Infeasible {
                label: l,
                squared_speed,
                ..
            } => {
                assert_eq!(*l, label);
                assert!(*squared_speed < 0.0);
            }
            other => panic!("expected Infeasible, got {other:?}"),
        }
        assert!(err.to_string().contains(&format!("rotor {label}")), "{err}");
    }
    // zero thrust with a yaw moment: the clockwise pair 1, 3 would run backwards
    assert!(matches!(
        mixer.rotor_speeds(0.0, [0.0, 0.0, 0.1]),
        Err(MixerError::Infeasible { index: 0, .. })
    ));
    assert!(matches!(
        mixer.rotor_speeds(f64::NAN, [0.0; 3]),
        Err(MixerError::NotFinite { name: "T", .. })
    ));
    // one rotor exactly stopped is feasible
    let (thrust, moments) = forward(&p, [60.0, 0.0, 60.0, 60.0]);
    let n = mixer.rotor_speeds(thrust, moments).unwrap();
    assert!(n[1].abs() < 1e-4 && (n[0] - 60.0).abs() < 1e-9);
}

#[test]
fn no_yaw_authority_without_rotor_torque() {
    let p = QuadrotorParams {
        cq0: 0.0,
        ..QuadrotorParams::default()
    };
    assert!(matches!(Mixer::new(&p), Err(MixerError::Singular { .. })));
}

/// Finite commands whose squared speeds overflow: `inf - inf` is NaN, which
/// passed the `< 0` feasibility test and came out as a stopped rotor.
#[test]
fn commands_whose_speeds_overflow_are_errors() {
    let mixer = Mixer::new(&QuadrotorParams::default()).unwrap();
    for (thrust, moments) in [
        (1e308, [1e308, -1e308, 1e308]),
        (f64::MAX, [0.0, 0.0, 0.0]),
        (1e308, [-1e308, 1e308, -1e308]),
    ] {
        let squared = mixer.squared_speeds(thrust, moments);
        assert!(squared.iter().any(|s| !s.is_finite()), "{squared:?}");
        let result = mixer.rotor_speeds(thrust, moments);
        assert!(
            matches!(result, Err(MixerError::OutOfRange { .. })),
            "T = {thrust:e}, moments {moments:?}: {result:?}"
        );
    }
    let n = mixer.rotor_speeds(1e300, [0.0; 3]).unwrap();
    assert!(n.iter().all(|v| v.is_finite() && *v > 0.0));
}
