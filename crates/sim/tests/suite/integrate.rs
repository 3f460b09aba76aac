//! RK4: its order on the generated dynamics, a small deviation from hover
//! against the exponential of the model's own `A`, the quaternion's
//! renormalisation. The closed-form drag decay of docs/model.md is pinned in
//! `tests/tests/spec/control.rs`.

use drone_dynamics::nalgebra::{SMatrix, SVector};
use drone_dynamics::{
    InputError, Quadrotor, QuadrotorParams, QuadrotorQuat, quadrotor_quat, rotor, state,
};
use dronegen_control::expm;
use dronegen_sim::{QUATERNION_NORM_BOUND, rk4_step};
use quadrotor_quat::state as qs;

/// `steps` RK4 steps over `t` seconds from the hover trim with the body
/// velocity moved by `dv`, at the hover rotor speeds.
fn run(quad: &Quadrotor, dv: [f64; 3], t: f64, steps: u32) -> [f64; state::LEN] {
    let trim = quad.hover_trim();
    let mut x = trim.x;
    for (i, d) in dv.iter().enumerate() {
        x[state::U + i] += d;
    }
    for _ in 0..steps {
        x = rk4_step(quad, &x, &trim.u, t / f64::from(steps)).unwrap();
    }
    x
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn rk4_converges_with_fourth_order() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let (v0, t) = ([2.0, -1.0, 0.5], 2.0);
    // the error of step h is C h^4 + O(h^5): the differences between runs
    // with h, h/2 and h/4 shrink by 2^4
    let [coarse, medium, fine] = [20, 40, 80].map(|steps| run(&quad, v0, t, steps));
    let order = (max_difference(&coarse, &medium) / max_difference(&medium, &fine)).log2();
    assert!(
        (order - 4.0).abs() < 0.2,
        "observed order {order}, RK4's is 4"
    );
    // and at 2000 steps the solution is converged to rounding of the state's size
    let (a, b) = (run(&quad, v0, t, 2000), run(&quad, v0, t, 4000));
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let difference = max_difference(&a, &b);
    assert!(
        difference <= 1e-12 * scale,
        "2000 vs 4000 steps differ by {difference:e}, state scale {scale:e}"
    );
}

/// A small velocity deviation from hover follows the linearization
/// `dx(t) = e^(A t) dx(0)`, `A` the generated Jacobian at the trim: the
/// drag decay at the model's own rates.
#[test]
fn a_small_deviation_from_hover_follows_the_models_own_a() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let trim = quad.hover_trim();
    let (a, _) = quad.jacobians(&trim.x, &trim.u);
    let a = SMatrix::<f64, { state::LEN }, { state::LEN }>::from_column_slice(&a);
    let (dv, t) = ([2e-3, -1e-3, 5e-4], 2.0);
    let mut dx0 = SVector::<f64, { state::LEN }>::zeros();
    for (i, d) in dv.iter().enumerate() {
        dx0[state::U + i] = *d;
    }
    let linear = expm(&(a * t)).unwrap() * dx0;
    let x = run(&quad, dv, t, 400);
    // second order in the deviation: relative to it, 1e-3 leaves room for
    // terms quadratic in the velocity
    let size = dx0.amax();
    for i in 0..state::LEN {
        let got = x[i] - trim.x[i];
        assert!(
            (got - linear[i]).abs() <= 1e-3 * size,
            "d{} at t = {t} s: RK4 {got:e} vs e^(A t) dx0 {:e} (deviation {size:e})",
            state::LABELS[i],
            linear[i]
        );
    }
    // the velocity modes are damped
    let v: f64 = (state::U..=state::W)
        .map(|i| x[i] * x[i])
        .sum::<f64>()
        .sqrt();
    let v0: f64 = dv.iter().map(|d| d * d).sum::<f64>().sqrt();
    assert!(v < v0, "|V| grew from {v0:e} to {v:e}");
}

#[test]
fn leaving_the_domain_is_an_error() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let mut x = [0.0; state::LEN];
    x[state::THETA] = core::f64::consts::FRAC_PI_2;
    assert!(matches!(
        rk4_step(&quad, &x, &[70.0; rotor::COUNT], 1e-3),
        Err(InputError::SingularAttitude { .. })
    ));
    assert!(matches!(
        rk4_step(&quad, &[0.0; state::LEN], &[70.0, -1.0, 70.0, 70.0], 1e-3),
        Err(InputError::NegativeRotorSpeed { index: 1, .. })
    ));
}

