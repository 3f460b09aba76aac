//! The quaternion model `quadrotor_quat` (`QuadrotorQuat`): its `f`, `A`, `B`
//! against the independent oracle (`oracle::quaternion`) and finite
//! differences; against the Euler-angle model `quadrotor` at the same
//! physical state; the Euler conversions; the checked API's quaternion-norm
//! rule; and a flip through `theta = 90 deg`, integrated with RK4 and
//! renormalisation.

use core::f64::consts::{FRAC_PI_2, PI};

use drone_dynamics::quadrotor_quat::{self, QuadrotorQuatParams, state as qstate};
use drone_dynamics::{
    InputError, QUATERNION_NORM_TOLERANCE, Quadrotor, QuadrotorParams, QuadrotorQuat,
    euler_to_quaternion, quaternion_to_euler, state,
};
use dronegen_tests::compare::{
    Reference, allowance, assert_entries_agree, assert_output_agrees, entry_label,
};
use dronegen_tests::finite_difference::{five_point_difference, step};
use dronegen_tests::oracle::{self, Airframe};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};

/// Random points per test.
const SAMPLES: usize = 1000;

/// `x_dot` of the generated model against `expected` (the oracle's), entry
/// by entry within the term-scale allowance of the IR's `dynamics`.
fn check_dynamics(
    dynamics: &ScaledFunction,
    inputs: [&[f64]; 3],
    got: &[f64],
    expected: &[f64],
    context: impl FnOnce() -> String,
) -> f64 {
    let scale = dynamics.scales(&inputs);
    assert_output_agrees(
        &dynamics.name(),
        Reference::Oracle(oracle::quaternion::SOURCE),
        dynamics.output(0),
        got,
        expected,
        &scale[0],
        context,
    )
}

/// The quaternion state of an Euler state: same position, body velocity and
/// rates, the attitude converted by the generated `euler_to_quaternion`.
fn quaternion_state_of(x: &[f64; 12]) -> [f64; 13] {
    let q = euler_to_quaternion(&[x[state::PHI], x[state::THETA], x[state::PSI]]);
    let mut xq = [0.0; 13];
    xq[qstate::P_N..=qstate::P_D].copy_from_slice(&x[state::P_N..=state::P_D]);
    xq[qstate::Q_W..=qstate::Q_Z].copy_from_slice(&q);
    xq[qstate::U..=qstate::R].copy_from_slice(&x[state::U..=state::R]);
    xq
}

#[test]
fn dynamics_matches_the_oracle() {
    let dynamics = ScaledFunction::load("quadrotor_quat", "dynamics");
    let mut rng = SplitMix64::new(0x9a_0001);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::quaternion_state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let got = quadrotor_quat::dynamics(&x, &u, &params);
        let expected = oracle::quaternion::dynamics(&x, &u, &Airframe::from(&airframe));
        let used = check_dynamics(&dynamics, [&x, &u, &params], &got, &expected, || {
            format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {airframe:?}")
        });
        worst = worst.max(used);
        let model = QuadrotorQuat::new(airframe).expect("sampled parameters are valid");
        assert_eq!(model.dynamics(&x, &u), got, "sample {k}: model type = raw");
    }
    eprintln!("quadrotor_quat dynamics vs oracle: worst {worst:.2e} of the term-scale allowance");
}

/// Five-point differences with step `1e-3 * max(1, |x_j|)`: allowed
/// `FIVE_POINT * S_ij` (the entry's term scale) plus the round-off
/// `ROUNDOFF_MARGIN * eps * S_f_i / h_j` of the quotient.
const FIVE_POINT: f64 = 1e-7;
/// The relative step of the five-point differences.
const FIVE_POINT_STEP: f64 = 1e-3;
/// Round-off allowance of a difference quotient, in `eps * S_f / h`.
const ROUNDOFF_MARGIN: f64 = 16.0;

fn difference_allowance<const C: usize>(
    entry_scale: &[f64],
    f_scale: &[f64],
    at: &[f64; C],
) -> Vec<f64> {
    (0..13 * C)
        .map(|k| {
            let (i, j) = (k % 13, k / 13);
            FIVE_POINT * entry_scale[k]
                + ROUNDOFF_MARGIN * f64::EPSILON * f_scale[i] / step(at[j], FIVE_POINT_STEP)
        })
        .collect()
}

