//! Spec pins of what `dronegen-control` and `dronegen-sim` compute from the
//! model: the hover trim, the steady climb and level flight, the static
//! allocation, the linearization at a climb, the flip schedule and the
//! velocity decay at hover. Each is a closed form of docs/model.md; a
//! failure names the section and the formula.

use core::f64::consts::PI;
use drone_dynamics::{Quadrotor, QuadrotorParams, QuadrotorQuat, quadrotor_quat, rotor, state};
use dronegen_control::{
    HoverLqr, LqrWeights, Mixer, SteadyFlight, TrimOptions, climb_trim, steady_trim,
};
use dronegen_sim::{FlipManeuver, rk4_step};

/// Fails unless `got` is within `tolerance` relative to `want`, naming the
/// docs/model.md section, the formula and both values.
fn pin(what: &str, section: &str, formula: &str, got: f64, want: f64, tolerance: f64) {
    assert!(
        (got - want).abs() <= tolerance * want.abs(),
        "docs/model.md \"{section}\", {formula}: {what} is {got:e}, the formula gives {want:e} \
         (relative difference {:e} > {tolerance:e})",
        ((got - want) / want).abs()
    );
}

/// `k = rho D^4 CT0`, the static thrust constant of docs/model.md.
fn k(p: &QuadrotorParams) -> f64 {
    p.rho * p.d.powi(4) * p.ct0
}

const HOVER: &str = "Hover equilibrium of `quadrotor`";
const N_H: &str = "n_h = sqrt(m*g / (4*rho*D^4*CT0))";

#[test]
fn hover_trim_is_the_closed_form_rotor_speed() {
    for m in [1.2, 2.0] {
        let p = QuadrotorParams {
            m,
            ..QuadrotorParams::default()
        };
        let q = Quadrotor::new(p).unwrap();
        let n_h = (p.m * p.g / (4.0 * k(&p))).sqrt();
        let newton = climb_trim(&q, 0.0, &TrimOptions::default()).unwrap();
        for i in 0..rotor::COUNT {
            let label = rotor::LABELS[i];
            pin(
                &format!("hover_trim {label}, m = {m}"),
                HOVER,
                N_H,
                q.hover_trim().u[i],
                n_h,
                1e-12,
            );
            pin(
                &format!("Newton trim at rest {label}, m = {m}"),
                HOVER,
                N_H,
                newton.u[i],
                n_h,
                1e-12,
            );
        }
    }
    // the default airframe's rounded value
    let n_h = Quadrotor::new(QuadrotorParams::default())
        .unwrap()
        .hover_trim()
        .u[0];
    pin(
        "n_h of the default airframe",
        "A and B at hover, closed form",
        "table \"Default airframe, rounded\": n_h = 72.4375 rev/s",
        n_h,
        72.4375,
        1e-6,
    );
}

#[test]
fn vertical_climb_balances_thrust_drag_and_weight() {
    // CT1 = CT2 = 0: w_dot = g - 4 k n^2 / m - 4 k n^2 Kc w / m = 0
    for m in [1.2, 2.0] {
        let p = QuadrotorParams {
            m,
            ..QuadrotorParams::default()
        };
        let q = Quadrotor::new(p).unwrap();
        for w in [-3.0, -1.0, 0.5, 2.0] {
            let t = climb_trim(&q, w, &TrimOptions::default()).unwrap();
            let n = (p.m * p.g / (4.0 * k(&p) * (1.0 + p.kc * w))).sqrt();
            for (i, ni) in t.u.iter().enumerate() {
                pin(
                    &format!("climb trim {} at m = {m}, w = {w}", rotor::LABELS[i]),
                    "Lumped drag",
                    "4*k*n^2*(1 + Kc*w) = m*g (CT1 = CT2 = 0)",
                    *ni,
                    n,
                    1e-10,
                );
            }
        }
    }
    // with an inflow-dependent propeller, V_a = -w:
    // 4 rho D^4 (CT0 n^2 + CT1 n V_a / D + CT2 (V_a/D)^2) + 4 k n^2 Kc w = m g
    let p = QuadrotorParams {
        ct1: -0.08,
        ct2: -0.02,
        cq1: -0.004,
        ..QuadrotorParams::default()
    };
    let q = Quadrotor::new(p).unwrap();
    for w in [-2.0, -0.5, 1.0] {
        let n = climb_trim(&q, w, &TrimOptions::default()).unwrap().u[0];
        let va = -w;
        let thrust = 4.0
            * p.rho
            * p.d.powi(4)
            * (p.ct0 * n * n + p.ct1 * n * va / p.d + p.ct2 * (va / p.d).powi(2));
        let drag = 4.0 * k(&p) * n * n * p.kc * w;
        pin(
            &format!("thrust + drag of the climb trim at w = {w}"),
            "Thrust and torque of one propeller",
            "sum T_i + k*sum(n_i^2)*Kc*w = m*g, T_i = rho*D^4*(CT0*n^2 + CT1*n*V_a/D + CT2*(V_a/D)^2)",
            thrust + drag,
            p.m * p.g,
            1e-10,
        );
    }
}

