//! The mixer against the generated rotor wrench (`blocks::rotor_forces_moments`
//! at zero velocity) and the generated dynamics at rest. The allocation
//! matrix's closed form is pinned in `tests/tests/spec/control.rs`.

use drone_dynamics::nalgebra::{SMatrix, SVector};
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

/// A hexacopter's allocation matrix written out (rotor `i` at angle
/// `30 + 60 i` degrees from the nose on a circle of radius `r`, turning
/// directions alternating): `[k; -y_i k; x_i k; -s_i kq]`.
fn hexacopter() -> SMatrix<f64, 4, 6> {
    let (k, kq, r) = (1.2e-5, 2.0e-7, 0.3);
    SMatrix::<f64, 4, 6>::from_fn(|row, i| {
        let angle = (30.0 + 60.0 * i as f64).to_radians();
        let (x, y) = (r * angle.cos(), r * angle.sin());
        let s = if i % 2 == 0 { 1.0 } else { -1.0 };
        [k, -y * k, x * k, -s * kq][row]
    })
}

const HEX_LABELS: [&str; 6] = ["n1", "n2", "n3", "n4", "n5", "n6"];

#[test]
fn a_hexacopter_mixer_gives_the_least_norm_squared_speeds() {
    let g = hexacopter();
    let mixer = Mixer::from_allocation(g, HEX_LABELS).unwrap();
    let (thrust, moments) = (20.0, [0.3, -0.2, 0.01]);
    let n = mixer.rotor_speeds(thrust, moments).unwrap();
    let s = SVector::<f64, 6>::from_fn(|i, _| n[i] * n[i]);
    // G s is the command ...
    let w = g * s;
    let command = [thrust, moments[0], moments[1], moments[2]];
    for (j, want) in command.iter().enumerate() {
        assert!(
            (w[j] - want).abs() <= 1e-12 * thrust,
            "wrench {j}: {} vs {want}",
            w[j]
        );
    }
    // ... and s has no component along G's null space (least norm).
    // The null space of a 4 x 6 matrix of rank 4 is two-dimensional: its
    // projector I - G+ G annihilates s.
    let projector = SMatrix::<f64, 6, 6>::identity() - mixer.inverse() * g;
    assert!(
        (projector * s).amax() <= 1e-9 * s.amax(),
        "{}",
        projector * s
    );
}

#[test]
fn dependent_rows_are_refused() {
    let mut g = hexacopter();
    let roll = g.row(1).into_owned();
    g.set_row(2, &roll);
    assert_eq!(
        Mixer::from_allocation(g, HEX_LABELS),
        Err(MixerError::RankDeficient { rotors: 6 })
    );
    g[(0, 0)] = f64::NAN;
    assert!(Mixer::from_allocation(g, HEX_LABELS).is_err());
}

/// Deterministic pseudo-random numbers in `[lo, hi)` (a 64-bit LCG).
fn uniform(seed: &mut u64, lo: f64, hi: f64) -> f64 {
    *seed = seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    lo + (hi - lo) * ((*seed >> 11) as f64 / (1u64 << 53) as f64)
}

