//! Hover trim and the hover linearization of `docs/model.md`, "Linearization":
//! the trim is an equilibrium at any position and yaw; `A`, `B` there are
//! the oracle's (whole matrices, zeros included) and have the entries that
//! `docs/model.md` writes out in closed form.

use drone_dynamics::{Quadrotor, QuadrotorParams, quadrotor};
use dronegen_tests::compare::assert_agrees_with_oracle;
use dronegen_tests::oracle::vector::{inverse, mat_vec};
use dronegen_tests::oracle::{self, Airframe};
use dronegen_tests::{SplitMix64, sampling};
use nalgebra::SMatrix;

/// Largest `|x_dot|` entry at a trim.
const EQUILIBRIUM_TOLERANCE: f64 = 1e-12;

/// Relative tolerance of the `A`, `B` entries, against the largest entry of
/// their row in the expected `[A B]`.
const ENTRY_TOLERANCE: f64 = 1e-12;

fn model_of(params: &QuadrotorParams) -> Quadrotor {
    Quadrotor::new(*params).expect("valid parameters")
}

/// The default airframe and `count` random ones.
fn airframes(rng: &mut SplitMix64, count: usize) -> Vec<QuadrotorParams> {
    let mut airframes = vec![QuadrotorParams::default()];
    airframes.extend((0..count).map(|_| sampling::airframe(rng)));
    airframes
}

#[test]
fn trim_speed_is_closed_form() {
    let mut rng = SplitMix64::new(0x40_0001);
    for params in &airframes(&mut rng, 200) {
        // n_h = sqrt(m*g / (4*rho*D^4*CT0)).
        let expected = Airframe::from(params).hover_rotor_speed();
        let model = model_of(params);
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
    let mut worst = 0.0_f64;
    for params in &airframes(&mut rng, 500) {
        let model = model_of(params);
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
                params.to_array()
            );
            worst = worst.max(size);
        }
    }
    eprintln!("hover trim: worst |x_dot| entry {worst:.2e}");
}

/// An entry of `A` or `B`.
#[derive(Clone, Copy, Debug)]
enum Entry {
    A(usize, usize),
    B(usize, usize),
}

/// The entries of `A` and `B` at hover that `docs/model.md` "Linearization"
/// writes in closed form, with the position block rotated by `psi` (`I` at
/// `psi = 0`). The rest of both matrices is the oracle's to state.
fn hover_closed_form(p: &Airframe, psi: f64) -> Vec<(Entry, f64)> {
    let (m, g) = (p.body.m, p.body.g);
    let n_h = p.hover_rotor_speed();
    let k = p.rho * p.d.powi(4) * p.ct[0];
    let k_q = p.rho * p.d.powi(5) * p.cq[0];
    let d = 4.0 * k * n_h * n_h * p.kc / m;
    assert!((d - g * p.kc).abs() <= 1e-12 * d.max(1e-300), "d = g Kc");

    let mut entries = Vec::new();
    // Position from velocity: R_b^E at level attitude, a yaw rotation.
    let (s, c) = psi.sin_cos();
    let yaw = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    // Drag, -d*I, and on top of it the inflow term of A[8,8].
    let inflow = 4.0 * p.rho * p.d.powi(3) * p.ct[1] * n_h / m;
    for (i, yaw_row) in yaw.iter().enumerate() {
        for (j, &yaw_entry) in yaw_row.iter().enumerate() {
            let identity = if i == j { 1.0 } else { 0.0 };
            entries.push((Entry::A(i, 6 + j), yaw_entry));
            // Angles from rates.
            entries.push((Entry::A(3 + i, 9 + j), identity));
            let drag = -d * identity + if (i, j) == (2, 2) { inflow } else { 0.0 };
            entries.push((Entry::A(6 + i, 6 + j), drag));
        }
    }
    // Gravity seen in tilted body axes.
    entries.push((Entry::A(6, 4), -g));
    entries.push((Entry::A(7, 3), g));

    // B[9..12, i] = J^-1 d[L, M, N]/dn_i from L = (l/2)(-T1 - T2 + T3 + T4),
    // M = (l/2)(T1 - T2 - T3 + T4), N = -Q1 + Q2 - Q3 + Q4 with
    // dT_i/dn_i = 2 k n_h, dQ_i/dn_i = 2 k_q n_h at hover.
    let l_sign = [-1.0, -1.0, 1.0, 1.0];
    let m_sign = [1.0, -1.0, -1.0, 1.0];
    let n_sign = [-1.0, 1.0, -1.0, 1.0];
    let j_inv = inverse(&p.body.inertia()).expect("J positive definite");
    for i in 0..4 {
        entries.push((Entry::B(8, i), -2.0 * k * n_h / m));
        let dmoment = [
            p.l / 2.0 * l_sign[i] * 2.0 * k * n_h,
            p.l / 2.0 * m_sign[i] * 2.0 * k * n_h,
            n_sign[i] * 2.0 * k_q * n_h,
        ];
        let domega = mat_vec(&j_inv, &dmoment);
        for (row, value) in domega.into_iter().enumerate() {
            entries.push((Entry::B(9 + row, i), value));
        }
    }
    entries
}

