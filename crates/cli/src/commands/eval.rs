//! `dronegen eval MODEL --x ... --u ...`: `xdot`, `A`, `B` as JSON.

use super::{ensure_finite, print_json, row_major};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, parse_vector};
use crate::params_source::load_model;
use drone_dynamics::{Quadrotor, RigidBody, rotor, state, wrench};
use serde_json::json;
use std::io::Write;

/// Runs the subcommand.
pub fn run(
    model: &str,
    x: &str,
    u: &str,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let model = Model::parse(model)?;
    let x = parse_vector("--x", x, "the state", &state::LABELS)?;
    let input = |source| CliError::Input {
        command: "eval",
        source,
    };
    let (xdot, a, b, nu) = match model {
        Model::Quadrotor => {
            let u = parse_vector("--u", u, "quadrotor input", &rotor::LABELS)?;
            let quad = load_model::<Quadrotor>(params)?;
            let (f, a, b) = quad.checked_dynamics_and_jacobians(&x, &u).map_err(input)?;
            (f, a, b.to_vec(), rotor::COUNT)
        }
        Model::RigidBody => {
            let u = parse_vector("--u", u, "rigid_body input", &wrench::LABELS)?;
            let body = load_model::<RigidBody>(params)?;
            let (f, a, b) = body.checked_dynamics_and_jacobians(&x, &u).map_err(input)?;
            (f, a, b.to_vec(), wrench::LEN)
        }
    };
    ensure_finite("eval", "xdot", &xdot)?;
    ensure_finite("eval", "A (column-major)", &a)?;
    ensure_finite("eval", "B (column-major)", &b)?;
    print_json(
        out,
        &[
            ("model", json!(model.name())),
            ("xdot", json!(xdot)),
            ("A", json!(row_major(&a, state::LEN, state::LEN))),
            ("B", json!(row_major(&b, state::LEN, nu))),
        ],
    )
}
