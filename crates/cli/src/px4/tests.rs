//! The PX4 mapping against hand-transcribed PX4 files and hand computations.
use super::*;

/// The layout of the model `name`, which the registry knows.
fn layout(name: &str) -> Px4Layout<'static> {
    Px4Layout::for_model(name).expect("a rotor-speed model")
}
use drone_dynamics::{HexXParams, OctaCoxParams, QuadXParams, QuadrotorParams, quad_x};

/// The CA_ROTOR lines (and a few of the others around them) of PX4's
/// SITL airframe ROMFS/px4fmu_common/init.d-posix/airframes/4001_gz_x500,
/// transcribed.
const X500: &str = "\
#!/bin/sh
#
# @name Gazebo x500
#
# @type Quadrotor
#

. ${R}etc/init.d/rc.mc_defaults

PX4_SIMULATOR=${PX4_SIMULATOR:=gz}

param set-default SIM_GZ_EN 1

param set-default CA_AIRFRAME 0
param set-default CA_ROTOR_COUNT 4

param set-default CA_ROTOR0_PX 0.13
param set-default CA_ROTOR0_PY 0.22
param set-default CA_ROTOR0_KM  0.05

param set-default CA_ROTOR1_PX -0.13
param set-default CA_ROTOR1_PY -0.20
param set-default CA_ROTOR1_KM  0.05

param set-default CA_ROTOR2_PX 0.13
param set-default CA_ROTOR2_PY -0.22
param set-default CA_ROTOR2_KM -0.05

param set-default CA_ROTOR3_PX -0.13
param set-default CA_ROTOR3_PY 0.20
param set-default CA_ROTOR3_KM -0.05

param set-default MPC_THR_HOVER 0.60
";

fn parsed(text: &str) -> Px4Params {
    parse(text, "test.params").expect("parses")
}

