//! RK4 against a closed-form trajectory of the model, and its order.

use drone_dynamics::{InputError, Quadrotor, QuadrotorParams};
use dronegen_sim::rk4_step;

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
