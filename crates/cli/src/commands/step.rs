//! `dronegen step MODEL --x ... --u ... --dt DT`: one RK4 step `x_next` and
//! its Jacobians `F = d x_next / dx`, `G = d x_next / du` as JSON.

use crate::error::CliError;
use crate::evaluation::{self, Precision};
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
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

/// Runs the subcommand in `precision`, printing `{"model", "x_next", "F",
/// "G"}` (with `"precision": "f32"` after the model for `--f32`).
pub fn run(
    options: &Options<'_>,
    params: &ParamArgs,
    precision: Precision,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let s = evaluation::step(
        options.model,
        (options.x, options.u, options.dt),
        params,
        precision,
    )?;
    ensure_finite("step", "x_next", &s.vector)?;
    ensure_finite("step", "F (column-major)", &s.state_jacobian)?;
    ensure_finite("step", "G (column-major)", &s.input_jacobian)?;
    let mut fields = vec![("model", json!(options.model))];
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
