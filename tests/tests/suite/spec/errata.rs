//! Spec pins of docs/model.md "Seed errors and their corrections" and "The
//! F-15 case, worked out": the values the seed got wrong, with the
//! corrected ones, checked on the generated code.

use drone_dynamics::{RigidBody, RigidBodyParams, blocks, rigid_body, state};
use dronegen_tests::compare::{TERM_ROUNDING, allowance};
use dronegen_tests::scale::ScaledFunction;

use super::{assert_pin, assert_printed};

const ERRATA: &str = "Seed errors and their corrections";
const F15: &str = "The F-15 case, worked out";

/// 82,000 lb in kg (erratum 4).
const F15_MASS: f64 = 82000.0 * 0.45359237;
const G: f64 = 9.81;

/// `F_g^b` of the F-15 as printed.
const F15_GRAVITY: [&str; 3] = ["-315994.29", "129004.13", "129004.13"];

/// The F-15 at theta = 60 deg, phi = 45 deg:
/// `F_g^b = [-315994.29, 129004.13, 129004.13]` N, and yawing changes nothing.
#[test]
fn erratum_4_f15_gravity_in_body_axes() {
    assert_printed(F15, "m = 82000 lb", F15_MASS, "37194.57434");
    assert_printed(F15, "m*g", F15_MASS * G, "364878.77");
    let (phi, theta) = (45f64.to_radians(), 60f64.to_radians());
    for psi_deg in [0.0, 90.0, -90.0, 180.0, 33.0] {
        let euler = [phi, theta, f64::to_radians(psi_deg)];
        let fg = blocks::gravity_body(&euler, &[F15_MASS, G]);
        for i in 0..3 {
            assert_printed(
                F15,
                &format!("F_g^b[{i}] at psi = {psi_deg} deg"),
                fg[i],
                F15_GRAVITY[i],
            );
        }
        // Not the seed's [-111218.93, 295701.98, 182557.42] (degrees read as
        // radians and flipped signs).
        assert!(
            (fg[0] - -111218.93).abs() > 1.0,
            "docs/model.md, section \"{ERRATA}\", erratum 4: F_g^b[0] is the seed's value"
        );
    }
}

/// The same through the `rigid_body` model with no applied wrench, at rest:
/// `m * V_dot = F_g^b` (the inertia plays no part at rest).
#[test]
fn erratum_4_f15_rigid_body_dynamics() {
    let params = RigidBodyParams {
        m: F15_MASS,
        g: G,
        ..RigidBodyParams::default()
    };
    let model = RigidBody::new(params).expect("valid F-15 parameters");
    for psi_deg in [0.0, 90.0] {
        let mut x = [0.0; state::LEN];
        x[state::PHI] = 45f64.to_radians();
        x[state::THETA] = 60f64.to_radians();
        x[state::PSI] = f64::to_radians(psi_deg);
        let xdot = model.dynamics(&x, &[0.0; 6]);
        assert_eq!(
            xdot,
            rigid_body::dynamics(&x, &[0.0; 6], &params.to_array())
        );
        for i in 0..3 {
            assert_printed(
                F15,
                &format!("m*V_dot[{i}] = F_g^b[{i}] at rest, psi = {psi_deg} deg"),
                F15_MASS * xdot[state::U + i],
                F15_GRAVITY[i],
            );
        }
        assert!(
            xdot[..state::U]
                .iter()
                .chain(&xdot[state::P..])
                .all(|v| *v == 0.0),
            "docs/model.md, section \"{F15}\": at rest only V changes: {xdot:?}"
        );
    }
}

/// Erratum 3: NED gravity points down, +z: level and at rest, `w_dot = +g`.
#[test]
fn erratum_3_gravity_points_down() {
    let p = RigidBodyParams::default();
    let xdot = rigid_body::dynamics(&[0.0; state::LEN], &[0.0; 6], &p.to_array());
    for (i, value) in xdot.iter().enumerate() {
        let expected = if i == state::W { p.g } else { 0.0 };
        assert_pin(
            ERRATA,
            "erratum 3: level and at rest, w_dot = +g, nothing else moves",
            *value,
            expected,
            0.0,
            || format!("x_dot[{}]", state::LABELS[i]),
        );
    }
    // Nose up 30 deg: gravity pulls backwards along body x.
    let euler = [0.0, 30f64.to_radians(), 0.0];
    let fg = blocks::gravity_body(&euler, &[1.0, 10.0]);
    let scale = ScaledFunction::load("blocks", "gravity_body").scales(&[&euler, &[1.0, 10.0]]);
    let allowed = allowance(&scale[0]);
    let expected = [-5.0, 0.0, 10.0 * 30f64.to_radians().cos()];
    for i in 0..3 {
        assert_pin(
            ERRATA,
            "erratum 3: F_g^b = m*g*[-s_th, c_th*s_phi, c_th*c_phi]",
            fg[i],
            expected[i],
            allowed[i],
            || format!("F_g^b[{i}] at theta = 30 deg, m*g = 10"),
        );
    }
}

