//! `dronegen eval MODEL --x ... --u ...`: `xdot`, `A`, `B` as JSON.

use crate::error::CliError;
use crate::evaluation::{self, Precision};
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
use serde_json::json;
use std::io::Write;

/// Runs the subcommand in `precision`.
pub fn run(
    model: &str,
    (x, u): (&str, &str),
    params: &ParamArgs,
    precision: Precision,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let e = evaluation::evaluate(model, (x, u), params, precision)?;
    ensure_finite("eval", "xdot", &e.vector)?;
    ensure_finite("eval", "A (column-major)", &e.state_jacobian)?;
    ensure_finite("eval", "B (column-major)", &e.input_jacobian)?;
    let mut fields = vec![("model", json!(model))];
    if precision == Precision::F32 {
        fields.push(("precision", json!("f32")));
    }
    fields.extend([
        ("xdot", json!(e.vector)),
        ("A", json!(row_major(&e.state_jacobian, e.states, e.states))),
        ("B", json!(row_major(&e.input_jacobian, e.states, e.inputs))),
    ]);
    print_json(out, &fields)
}
