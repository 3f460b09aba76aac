//! The rules against hand-transcribed PX4 files and hand computations.

use super::fixtures::{X500, apply_text, layout};
use crate::px4::error::Px4Error;
use crate::px4::params::parse;
use crate::px4::rules::apply;
use drone_dynamics::{HexXParams, QuadXParams, QuadrotorParams};

#[test]
fn the_x500_sets_quad_x_positions_and_cq0() {
    let mut p = QuadXParams::default();
    for k in 1..=4 {
        for axis in ["x", "y", "z"] {
            p.set(&format!("{axis}{k}"), 0.5 * k as f64).unwrap();
        }
    }
    let notes = apply_text(&mut p, &layout("quad_x"), X500).unwrap();
    assert_eq!([p.x1, p.y1, p.x2, p.y2], [0.13, 0.22, -0.13, -0.2]);
    assert_eq!([p.x3, p.y3, p.x4, p.y4], [0.13, -0.22, -0.13, 0.2]);
    // no PZ in the file: the heights stay
    assert_eq!([p.z1, p.z2, p.z3, p.z4], [0.5, 1.0, 1.5, 2.0]);
    // CQ0 = KM CT0 / D = 0.05 * 0.11 / 0.254 = 0.0055 / 0.254
    assert!(
        (p.cq0 - 0.021_653_543_307_086_61).abs() < 1e-15,
        "{}",
        p.cq0
    );
    let d = QuadXParams::default();
    assert_eq!((p.ct0, p.d, p.cq1, p.cq2), (d.ct0, d.d, d.cq1, d.cq2));
    assert_eq!((p.m, p.jx, p.jz), (d.m, d.jx, d.jz));
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(notes[0].starts_with("CQ0 = 0.0216535"), "{}", notes[0]);
    assert!(notes[0].contains("CQ1, CQ2 unchanged"));
    p.validate().unwrap();
}

#[test]
fn a_rotor_count_other_than_the_models_is_an_error() {
    let mut p = QuadXParams::default();
    let text = "# hexa\nparam set CA_ROTOR_COUNT 6\n";
    let error = apply(
        &mut p,
        &layout("quad_x"),
        &parse(text, "hexa.params").unwrap(),
    );
    assert_eq!(
        error.unwrap_err().to_string(),
        "`quad_x` has 4 rotors, hexa.params sets CA_ROTOR_COUNT = 6 (line 2)"
    );
    assert_eq!(p, QuadXParams::default());
    let error = apply_text(&mut p, &layout("quad_x"), "param set CA_ROTOR_COUNT 4.5\n");
    assert!(
        matches!(error, Err(Px4Error::NotACount { line: 1, .. })),
        "{error:?}"
    );
}

#[test]
fn a_motor_beyond_the_rotors_is_an_error_without_a_count() {
    let mut p = QuadXParams::default();
    let error = apply_text(&mut p, &layout("quad_x"), "param set CA_ROTOR4_PX 0.1\n");
    assert_eq!(
        error.unwrap_err().to_string(),
        "file.params line 1: CA_ROTOR4_PX is of PX4 motor 5, but `quad_x` has 4 rotors (motors 1 to 4, CA_ROTOR0 to CA_ROTOR3)"
    );
    // with CA_ROTOR_COUNT, PX4 ignores them, and so does apply
    let text =
        "param set CA_ROTOR_COUNT 4\nparam set CA_ROTOR4_PX 0.1\nparam set CA_ROTOR7_KM 0.05\n";
    let notes = apply_text(&mut p, &layout("quad_x"), text).unwrap();
    assert_eq!(p, QuadXParams::default());
    assert_eq!(
        notes,
        ["2 parameters of motors beyond CA_ROTOR_COUNT = 4 (line 1) ignored, as PX4 does"]
    );
}

