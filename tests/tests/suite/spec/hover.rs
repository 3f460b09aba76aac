//! Spec pins of docs/model.md "Hover equilibrium of `quadrotor`" and "A and
//! B at hover, closed form": the hover rotor speed, the entries of `A` and
//! `B` written there (with the position block rotated by `psi`), and the
//! default airframe's rounded values.

use drone_dynamics::{Quadrotor, QuadrotorParams, quadrotor, rotor, state};
use dronegen_tests::compare::TERM_ROUNDING;
use dronegen_tests::oracle::rotors;
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};

use super::{assert_pin, assert_printed};

const EQUILIBRIUM: &str = "Hover equilibrium of `quadrotor`";
const CLOSED_FORM: &str = "A and B at hover, closed form";

/// An entry of `A` or `B` (row, column) and the formula that gives it.
#[derive(Clone, Copy, Debug)]
enum Entry {
    A(usize, usize, &'static str),
    B(usize, usize, &'static str),
}

/// The entries of `A` and `B` at hover that docs/model.md writes in closed
/// form, with the position block rotated by `psi`.
fn hover_closed_form(p: &QuadrotorParams, psi: f64) -> Vec<(Entry, f64)> {
    let (m, g) = (p.m, p.g);
    let n_h = (m * g / (4.0 * p.rho * p.d.powi(4) * p.ct0)).sqrt();
    let k = p.rho * p.d.powi(4) * p.ct0;
    let k_q = p.rho * p.d.powi(5) * p.cq0;
    let d = g * p.kc;

    let mut entries = Vec::new();
    let (s, c) = psi.sin_cos();
    let yaw = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let inflow = 4.0 * p.rho * p.d.powi(3) * p.ct1 * n_h / m;
    for (i, yaw_row) in yaw.iter().enumerate() {
        for (j, &yaw_entry) in yaw_row.iter().enumerate() {
            let identity = if i == j { 1.0 } else { 0.0 };
            entries.push((
                Entry::A(state::P_N + i, state::U + j, "A[0..3, 6..9] = R_b^E(psi)"),
                yaw_entry,
            ));
            entries.push((
                Entry::A(state::PHI + i, state::P + j, "A[3..6, 9..12] = I"),
                identity,
            ));
            let (drag, formula) = if (i, j) == (2, 2) {
                (-d + inflow, "A[8,8] = -g*Kc + 4*rho*D^3*CT1*n_h/m")
            } else {
                (-d * identity, "A[6..9, 6..9] = -d*I, d = g*Kc")
            };
            entries.push((Entry::A(state::U + i, state::U + j, formula), drag));
        }
    }
    entries.push((Entry::A(state::U, state::THETA, "A[6,4] = -g"), -g));
    entries.push((Entry::A(state::V, state::PHI, "A[7,3] = +g"), g));

    // d[L, M, N]/dn_i = 2 n_h [-y_i k, x_i k, -s_i k_Q], x_i, y_i = +-l/2.
    let jg = p.jx * p.jz - p.jxz * p.jxz;
    let j_inv = [
        [p.jz / jg, 0.0, p.jxz / jg],
        [0.0, 1.0 / p.jy, 0.0],
        [p.jxz / jg, 0.0, p.jx / jg],
    ];
    for i in 0..rotor::COUNT {
        entries.push((
            Entry::B(state::W, i, "B[8, j] = -2*k*n_h/m"),
            -2.0 * k * n_h / m,
        ));
        let [x_i, y_i] = rotors::LAYOUT[i].map(|v| v * p.l / 2.0);
        let dmoment = [
            -2.0 * n_h * y_i * k,
            2.0 * n_h * x_i * k,
            -2.0 * n_h * rotors::SPIN[i] * k_q,
        ];
        for (row, j_row) in j_inv.iter().enumerate() {
            let value: f64 = j_row.iter().zip(dmoment).map(|(a, b)| a * b).sum();
            entries.push((
                Entry::B(state::P + row, i, "B[9..12, j] = J^-1 * d[L, M, N]/dn_i"),
                value,
            ));
        }
    }
    entries
}

/// Checks the closed-form entries at the hover trim of `params` yawed by
/// `psi`, each within the allowance of the generated entry's term scale
/// plus the formula's own size.
fn check_closed_form(jacobians: &ScaledFunction, params: &QuadrotorParams, psi: f64) {
    let trim = Quadrotor::new(*params).expect("valid").hover_trim();
    let mut x = trim.x;
    x[state::PSI] = psi;
    let p = params.to_array();
    let (a, b) = quadrotor::jacobians(&x, &trim.u, &p);
    let scales = jacobians.scales(&[&x, &trim.u, &p]);
    for (entry, expected) in hover_closed_form(params, psi) {
        let (got, scale, formula) = match entry {
            Entry::A(i, j, f) => (a[i + 12 * j], scales[0][i + 12 * j], f),
            Entry::B(i, j, f) => (b[i + 12 * j], scales[1][i + 12 * j], f),
        };
        let allowed = TERM_ROUNDING * f64::EPSILON * (scale + expected.abs());
        assert_pin(CLOSED_FORM, formula, got, expected, allowed, || {
            format!("{entry:?} at psi = {psi}, params = {params:?}")
        });
    }
}

#[test]
fn hover_rotor_speed() {
    let mut rng = SplitMix64::new(0x5bec_0001);
    let mut airframes = vec![QuadrotorParams::default()];
    airframes.extend((0..200).map(|_| sampling::airframe(&mut rng)));
    for p in airframes {
        let n_h = Quadrotor::new(p).expect("valid").hover_trim().u;
        let expected = (p.m * p.g / (4.0 * p.rho * p.d.powi(4) * p.ct0)).sqrt();
        for n in n_h {
            assert_pin(
                EQUILIBRIUM,
                "n_h = sqrt(m*g / (4*rho*D^4*CT0))",
                n,
                expected,
                TERM_ROUNDING * f64::EPSILON * expected,
                || format!("params = {p:?}"),
            );
        }
    }
}

#[test]
fn hover_a_and_b_of_the_default_and_random_airframes() {
    let jacobians = ScaledFunction::load("quadrotor", "jacobians");
    let mut p = QuadrotorParams::default();
    check_closed_form(&jacobians, &p, 0.0);
    // With CT1 != 0 the inflow term of A[8,8] appears; CT1 < 0 damps.
    p.ct1 = -0.08;
    check_closed_form(&jacobians, &p, 0.0);
    let mut rng = SplitMix64::new(0x5bec_0002);
    for _ in 0..300 {
        let p = sampling::airframe(&mut rng);
        check_closed_form(&jacobians, &p, 0.0);
        let psi = sampling::state(&mut rng)[state::PSI];
        check_closed_form(&jacobians, &p, psi);
    }
}

#[test]
fn hover_position_and_angle_blocks_are_exactly_the_identity_at_psi_0() {
    let model = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let trim = model.hover_trim();
    let (a, _) = model.jacobians(&trim.x, &trim.u);
    for i in 0..3 {
        for j in 0..3 {
            let identity = if i == j { 1.0 } else { 0.0 };
            assert_pin(
                CLOSED_FORM,
                "A[0..3, 6..9] = I (R_b^E = I when level with psi = 0)",
                a[(state::P_N + i) + 12 * (state::U + j)],
                identity,
                0.0,
                || format!("row {i}, column {j}"),
            );
            assert_pin(
                CLOSED_FORM,
                "A[3..6, 9..12] = I (H^-1 = I when level)",
                a[(state::PHI + i) + 12 * (state::P + j)],
                identity,
                0.0,
                || format!("row {i}, column {j}"),
            );
        }
    }
}

/// The table "Default airframe, rounded".
#[test]
fn default_airframe_rounded_values() {
    let p = QuadrotorParams::default();
    let model = Quadrotor::new(p).expect("valid");
    let trim = model.hover_trim();
    let n_h = trim.u[0];
    let (_, b) = model.jacobians(&trim.x, &trim.u);
    let k = p.rho * p.d.powi(4) * p.ct0;
    let k_q = p.rho * p.d.powi(5) * p.cq0;
    assert_printed(CLOSED_FORM, "k = rho*D^4*CT0", k, "5.60872e-4");
    assert_printed(CLOSED_FORM, "k_Q = rho*D^5*CQ0", k_q, "9.32475e-6");
    assert_printed(CLOSED_FORM, "n_h (rev/s)", n_h, "72.4375");
    assert_printed(
        CLOSED_FORM,
        "n_h (rad/s)",
        2.0 * core::f64::consts::PI * n_h,
        "455.138",
    );
    assert_printed(CLOSED_FORM, "n_h (rpm)", 60.0 * n_h, "4346.2");
    let (thrust, torque) =
        drone_dynamics::blocks::rotor_thrust_torque(&trim.u, &[0.0; 3], &p.to_array());
    assert_printed(CLOSED_FORM, "thrust per rotor at hover", thrust[0], "2.943");
    assert_printed(
        CLOSED_FORM,
        "torque per rotor at hover",
        torque[0],
        "0.0489287",
    );
    assert_printed(CLOSED_FORM, "d = g*Kc", p.g * p.kc, "2.1582");
    for j in 0..rotor::COUNT {
        assert_printed(
            CLOSED_FORM,
            "B[8, j] = -g/(2*n_h)",
            b[state::W + 12 * j],
            "-0.0677136",
        );
        assert_printed(
            CLOSED_FORM,
            "b_L = |B[9, j]|",
            b[state::P + 12 * j].abs(),
            "1.05699",
        );
        assert_printed(
            CLOSED_FORM,
            "b_M = |B[10, j]|",
            b[state::Q + 12 * j].abs(),
            "1.05699",
        );
        assert_printed(
            CLOSED_FORM,
            "b_N = |B[11, j]|",
            b[state::R + 12 * j].abs(),
            "0.0603090",
        );
    }
}