fn syntax_error(text: &str) -> (usize, String) {
    match parse(text, "bad.params") {
        Err(Px4Error::Syntax {
            origin,
            line,
            error,
        }) => {
            assert_eq!(origin, "bad.params");
            (line, error.to_string())
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

fn apply_text<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    text: &str,
) -> Result<Vec<String>, Px4Error> {
    apply(params, layout, &parse(text, "file.params").expect("parses"))
}

#[test]
fn parses_the_airframe_script_of_px4s_x500() {
    let p = parsed(X500);
    assert_eq!(p.origin(), "test.params");
    // SIM_GZ_EN, CA_AIRFRAME, CA_ROTOR_COUNT, 12 rotor lines, MPC_THR_HOVER
    assert_eq!(p.len(), 16);
    assert_eq!(p.get("CA_ROTOR_COUNT"), Some(4.0));
    assert_eq!(p.get("CA_ROTOR0_PX"), Some(0.13));
    assert_eq!(p.get("CA_ROTOR1_PY"), Some(-0.2));
    assert_eq!(p.get("CA_ROTOR2_KM"), Some(-0.05));
    assert_eq!(p.get("CA_ROTOR3_PY"), Some(0.2));
    assert_eq!(p.get("CA_ROTOR0_PZ"), None);
    let entry = p.entry("CA_ROTOR3_KM").unwrap();
    assert_eq!((entry.line, entry.value), (31, -0.05));
    assert_eq!(p.entries()[0].name, "SIM_GZ_EN");
    assert_eq!(p.entries()[0].line, 12);
}

#[test]
fn parses_a_qgroundcontrol_parameter_file() {
    let text = "\
# Onboard parameters for Vehicle 1
#
# Stack: PX4 Pro
# Vehicle: Multi-Rotor
#
# Vehicle-Id Component-Id Name Value Type
1\t1\tATT_W_ACC\t0.200000002980232239\t9
1\t1\tCA_AIRFRAME\t0\t6
1\t1\tCA_ROTOR0_KM\t0.050000000745058060\t9
1\t1\tCA_ROTOR0_PX\t0.129999995231628418\t9
1\t1\tCA_ROTOR0_PY\t-0.219999998807907104\t9
1\t1\tCA_ROTOR_COUNT\t4\t6
1\t1\tCA_ROTOR0_CT\t6.5\t9
";
    let p = parsed(text);
    assert_eq!(p.len(), 7);
    // REAL32: the decimal that was typed, not the f32's 18 digits
    assert_eq!(p.get("CA_ROTOR0_PX"), Some(0.13));
    assert_eq!(p.get("CA_ROTOR0_PY"), Some(-0.22));
    assert_eq!(p.get("CA_ROTOR0_KM"), Some(0.05));
    assert_eq!(p.get("ATT_W_ACC"), Some(0.2));
    assert_eq!(p.get("CA_ROTOR_COUNT"), Some(4.0));
    assert_eq!(p.entry("CA_ROTOR0_PX").unwrap().line, 10);
    // a REAL64 (type 10) value stays as written
    let p = parsed("1\t1\tX\t0.129999995231628418\t10\n");
    assert_eq!(p.get("X"), "0.129999995231628418".parse().ok());
}

#[test]
fn both_formats_in_one_file_and_other_lines_ignored() {
    let text = "\
set VEHICLE_TYPE mc
if param compare SYS_AUTOSTART 4001
then
param set CA_ROTOR0_PX 0.5 # front
fi
param save
param set CA_ROTOR0_PY 0.25 fail
1\t1\tCA_ROTOR0_PZ\t-0.125\t9
\t
";
    let p = parsed(text);
    assert_eq!(p.len(), 3);
    assert_eq!(p.get("CA_ROTOR0_PX"), Some(0.5));
    assert_eq!(p.get("CA_ROTOR0_PY"), Some(0.25));
    assert_eq!(p.get("CA_ROTOR0_PZ"), Some(-0.125));
    assert!(parsed("").is_empty());
}

#[test]
fn malformed_lines_name_the_file_and_line() {
    let (line, message) = syntax_error("# x\n\nparam set CA_ROTOR0_PX\n");
    assert_eq!(line, 3);
    assert!(
        message.contains("CA_ROTOR0_PX") && message.contains("no value"),
        "{message}"
    );

    let (line, message) = syntax_error("param set-default CA_ROTOR0_PX 0.1O\n");
    assert_eq!(line, 1);
    assert!(
        message.contains("`0.1O` is not a finite number"),
        "{message}"
    );

    let (line, message) = syntax_error("param set CA_ROTOR0_PX ${X}\n");
    assert_eq!(line, 1);
    assert!(message.contains("${X}"), "{message}");

    let (_, message) = syntax_error("param set CA_ROTOR0_PX inf\n");
    assert!(message.contains("not a finite number"), "{message}");

    let (_, message) = syntax_error("param set\n");
    assert!(message.contains("without a parameter name"), "{message}");

    let (_, message) = syntax_error("param set CA_ROTOR0_PX 1 2\n");
    assert!(message.contains("unexpected `2`"), "{message}");

    let (line, message) = syntax_error("1\t1\tCA_ROTOR0_PX\t0.13\n1\t1\tCA_ROTOR0_PY\t9\n");
    assert_eq!(line, 1);
    assert!(message.contains("5 tab-separated fields"), "{message}");

    let (line, message) = syntax_error("\n\n1\t1\tCA_ROTOR0_PX\tabc\t9\n");
    assert_eq!(line, 3);
    assert!(message.contains("`abc`"), "{message}");

    let (_, message) = syntax_error("1\t1\tCA_ROTOR0_PX\t0.1\tREAL32\n");
    assert!(message.contains("type `REAL32`"), "{message}");

    let error = parse("\nparam set A\n", "dir/x500.txt")
        .unwrap_err()
        .to_string();
    assert_eq!(error, "dir/x500.txt line 2: `param set A` has no value");
}

#[test]
fn one_parameter_twice_with_different_values_names_both_lines() {
    let text = "param set CA_ROTOR0_PX 0.13\n\nparam set CA_ROTOR0_PX 0.14\n";
    let error = parse(text, "a.params").unwrap_err();
    assert_eq!(
        error.to_string(),
        "a.params: CA_ROTOR0_PX is set twice with different values, 0.13 (line 1) and 0.14 (line 3)"
    );
    // the same value twice is no conflict; the first line counts
    let p = parsed("param set CA_ROTOR0_PX 0.13\n1\t1\tCA_ROTOR0_PX\t0.129999995231628418\t9\n");
    assert_eq!(p.len(), 1);
    assert_eq!(p.entry("CA_ROTOR0_PX").unwrap().line, 1);
}

/// `to_px4` -> `parse` -> `apply` onto the defaults gives `params` back:
/// every parameter bit for bit but `CQ0`, which KM gives to a few ulps
/// (`CQ0 -> KM` rounds twice); exporting again writes the same text.
/// Applied onto `params` itself, nothing changes at all.
fn round_trip<P: ParameterSet>(params: P, layout: &Px4Layout) {
    let text = to_px4(&params, layout);
    let px4 = parse(&text, "export").expect("the export parses");
    let mut back = P::default();
    apply(&mut back, layout, &px4).expect("the export applies");
    for name in P::NAMES {
        let (got, want) = (back.get(name).unwrap(), params.get(name).unwrap());
        if *name == "CQ0" {
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want,
                "CQ0 {got} {want}"
            );
        } else {
            assert_eq!(got, want, "{}: {name}\n{text}", layout.model);
        }
    }
    back.validate().expect("valid");
    assert_eq!(to_px4(&back, layout), text);
    let mut same = params;
    apply(&mut same, layout, &px4).expect("the export applies");
    assert_eq!(same, params);
}

/// Every position scaled by 1.1, and CQ0 by 1.3.
fn modified<P: ParameterSet>(layout: &Px4Layout) -> P {
    let mut p = P::default();
    let mut scale = |name: &str, factor: f64| {
        let v = p.get(name).unwrap();
        p.set(name, v * factor).unwrap();
    };
    scale("CQ0", 1.3);
    match layout.positions {
        Positions::PerRotor => {
            for k in 1..=layout.rotor_count() {
                for axis in ["x", "y", "z"] {
                    scale(&format!("{axis}{k}"), 1.1);
                }
            }
        }
        Positions::Square { .. } => scale("l", 1.1),
    }
    assert_ne!(p, P::default());
    p.validate().expect("the modified parameters are valid");
    p
}

#[test]
fn round_trip_quad_x() {
    round_trip(QuadXParams::default(), &layout("quad_x"));
    round_trip(
        modified::<QuadXParams>(&layout("quad_x")),
        &layout("quad_x"),
    );
}

#[test]
fn round_trip_hex_x() {
    round_trip(HexXParams::default(), &layout("hex_x"));
    round_trip(modified::<HexXParams>(&layout("hex_x")), &layout("hex_x"));
}

#[test]
fn round_trip_octa_cox() {
    round_trip(OctaCoxParams::default(), &layout("octa_cox"));
    round_trip(
        modified::<OctaCoxParams>(&layout("octa_cox")),
        &layout("octa_cox"),
    );
}

#[test]
fn round_trip_quadrotor() {
    round_trip(QuadrotorParams::default(), &layout("quadrotor"));
    round_trip(
        modified::<QuadrotorParams>(&layout("quadrotor")),
        &layout("quadrotor"),
    );
}

#[test]
fn the_layouts_are_docs_model_md_tables() {
    // docs/model.md "Shipped airframes": turning seen from above
    assert_eq!(
        layout("quadrotor").counter_clockwise,
        [false, true, false, true]
    );
    assert_eq!(
        layout("quad_x").counter_clockwise,
        [true, true, false, false]
    );
    assert_eq!(
        layout("hex_x").counter_clockwise,
        [false, true, false, true, true, false]
    );
    assert_eq!(
        layout("octa_cox").counter_clockwise,
        [true, false, true, false, true, false, true, false]
    );
    assert_eq!(layout("quadrotor").px4_motor, [1.0, 2.0, 3.0, 4.0]);
    for layout in [
        layout("quadrotor"),
        layout("quad_x"),
        layout("hex_x"),
        layout("octa_cox"),
    ] {
        let n = layout.rotor_count();
        assert_eq!(layout.px4_motor.len(), n);
        assert_eq!(layout.counter_clockwise.len(), n);
        assert_eq!(layout.axis.len(), n);
        for motor in 1..=n {
            assert!(layout.rotor_of_motor(motor).is_some(), "{}", layout.model);
        }
        let same = Px4Layout::for_model(layout.model).unwrap();
        assert_eq!(same.model, layout.model);
        let quat = Px4Layout::for_model(&format!("{}_quat", layout.model)).unwrap();
        assert_eq!(quat.model, layout.model);
    }
    assert!(Px4Layout::for_model("rigid_body").is_none());
}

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
        px4_motor: &[2.0, 1.0, 3.0, 4.0],
        counter_clockwise: &[true, true, false, false],
        axis: &quad_x::rotor::AXIS,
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
