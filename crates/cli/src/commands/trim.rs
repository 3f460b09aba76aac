//! `dronegen trim`: the quadrotor's hover trim, or a steady-flight trim.

use super::{ensure_finite, print_json};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{parse_number, parse_vector};
use crate::params_source::load_model;
use drone_dynamics::Quadrotor;
use dronegen_control::{SteadyFlight, TrimOptions, steady_trim};
use serde_json::json;
use std::io::Write;

/// Runs the subcommand: closed-form hover without `w`/`velocity`, Newton with.
pub fn run(
    w: Option<&str>,
    velocity: Option<&str>,
    yaw: Option<&str>,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let quad = load_model::<Quadrotor>(params)?;
    let velocity_ned = match (w, velocity) {
        (Some(w), _) => Some([0.0, 0.0, parse_number("--w", w)?]),
        (None, Some(v)) => Some(parse_vector(
            "--velocity",
            v,
            "the NED velocity",
            &["v_n", "v_e", "v_d"],
        )?),
        (None, None) => None,
    };
    let yaw = yaw.map(|y| parse_number("--yaw", y)).transpose()?;
    let trim = match (velocity_ned, yaw) {
        (None, None) => quad.hover_trim(),
        (v, yaw) => steady_trim(
            &quad,
            &SteadyFlight {
                velocity_ned: v.unwrap_or([0.0; 3]),
                yaw: yaw.unwrap_or(0.0),
            },
            &TrimOptions::default(),
        )?,
    };
    ensure_finite("trim", "x", &trim.x)?;
    ensure_finite("trim", "u", &trim.u)?;
    print_json(out, &[("x", json!(trim.x)), ("u", json!(trim.u))])
}
