//! RK4 against closed-form trajectories of the models, its order, and the
//! quaternion's renormalisation.

use drone_dynamics::{InputError, Quadrotor, QuadrotorParams, QuadrotorQuat};
use dronegen_sim::{QUATERNION_NORM_BOUND, rk4_step, rk4_step_quaternion};

/// Level, no rates, hover rotor speeds: thrust balances gravity and the drag
/// `-k sum(n^2) Kc V / m = -g Kc V` is linear, so `V(t) = V0 e^(-g Kc t)` and,
/// heading 0, `p(t) = V0 (1 - e^(-g Kc t)) / (g Kc)`.
fn exact(p: &QuadrotorParams, v0: [f64; 3], t: f64) -> [f64; 6] {
    let d = p.g * p.kc;
    let e = (-d * t).exp();
    [
        v0[0] * (1.0 - e) / d,
        v0[1] * (1.0 - e) / d,
        v0[2] * (1.0 - e) / d,
        v0[0] * e,
        v0[1] * e,
        v0[2] * e,
    ]
}

fn run(quad: &Quadrotor, v0: [f64; 3], dt: f64, steps: usize) -> [f64; 12] {
    let p = quad.params();
    let n = (p.m * p.g / (4.0 * p.rho * p.d.powi(4) * p.ct0)).sqrt();
    let mut x = [0.0; 12];
    x[6..9].copy_from_slice(&v0);
    for _ in 0..steps {
        x = rk4_step(quad, &x, &[n; 4], dt).unwrap();
    }
    x
}

#[test]
fn rk4_follows_the_drag_decay_with_fourth_order_error() {
    let p = QuadrotorParams::default();
    let quad = Quadrotor::new(p).unwrap();
    let v0 = [2.0, -1.0, 0.5];
    let t = 2.0;
    let error = |steps: usize| {
        let x = run(&quad, v0, t / steps as f64, steps);
        let e = exact(&p, v0, t);
        (0..3)
            .map(|i| (x[i] - e[i]).abs().max((x[6 + i] - e[3 + i]).abs()))
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error(20), error(40));
    assert!(fine < 1e-5, "{fine:e}");
    let order = (coarse / fine).log2();
    assert!((order - 4.0).abs() < 0.2, "observed order {order}");
    assert!(error(2000) < 1e-12);
    // the attitude and rates stay exactly level
    let x = run(&quad, v0, 0.01, 200);
    assert!(x[3..6].iter().chain(&x[9..12]).all(|v| v.abs() < 1e-12));
}

#[test]
fn leaving_the_domain_is_an_error() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let mut x = [0.0; 12];
    x[4] = core::f64::consts::FRAC_PI_2;
    assert!(matches!(
        rk4_step(&quad, &x, &[70.0; 4], 1e-3),
        Err(InputError::SingularAttitude { .. })
    ));
    assert!(matches!(
        rk4_step(&quad, &[0.0; 12], &[70.0, -1.0, 70.0, 70.0], 1e-3),
        Err(InputError::NegativeRotorSpeed { index: 1, .. })
    ));
}

fn norm_error(x: &[f64; 13]) -> f64 {
    (x[3..7].iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs()
}

/// Hover thrust and a pure pitch rate `q0`: no moment, so the rate stays and
/// the attitude is `[cos(q0 t / 2), 0, sin(q0 t / 2), 0]`, around and around.
/// Each step lands within the norm bound; the stages in between are off the
/// unit sphere by far more than the checked API's tolerance at this step.
#[test]
fn quaternion_step_follows_a_constant_rotation_and_stays_unit() {
    let quat = QuadrotorQuat::new(QuadrotorParams::default()).unwrap();
    let n = quat.params().hover_rotor_speed();
    let q0 = 20.0;
    let dt = 2e-3; // (dt q0)^2 / 8 = 2e-4 off the sphere inside a step
    let mut x = [0.0; 13];
    x[3] = 1.0;
    x[11] = q0;
    let (mut worst_norm, mut worst_attitude) = (0.0_f64, 0.0_f64);
    for k in 1..=1000 {
        x = rk4_step_quaternion(&quat, &x, &[n; 4], dt).unwrap();
        worst_norm = worst_norm.max(norm_error(&x));
        let half = q0 * k as f64 * dt / 2.0;
        let exact = [half.cos(), 0.0, half.sin(), 0.0];
        for (a, b) in x[3..7].iter().zip(exact) {
            worst_attitude = worst_attitude.max((a - b).abs());
        }
    }
    assert!(worst_norm <= QUATERNION_NORM_BOUND, "{worst_norm:e}");
    // 2 s at 20 rad/s is more than six turns; RK4's phase error stays small
    assert!(worst_attitude < 1e-7, "{worst_attitude:e}");
    assert_eq!(x[11], q0, "no moment: the rate is kept exactly");
}

#[test]
fn quaternion_step_checks_its_state() {
    let quat = QuadrotorQuat::new(QuadrotorParams::default()).unwrap();
    let mut x = [0.0; 13];
    x[3] = 1.0 + 1e-3;
    assert!(matches!(
        rk4_step_quaternion(&quat, &x, &[70.0; 4], 1e-3),
        Err(InputError::QuaternionNotUnit { .. })
    ));
    x[3] = 1.0;
    assert!(matches!(
        rk4_step_quaternion(&quat, &x, &[70.0, 70.0, -1.0, 70.0], 1e-3),
        Err(InputError::NegativeRotorSpeed { index: 2, .. })
    ));
    x[9] = 1e300; // w: the step overflows
    assert!(matches!(
        rk4_step_quaternion(&quat, &x, &[70.0; 4], 1.0),
        Err(InputError::StateNotFinite { .. })
    ));
}
