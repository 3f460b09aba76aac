//! `dronegen eval MODEL --x ... --u ...`: `xdot`, `A`, `B` as JSON.

use crate::error::CliError;
use crate::evaluation::{self, Precision};
use crate::input::VECTOR;
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
use serde_json::json;
use std::io::Write;

/// The flags of `dronegen eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A model of `dronegen models`: `quadrotor`, `quadrotor_quat`,
    /// `rigid_body`, `quad_x`, `quad_x_quat`, `hex_x`, ...
    pub model: String,
    /// The state values (SI, rad): 12, p_n,p_e,p_d,phi,theta,psi,u,v,w,p,q,r;
    /// for a quaternion model (`*_quat`) 13, p_n,p_e,p_d,q_w,q_x,q_y,q_z,u,v,w,p,q,r
    /// with a unit quaternion (an error names the tolerance).
    #[arg(long, value_name = "V0,...", allow_hyphen_values = true, value_parser = VECTOR)]
    pub x: ::std::vec::Vec<f64>,
    /// The inputs: the rotor speeds n1..nN in rev/s, or X,Y,Z,L,M,N (rigid_body).
    #[arg(long, value_name = "V0,...", allow_hyphen_values = true, value_parser = VECTOR)]
    pub u: ::std::vec::Vec<f64>,
    /// Evaluate the single-precision model (what a flight controller
    /// runs): parameters, x and u rounded once to f32, results printed
    /// as the f32 values.
    #[arg(long = "f32")]
    pub single: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Runs the subcommand, in `f32` with `--f32`.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let precision = Precision::from_flag(args.single);
    let e = evaluation::evaluate(&args.model, (&args.x, &args.u), &args.params, precision)?;
    ensure_finite("eval", "xdot", &e.vector)?;
    ensure_finite("eval", "A (column-major)", &e.state_jacobian)?;
    ensure_finite("eval", "B (column-major)", &e.input_jacobian)?;
    let mut fields = vec![("model", json!(args.model))];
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
