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
use dronegen_tests::compare::{assert_agrees_with_oracle, block_relative_error};
use dronegen_tests::finite_difference::five_point_difference;
use dronegen_tests::oracle::{self, Airframe};
use dronegen_tests::{SplitMix64, sampling};
use nalgebra::SMatrix;

/// Random points per test.
const SAMPLES: usize = 1000;

/// `x_dot` against the oracle: error relative to the largest entry of each
/// physical block (position rate, quaternion rate, `V_dot`, `omega_dot`).
const TOLERANCE: f64 = 1e-10;

/// The blocks of the 13-state: `[start, end)`.
const BLOCKS: [(usize, usize); 4] = [(0, 3), (3, 7), (7, 10), (10, 13)];

/// [`block_relative_error`] over the blocks of the 13-state.
fn state_error(got: &[f64; 13], expected: &[f64; 13]) -> f64 {
    BLOCKS
        .iter()
        .map(|&(a, b)| {
            let len = b - a;
            block_relative_error(&got[a..b], &expected[a..b], len, 1e-300)
        })
        .fold(0.0, f64::max)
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
    let mut rng = SplitMix64::new(0x9a_0001);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::quaternion_state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let got = quadrotor_quat::dynamics(&x, &u, &params);
        let expected = oracle::quaternion::dynamics(&x, &u, &Airframe::from(&airframe));
        let err = state_error(&got, &expected);
        assert_agrees_with_oracle(
            "quadrotor_quat dynamics",
            oracle::quaternion::SOURCE,
            err,
            TOLERANCE,
            || format!("sample {k}\n x = {x:?}\n u = {u:?}\n got {got:?}\n expected {expected:?}"),
        );
        worst = worst.max(err);
        let model = QuadrotorQuat::new(airframe).expect("sampled parameters are valid");
        assert_eq!(model.dynamics(&x, &u), got, "sample {k}: model type = raw");
    }
    eprintln!("quadrotor_quat dynamics vs oracle: worst block-relative error {worst:.2e}");
}

/// Worst `|a - b| / max(|b_ij|, floor * max_j |b_ij|)` over the matrix, each
/// row measured against its own largest entry times `floor`.
fn matrix_error<const C: usize>(a: &SMatrix<f64, 13, C>, b: &SMatrix<f64, 13, C>) -> f64 {
    let mut worst = 0.0_f64;
    for i in 0..13 {
        let row_max = b.row(i).iter().fold(1e-300_f64, |m, v| m.max(v.abs()));
        for j in 0..C {
            let scale = b[(i, j)].abs().max(1e-3 * row_max);
            let err = (a[(i, j)] - b[(i, j)]).abs() / scale;
            if err.is_nan() || err > worst {
                worst = err;
            }
        }
    }
    worst
}

#[test]
fn jacobians_match_the_oracle_and_finite_differences() {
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

        let (_, a_ad, b_ad) = oracle::quaternion::linearization(&x, &u, &Airframe::from(&airframe));
        let err_ad = matrix_error(&a, &a_ad).max(matrix_error(&b, &b_ad));
        assert_agrees_with_oracle(
            "quadrotor_quat jacobians",
            oracle::quaternion::SOURCE,
            err_ad,
            1e-9,
            || format!("sample {k}\n x = {x:?}\n u = {u:?}"),
        );
        worst_ad = worst_ad.max(err_ad);

        let a_fd = five_point_difference(|z| model.dynamics(z, &u), &x, 1e-3);
        let b_fd = five_point_difference(|z| model.dynamics(&x, z), &u, 1e-3);
        let err_fd = matrix_error(&a, &a_fd).max(matrix_error(&b, &b_fd));
        assert!(
            err_fd < 1e-6,
            "sample {k}: finite differences differ by {err_fd:e}"
        );
        worst_fd = worst_fd.max(err_fd);
    }
    eprintln!(
        "quadrotor_quat jacobians: worst error {worst_ad:.2e} vs forward AD, {worst_fd:.2e} vs five-point differences"
    );
}

