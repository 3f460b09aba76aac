//! Hover trim and the hover linearization of `MODEL.md`, "Linearization":
//! the trim is an equilibrium at any position and yaw, and `A`, `B` there
//! have the entries written out by hand, everything else zero.

use drone_dynamics::{Quadrotor, QuadrotorParams, quadrotor};
use dronegen_tests::frames::rotation_body_to_earth;
use dronegen_tests::{Airframe, SplitMix64, sampling};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Largest `|x_dot|` entry at a trim.
const EQUILIBRIUM_TOLERANCE: f64 = 1e-12;

/// Relative tolerance of the hand-computed `A`, `B` entries.
const ENTRY_TOLERANCE: f64 = 1e-12;

fn model_of(airframe: &Airframe) -> Quadrotor {
    Quadrotor::new(QuadrotorParams::from_array(&airframe.to_array())).expect("valid parameters")
}

#[test]
fn trim_speed_is_closed_form() {
    let mut rng = SplitMix64::new(0x40_0001);
    let mut airframes = vec![Airframe::model_md_default()];
    airframes.extend((0..200).map(|_| sampling::airframe(&mut rng)));
    for airframe in &airframes {
        let expected = airframe.hover_rotor_speed();
        let model = model_of(airframe);
        let trim = model.hover_trim();
        let n_h = trim.u[0];
        assert!(
            (n_h - expected).abs() <= 1e-14 * expected,
            "{n_h} vs {expected}"
        );
        assert_eq!(trim.u, [n_h; 4]);
        assert_eq!(
            trim.x, [0.0; 12],
            "trim state is the origin, level, psi = 0, at rest"
        );
        // closed form: no iterations; the residual is that of the dynamics there
        assert_eq!(trim.iterations, 0);
        let xdot = model.dynamics(&trim.x, &trim.u);
        let residual = xdot[6..12].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(trim.residual, residual);
        assert!(trim.residual < EQUILIBRIUM_TOLERANCE);
    }
}

#[test]
fn trim_is_equilibrium_at_any_yaw_and_position() {
    let mut rng = SplitMix64::new(0x40_0002);
    let mut airframes = vec![Airframe::model_md_default()];
    airframes.extend((0..500).map(|_| sampling::airframe(&mut rng)));
    let mut worst = 0.0_f64;
    for airframe in &airframes {
        let model = model_of(airframe);
        let trim = model.hover_trim();
        for _ in 0..4 {
            let mut x = trim.x;
            x[0] = rng.symmetric(1000.0);
            x[1] = rng.symmetric(1000.0);
            x[2] = rng.symmetric(1000.0);
            x[5] = rng.symmetric(std::f64::consts::PI);
            let xdot = model.dynamics(&x, &trim.u);
            let size = xdot.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            assert!(
                size < EQUILIBRIUM_TOLERANCE,
                "|x_dot| = {size:e} at hover\n x = {x:?}\n params = {:?}",
                airframe.to_array()
            );
            worst = worst.max(size);
        }
    }
    eprintln!("hover trim: worst |x_dot| entry {worst:.2e}");
}

/// `A` and `B` at hover, written out from `MODEL.md` "Linearization" (with
/// the position block rotated by `psi`, which is `I` at `psi = 0`).
fn hover_linearization_by_hand(
    p: &Airframe,
    psi: f64,
) -> (SMatrix<f64, 12, 12>, SMatrix<f64, 12, 4>) {
    let (m, g) = (p.body.m, p.body.g);
    let n_h = p.hover_rotor_speed();
    let k = p.rho * p.d.powi(4) * p.ct[0];
    let k_q = p.rho * p.d.powi(5) * p.cq[0];
    let d = 4.0 * k * n_h * n_h * p.kc / m;
    assert!((d - g * p.kc).abs() <= 1e-12 * d.max(1e-300), "d = g Kc");

    let mut a = SMatrix::<f64, 12, 12>::zeros();
    let r_be = rotation_body_to_earth(&Vector3::new(0.0, 0.0, psi));
    a.fixed_view_mut::<3, 3>(0, 6).copy_from(&r_be);
    a.fixed_view_mut::<3, 3>(3, 9)
        .copy_from(&Matrix3::identity());
    a[(6, 4)] = -g;
    a[(7, 3)] = g;
    for i in 6..9 {
        a[(i, i)] = -d;
    }
    a[(8, 8)] += 4.0 * p.rho * p.d.powi(3) * p.ct[1] * n_h / m;

    // d[L, M, N]/dn_i from L = (l/2)(-T1 - T2 + T3 + T4),
    // M = (l/2)(T1 - T2 - T3 + T4), N = -Q1 + Q2 - Q3 + Q4 with
    // dT_i/dn_i = 2 k n_h, dQ_i/dn_i = 2 k_q n_h at hover.
    let l_sign = [-1.0, -1.0, 1.0, 1.0];
    let m_sign = [1.0, -1.0, -1.0, 1.0];
    let n_sign = [-1.0, 1.0, -1.0, 1.0];
    let j_inv = p.body.inertia().try_inverse().expect("J positive definite");
    let mut b = SMatrix::<f64, 12, 4>::zeros();
    for i in 0..4 {
        b[(8, i)] = -2.0 * k * n_h / m;
        let dmoment = Vector3::new(
            p.l / 2.0 * l_sign[i] * 2.0 * k * n_h,
            p.l / 2.0 * m_sign[i] * 2.0 * k * n_h,
            n_sign[i] * 2.0 * k_q * n_h,
        );
        b.fixed_view_mut::<3, 1>(9, i).copy_from(&(j_inv * dmoment));
    }
    (a, b)
}

