//! The hover LQR controller: deviations, the law at the trim, saturation, errors.

use core::f64::consts::PI;
use drone_dynamics::{Quadrotor, QuadrotorParams, rotor, state};
use dronegen_control::{ControllerError, HoverLqr, HoverReference, LqrWeights, wrap_angle};

fn controller() -> (Quadrotor, HoverLqr) {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let c = HoverLqr::new(&quad, &LqrWeights::default(), 200.0).unwrap();
    (quad, c)
}

#[test]
fn at_the_reference_the_law_gives_the_trim() {
    let (quad, c) = controller();
    let trim = quad.hover_trim();
    let reference = HoverReference {
        position: [1.0, -2.0, -3.0],
        yaw: 0.4,
    };
    let mut x = [0.0; state::LEN];
    x[..3].copy_from_slice(&reference.position);
    x[5] = 0.4 + 2.0 * PI; // the same heading, one turn later
    for (n, n_h) in c.control(&x, &reference).iter().zip(trim.u) {
        assert!(
            (n - n_h).abs() <= 1e-9 * n_h,
            "at the reference: {n} vs the hover trim's {n_h}"
        );
    }
    assert!(c.lqr().spectral_radius < 1.0);
    assert!((c.sample_time() - 0.005).abs() < 1e-15);
}

#[test]
fn deviations_wrap_the_heading_and_rotate_the_position() {
    let (_, c) = controller();
    let reference = HoverReference {
        position: [0.0; 3],
        yaw: PI / 2.0,
    };
    // facing east, a point 1 m north lies to the left: -1 m along the heading frame's y
    let mut x = [0.0; state::LEN];
    x[0] = 1.0;
    x[2] = 0.5;
    x[5] = PI / 2.0;
    let dx = c.deviation(&x, &reference);
    assert!(dx[0].abs() < 1e-15 && (dx[1] + 1.0).abs() < 1e-15 && dx[2] == 0.5);
    // 3.1 rad against -3.1 rad is 0.083 rad short of a turn
    let r = HoverReference {
        position: [0.0; 3],
        yaw: -3.1,
    };
    let mut x = [0.0; state::LEN];
    x[5] = 3.1;
    assert!((c.deviation(&x, &r)[5] - (6.2 - 2.0 * PI)).abs() < 1e-12);
    assert!((wrap_angle(PI) + PI).abs() < 1e-15);
    assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
}

#[test]
fn rotor_speeds_are_clamped_at_zero() {
    let (_, c) = controller();
    // far above the reference and rolling fast: the law asks for reversed rotors
    let mut x = [0.0; state::LEN];
    x[2] = -50.0;
    x[9] = 30.0;
    let raw = c.command(&x, &HoverReference::default());
    assert!(raw.iter().any(|n| *n < 0.0), "{raw:?}");
    let clamped = c.control(&x, &HoverReference::default());
    for i in 0..rotor::COUNT {
        assert_eq!(clamped[i], raw[i].max(0.0));
    }
}

#[test]
fn gain_directions_make_physical_sense() {
    // a roll to the right (phi > 0) must be answered by more thrust on the right
    // rotors 1, 2 than on the left 3, 4 (rolling back left)
    let (_, c) = controller();
    let mut x = [0.0; state::LEN];
    x[3] = 0.1;
    let n = c.command(&x, &HoverReference::default());
    assert!(n[0] + n[1] > n[2] + n[3], "{n:?}");
    // too low (p_d > 0, below the reference): more thrust on all
    let mut x = [0.0; state::LEN];
    x[2] = 0.5;
    let t = c.trim().u[0];
    assert!(
        c.command(&x, &HoverReference::default())
            .iter()
            .all(|n| *n > t)
    );
}

#[test]
fn invalid_designs_are_errors() {
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    for rate in [0.0, -5.0, f64::NAN] {
        assert!(matches!(
            HoverLqr::new(&quad, &LqrWeights::default(), rate),
            Err(ControllerError::InvalidRate { .. })
        ));
    }
    let mut w = LqrWeights::default();
    w.input[2] = 0.0;
    let err = HoverLqr::new(&quad, &w, 100.0).unwrap_err();
    assert!(err.to_string().contains("n3"), "{err}");
    let mut w = LqrWeights::default();
    w.state[4] = -1.0;
    let err = HoverLqr::new(&quad, &w, 100.0).unwrap_err();
    assert!(err.to_string().contains("theta"), "{err}");
}

/// `NaN.max(0.0)` is `0`: a NaN command once came out as four stopped rotors,
/// which the model accepts, instead of a NaN the checks reject.
#[test]
fn a_nan_command_is_not_clamped_to_stopped_rotors() {
    let (_, lqr) = controller();
    let mut x = [0.0; state::LEN];
    x[3] = f64::NAN;
    let u = lqr.control(&x, &HoverReference::default());
    assert!(u.iter().all(|n| n.is_nan()), "{u:?}");
    assert!(Quadrotor::check(&x, &u).is_err());
    // an overflowing but finite state: K dx is inf - inf somewhere
    let x = [
        1e308, -1e308, 1e308, 0.0, 0.0, 0.0, 1e308, -1e308, 1e308, 0.0, 0.0, 0.0,
    ];
    let command = lqr.command(&x, &HoverReference::default());
    let u = lqr.control(&x, &HoverReference::default());
    for (c, n) in command.iter().zip(u) {
        assert!(n.is_nan() == c.is_nan() && (c.is_nan() || n >= 0.0));
    }
}