#[test]
fn jacobians_match_the_oracle_and_finite_differences() {
    let function = ScaledFunction::load("quadrotor_quat", "dynamics_and_jacobians");
    let mut rng = SplitMix64::new(0x9a_0002);
    let (mut worst_ad, mut worst_fd) = (0.0_f64, 0.0_f64);
    for k in 0..300 {
        let airframe = sampling::airframe(&mut rng);
        let model = QuadrotorQuat::new(airframe).expect("valid");
        let x = sampling::quaternion_state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let (a, b) = model.jacobian_matrices(&x.into(), &u.into());
        let (f, a2, b2) = model.dynamics_and_jacobians(&x, &u);
        assert_eq!(f, model.dynamics(&x, &u));
        assert_eq!((a.as_slice(), b.as_slice()), (&a2[..], &b2[..]));
        let params = airframe.to_array();
        let scales = function.scales(&[&x, &u, &params]);
        let context = || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {airframe:?}");

        let (_, a_ad, b_ad) = oracle::quaternion::linearization(&x, &u, &Airframe::from(&airframe));
        for (index, got, expected) in [
            (1, a.as_slice(), a_ad.as_slice()),
            (2, b.as_slice(), b_ad.as_slice()),
        ] {
            worst_ad = worst_ad.max(assert_output_agrees(
                &function.name(),
                Reference::Oracle(oracle::quaternion::SOURCE),
                function.output(index),
                got,
                expected,
                &scales[index],
                context,
            ));
        }

        let a_fd = five_point_difference(|z| model.dynamics(z, &u), &x, FIVE_POINT_STEP);
        let b_fd = five_point_difference(|z| model.dynamics(&x, z), &u, FIVE_POINT_STEP);
        let against = Reference::Other("five-point differences of the dynamics");
        worst_fd = worst_fd.max(assert_entries_agree(
            &function.name(),
            against,
            |i| entry_label(function.output(1), i),
            a.as_slice(),
            a_fd.as_slice(),
            &difference_allowance(&scales[1], &scales[0], &x),
            context,
        ));
        worst_fd = worst_fd.max(assert_entries_agree(
            &function.name(),
            against,
            |i| entry_label(function.output(2), i),
            b.as_slice(),
            b_fd.as_slice(),
            &difference_allowance(&scales[2], &scales[0], &u),
            context,
        ));
    }
    eprintln!(
        "quadrotor_quat jacobians: worst {worst_ad:.2e} of the allowance vs forward AD, {worst_fd:.2e} vs five-point differences"
    );
}

/// The quaternion rate against the derivative of the conversion in time:
/// allowed this much of the rate's term scale on top of the round-off.
const Q_DOT_TOLERANCE: f64 = 1e-9;