/// Compares generated `A`, `B` at hover with the hand-written ones: entries
/// relative to the largest entry of their row in the expected `[A B]`; the
/// hand-written zeros must be zero to round-off of that row.
fn check_hover(p: &Airframe, psi: f64, position: [f64; 3]) -> f64 {
    let model = model_of(p);
    let trim = model.hover_trim();
    let mut x = trim.x;
    x[..3].copy_from_slice(&position);
    x[5] = psi;
    let (a_flat, b_flat) = quadrotor::jacobians(&x, &trim.u, &p.to_array());
    let a = SMatrix::<f64, 12, 12>::from_column_slice(&a_flat);
    let b = SMatrix::<f64, 12, 4>::from_column_slice(&b_flat);
    let (a_hand, b_hand) = hover_linearization_by_hand(p, psi);
    let mut worst = 0.0_f64;
    for i in 0..12 {
        let scale = a_hand.row(i).amax().max(b_hand.row(i).amax()).max(1e-300);
        for j in 0..12 {
            let err = (a[(i, j)] - a_hand[(i, j)]).abs() / scale;
            assert!(
                err <= ENTRY_TOLERANCE,
                "hover A[{i},{j}] = {:e}, by hand {:e} (psi = {psi}, params = {:?})",
                a[(i, j)],
                a_hand[(i, j)],
                p.to_array()
            );
            worst = worst.max(err);
        }
        for j in 0..4 {
            let err = (b[(i, j)] - b_hand[(i, j)]).abs() / scale;
            assert!(
                err <= ENTRY_TOLERANCE,
                "hover B[{i},{j}] = {:e}, by hand {:e} (psi = {psi}, params = {:?})",
                b[(i, j)],
                b_hand[(i, j)],
                p.to_array()
            );
            worst = worst.max(err);
        }
    }
    worst
}

#[test]
fn hover_linearization_of_default_airframe() {
    let mut p = Airframe::model_md_default();
    check_hover(&p, 0.0, [0.0; 3]);
    // With CT1 != 0 the inflow term of A[8,8] appears.
    p.ct[1] = -0.08;
    check_hover(&p, 0.0, [0.0; 3]);
    let model = model_of(&p);
    let trim = model.hover_trim();
    let (a, _) = model.jacobians(&trim.x, &trim.u);
    let drag = -p.body.g * p.kc;
    let inflow = 4.0 * p.rho * p.d.powi(3) * p.ct[1] * trim.u[0] / p.body.m;
    assert!(inflow < 0.0, "CT1 < 0 damps");
    assert!(
        (a[8 + 8 * 12] - (drag + inflow)).abs() < 1e-12,
        "A[8,8] = -g Kc + 4 rho D^3 CT1 n_h / m"
    );
    // The psi = 0 position block is exactly the identity.
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(
                a[i + (6 + j) * 12],
                if i == j { 1.0 } else { 0.0 },
                "A[{i},{}]",
                6 + j
            );
            assert_eq!(
                a[(3 + i) + (9 + j) * 12],
                if i == j { 1.0 } else { 0.0 },
                "A[{},{}]",
                3 + i,
                9 + j
            );
        }
    }
}

#[test]
fn hover_linearization_of_random_airframes() {
    let mut rng = SplitMix64::new(0x40_0003);
    let mut worst = 0.0_f64;
    for _ in 0..300 {
        let p = sampling::airframe(&mut rng);
        let psi = rng.symmetric(std::f64::consts::PI);
        let position = [
            rng.symmetric(100.0),
            rng.symmetric(100.0),
            rng.symmetric(100.0),
        ];
        worst = worst.max(check_hover(&p, 0.0, [0.0; 3]));
        worst = worst.max(check_hover(&p, psi, position));
    }
    eprintln!("hover A, B: worst error against the hand-written entries {worst:.2e}");
}