/// The same physical state in both models: position, attitude (converted),
/// body velocity and rates. The body-frame derivatives and the position rate
/// are the same; the quaternion's rate is the derivative of the conversion
/// along the Euler model's `Theta_dot`, by five-point differences in time.
#[test]
fn agrees_with_the_euler_model_away_from_gimbal_lock() {
    let mut rng = SplitMix64::new(0x9a_0003);
    let (mut worst_body, mut worst_position, mut worst_q_dot) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let euler_model = Quadrotor::new(airframe).expect("valid");
        let quat_model = QuadrotorQuat::new(airframe).expect("valid");
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let xq = quaternion_state_of(&x);
        QuadrotorQuat::check(&xq, &u).expect("a converted attitude is a unit quaternion");
        let f = euler_model.dynamics(&x, &u);
        let fq = quat_model.dynamics(&xq, &u);

        let body = block_relative_error(&fq[qstate::U..], &f[state::U..], 3, 1e-300);
        let position = block_relative_error(&fq[..3], &f[..3], 3, 1e-300);
        let theta = [x[state::PHI], x[state::THETA], x[state::PSI]];
        let theta_dot = [f[state::PHI], f[state::THETA], f[state::PSI]];
        let along = |t: &[f64; 1]| {
            euler_to_quaternion(&core::array::from_fn(|i| theta[i] + t[0] * theta_dot[i]))
        };
        // a step of 1e-3 rad along the fastest Euler rate
        let speed = theta_dot.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        let q_dot = five_point_difference(along, &[0.0], 1e-3 / speed);
        let q_dot: [f64; 4] = core::array::from_fn(|i| q_dot[(i, 0)]);
        let q_dot_err = block_relative_error(&fq[qstate::Q_W..=qstate::Q_Z], &q_dot, 4, 1e-300);
        assert!(
            body <= 1e-12 && position <= 1e-12 && q_dot_err <= 1e-9,
            "sample {k}: body {body:e}, position {position:e}, q_dot {q_dot_err:e}\n x = {x:?}\n u = {u:?}"
        );
        worst_body = worst_body.max(body);
        worst_position = worst_position.max(position);
        worst_q_dot = worst_q_dot.max(q_dot_err);
    }
    eprintln!(
        "quadrotor_quat vs quadrotor: worst block-relative difference u_dot..r_dot {worst_body:.2e}, \
         p_dot {worst_position:.2e}, q_dot vs d/dt q(Theta) {worst_q_dot:.2e}"
    );
}

#[test]
fn conversions_round_trip_and_match_the_oracle() {
    let mut rng = SplitMix64::new(0x9a_0004);
    for k in 0..SAMPLES {
        // Euler -> quaternion: the oracle's product of elementary rotations
        let euler = [
            rng.symmetric(PI),
            rng.symmetric(FRAC_PI_2 - sampling::THETA_MARGIN),
            rng.symmetric(PI),
        ];
        let q = euler_to_quaternion(&euler);
        let expected = oracle::quaternion::from_euler(&euler);
        let err = q
            .iter()
            .zip(expected)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-15, "sample {k}: {q:?} vs {expected:?}");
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
    assert_eq!(
        QuadrotorQuatParams::default().to_array(),
        QuadrotorParams::default().to_array()
    );
    assert_eq!(qstate::LEN, 13);
    assert_eq!(
        qstate::LABELS,
        [
            "p_n", "p_e", "p_d", "q_w", "q_x", "q_y", "q_z", "u", "v", "w", "p", "q", "r"
        ]
    );
    assert_eq!(QuadrotorQuat::INPUTS, 4);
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

/// A flip: from level hover, pitch rate `q = 4 rad/s` with hover thrust; with
/// no moment the rate stays, so the attitude is known exactly,
/// `q(t) = [cos(2 t), 0, sin(2 t), 0]`: pitch passes 90 deg at `t = pi/8`
/// and the vehicle turns over more than once in 2 s.
#[test]
fn flip_through_90_degrees_stays_finite_and_unit() {
    let model = QuadrotorQuat::new(QuadrotorParams::default()).expect("valid");
    let u = [model.params().hover_rotor_speed(); 4];
    let mut x = [0.0; 13];
    x[qstate::Q_W] = 1.0;
    x[qstate::Q] = 4.0;
    let dt = 1e-3;
    // highest nose (sin of the pitch) and lowest belly (down component of body z)
    let (mut nose_up, mut belly_down) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut worst_drift, mut worst_norm, mut worst_attitude) = (0.0_f64, 0.0_f64, 0.0_f64);
    for step in 1..=2000 {
        let (next, norm_before) = rk4_renormalised(|z| model.dynamics(z, &u), &x, dt);
        x = next;
        assert!(x.iter().all(|v| v.is_finite()), "step {step}: {x:?}");
        QuadrotorQuat::check(&x, &u).expect("every step's state passes the checked API");
        worst_drift = worst_drift.max((norm_before - 1.0).abs());
        worst_norm = worst_norm.max((quaternion_norm(&x) - 1.0).abs());
        let t = step as f64 * dt;
        let exact = [(2.0 * t).cos(), 0.0, (2.0 * t).sin(), 0.0];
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
        "attitude off the exact rotation by {worst_attitude:e}"
    );
    eprintln!(
        "flip: pitch passed 90 deg; | |q| - 1 | before renormalising <= {worst_drift:.1e}, after <= {worst_norm:.1e}; \
         attitude within {worst_attitude:.1e} of the exact rotation"
    );
}