/// Compares the generated `A`, `B` at a hover trim moved to `position` and
/// yawed by `psi` with the oracle's (every entry) and with the closed-form
/// entries of `docs/model.md`, each relative to the largest entry of its row in
/// the oracle's `[A B]`. Returns the worst error.
fn check_hover(params: &QuadrotorParams, psi: f64, position: [f64; 3]) -> f64 {
    let p = Airframe::from(params);
    let trim = model_of(params).hover_trim();
    let mut x = trim.x;
    x[..3].copy_from_slice(&position);
    x[5] = psi;
    let (a_flat, b_flat) = quadrotor::jacobians(&x, &trim.u, &params.to_array());
    let a = SMatrix::<f64, 12, 12>::from_column_slice(&a_flat);
    let b = SMatrix::<f64, 12, 4>::from_column_slice(&b_flat);
    let (_, a_oracle, b_oracle) = oracle::quadrotor::linearization(&x, &trim.u, &p);
    let scale = |i: usize| {
        a_oracle
            .row(i)
            .amax()
            .max(b_oracle.row(i).amax())
            .max(1e-300)
    };
    let context = |what: &str, got: f64, expected: f64| {
        format!(
            "hover {what} = {got:e}, expected {expected:e} (psi = {psi}, params = {:?})",
            params.to_array()
        )
    };
    let mut worst = 0.0_f64;
    for i in 0..12 {
        for j in 0..16 {
            let (what, got, expected) = if j < 12 {
                (format!("A[{i},{j}]"), a[(i, j)], a_oracle[(i, j)])
            } else {
                (
                    format!("B[{i},{}]", j - 12),
                    b[(i, j - 12)],
                    b_oracle[(i, j - 12)],
                )
            };
            let err = (got - expected).abs() / scale(i);
            assert_agrees_with_oracle(
                "hover linearization",
                oracle::quadrotor::SOURCE,
                err,
                ENTRY_TOLERANCE,
                || context(&what, got, expected),
            );
            worst = worst.max(err);
        }
    }
    for (entry, expected) in hover_closed_form(&p, psi) {
        let (i, got) = match entry {
            Entry::A(i, j) => (i, a[(i, j)]),
            Entry::B(i, j) => (i, b[(i, j)]),
        };
        let err = (got - expected).abs() / scale(i);
        assert!(
            err <= ENTRY_TOLERANCE,
            "{} (docs/model.md closed form)",
            context(&format!("{entry:?}"), got, expected)
        );
        worst = worst.max(err);
    }
    worst
}

#[test]
fn hover_linearization_of_default_airframe() {
    let mut p = QuadrotorParams::default();
    check_hover(&p, 0.0, [0.0; 3]);
    // With CT1 != 0 the inflow term of A[8,8] appears.
    p.ct1 = -0.08;
    check_hover(&p, 0.0, [0.0; 3]);
    let model = model_of(&p);
    let trim = model.hover_trim();
    let (a, _) = model.jacobians(&trim.x, &trim.u);
    let drag = -p.g * p.kc;
    let inflow = 4.0 * p.rho * p.d.powi(3) * p.ct1 * trim.u[0] / p.m;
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
    eprintln!("hover A, B: worst error against the oracle and the closed form {worst:.2e}");
}