#[test]
fn a_turning_direction_other_than_the_models_is_an_error() {
    let mut p = QuadXParams::default();
    let text = "param set CA_ROTOR1_KM 0.05\nparam set CA_ROTOR0_KM -0.05\n";
    let error = apply(&mut p, &layout("quad_x"), &parse(text, "x.params").unwrap());
    assert_eq!(
        error.unwrap_err().to_string(),
        "motor 1 of `quad_x` turns counter-clockwise (KM > 0), x.params line 2 has CA_ROTOR0_KM = -0.05; the turning directions come from codegen/airframes/quad_x.toml"
    );
    // the x500 (PX4's quad-X) on the seed quadrotor, whose motor 1 turns clockwise
    let mut q = QuadrotorParams::default();
    let error = apply_text(&mut q, &layout("quadrotor"), X500).unwrap_err();
    assert!(
        matches!(
            error,
            Px4Error::Turning {
                motor: 1,
                counter_clockwise: false,
                line: 19,
                ..
            }
        ),
        "{error:?}"
    );
    assert_eq!(q, QuadrotorParams::default());
}

#[test]
fn km_of_zero_or_of_two_magnitudes_is_an_error() {
    let mut p = QuadXParams::default();
    let error = apply_text(&mut p, &layout("quad_x"), "param set CA_ROTOR2_KM 0\n");
    assert!(
        matches!(error, Err(Px4Error::ZeroKm { line: 1, .. })),
        "{error:?}"
    );
    let text = "param set CA_ROTOR0_KM 0.05\nparam set CA_ROTOR2_KM -0.06\n";
    let error = apply_text(&mut p, &layout("quad_x"), text).unwrap_err();
    assert_eq!(
        error.to_string(),
        "file.params: |CA_ROTOR0_KM| = 0.05 (line 1) and |CA_ROTOR2_KM| = 0.06 (line 2) differ; `quad_x` has one propeller, one CQ0, for all rotors"
    );
    // a single KM sets CQ0 for every rotor, and says so
    let notes = apply_text(
        &mut p,
        &layout("quad_x"),
        "param set CA_ROTOR2_KM -0.0254\n",
    )
    .unwrap();
    assert!((p.cq0 - 0.0254 * 0.11 / 0.254).abs() < 1e-16);
    assert!(
        notes[0].ends_with("; no KM for motor 1, 2, 4, CQ0 is every rotor's"),
        "{notes:?}"
    );
}

#[test]
fn ct_is_a_note_not_an_error() {
    let mut p = QuadXParams::default();
    let notes = apply_text(&mut p, &layout("quad_x"), "param set CA_ROTOR0_CT 6.5\n").unwrap();
    assert_eq!(p, QuadXParams::default());
    assert_eq!(notes.len(), 1);
    assert!(
        notes[0].starts_with(
            "CA_ROTOR0_CT (thrust per normalised command) has no counterpart in C_T(J); not used"
        ),
        "{}",
        notes[0]
    );
    let text = "param set CA_ROTOR0_CT 6.5\nparam set CA_ROTOR3_CT 6.5\nparam set CA_ROTOR1_CT 7\n";
    let notes = apply_text(&mut p, &layout("quad_x"), text).unwrap();
    assert!(notes[0].starts_with("CA_ROTOR0_CT, CA_ROTOR1_CT and CA_ROTOR3_CT (thrust per normalised command) have no counterpart"), "{}", notes[0]);
}

#[test]
fn other_parameters_are_ignored_and_unknown_rotor_ones_noted() {
    let mut p = QuadXParams::default();
    let text = "param set MPC_THR_HOVER 0.6\nparam set CA_AIRFRAME 0\nparam set CA_ROTOR0_TILT 0\n";
    assert_eq!(
        apply_text(&mut p, &layout("quad_x"), text).unwrap(),
        Vec::<String>::new()
    );
    let text = "param set CA_ROTOR1_TILT 1\nparam set CA_ROTOR0_FOO 1\nparam set CA_ROTORX 2\n";
    let notes = apply_text(&mut p, &layout("quad_x"), text).unwrap();
    assert_eq!(p, QuadXParams::default());
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(
        notes[0].starts_with("CA_ROTOR1_TILT = 1: tilt servos"),
        "{}",
        notes[0]
    );
    assert!(
        notes[1].starts_with("CA_ROTORX and CA_ROTOR0_FOO: not"),
        "{}",
        notes[1]
    );
}

