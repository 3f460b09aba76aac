//! `dronegen step MODEL --x ... --u ... --dt DT`: one RK4 step `x_next` and
//! its Jacobians `F = d x_next / dx`, `G = d x_next / du` as JSON.

use super::{ensure_finite, print_json, row_major};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, for_model, parse_array, parse_number};
use crate::params_source::load_model;
use drone_dynamics::{DiscreteModel, ParameterSet, RigidBody, check_step_length};
use serde_json::json;
use std::io::Write;

/// What the user typed.
pub struct Options<'a> {
    /// MODEL.
    pub model: &'a str,
    /// `--x`.
    pub x: &'a str,
    /// `--u`.
    pub u: &'a str,
    /// `--dt`.
    pub dt: &'a str,
}

/// Runs the subcommand.
pub fn run(options: &Options<'_>, params: &ParamArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let model = Model::parse(options.model)?;
    for_model!(
        model,
        |M, _E| step::<M>(model, options, params, out),
        rigid_body => step::<RigidBody>(model, options, params, out),
    )
}

/// The step of model type `M`, printed as `{"model", "x_next", "F", "G"}`.
fn step<M: DiscreteModel>(
    model: Model,
    options: &Options<'_>,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let x: M::State = parse_array("--x", options.x, "the state", M::STATE_LABELS)?;
    let what = format!("{} input", <M::Params as ParameterSet>::MODEL);
    let u: M::Input = parse_array("--u", options.u, &what, M::INPUT_LABELS)?;
    let dt = parse_number("--dt", options.dt)?;
    check_step_length(dt).map_err(|e| CliError::BadValue {
        origin: "--dt".to_string(),
        message: e.to_string(),
    })?;
    let model_value = load_model::<M>(params)?;
    let (x_next, f, g) = model_value
        .checked_step_and_jacobians(&x, &u, dt)
        .map_err(|source| CliError::Input {
            command: "step",
            source,
        })?;
    let (x_next, f, g) = (x_next.as_ref(), f.as_ref(), g.as_ref());
    ensure_finite("step", "x_next", x_next)?;
    ensure_finite("step", "F (column-major)", f)?;
    ensure_finite("step", "G (column-major)", g)?;
    let (nx, nu) = (M::STATE_LABELS.len(), M::INPUT_LABELS.len());
    print_json(
        out,
        &[
            ("model", json!(model.name())),
            ("x_next", json!(x_next)),
            ("F", json!(row_major(f, nx, nx))),
            ("G", json!(row_major(g, nx, nu))),
        ],
    )
}
