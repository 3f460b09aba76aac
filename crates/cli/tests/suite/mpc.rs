//! `simulate --controller tinympc` and `--compare`: the MPC in the loop, its
//! summary, the comparison's line and plot, and the refusals.

use crate::common::{assert_error, ok};

fn tmp(name: &str) -> String {
    format!("{}/{name}", env!("CARGO_TARGET_TMPDIR"))
}

#[test]
fn tinympc_flies_the_step_beside_the_lqr() {
    let svg = tmp("tinympc-step.svg");
    let text = ok(&[
        "simulate",
        "--scenario",
        "step",
        "--controller",
        "tinympc",
        "--compare",
        "lqr",
        "--duration",
        "6",
        "--plot",
        &svg,
    ]);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("step: t = 6.000 s"), "{text}");
    assert!(
        lines[0].contains("within 5 cm and 0.5 deg from 3."),
        "{text}"
    );
    assert!(
        lines[0].contains("; tinympc: max rotor speed 85.71 rev/s of n_max 85.71 rev/s"),
        "{text}"
    );
    assert!(lines[0].contains("solve time mean"), "{text}");
    assert!(
        lines[1].starts_with("compare lqr: step: t = 6.000 s"),
        "{text}"
    );
    assert!(lines[1].contains("; lqr: max rotor speed 87.2"), "{text}");
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.contains("thin: lqr") && drawn.contains("rotor speeds"));
}

#[test]
fn controller_choices_are_checked() {
    assert_error(
        &["simulate", "--scenario", "step", "--controller", "pid"],
        &["--controller", "unknown controller `pid`", "lqr, tinympc"],
    );
    assert_error(
        &["simulate", "--scenario", "step", "--compare", "lqr"],
        &["--compare", "`lqr` is the --controller already"],
    );
    assert_error(
        &[
            "simulate",
            "--scenario",
            "step",
            "--model",
            "quadrotor_quat",
            "--controller",
            "tinympc",
        ],
        &["quadrotor_quat", "Euler-angle"],
    );
}