/// The same physical state in both models: position, attitude (converted),
/// body velocity and rates. The body-frame derivatives and the position rate
/// are the same, within the allowance of both models' terms; the
/// quaternion's rate is the derivative of the conversion along the Euler
/// model's `Theta_dot`, by five-point differences in time.
#[test]
fn agrees_with_the_euler_model_away_from_gimbal_lock() {
    let quat_ir = ScaledFunction::load("quadrotor_quat", "dynamics");
    let euler_ir = ScaledFunction::load("quadrotor", "dynamics");
    let mut rng = SplitMix64::new(0x9a_0003);
    let (mut worst_same, mut worst_q_dot) = (0.0_f64, 0.0_f64);
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let euler_model = Quadrotor::new(airframe).expect("valid");
        let quat_model = QuadrotorQuat::new(airframe).expect("valid");
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let xq = quaternion_state_of(&x);
        QuadrotorQuat::check(&xq, &u).expect("a converted attitude is a unit quaternion");
        let f = euler_model.dynamics(&x, &u);
        let fq = quat_model.dynamics(&xq, &u);
        let s = euler_ir.scales(&[&x, &u, &params]).remove(0);
        let sq = quat_ir.scales(&[&xq, &u, &params]).remove(0);
        let context = || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {airframe:?}");

        // Position rate and body-frame rates: the same entries of both.
        let shared: Vec<(usize, usize)> = (state::P_N..=state::P_D)
            .map(|i| (i, qstate::P_N + i))
            .chain((state::U..=state::R).map(|i| (i, qstate::U + i - state::U)))
            .collect();
        let pick = |v: &[f64], of_quat: bool| -> Vec<f64> {
            shared
                .iter()
                .map(|&(e, q)| if of_quat { v[q] } else { v[e] })
                .collect()
        };
        let both: Vec<f64> = shared.iter().map(|&(e, q)| s[e] + sq[q]).collect();
        worst_same = worst_same.max(assert_entries_agree(
            &quat_ir.name(),
            Reference::Other("the Euler-angle quadrotor::dynamics at the same physical state"),
            |i| format!("xdot[{}]", state::LABELS[shared[i].0]),
            &pick(&fq, true),
            &pick(&f, false),
            &allowance(&both),
            context,
        ));

        let theta = [x[state::PHI], x[state::THETA], x[state::PSI]];
        let theta_dot = [f[state::PHI], f[state::THETA], f[state::PSI]];
        let along = |t: &[f64; 1]| {
            euler_to_quaternion(&core::array::from_fn(|i| theta[i] + t[0] * theta_dot[i]))
        };
        // a step of 1e-3 rad along the fastest Euler rate
        let speed = theta_dot.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        let h = 1e-3 / speed;
        let q_dot = five_point_difference(along, &[0.0], h);
        let allowed: Vec<f64> = (qstate::Q_W..=qstate::Q_Z)
            .map(|i| Q_DOT_TOLERANCE * sq[i] + ROUNDOFF_MARGIN * f64::EPSILON / h)
            .collect();
        worst_q_dot = worst_q_dot.max(assert_entries_agree(
            &quat_ir.name(),
            Reference::Other("d/dt euler_to_quaternion(Theta) along the Euler model's Theta_dot"),
            |i| format!("xdot[{}]", qstate::LABELS[qstate::Q_W + i]),
            &fq[qstate::Q_W..=qstate::Q_Z],
            q_dot.as_slice(),
            &allowed,
            context,
        ));
    }
    eprintln!(
        "quadrotor_quat vs quadrotor: worst {worst_same:.2e} of the allowance (p_dot, u_dot..r_dot), \
         {worst_q_dot:.2e} (q_dot vs d/dt q(Theta))"
    );
}

#[test]
fn conversions_round_trip_and_match_the_oracle() {
    let to_quaternion = ScaledFunction::load("quadrotor_quat", "euler_to_quaternion");
    let mut rng = SplitMix64::new(0x9a_0004);
    for k in 0..SAMPLES {
        // Euler -> quaternion: the oracle's product of elementary rotations
        let euler = sampling::euler(&mut rng);
        let q = euler_to_quaternion(&euler);
        let expected = oracle::quaternion::from_euler(&euler);
        assert_output_agrees(
            &to_quaternion.name(),
            Reference::Oracle(oracle::quaternion::SOURCE),
            to_quaternion.output(0),
            &q,
            &expected,
            &to_quaternion.scales(&[&euler])[0],
            || format!("sample {k}: euler = {euler:?}"),
        );
        let back = quaternion_to_euler(&q);
        let err = back
            .iter()
            .zip(euler)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-14, "sample {k}: {euler:?} -> {q:?} -> {back:?}");

        // quaternion -> Euler -> quaternion: the same rotation, up to the sign of q
        let q = sampling::unit_quaternion(&mut rng);
        let euler = quaternion_to_euler(&q);
        assert!(euler[1].abs() <= FRAC_PI_2 && euler.iter().all(|a| a.abs() <= PI));
        let back = euler_to_quaternion(&euler);
        let sign = q.iter().zip(back).map(|(a, b)| a * b).sum::<f64>().signum();
        let err = q
            .iter()
            .zip(back)
            .map(|(a, b)| (a - sign * b).abs())
            .fold(0.0, f64::max);
        // near gimbal lock roll and yaw lose digits (1e-16 / cos(theta))
        assert!(
            err < 1e-15 / euler[1].cos().max(1e-6),
            "sample {k}: {q:?} -> {euler:?} -> {back:?}"
        );
        // any positive scale: the angles of q/|q|
        assert_eq!(quaternion_to_euler(&q.map(|v| 4.0 * v)), euler);
    }
}

#[test]
fn pitch_near_gimbal_lock_is_recovered_to_rounding() {
    for theta in [FRAC_PI_2 - 1e-7, -FRAC_PI_2 + 1e-9, FRAC_PI_2, -FRAC_PI_2] {
        let q = euler_to_quaternion(&[0.3, theta, -0.8]);
        let got = quaternion_to_euler(&q)[1];
        assert!((got - theta).abs() < 4e-16, "theta {theta}: got {got}");
    }
}