fn norm_error(x: &[f64; qs::LEN]) -> f64 {
    (x[qs::Q_W..=qs::Q_Z]
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
        - 1.0)
        .abs()
}

/// What the torque-free rotation assumes of the model, with where
/// docs/model.md specifies it.
const TORQUE_FREE_ASSUMES: &str = "a torque-free rotation assumes that equal rotor speeds at a \
    pure pitch rate give omega_dot = 0 whatever the attitude and velocity: equal thrusts and \
    torques cancel in L, M, N (docs/model.md \"Forces and moments of the rotors\"); no \
    aerodynamic moment (\"Lumped drag\"); no rotor momentum, n1 - n2 + n3 - n4 = 0 \
    (\"Angular momentum of the rotors\"); body y a principal axis, J with the product Jxz only \
    (\"Parameters\"), so omega x J omega = 0 (\"Momentum balance in body axes\"; the same \
    forces and moments in \"Quaternion model `quadrotor_quat`\")";

/// Hover thrust and a pure pitch rate `q0`: no moment (the model properties
/// of [`TORQUE_FREE_ASSUMES`]), so the rate stays and the attitude is
/// `[cos(q0 t / 2), 0, sin(q0 t / 2), 0]`, around and around. Each step
/// lands within the norm bound; the stages in between are off the unit
/// sphere by far more than the checked API's tolerance at this step.
#[test]
fn quaternion_step_follows_a_constant_rotation_and_stays_unit() {
    let quat = QuadrotorQuat::new(QuadrotorParams::default()).unwrap();
    let n = quat.params().hover_rotor_speed();
    let q0 = 20.0;
    let dt = 2e-3; // (dt q0)^2 / 8 = 2e-4 off the sphere inside a step
    let mut x = [0.0; qs::LEN];
    x[qs::Q_W] = 1.0;
    x[qs::Q] = q0;
    let (mut worst_norm, mut worst_attitude) = (0.0_f64, 0.0_f64);
    for k in 1..=1000 {
        // the premise, from the model at every state the run passes
        let x_dot = quat.dynamics(&x, &[n; rotor::COUNT]);
        let omega_dot = [qs::P, qs::Q, qs::R].map(|i| x_dot[i]);
        assert!(
            omega_dot.iter().all(|a| a.abs() <= 1e-12 * q0 * q0),
            "step {k}: the model's [p_dot, q_dot, r_dot] = {omega_dot:?} rad/s^2, not 0; \
             {TORQUE_FREE_ASSUMES}"
        );
        x = rk4_step(&quat, &x, &[n; rotor::COUNT], dt).unwrap();
        worst_norm = worst_norm.max(norm_error(&x));
        let half = q0 * k as f64 * dt / 2.0;
        let exact = [half.cos(), 0.0, half.sin(), 0.0];
        for (a, b) in x[qs::Q_W..=qs::Q_Z].iter().zip(exact) {
            worst_attitude = worst_attitude.max((a - b).abs());
        }
    }
    assert!(worst_norm <= QUATERNION_NORM_BOUND, "{worst_norm:e}");
    // 2 s at 20 rad/s is more than six turns; RK4's phase error stays small
    // (against the rotation of TORQUE_FREE_ASSUMES)
    assert!(
        worst_attitude < 1e-7,
        "attitude off the torque-free rotation by {worst_attitude:e}; {TORQUE_FREE_ASSUMES}"
    );
    assert_eq!(x[qs::Q], q0, "the pitch rate moved; {TORQUE_FREE_ASSUMES}");
}

#[test]
fn quaternion_step_checks_its_state() {
    let quat = QuadrotorQuat::new(QuadrotorParams::default()).unwrap();
    let mut x = [0.0; qs::LEN];
    x[qs::Q_W] = 1.0 + 1e-3;
    assert!(matches!(
        rk4_step(&quat, &x, &[70.0; rotor::COUNT], 1e-3),
        Err(InputError::QuaternionNotUnit { .. })
    ));
    x[qs::Q_W] = 1.0;
    assert!(matches!(
        rk4_step(&quat, &x, &[70.0, 70.0, -1.0, 70.0], 1e-3),
        Err(InputError::NegativeRotorSpeed { index: 2, .. })
    ));
    x[qs::W] = 1e300; // the step overflows
    assert!(matches!(
        rk4_step(&quat, &x, &[70.0; rotor::COUNT], 1.0),
        Err(InputError::StateNotFinite { .. })
    ));
}