/// A tumbling flip with roll and yaw rates (gyroscopic coupling, rotor
/// momentum from unequal speeds): the generated model and the oracle,
/// integrated alike, stay together while the pitch read from the quaternion
/// comes within 2 deg of 90 deg (the rotation axis is tilted a little off
/// body y, so the nose does not point exactly up).
#[test]
fn tumbling_flip_follows_the_oracle() {
    let airframe = QuadrotorParams {
        jxz: 0.002,
        ..QuadrotorParams::default()
    };
    let model = QuadrotorQuat::new(airframe).expect("valid");
    let reference = Airframe::from(&airframe);
    let n_h = airframe.hover_rotor_speed();
    let u = [n_h * 1.002, n_h * 0.998, n_h * 1.002, n_h * 0.997];
    let mut x =
        quaternion_state_of(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 1.0, 0.0, 0.0, 0.1, 4.0, -0.05]);
    let mut y = x;
    let dt = 1e-3;
    let (mut max_pitch, mut worst) = (f64::NEG_INFINITY, 0.0_f64);
    for step in 1..=2000 {
        x = rk4_renormalised(|z| model.dynamics(z, &u), &x, dt).0;
        y = rk4_renormalised(|z| oracle::quaternion::dynamics(z, &u, &reference), &y, dt).0;
        assert!(x.iter().all(|v| v.is_finite()), "step {step}: {x:?}");
        assert!((quaternion_norm(&x) - 1.0).abs() <= RENORMALISED_NORM_BOUND);
        worst = worst.max(state_error(&x, &y));
        let pitch = quaternion_to_euler(&[x[3], x[4], x[5], x[6]])[1];
        max_pitch = max_pitch.max(pitch);
    }
    assert!(
        max_pitch > FRAC_PI_2 - 0.035,
        "the pitch rose to {max_pitch} only"
    );
    assert_agrees_with_oracle(
        "quadrotor_quat trajectory",
        oracle::quaternion::SOURCE,
        worst,
        1e-9,
        || format!("final x = {x:?}\n oracle  {y:?}"),
    );
    eprintln!(
        "tumbling flip: pitch up to {max_pitch:.4} rad; worst block-relative difference to the oracle's trajectory {worst:.1e}"
    );
}

/// The generated `f` of the quaternion model at hover is an equilibrium at
/// any heading, as the Euler model's is.
#[test]
fn hover_is_an_equilibrium() {
    let model = QuadrotorQuat::new(QuadrotorParams::default()).expect("valid");
    let trim = Quadrotor::new(QuadrotorParams::default())
        .expect("valid")
        .hover_trim();
    for psi in [0.0, 1.0, -2.5] {
        let mut x = trim.x;
        x[state::PSI] = psi;
        let xdot = model
            .checked_dynamics(&quaternion_state_of(&x), &trim.u)
            .expect("valid");
        assert!(xdot.iter().all(|v| v.abs() < 1e-12), "psi {psi}: {xdot:?}");
    }
}