#[test]
fn level_forward_flight_tilts_by_the_drag_angle() {
    // CT1 = 0: the drag is Kc V times the thrust, so sin(theta) = -Kc V and
    // the total thrust is m g / cos(theta)
    let p = QuadrotorParams::default();
    let q = Quadrotor::new(p).unwrap();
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
        pin(
            &format!("theta of the level trim at V = {v} m/s"),
            "Parameters",
            "\"Kc is strong\": sin(theta) = -Kc*V in level flight",
            t.x[state::THETA],
            theta,
            1e-10,
        );
        let n = (p.m * p.g / theta.cos() / (4.0 * k(&p))).sqrt();
        for (i, ni) in t.u.iter().enumerate() {
            pin(
                &format!("level trim {} at V = {v} m/s", rotor::LABELS[i]),
                "Lumped drag",
                "4*k*n^2*cos(theta) = m*g",
                *ni,
                n,
                1e-9,
            );
        }
    }
}

#[test]
fn allocation_is_the_static_rotor_wrench() {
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
        let g = *Mixer::new(&p).unwrap().allocation();
        let (kk, kq, h) = (k(&p), p.rho * p.d.powi(5) * p.cq0, p.l / 2.0);
        // rows [T, L, M, N] of n_i^2, T = -F_T,z
        let want = [
            [kk, kk, kk, kk],
            [-kk * h, -kk * h, kk * h, kk * h],
            [kk * h, -kk * h, -kk * h, kk * h],
            [-kq, kq, -kq, kq],
        ];
        for (row, (name, entries)) in ["T", "L", "M", "N"].iter().zip(want).enumerate() {
            for (col, want) in entries.iter().enumerate() {
                pin(
                    &format!("allocation[{name}, {}^2]", rotor::LABELS[col]),
                    "Forces and moments of the rotors",
                    "\"Static allocation\", k = rho*D^4*CT0, k_Q = rho*D^5*CQ0",
                    g[(row, col)],
                    *want,
                    1e-12,
                );
            }
        }
    }
}

#[test]
fn the_climb_linearization_has_the_inflow_and_drag_terms() {
    // level, w != 0, four equal speeds n: w_dot = g - sum(T_i)/m - k sum(n^2) Kc w / m
    // with T_i = rho D^4 (CT0 n^2 - CT1 n w / D), so
    // A[w, w] = 4 rho D^3 CT1 n / m - 4 k n^2 Kc / m
    let p = QuadrotorParams {
        ct1: -0.05,
        ..QuadrotorParams::default()
    };
    let q = Quadrotor::new(p).unwrap();
    let trim = climb_trim(&q, -1.5, &TrimOptions::default()).unwrap();
    let (a, _) = q.jacobians(&trim.x, &trim.u);
    let n = trim.u[0];
    let want = 4.0 * p.rho * p.d.powi(3) * p.ct1 * n / p.m - 4.0 * k(&p) * n * n * p.kc / p.m;
    pin(
        "A[w, w] at the climb trim w = -1.5 m/s, CT1 = -0.05",
        "A and B at hover, closed form",
        "A[8,8] = -4*k*n^2*Kc/m + 4*rho*D^3*CT1*n/m, at the climb's n",
        a[state::W + state::LEN * state::W],
        want,
        1e-12,
    );
}

