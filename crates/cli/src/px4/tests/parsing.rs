//! Both line formats, hand-transcribed from PX4 and QGroundControl files,
//! and a file of either.

use super::fixtures::X500;
use crate::px4::error::{LineError, Px4Error};
use crate::px4::ground_station::GroundStationError;
use crate::px4::line::NotFinite;
use crate::px4::params::{Px4Params, parse};
use crate::px4::script::{ScriptError, SetCommand};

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

/// A malformed line is an error of its format that names the parameter;
/// both formats read a value by the one rule.
#[test]
fn malformed_lines_are_errors_of_their_format() {
    let error = |text: &str| match parse(text, "f.params") {
        Err(Px4Error::Syntax { error, .. }) => error,
        other => panic!("expected a syntax error, got {other:?}"),
    };
    assert_eq!(
        error("param set-default CA_ROTOR0_PX\n"),
        LineError::Script(ScriptError::NoValue {
            command: SetCommand::SetDefault,
            name: "CA_ROTOR0_PX".to_string(),
        })
    );
    assert_eq!(
        error("1\t1\tCA_ROTOR0_PX\t0.1\n"),
        LineError::GroundStation(GroundStationError::FieldCount { count: 4 })
    );
    let too_large = NotFinite {
        name: "X".to_string(),
        text: "1e999".to_string(),
    };
    assert_eq!(
        error("param set X 1e999\n"),
        LineError::Script(ScriptError::Value(too_large.clone()))
    );
    assert_eq!(
        error("1\t1\tX\t1e999\t9\n"),
        LineError::GroundStation(GroundStationError::Value(too_large))
    );
}
