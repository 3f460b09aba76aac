//! The mixer against the generated rotor wrench (`blocks::rotor_forces_moments`
//! at zero velocity) and the generated dynamics at rest. The allocation
//! matrix's closed form is pinned in `tests/tests/spec/control.rs`.

use drone_dynamics::{Quadrotor, QuadrotorParams, blocks, rotor, state};
use dronegen_control::{Mixer, MixerError};

/// The generated rotor wrench at rest (`V_a = 0`): thrust `-F_T,z`, then
/// `[L, M, N]` of rotor speeds `n`.
fn forward(p: &QuadrotorParams, n: [f64; rotor::COUNT]) -> (f64, [f64; 3]) {
    let (force, moments) = blocks::rotor_forces_moments(&n, &[0.0; 3], &p.to_array());
    (-force[2], moments)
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
            // compare squares, relative to the largest: near a stopped rotor
            // the square root magnifies rounding
            let largest = n.iter().fold(0.0_f64, |m, v| m.max(v * v));
            for i in 0..rotor::COUNT {
                assert!(
                    (back[i] * back[i] - n[i] * n[i]).abs() <= 1e-12 * largest,
                    "{}: {n:?} -> {back:?}",
                    rotor::LABELS[i]
                );
            }
            // the mixer's forward map is the generated wrench, to rounding of
            // the sums (scale: the thrust, of which every moment is a part
            // times l/2 or D CQ0/CT0)
            let (t2, m2) = mixer.wrench(&n);
            assert!(
                (t2 - thrust).abs() <= 1e-12 * thrust,
                "{n:?}: mixer thrust {t2} vs generated {thrust}"
            );
            let scale = thrust * p.l.max(p.d);
            for j in 0..3 {
                assert!(
                    (m2[j] - moments[j]).abs() <= 1e-12 * scale,
                    "{n:?}: mixer moment {j} {} vs generated {}",
                    m2[j],
                    moments[j]
                );
            }
        }
    }
}

#[test]
fn mixer_agrees_with_the_generated_dynamics_at_rest() {
    // level, at rest, two sets of rotor speeds: the change of the
    // accelerations is the change of the wrench through the mass and the
    // inertia, m dw_dot = -dT and J d(omega_dot) = d[L, M, N], whatever
    // else acts at rest (gravity, any force that does not depend on n)
    let p = QuadrotorParams {
        jxz: 1.5e-3,
        ..QuadrotorParams::default()
    };
    let quad = Quadrotor::new(p).unwrap();
    let mixer = Mixer::new(&p).unwrap();
    let rest = [0.0; state::LEN];
    let (n0, n1) = ([72.0; rotor::COUNT], [71.0, 74.0, 69.5, 72.0]);
    let (f0, f1) = (quad.dynamics(&rest, &n0), quad.dynamics(&rest, &n1));
    let ((t0, m0), (t1, m1)) = (mixer.wrench(&n0), mixer.wrench(&n1));
    let dw = p.m * (f1[state::W] - f0[state::W]);
    assert!(
        (dw + (t1 - t0)).abs() <= 1e-12 * t0,
        "m dw_dot = {dw} vs -dT = {}",
        t0 - t1
    );
    // J d(omega_dot), J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]] (docs/model.md "Parameters")
    let d: [f64; 3] = core::array::from_fn(|i| f1[state::P + i] - f0[state::P + i]);
    let j_d = [
        p.jx * d[0] - p.jxz * d[2],
        p.jy * d[1],
        -p.jxz * d[0] + p.jz * d[2],
    ];
    let scale = t0 * p.l;
    for i in 0..3 {
        let want = m1[i] - m0[i];
        assert!(
            (j_d[i] - want).abs() <= 1e-12 * scale,
            "moment {i} at rest: J d(omega_dot) = {} vs the mixer's d[L, M, N] = {want}",
            j_d[i]
        );
    }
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