#[test]
fn quaternion_hover_couples_gravity_by_twice_g() {
    use quadrotor_quat::state as qs;
    let p = QuadrotorParams::default();
    let quat = QuadrotorQuat::new(p).unwrap();
    let mut x = [0.0; qs::LEN];
    x[qs::Q_W] = 1.0;
    let u = [p.hover_rotor_speed(); rotor::COUNT];
    let (a, _) = quat.jacobians(&x, &u);
    let section = "A and B at hover, quaternion model";
    pin(
        "A[u, q_y]",
        section,
        "A[7,5] = -2*g",
        a[qs::U + qs::LEN * qs::Q_Y],
        -2.0 * p.g,
        1e-15,
    );
    pin(
        "A[v, q_x]",
        section,
        "A[8,4] = +2*g",
        a[qs::V + qs::LEN * qs::Q_X],
        2.0 * p.g,
        1e-15,
    );
}

#[test]
fn the_flip_differential_is_one_turn_by_the_hover_b() {
    // a rotor's pitch acceleration at hover is b_M = l k n_h / Jy, so +-dn on
    // front and rear gives 4 b_M dn, and one turn in 2 T needs alpha = 2 pi / T^2
    for (m, rate) in [(1.2, 200.0), (2.0, 250.0), (1.2, 30.0)] {
        let p = QuadrotorParams {
            m,
            ..QuadrotorParams::default()
        };
        let quad = Quadrotor::new(p).unwrap();
        let lqr = HoverLqr::new(&quad, &LqrWeights::default(), rate).unwrap();
        let s = *FlipManeuver::new(lqr).schedule();
        let n_h = (p.m * p.g / (4.0 * k(&p))).sqrt();
        let half = s.pitch_down - s.pitch_up;
        let alpha = 2.0 * PI / (half * half);
        let dn = alpha * p.jy / (4.0 * p.l * k(&p) * n_h);
        let section = "A and B at hover, closed form";
        let at = format!("m = {m} kg at {rate} Hz");
        pin(
            &format!("flip differential, {at}"),
            section,
            "dn = alpha / (4*b_M), b_M = l*k*n_h/Jy",
            s.differential,
            dn,
            1e-9,
        );
        pin(
            &format!("flip mean speed, {at}"),
            HOVER,
            N_H,
            s.mean_speed,
            n_h,
            1e-12,
        );
        pin(
            &format!("flip boost speed, {at}"),
            HOVER,
            "twice the hover thrust: sqrt(2)*n_h",
            s.boost_speed,
            2f64.sqrt() * n_h,
            1e-12,
        );
    }
}

#[test]
fn velocity_decays_at_the_drag_pole() {
    // level, no rates, hover rotor speeds: thrust balances gravity and the
    // drag -k sum(n^2) Kc V / m = -g Kc V is linear, so V(t) = V0 e^(-g Kc t)
    // and, heading 0, p(t) = V0 (1 - e^(-g Kc t)) / (g Kc); RK4 with 2000
    // steps over 2 s follows it to rounding
    let p = QuadrotorParams::default();
    let quad = Quadrotor::new(p).unwrap();
    let v0 = [2.0, -1.0, 0.5];
    let (t, steps) = (2.0, 2000);
    let n = [(p.m * p.g / (4.0 * k(&p))).sqrt(); rotor::COUNT];
    let mut x = [0.0; state::LEN];
    x[state::U..=state::W].copy_from_slice(&v0);
    for _ in 0..steps {
        x = rk4_step(&quad, &x, &n, t / f64::from(steps)).unwrap();
    }
    let d = p.g * p.kc;
    let e = (-d * t).exp();
    let section = "A and B at hover, closed form";
    for (i, &v0_i) in v0.iter().enumerate() {
        let (position, velocity) = (state::P_N + i, state::U + i);
        pin(
            &format!("RK4 {} at t = {t} s", state::LABELS[velocity]),
            section,
            "d = g*Kc: V(t) = V0*exp(-d*t)",
            x[velocity],
            v0_i * e,
            1e-12,
        );
        pin(
            &format!("RK4 {} at t = {t} s", state::LABELS[position]),
            section,
            "d = g*Kc: p(t) = V0*(1 - exp(-d*t))/d",
            x[position],
            v0_i * (1.0 - e) / d,
            1e-12,
        );
    }
}
