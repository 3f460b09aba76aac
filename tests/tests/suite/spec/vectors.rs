//! Spec pins of docs/model.md "State", "The two models and their inputs",
//! "Parameters" and "Quaternion model `quadrotor_quat`": the vectors' order,
//! labels, the parameter table's defaults and physical constraints.

use drone_dynamics::{
    Constraint, QuadrotorParams, QuadrotorQuat, RigidBodyParams, quadrotor_quat, rotor, state,
    wrench,
};

const PARAMETERS: &str = "Parameters";

/// The docs/model.md parameter table: name, default airframe, physical
/// constraint, in its order. A parameter appended to the table needs no row
/// here: its default and constraint are checked against docs/model.md's
/// table itself by `codegen/tests/test_spec.py`.
const TABLE: &[(&str, f64, Constraint)] = &[
    ("m", 1.2, Constraint::Positive),
    ("g", 9.81, Constraint::Positive),
    ("Jx", 0.0123, Constraint::Positive),
    ("Jy", 0.0123, Constraint::Positive),
    ("Jz", 0.0224, Constraint::Positive),
    ("Jxz", 0.0, Constraint::Free),
    ("Jp", 6.0e-5, Constraint::NonNegative),
    ("l", 0.32, Constraint::Positive),
    ("D", 0.254, Constraint::Positive),
    ("rho", 1.225, Constraint::Positive),
    ("CT0", 0.11, Constraint::Positive),
    ("CT1", 0.0, Constraint::Free),
    ("CT2", 0.0, Constraint::Free),
    ("CQ0", 0.0072, Constraint::NonNegative),
    ("CQ1", 0.0, Constraint::Free),
    ("CQ2", 0.0, Constraint::Free),
    ("Kc", 0.22, Constraint::NonNegative),
];

/// Rows of [`TABLE`] the `rigid_body` model takes.
const RIGID_BODY_ROWS: usize = 6;

#[test]
fn parameter_table() {
    let defaults = QuadrotorParams::default().to_array();
    for (i, &(name, default, constraint)) in TABLE.iter().enumerate() {
        let row = format!("docs/model.md, section \"{PARAMETERS}\", row {i} `{name}`");
        assert_eq!(QuadrotorParams::NAMES[i], name, "{row}: name");
        assert_eq!(defaults[i], default, "{row}: default airframe");
        assert_eq!(
            QuadrotorParams::CONSTRAINTS[i],
            constraint,
            "{row}: constraint"
        );
    }
    assert_eq!(
        RigidBodyParams::NAMES[..],
        QuadrotorParams::NAMES[..RIGID_BODY_ROWS],
        "docs/model.md, section \"{PARAMETERS}\": rigid_body uses rows 0..6"
    );
    assert_eq!(
        RigidBodyParams::default().to_array()[..],
        defaults[..RIGID_BODY_ROWS],
        "docs/model.md, section \"{PARAMETERS}\": with the same defaults"
    );
}

#[test]
fn state_and_inputs() {
    assert_eq!(
        state::LABELS,
        [
            "p_n", "p_e", "p_d", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"
        ],
        "docs/model.md, section \"State\": the state's order"
    );
    assert_eq!(
        rotor::LABELS,
        ["n1", "n2", "n3", "n4"],
        "docs/model.md, section \"The two models and their inputs\": rotor speeds"
    );
    assert_eq!(
        wrench::LABELS,
        ["X", "Y", "Z", "L", "M", "N"],
        "docs/model.md, section \"The two models and their inputs\": the wrench"
    );
    assert_eq!(
        quadrotor_quat::state::LABELS,
        [
            "p_n", "p_e", "p_d", "q_w", "q_x", "q_y", "q_z", "u", "v", "w", "p", "q", "r"
        ],
        "docs/model.md, section \"Quaternion model `quadrotor_quat`\": the 13-state"
    );
    assert_eq!(
        QuadrotorQuat::INPUTS,
        rotor::COUNT,
        "docs/model.md, section \"Quaternion model `quadrotor_quat`\": the quadrotor's rotor speeds"
    );
}