#[test]
fn parameters_are_the_quadrotors() {
    assert_eq!(QuadrotorQuatParams::NAMES, QuadrotorParams::NAMES);
    assert_eq!(QuadrotorQuatParams::UNITS, QuadrotorParams::UNITS);
    assert_eq!(QuadrotorQuatParams::SAMPLES, QuadrotorParams::SAMPLES);
    assert_eq!(
        QuadrotorQuatParams::default().to_array(),
        QuadrotorParams::default().to_array()
    );
}

#[test]
fn checked_apis_reject_off_unit_quaternions() {
    let model = QuadrotorQuat::new(QuadrotorParams::default()).expect("valid");
    let u = [72.0; 4];
    let with_norm = |norm: f64| {
        let q = euler_to_quaternion(&[0.2, 1.5, -0.4]).map(|v| v * norm);
        let mut x = [0.0; 13];
        x[qstate::Q_W..=qstate::Q_Z].copy_from_slice(&q);
        x
    };
    let inside = 1.0 + 0.9 * QUATERNION_NORM_TOLERANCE;
    assert!(model.checked_dynamics(&with_norm(inside), &u).is_ok());
    assert!(
        model
            .checked_jacobians(&with_norm(2.0 - inside), &u)
            .is_ok()
    );
    for norm in [1.0 + 2.0 * QUATERNION_NORM_TOLERANCE, 0.5, 0.0, 1e10] {
        match model.checked_dynamics_and_jacobians(&with_norm(norm), &u) {
            Err(InputError::QuaternionNotUnit { norm: reported }) => {
                assert!(
                    (reported - norm).abs() <= 1e-12 * norm.max(1.0),
                    "{reported} vs {norm}"
                );
            }
            other => panic!("norm {norm}: {other:?}"),
        }
    }
    // a norm that overflows is infinite, and refused as well
    assert_eq!(
        QuadrotorQuat::check(&with_norm(1e300), &u),
        Err(InputError::QuaternionNotUnit {
            norm: f64::INFINITY
        })
    );
    let message = QuadrotorQuat::check(&with_norm(1.5), &u)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("norm 1.5") && message.contains("1e-6") && message.contains("divide"),
        "{message}"
    );
    let mut x = with_norm(1.0);
    x[qstate::Q_X] = f64::NAN;
    assert!(matches!(
        QuadrotorQuat::check(&x, &u),
        Err(InputError::StateNotFinite {
            index: 4,
            label: "q_x",
            ..
        })
    ));
    assert!(matches!(
        QuadrotorQuat::check(&with_norm(1.0), &[72.0, -1.0, 72.0, 72.0]),
        Err(InputError::NegativeRotorSpeed { index: 1, .. })
    ));
    // gimbal lock of the Euler angles is no error for the quaternion model
    assert!(
        QuadrotorQuat::check(
            &quaternion_state_of(&{
                let mut x = [0.0; 12];
                x[state::THETA] = FRAC_PI_2;
                x
            }),
            &u
        )
        .is_ok()
    );
}

/// Largest `| |q| - 1 |` after each renormalised step (a few ulp).
const RENORMALISED_NORM_BOUND: f64 = 4.0 * f64::EPSILON;

/// One classical RK4 step of `f` over `dt` (input held), then the quaternion
/// divided by its norm. The four stages are evaluated unchecked: inside a
/// step the quaternion leaves the unit sphere by about `(h |omega|)^2 / 8`,
/// which the checked API would refuse for large `h |omega|`.
fn rk4_renormalised(
    f: impl Fn(&[f64; 13]) -> [f64; 13],
    x: &[f64; 13],
    dt: f64,
) -> ([f64; 13], f64) {
    let shifted =
        |k: &[f64; 13], h: f64| -> [f64; 13] { core::array::from_fn(|i| x[i] + h * k[i]) };
    let k1 = f(x);
    let k2 = f(&shifted(&k1, dt / 2.0));
    let k3 = f(&shifted(&k2, dt / 2.0));
    let k4 = f(&shifted(&k3, dt));
    let mut next: [f64; 13] =
        core::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    let q = &mut next[qstate::Q_W..=qstate::Q_Z];
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.iter_mut().for_each(|v| *v /= norm);
    (next, norm)
}

fn quaternion_norm(x: &[f64; 13]) -> f64 {
    x[qstate::Q_W..=qstate::Q_Z]
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
}