/// Erratum 2: the moments are scaled by the inverse inertia:
/// `p_dot = (Jz L + Jxz N)/G`, `r_dot = (Jxz L + Jx N)/G`, `q_dot = M/Jy` at
/// `omega = 0`, with `G = Jx Jz - Jxz^2`.
#[test]
fn erratum_2_moments_scaled_by_inverse_inertia() {
    let p = RigidBodyParams {
        jx: 0.02,
        jy: 0.03,
        jz: 0.05,
        jxz: 0.004,
        ..RigidBodyParams::default()
    };
    let (l, m, n) = (0.7, 0.2, -0.3);
    let (x, u) = ([0.0; state::LEN], [0.0, 0.0, 0.0, l, m, n]);
    let xdot = rigid_body::dynamics(&x, &u, &p.to_array());
    let scale = ScaledFunction::load("rigid_body", "dynamics").scales(&[&x, &u, &p.to_array()]);
    let allowed = allowance(&scale[0]);
    let g = p.jx * p.jz - p.jxz * p.jxz;
    let expected = [
        (
            (p.jz * l + p.jxz * n) / g,
            "erratum 2: p_dot = (Jz*L + Jxz*N)/G",
        ),
        (m / p.jy, "erratum 2: q_dot = M/Jy"),
        (
            (p.jxz * l + p.jx * n) / g,
            "erratum 2: r_dot = (Jxz*L + Jx*N)/G",
        ),
    ];
    for (i, (value, formula)) in expected.into_iter().enumerate() {
        let k = state::P + i;
        assert_pin(ERRATA, formula, xdot[k], value, allowed[k], || {
            format!("omega = 0, [L, M, N] = {:?}, params = {p:?}", [l, m, n])
        });
    }
}

/// Erratum 5: `p_e_dot` has `u cos(theta) sin(psi)` (not `sin(phi)`).
#[test]
fn erratum_5_east_velocity() {
    let euler = [0.9_f64, 0.3_f64, -0.4_f64];
    let v = [1.0, 0.0, 0.0];
    let v_e = blocks::velocity_ned(&euler, &v);
    let scale = ScaledFunction::load("blocks", "velocity_ned").scales(&[&euler, &v]);
    assert_pin(
        ERRATA,
        "erratum 5: p_e_dot = ... + u*c_th*s_psi",
        v_e[1],
        euler[1].cos() * euler[2].sin(),
        allowance(&scale[0])[1],
        || format!("euler = {euler:?}, V^b = {v:?}"),
    );
}

/// Erratum 8: at `theta = +pi/2` the kinematics are singular. Near it, with
/// `q = r = 0` only roll moves, and with `q = 0, r != 0` the roll and yaw
/// rates blow up together while their combination stays bounded:
/// `phi_dot - psi_dot -> p` at `+pi/2`.
#[test]
fn erratum_8_near_gimbal_lock() {
    let params = RigidBodyParams::default().to_array();
    let dynamics = ScaledFunction::load("rigid_body", "dynamics");
    let u = [0.0; 6];
    let mut x = [0.0; state::LEN];
    x[state::THETA] = std::f64::consts::FRAC_PI_2 - 1e-7;
    x[state::P] = 5.0;
    let xdot = rigid_body::dynamics(&x, &u, &params);
    let allowed = allowance(&dynamics.scales(&[&x, &u, &params])[0]);
    let formula = "erratum 8: theta_dot = 0, phi_dot = p when q = r = 0";
    assert_pin(
        ERRATA,
        formula,
        xdot[state::PHI],
        5.0,
        allowed[state::PHI],
        String::new,
    );
    assert_pin(ERRATA, formula, xdot[state::THETA], 0.0, 0.0, String::new);
    assert_pin(ERRATA, formula, xdot[state::PSI], 0.0, 0.0, String::new);
    // r: phi_dot = r tan(theta), psi_dot = r / cos(theta), both ~ 1e7
    x[state::R] = 1.0;
    let xdot = rigid_body::dynamics(&x, &u, &params);
    let allowed = allowance(&dynamics.scales(&[&x, &u, &params])[0]);
    assert!(
        xdot[state::PHI] > 1e6 && xdot[state::PSI] > 1e6,
        "docs/model.md, section \"{ERRATA}\", erratum 8: roll and yaw rates blow up together: {xdot:?}"
    );
    assert_pin(
        ERRATA,
        "erratum 8: at +pi/2 only phi_dot - psi_dot = p is fixed",
        xdot[state::PHI] - xdot[state::PSI],
        5.0,
        allowed[state::PHI] + allowed[state::PSI],
        || format!("{xdot:?}"),
    );
}

/// Erratum 7 (with 9): at hover the angle rows are `I` in the rate columns
/// and the velocity rows carry gravity; pinned in full in `hover`.
#[test]
fn erratum_7_gravity_couples_tilt_into_velocity() {
    let p = RigidBodyParams::default();
    let (a, _) = rigid_body::jacobians(&[0.0; state::LEN], &[0.0; 6], &p.to_array());
    assert_pin(
        ERRATA,
        "erratum 7: A[6,4] = -g",
        a[state::U + 12 * state::THETA],
        -p.g,
        TERM_ROUNDING * f64::EPSILON * p.g,
        String::new,
    );
    assert_pin(
        ERRATA,
        "erratum 7: A[7,3] = +g",
        a[state::V + 12 * state::PHI],
        p.g,
        TERM_ROUNDING * f64::EPSILON * p.g,
        String::new,
    );
}
