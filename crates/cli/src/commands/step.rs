//! `dronegen step MODEL --x ... --u ... --dt DT`: one RK4 step `x_next` and
//! its Jacobians `F = d x_next / dx`, `G = d x_next / du` as JSON.

use crate::error::CliError;
use crate::evaluation::{self, Precision};
use crate::input::{NUMBER, VECTOR};
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
use serde_json::json;
use std::io::Write;

/// The flags of `dronegen step`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A model of `dronegen models`.
    pub model: String,
    /// The state values (12, or 13 for a quaternion model; SI, rad).
    #[arg(long, value_name = "V0,...,V11", allow_hyphen_values = true, value_parser = VECTOR)]
    pub x: ::std::vec::Vec<f64>,
    /// The inputs, held over the step: n1..nN in rev/s, or X,Y,Z,L,M,N (rigid_body).
    #[arg(long, value_name = "V0,...", allow_hyphen_values = true, value_parser = VECTOR)]
    pub u: ::std::vec::Vec<f64>,
    /// Step length, s (finite, positive).
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = NUMBER)]
    pub dt: f64,
    /// Step the single-precision model: parameters, x, u and dt rounded
    /// once to f32, results printed as the f32 values.
    #[arg(long = "f32")]
    pub single: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Runs the subcommand, printing `{"model", "x_next", "F", "G"}` (with
/// `"precision": "f32"` after the model for `--f32`).
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let precision = Precision::from_flag(args.single);
    let s = evaluation::step(
        &args.model,
        (&args.x, &args.u, args.dt),
        &args.params,
        precision,
    )?;
    ensure_finite("step", "x_next", &s.vector)?;
    ensure_finite("step", "F (column-major)", &s.state_jacobian)?;
    ensure_finite("step", "G (column-major)", &s.input_jacobian)?;
    let mut fields = vec![("model", json!(args.model))];
    if precision == Precision::F32 {
        fields.push(("precision", json!("f32")));
    }
    fields.extend([
        ("x_next", json!(s.vector)),
        ("F", json!(row_major(&s.state_jacobian, s.states, s.states))),
        ("G", json!(row_major(&s.input_jacobian, s.states, s.inputs))),
    ]);
    print_json(out, &fields)
}