/// What the torque-free flip assumes of the model, with where docs/model.md
/// specifies it.
const TORQUE_FREE_ASSUMES: &str = "a torque-free rotation assumes that equal rotor speeds at a \
    pure pitch rate give omega_dot = 0 whatever the attitude and velocity: equal thrusts and \
    torques cancel in L, M, N (docs/model.md \"Forces and moments of the rotors\"); no \
    aerodynamic moment (\"Lumped drag\"); no rotor momentum, n1 - n2 + n3 - n4 = 0 \
    (\"Angular momentum of the rotors\"); body y a principal axis, J with the product Jxz only \
    (\"Parameters\"), so omega x J omega = 0 (\"Momentum balance in body axes\"; the same \
    forces and moments in \"Quaternion model `quadrotor_quat`\")";

/// A flip: from level hover, pitch rate `q = 4 rad/s` with hover thrust; with
/// no moment (the model properties of [`TORQUE_FREE_ASSUMES`], checked on
/// the model at every step) the rate stays, so the attitude is known
/// exactly, `q(t) = [cos(2 t), 0, sin(2 t), 0]`: pitch passes 90 deg at
/// `t = pi/8` and the vehicle turns over more than once in 2 s.
#[test]
fn flip_through_90_degrees_stays_finite_and_unit() {
    let model = QuadrotorQuat::new(QuadrotorParams::default()).expect("valid");
    let u = [model.params().hover_rotor_speed(); 4];
    let mut x = [0.0; 13];
    x[qstate::Q_W] = 1.0;
    let q0 = 4.0;
    x[qstate::Q] = q0;
    let dt = 1e-3;
    // highest nose (sin of the pitch) and lowest belly (down component of body z)
    let (mut nose_up, mut belly_down) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut worst_drift, mut worst_norm, mut worst_attitude) = (0.0_f64, 0.0_f64, 0.0_f64);
    for step in 1..=2000 {
        let x_dot = model.dynamics(&x, &u);
        let omega_dot = [qstate::P, qstate::Q, qstate::R].map(|i| x_dot[i]);
        assert!(
            omega_dot.iter().all(|a| a.abs() <= 1e-12 * q0 * q0),
            "step {step}: the model's [p_dot, q_dot, r_dot] = {omega_dot:?} rad/s^2, not 0; \
             {TORQUE_FREE_ASSUMES}"
        );
        let (next, norm_before) = rk4_renormalised(|z| model.dynamics(z, &u), &x, dt);
        x = next;
        assert!(x.iter().all(|v| v.is_finite()), "step {step}: {x:?}");
        QuadrotorQuat::check(&x, &u).expect("every step's state passes the checked API");
        worst_drift = worst_drift.max((norm_before - 1.0).abs());
        worst_norm = worst_norm.max((quaternion_norm(&x) - 1.0).abs());
        let t = step as f64 * dt;
        let half = q0 * t / 2.0;
        let exact = [half.cos(), 0.0, half.sin(), 0.0];
        worst_attitude = x[qstate::Q_W..=qstate::Q_Z]
            .iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs())
            .fold(worst_attitude, f64::max);
        // R_b^E(q): the up component of the body x axis is sin(pitch); the
        // down component of body z is negative once the vehicle is inverted
        let [q_w, q_x, q_y, q_z] = [x[3], x[4], x[5], x[6]];
        nose_up = nose_up.max(2.0 * (q_w * q_y - q_x * q_z));
        belly_down = belly_down.min(1.0 - 2.0 * (q_x * q_x + q_y * q_y));
    }
    // the nose came within 0.1 deg of vertical (samples are 0.23 deg apart)
    // and went over: the vehicle was upside down
    assert!(
        nose_up > (FRAC_PI_2 - 2e-3).sin(),
        "the nose rose to asin({nose_up}) only"
    );
    assert!(belly_down < -0.999, "never inverted: {belly_down}");
    assert!(
        worst_norm <= RENORMALISED_NORM_BOUND,
        "norm off by {worst_norm:e}"
    );
    assert!(
        worst_attitude < 1e-10,
        "attitude off the torque-free rotation by {worst_attitude:e}; {TORQUE_FREE_ASSUMES}"
    );
    eprintln!(
        "flip: pitch passed 90 deg; | |q| - 1 | before renormalising <= {worst_drift:.1e}, after <= {worst_norm:.1e}; \
         attitude within {worst_attitude:.1e} of the exact rotation"
    );
}