/// Checks [`Mixer::saturated`] on `mixer` at random commands around hover:
/// speeds within the limit, the wrench they make what `Saturated` says it
/// kept, a feasible command kept whole.
fn check_saturation<const N: usize>(mixer: &Mixer<N>, hover_thrust: f64, n_max: f64) {
    let g = mixer.allocation();
    let mut seed = 7;
    let (mut clipped_yaw, mut clipped_roll) = (0, 0);
    for _ in 0..2000 {
        let thrust = uniform(&mut seed, -0.5, 3.0) * hover_thrust;
        let moments = [
            uniform(&mut seed, -1.0, 1.0) * 0.2 * hover_thrust,
            uniform(&mut seed, -1.0, 1.0) * 0.2 * hover_thrust,
            uniform(&mut seed, -1.0, 1.0) * 0.002 * hover_thrust,
        ];
        let out = mixer.saturated(thrust, moments, n_max).unwrap();
        assert!(
            out.speeds.iter().all(|n| (0.0..=n_max).contains(n)),
            "{out:?}"
        );
        assert!((0.0..=1.0).contains(&out.roll_pitch) && (0.0..=1.0).contains(&out.yaw));
        let s = SVector::<f64, N>::from_fn(|i, _| out.speeds[i] * out.speeds[i]);
        let w = g * s;
        let kept = [
            out.thrust,
            out.roll_pitch * moments[0],
            out.roll_pitch * moments[1],
            out.yaw * moments[2],
        ];
        for j in 0..4 {
            assert!(
                (w[j] - kept[j]).abs() <= 1e-9 * hover_thrust,
                "T = {thrust}, {moments:?}: wrench {j} {} vs kept {}",
                w[j],
                kept[j]
            );
        }
        let feasible = mixer
            .rotor_speeds(thrust, moments)
            .is_ok_and(|n| n.iter().all(|v| *v <= n_max));
        if feasible {
            assert_eq!((out.roll_pitch, out.yaw), (1.0, 1.0), "{out:?}");
            assert!(
                (out.thrust - thrust).abs() <= 1e-12 * hover_thrust,
                "T = {thrust}, {moments:?}: {out:?}"
            );
        }
        // Whatever was given up, some rotor is at a limit (else more of it
        // would have fit): for roll and pitch before yaw is added, for yaw
        // after.
        let inverse = mixer.inverse();
        let before_yaw: Vec<f64> = (0..N)
            .map(|i| s[i] - out.yaw * moments[2] * inverse[(i, 3)])
            .collect();
        let top = n_max * n_max;
        let at_limit = |squares: &[f64]| {
            squares
                .iter()
                .any(|v| v.abs() <= 1e-9 * top || (top - v).abs() <= 1e-9 * top)
        };
        if out.roll_pitch < 1.0 {
            assert!(at_limit(&before_yaw), "T = {thrust}, {moments:?}: {out:?}");
        }
        if out.yaw < 1.0 {
            assert!(at_limit(s.as_slice()), "T = {thrust}, {moments:?}: {out:?}");
        }
        if out.roll_pitch < 1.0 {
            clipped_roll += 1;
        } else if out.yaw < 1.0 {
            clipped_yaw += 1;
        }
    }
    // The commands reach both kinds of saturation.
    assert!(
        clipped_yaw > 0 && clipped_roll > 0,
        "{clipped_yaw} {clipped_roll}"
    );
}

#[test]
fn saturation_keeps_speeds_within_the_limit_in_priority_order() {
    let p = QuadrotorParams::default();
    let quad = Mixer::new(&p).unwrap();
    let hover = p.m * p.g;
    let n_h = p.hover_rotor_speed();
    check_saturation(&quad, hover, 1.6 * n_h);
    let hex = Mixer::from_allocation(hexacopter(), HEX_LABELS).unwrap();
    check_saturation(&hex, 20.0, 1.6 * (20.0 / 6.0 / 1.2e-5_f64).sqrt());
}

#[test]
fn saturation_gives_up_yaw_first() {
    let p = QuadrotorParams::default();
    let mixer = Mixer::new(&p).unwrap();
    let n_max = 1.3 * p.hover_rotor_speed();
    let hover = p.m * p.g;
    // Hover thrust with a small roll and a yaw moment too large for the
    // remaining room: roll and thrust whole, yaw in part.
    let out = mixer
        .saturated(hover, [0.02 * hover * p.l, 0.0, 0.05 * hover], n_max)
        .unwrap();
    assert_eq!(out.roll_pitch, 1.0);
    assert!((out.thrust - hover).abs() <= 1e-12 * hover);
    assert!(out.yaw > 0.0 && out.yaw < 1.0, "{out:?}");
    // Full thrust asked with a roll moment: the thrust gives way to the roll.
    let out = mixer
        .saturated(10.0 * hover, [0.05 * hover * p.l, 0.0, 0.0], n_max)
        .unwrap();
    assert_eq!(out.roll_pitch, 1.0);
    assert!(out.thrust < 10.0 * hover);
    assert!(matches!(
        mixer.saturated(hover, [0.0; 3], 0.0),
        Err(MixerError::BadLimit { .. })
    ));
}
