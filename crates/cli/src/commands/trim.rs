//! `dronegen trim [MODEL]`: a rotor-speed model's hover trim, or a
//! steady-flight trim; a quaternion model is trimmed on its Euler-angle twin
//! and its state converted.

use super::{ensure_finite, print_json};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, for_model, parse_number, parse_vector};
use crate::params_source::load_model;
use drone_dynamics::{Multirotor, quadrotor_quat, state};
use dronegen_control::{SteadyFlight, TrimOptions, hover_trim, steady_trim};
use dronegen_sim::FlightState;
use serde_json::json;
use std::io::Write;

/// The trim of the Euler-angle model `E`, its state in the layout of `NX`
/// states: hover (least-norm squared speeds) without `w`/`velocity`/`yaw`,
/// Newton with.
fn trim<E: Multirotor<{ state::LEN }, NU>, const NX: usize, const NU: usize>(
    w: Option<&str>,
    velocity: Option<&str>,
    yaw: Option<&str>,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError>
where
    [f64; NX]: FlightState,
{
    let design = load_model::<E>(params)?;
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
        (None, None) => hover_trim(&design)?,
        (v, yaw) => steady_trim(
            &design,
            &SteadyFlight {
                velocity_ned: v.unwrap_or([0.0; 3]),
                yaw: yaw.unwrap_or(0.0),
            },
            &TrimOptions::default(),
        )?,
    };
    let x = <[f64; NX]>::from_euler_state(&trim.x);
    ensure_finite("trim", "x", x.as_ref())?;
    ensure_finite("trim", "u", &trim.u)?;
    print_json(
        out,
        &[("x", json!(x.as_ref())), ("u", json!(trim.u.as_slice()))],
    )
}

/// Runs the subcommand for `model`.
pub fn run(
    model: &str,
    (w, velocity, yaw): (Option<&str>, Option<&str>, Option<&str>),
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let model = Model::parse(model)?;
    for_model!(
        model,
        euler: |E| trim::<E, { state::LEN }, _>(w, velocity, yaw, params, out),
        quaternion: |_Q, E| trim::<E, { quadrotor_quat::state::LEN }, _>(w, velocity, yaw, params, out),
        rigid_body => Err(CliError::UnsupportedModel {
            command: "trim",
            model: model.name(),
            supported: "the rotor-speed models (every model but rigid_body)",
        }),
    )
}
