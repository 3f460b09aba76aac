//! `to_px4` against hand computations.

use super::fixtures::{apply_text, layout};
use crate::px4::export::{number, to_px4};
use crate::px4::layout::{Positions, Px4Layout};
use drone_dynamics::{QuadXParams, QuadrotorParams, quad_x};

#[test]
fn to_px4_writes_quad_x_as_px4_parameters() {
    let text = to_px4(&QuadXParams::default(), &layout("quad_x"));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "# dronegen quad_x: rotor geometry as PX4 control-allocation parameters"
    );
    assert!(text.contains("CA_ROTOR{i}_CT is not written"));
    let set: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| !l.starts_with('#'))
        .collect();
    assert_eq!(set.len(), 1 + 4 * 7);
    assert_eq!(set[0], "param set CA_ROTOR_COUNT 4");
    // the x500's positions, docs/model.md; vertical axes
    assert_eq!(
        &set[1..7],
        [
            "param set CA_ROTOR0_PX 0.13",
            "param set CA_ROTOR0_PY 0.22",
            "param set CA_ROTOR0_PZ 0",
            "param set CA_ROTOR0_AX 0",
            "param set CA_ROTOR0_AY 0",
            "param set CA_ROTOR0_AZ -1",
        ]
    );
    // KM = D CQ0 / CT0 = 0.254 * 0.0072 / 0.11 = 0.0166254545..., ccw +
    let km = |line: &str| line.rsplit(' ').next().unwrap().parse::<f64>().unwrap();
    assert!(
        (km(set[7]) - 0.016_625_454_545_454_5).abs() < 1e-15,
        "{}",
        set[7]
    );
    assert!(set[7].starts_with("param set CA_ROTOR0_KM 0.01662545"));
    assert!(set[14].starts_with("param set CA_ROTOR1_KM 0.01662545"));
    assert!(set[21].starts_with("param set CA_ROTOR2_KM -0.01662545"));
    assert!(set[28].starts_with("param set CA_ROTOR3_KM -0.01662545"));
    assert_eq!(set[22], "param set CA_ROTOR3_PX -0.13");
    assert_eq!(set[23], "param set CA_ROTOR3_PY 0.2");
    assert!(
        !text
            .lines()
            .any(|l| l.starts_with("param") && l.contains("_CT "))
    );
}

#[test]
fn to_px4_writes_the_quadrotor_square() {
    let text = to_px4(&QuadrotorParams::default(), &layout("quadrotor"));
    // l = 0.32: (+-0.16, +-0.16); rotor 1 front-right clockwise
    for line in [
        "param set CA_ROTOR0_PX 0.16",
        "param set CA_ROTOR0_PY 0.16",
        "param set CA_ROTOR1_PX -0.16",
        "param set CA_ROTOR1_PY 0.16",
        "param set CA_ROTOR2_PY -0.16",
        "param set CA_ROTOR3_PX 0.16",
        "param set CA_ROTOR3_PY -0.16",
    ] {
        assert!(text.lines().any(|l| l == line), "{line}\n{text}");
    }
    assert!(text.contains("param set CA_ROTOR0_KM -0.0166"), "{text}");
    assert!(text.contains("param set CA_ROTOR1_KM 0.0166"), "{text}");
}

/// Our rotor 1 is PX4 motor 2 and the other way round: both directions
/// map through the motor number.
#[test]
fn motors_map_through_the_px4_motor_number() {
    let layout = Px4Layout {
        model: "quad_x",
        labels: &quad_x::rotor::LABELS,
        px4_motor: &[2, 1, 3, 4],
        counter_clockwise: &[true, true, false, false],
        axis: &[[0.0, 0.0, -1.0]; 4],
        positions: Positions::PerRotor,
    };
    let text = to_px4(&QuadXParams::default(), &layout);
    assert!(text.contains("param set CA_ROTOR0_PX -0.13\nparam set CA_ROTOR0_PY -0.2\n"));
    assert!(text.contains("param set CA_ROTOR1_PX 0.13\nparam set CA_ROTOR1_PY 0.22\n"));
    assert!(text.contains("# motor 1: rotor n2 (ccw)"));
    let mut p = QuadXParams::default();
    apply_text(&mut p, &layout, "param set CA_ROTOR0_PX -0.5\n").unwrap();
    assert_eq!((p.x1, p.x2), (0.13, -0.5));
}

#[test]
fn numbers_are_the_shortest_that_read_back() {
    assert_eq!(number(0.13), "0.13");
    assert_eq!(number(-0.05), "-0.05");
    assert_eq!(number(1.0), "1");
    assert_eq!(number(-0.0), "0");
    assert_eq!(number(1e-7), "1e-7");
    for v in [0.1 + 0.2, 1.0 / 3.0, 6e-5, 0.016_625_454_545_454_5] {
        assert_eq!(number(v).parse::<f64>().unwrap(), v);
    }
}