/// The two trajectories of [`tumbling_flip_follows_the_oracle`] may drift
/// apart by this many `eps` times the size of what was summed into each
/// state entry, `|x_0| + sum over steps of dt * S_f` (`S_f` the term scale
/// of `x_dot` along the way): every step adds the rounding of its
/// increments, and the flip's dynamics amplify earlier differences
/// (observed about 1 % of it).
const TRAJECTORY_ROUNDING: f64 = 1e3;

/// A tumbling flip with roll and yaw rates (gyroscopic coupling, rotor
/// momentum from unequal speeds): the generated model and the oracle,
/// integrated alike, stay together while the pitch read from the quaternion
/// comes within 2 deg of 90 deg (the rotation axis is tilted a little off
/// body y, so the nose does not point exactly up).
#[test]
fn tumbling_flip_follows_the_oracle() {
    let dynamics = ScaledFunction::load("quadrotor_quat", "dynamics");
    let airframe = QuadrotorParams {
        jxz: 0.002,
        ..QuadrotorParams::default()
    };
    let params = airframe.to_array();
    let model = QuadrotorQuat::new(airframe).expect("valid");
    let reference = Airframe::from(&airframe);
    let n_h = airframe.hover_rotor_speed();
    let u = [n_h * 1.002, n_h * 0.998, n_h * 1.002, n_h * 0.997];
    let mut x =
        quaternion_state_of(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 1.0, 0.0, 0.0, 0.1, 4.0, -0.05]);
    let mut y = x;
    // |x_0| plus dt times the term scale of x_dot at every RK4 stage (the
    // stages' weights sum to 1 per step; counting each with 1 keeps a margin).
    let summed = core::cell::RefCell::new(x.map(f64::abs));
    let dt = 1e-3;
    let (mut max_pitch, mut worst) = (f64::NEG_INFINITY, 0.0_f64);
    for step in 1..=2000 {
        let stage = |z: &[f64; 13]| {
            let scale = dynamics.scales(&[z, &u, &params]).remove(0);
            for (s, f) in summed.borrow_mut().iter_mut().zip(scale) {
                *s += dt * f;
            }
            model.dynamics(z, &u)
        };
        x = rk4_renormalised(stage, &x, dt).0;
        y = rk4_renormalised(|z| oracle::quaternion::dynamics(z, &u, &reference), &y, dt).0;
        assert!(x.iter().all(|v| v.is_finite()), "step {step}: {x:?}");
        assert!((quaternion_norm(&x) - 1.0).abs() <= RENORMALISED_NORM_BOUND);
        let allowed = summed
            .borrow()
            .map(|s| TRAJECTORY_ROUNDING * f64::EPSILON * s);
        worst = worst.max(assert_entries_agree(
            "quadrotor_quat::dynamics integrated by RK4",
            Reference::Oracle(oracle::quaternion::SOURCE),
            |i| format!("x[{}] after {step} steps", qstate::LABELS[i]),
            &x,
            &y,
            &allowed,
            || format!("x = {x:?}\n oracle  {y:?}"),
        ));
        let pitch = quaternion_to_euler(&[x[3], x[4], x[5], x[6]])[1];
        max_pitch = max_pitch.max(pitch);
    }
    assert!(
        max_pitch > FRAC_PI_2 - 0.035,
        "the pitch rose to {max_pitch} only"
    );
    eprintln!(
        "tumbling flip: pitch up to {max_pitch:.4} rad; worst {worst:.1e} of the allowance against the oracle's trajectory"
    );
}

/// The generated `f` of the quaternion model at hover is an equilibrium at
/// any heading, as the Euler model's is: every entry zero within the
/// allowance of the terms that cancel.
#[test]
fn hover_is_an_equilibrium() {
    let dynamics = ScaledFunction::load("quadrotor_quat", "dynamics");
    let params = QuadrotorParams::default();
    let model = QuadrotorQuat::new(params).expect("valid");
    let trim = Quadrotor::new(params).expect("valid").hover_trim();
    for psi in [0.0, 1.0, -2.5] {
        let mut x = trim.x;
        x[state::PSI] = psi;
        let xq = quaternion_state_of(&x);
        let xdot = model.checked_dynamics(&xq, &trim.u).expect("valid");
        let scale = dynamics
            .scales(&[&xq, &trim.u, &params.to_array()])
            .remove(0);
        assert_entries_agree(
            &dynamics.name(),
            Reference::Other("x_dot = 0 at the hover trim"),
            |i| entry_label(dynamics.output(0), i),
            &xdot,
            &[0.0; qstate::LEN],
            &allowance(&scale),
            || format!("psi = {psi}"),
        );
    }
}
