//! Numbers from `docs/model.md` "Seed errata", checked on the generated code: the
//! values the seed got wrong, with the corrected ones from the errata.

use drone_dynamics::{RigidBody, RigidBodyParams, blocks, rigid_body};

/// 82,000 lb in kg (erratum 4).
const F15_MASS: f64 = 82000.0 * 0.45359237;
const G: f64 = 9.81;

/// `|value - printed| <= half a unit of the last printed digit`.
fn to_printed_digits(value: f64, printed: f64, decimals: i32) -> bool {
    (value - printed).abs() <= 0.5 * 10f64.powi(-decimals)
}

/// The F-15 at theta = 60 deg, phi = 45 deg:
/// `F_g^b = [-315994.29, 129004.13, 129004.13]` N, and yawing changes nothing.
#[test]
fn erratum_4_f15_gravity_in_body_axes() {
    assert!(
        to_printed_digits(F15_MASS, 37194.57434, 5),
        "mass {F15_MASS}"
    );
    assert!(
        to_printed_digits(F15_MASS * G, 364878.77, 2),
        "weight {}",
        F15_MASS * G
    );
    let printed = [-315994.29, 129004.13, 129004.13];
    let (phi, theta) = (45f64.to_radians(), 60f64.to_radians());
    for psi_deg in [0.0, 90.0, -90.0, 180.0, 33.0] {
        let euler = [phi, theta, f64::to_radians(psi_deg)];
        let fg = blocks::gravity_body(&euler, &[F15_MASS, G]);
        for i in 0..3 {
            assert!(
                to_printed_digits(fg[i], printed[i], 2),
                "psi = {psi_deg} deg: F_g^b[{i}] = {} but docs/model.md prints {}",
                fg[i],
                printed[i]
            );
        }
        // Not the seed's [-111218.93, 295701.98, 182557.42] (degrees read as
        // radians and flipped signs).
        assert!((fg[0] - -111218.93).abs() > 1.0);
    }
}

/// The same through the `rigid_body` model with no applied wrench, at rest:
/// `m * V_dot = F_g^b`.
#[test]
fn erratum_4_f15_rigid_body_dynamics() {
    let params = RigidBodyParams {
        m: F15_MASS,
        g: G,
        jx: 25000.0,
        jy: 160000.0,
        jz: 180000.0,
        jxz: -1000.0,
    };
    let model = RigidBody::new(params).expect("valid F-15 parameters");
    let printed = [-315994.29, 129004.13, 129004.13];
    for psi_deg in [0.0, 90.0] {
        let mut x = [0.0; 12];
        x[3] = 45f64.to_radians();
        x[4] = 60f64.to_radians();
        x[5] = f64::to_radians(psi_deg);
        let xdot = model.dynamics(&x, &[0.0; 6]);
        assert_eq!(
            xdot,
            rigid_body::dynamics(&x, &[0.0; 6], &params.to_array())
        );
        for i in 0..3 {
            let force = F15_MASS * xdot[6 + i];
            // One more ulp-level rounding than the block (divide, multiply by m).
            assert!(
                (force - printed[i]).abs() <= 0.005 + 1e-9 * printed[i].abs(),
                "psi = {psi_deg} deg: m*V_dot[{i}] = {force} but docs/model.md prints {}",
                printed[i]
            );
        }
        assert!(
            xdot[..6].iter().chain(&xdot[9..]).all(|v| *v == 0.0),
            "at rest only V changes: {xdot:?}"
        );
    }
}

/// Erratum 3: NED gravity points down, +z: level and at rest, `w_dot = +g`.
#[test]
fn erratum_3_gravity_points_down() {
    let xdot = rigid_body::dynamics(
        &[0.0; 12],
        &[0.0; 6],
        &RigidBodyParams::default().to_array(),
    );
    let mut expected = [0.0; 12];
    expected[8] = 9.81;
    assert_eq!(xdot, expected);
    // Nose up 30 deg: gravity pulls backwards along body x.
    let fg = blocks::gravity_body(&[0.0, 30f64.to_radians(), 0.0], &[1.0, 10.0]);
    assert!(
        (fg[0] + 5.0).abs() < 1e-12
            && fg[1] == 0.0
            && (fg[2] - 10.0 * 30f64.to_radians().cos()).abs() < 1e-12
    );
}

/// Erratum 2: the moments are scaled by the inverse inertia:
/// `p_dot = (Jz L + Jxz N)/G`, `r_dot = (Jxz L + Jx N)/G`, `q_dot = M/Jy` at
/// `omega = 0`, with `G = Jx Jz - Jxz^2`.
#[test]
fn erratum_2_moments_scaled_by_inverse_inertia() {
    let p = RigidBodyParams {
        m: 3.0,
        g: 9.81,
        jx: 0.02,
        jy: 0.03,
        jz: 0.05,
        jxz: 0.004,
    };
    let (l, m, n) = (0.7, 0.2, -0.3);
    let xdot = rigid_body::dynamics(&[0.0; 12], &[0.0, 0.0, 0.0, l, m, n], &p.to_array());
    let g = p.jx * p.jz - p.jxz * p.jxz;
    let expected = [
        (p.jz * l + p.jxz * n) / g,
        m / p.jy,
        (p.jxz * l + p.jx * n) / g,
    ];
    for i in 0..3 {
        assert!(
            (xdot[9 + i] - expected[i]).abs() <= 1e-13 * expected[i].abs(),
            "omega_dot[{i}] = {} vs {}",
            xdot[9 + i],
            expected[i]
        );
    }
}

/// Erratum 5: `p_e_dot` has `u cos(theta) sin(psi)` (not `sin(phi)`).
#[test]
fn erratum_5_east_velocity() {
    let (phi, theta, psi) = (0.9_f64, 0.3_f64, -0.4_f64);
    let v_e = blocks::velocity_ned(&[phi, theta, psi], &[1.0, 0.0, 0.0]);
    assert!((v_e[1] - theta.cos() * psi.sin()).abs() < 1e-15, "{v_e:?}");
}

/// Erratum 8: at `theta = ±pi/2` the kinematics are singular. Near it, with
/// `q = r = 0` only roll moves, and with `q = 0, r != 0` the roll and yaw
/// rates blow up together while their combination stays bounded:
/// `phi_dot - psi_dot -> p` at `+pi/2` for `r` tied to `phi = 0`.
#[test]
fn erratum_8_near_gimbal_lock() {
    let params = RigidBodyParams::default().to_array();
    let mut x = [0.0; 12];
    x[4] = std::f64::consts::FRAC_PI_2 - 1e-7;
    x[9] = 5.0; // large p
    let xdot = rigid_body::dynamics(&x, &[0.0; 6], &params);
    assert!(
        (xdot[3] - 5.0).abs() < 1e-9 && xdot[4] == 0.0 && xdot[5] == 0.0,
        "{xdot:?}"
    );
    x[11] = 1.0; // r: phi_dot = r tan(theta), psi_dot = r / cos(theta), both ~ 1e7
    let xdot = rigid_body::dynamics(&x, &[0.0; 6], &params);
    assert!(xdot[3] > 1e6 && xdot[5] > 1e6, "{xdot:?}");
    assert!(
        (xdot[3] - xdot[5] - 5.0).abs() < 1e-6,
        "phi_dot - psi_dot = p: {xdot:?}"
    );
}