#[test]
fn an_axis_other_than_the_models_is_an_error() {
    let mut p = HexXParams::default();
    let text = "param set CA_ROTOR_COUNT 6\nparam set CA_ROTOR3_AX 1\n";
    let error = apply_text(&mut p, &layout("hex_x"), text).unwrap_err();
    assert!(
        matches!(
            error,
            Px4Error::Axis {
                motor: 4,
                line: 2,
                ..
            }
        ),
        "{error:?}"
    );
    let message = error.to_string();
    assert!(
        message.contains("codegen/airframes/hex_x.toml"),
        "{message}"
    );
    assert!(message.contains("CA_ROTOR3_AX = 1"), "{message}");
    // the same direction, other length: PX4 normalises
    let text = "param set CA_ROTOR3_AZ -2\nparam set CA_ROTOR3_AX 0\n";
    assert!(apply_text(&mut p, &layout("hex_x"), text).is_ok());
    let error = apply_text(&mut p, &layout("hex_x"), "param set CA_ROTOR0_AZ 0\n");
    assert!(matches!(error, Err(Px4Error::Axis { .. })), "{error:?}");
    let error = apply_text(&mut p, &layout("hex_x"), "param set CA_ROTOR0_AZ 1\n");
    assert!(matches!(error, Err(Px4Error::Axis { .. })), "{error:?}");
    assert_eq!(p, HexXParams::default());
}

#[test]
fn a_square_sets_the_quadrotors_side() {
    let mut q = QuadrotorParams::default();
    let text = "\
param set CA_ROTOR0_PX 0.25
param set CA_ROTOR0_PY 0.25
param set CA_ROTOR1_PX -0.25
param set CA_ROTOR1_PY 0.25
param set CA_ROTOR2_PX -0.25
param set CA_ROTOR2_PY -0.25
param set CA_ROTOR2_PZ 0
param set CA_ROTOR3_PX 0.25
param set CA_ROTOR3_PY -0.25
param set CA_ROTOR0_KM -0.03
param set CA_ROTOR1_KM 0.03
";
    let notes = apply_text(&mut q, &layout("quadrotor"), text).unwrap();
    assert_eq!(q.l, 0.5);
    assert!((q.cq0 - 0.03 * q.ct0 / q.d).abs() < 1e-16);
    assert_eq!(notes.len(), 1, "{notes:?}");
    q.validate().unwrap();
    // some corners only: l from them, and a note
    let mut q = QuadrotorParams::default();
    let notes = apply_text(
        &mut q,
        &layout("quadrotor"),
        "param set CA_ROTOR2_PY -0.2\n",
    )
    .unwrap();
    assert_eq!(q.l, 0.4);
    assert_eq!(
        notes,
        [
            "l = 0.4 from CA_ROTOR2_PY (line 1): 1 of the 8 CA_ROTOR{i}_PX/PY given; `quadrotor`'s rotors all move with l"
        ]
    );
}

#[test]
fn a_geometry_other_than_a_square_is_an_error_for_the_quadrotor() {
    let mut q = QuadrotorParams::default();
    let text = "param set CA_ROTOR0_PX 0.13\nparam set CA_ROTOR0_PY 0.22\n";
    let error = apply_text(&mut q, &layout("quadrotor"), text).unwrap_err();
    assert_eq!(
        error.to_string(),
        "file.params line 2: CA_ROTOR0_PY = 0.22 does not fit the `quadrotor` model, whose rotors are the corners of a square of side l at height 0 (motor 1 at (l/2, l/2, 0): with l/2 = 0.13 from CA_ROTOR0_PX (line 1) it would be 0.13); for another geometry use model quad_x, whose rotor positions are parameters"
    );
    let error = apply_text(&mut q, &layout("quadrotor"), "param set CA_ROTOR1_PZ 0.1\n");
    assert!(
        matches!(error, Err(Px4Error::NotSquare { motor: 2, .. })),
        "{error:?}"
    );
    // mirrored: l/2 < 0
    let error = apply_text(
        &mut q,
        &layout("quadrotor"),
        "param set CA_ROTOR0_PX -0.16\n",
    );
    assert!(
        matches!(error, Err(Px4Error::NotSquare { motor: 1, .. })),
        "{error:?}"
    );
    // within 1e-6 relative is the same corner
    let text = "param set CA_ROTOR0_PX 0.16\nparam set CA_ROTOR3_PY -0.16000001\n";
    apply_text(&mut q, &layout("quadrotor"), text).unwrap();
    assert_eq!(q.l, 0.32);
}
