//! `dronegen step MODEL --x ... --u ... --dt DT`: one RK4 step `x_next` and
//! its Jacobians `F = d x_next / dx`, `G = d x_next / du` as JSON.

use super::{Precision, ensure_finite, print_json, row_major, single};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, for_model, parse_array, parse_number};
use crate::params_source::load_model;
use drone_dynamics::{Model as ModelTrait, ParameterSet, RigidBody, check_step_length};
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

/// `x_next`, `F`, `G` (flat, column-major) and the sizes of one step.
pub struct Stepped {
    /// `x_next`.
    pub x_next: Vec<f64>,
    /// `F = d x_next / dx`, flat, column-major.
    pub f: Vec<f64>,
    /// `G = d x_next / du`, flat, column-major.
    pub g: Vec<f64>,
    /// Number of states.
    pub states: usize,
    /// Number of inputs.
    pub inputs: usize,
}

/// Runs the subcommand in `precision`, printing `{"model", "x_next", "F",
/// "G"}` (with `"precision": "f32"` after the model for `--f32`).
pub fn run(
    options: &Options<'_>,
    params: &ParamArgs,
    precision: Precision,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let model = Model::parse(options.model)?;
    let s = match precision {
        Precision::F64 => for_model!(
            model,
            |M, _E| step::<M>(options, params),
            rigid_body => step::<RigidBody>(options, params),
        )?,
        Precision::F32 => single::step(model, (options.x, options.u, options.dt), params)?,
    };
    ensure_finite("step", "x_next", &s.x_next)?;
    ensure_finite("step", "F (column-major)", &s.f)?;
    ensure_finite("step", "G (column-major)", &s.g)?;
    let mut fields = vec![("model", json!(model.name()))];
    if precision == Precision::F32 {
        fields.push(("precision", json!("f32")));
    }
    fields.extend([
        ("x_next", json!(s.x_next)),
        ("F", json!(row_major(&s.f, s.states, s.states))),
        ("G", json!(row_major(&s.g, s.states, s.inputs))),
    ]);
    print_json(out, &fields)
}

/// The `f64` step of model type `M`.
fn step<M: ModelTrait>(options: &Options<'_>, params: &ParamArgs) -> Result<Stepped, CliError> {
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
    Ok(Stepped {
        x_next: x_next.as_ref().to_vec(),
        f: f.as_ref().to_vec(),
        g: g.as_ref().to_vec(),
        states: M::STATE_LABELS.len(),
        inputs: M::INPUT_LABELS.len(),
    })
}
