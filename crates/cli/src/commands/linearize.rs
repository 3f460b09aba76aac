//! `dronegen linearize MODEL [--json]`: `A`, `B` at the model's equilibrium.

use super::{ensure_finite, print_json, row_major};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::Model;
use crate::params_source::load_model;
use crate::table::{format_number, matrix_table};
use drone_dynamics::{Quadrotor, RigidBody, rotor, state, wrench};
use serde_json::json;
use std::io::Write;

/// The equilibrium and its Jacobians (flat, column-major), with input labels.
struct Linearization {
    x: [f64; 12],
    u: Vec<f64>,
    a: [f64; 144],
    b: Vec<f64>,
    input_labels: &'static [&'static str],
    description: String,
}

fn linearize(model: Model, params: &ParamArgs) -> Result<Linearization, CliError> {
    let input = |source| CliError::Input {
        command: "linearize",
        source,
    };
    match model {
        Model::QuadrotorQuat => Err(CliError::UnsupportedModel {
            command: "linearize",
            model: model.name(),
            supported: "quadrotor, rigid_body",
        }),
        Model::Quadrotor => {
            let quad = load_model::<Quadrotor>(params)?;
            let trim = quad.hover_trim();
            let (a, b) = quad.checked_jacobians(&trim.x, &trim.u).map_err(input)?;
            Ok(Linearization {
                x: trim.x,
                u: trim.u.to_vec(),
                a,
                b: b.to_vec(),
                input_labels: &rotor::LABELS,
                description: format!(
                    "quadrotor at hover: level, at rest, psi = 0, every rotor at n_h = {} rev/s",
                    format_number(quad.params().hover_rotor_speed())
                ),
            })
        }
        Model::RigidBody => {
            let body = load_model::<RigidBody>(params)?;
            let p = body.params();
            let x = [0.0; 12];
            let mut u = [0.0; 6];
            u[wrench::Z] = -p.m * p.g;
            let (a, b) = body.checked_jacobians(&x, &u).map_err(input)?;
            Ok(Linearization {
                x,
                u: u.to_vec(),
                a,
                b: b.to_vec(),
                input_labels: &wrench::LABELS,
                description: format!(
                    "rigid_body at rest: level, psi = 0, u = [0, 0, -m g, 0, 0, 0] with -m g = {} N",
                    format_number(u[wrench::Z])
                ),
            })
        }
    }
}

/// Runs the subcommand.
pub fn run(
    model: &str,
    json: bool,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let model = Model::parse(model)?;
    let lin = linearize(model, params)?;
    ensure_finite("linearize", "A (column-major)", &lin.a)?;
    ensure_finite("linearize", "B (column-major)", &lin.b)?;
    let nu = lin.input_labels.len();
    let a = row_major(&lin.a, state::LEN, state::LEN);
    let b = row_major(&lin.b, state::LEN, nu);
    if json {
        return print_json(
            out,
            &[
                ("model", json!(model.name())),
                ("x", json!(lin.x)),
                ("u", json!(lin.u)),
                ("A", json!(a)),
                ("B", json!(b)),
            ],
        );
    }
    let rows: Vec<String> = state::LABELS.iter().map(|l| format!("{l}_dot")).collect();
    let text = format!(
        "{}\n\nA = d(xdot)/dx\n{}\nB = d(xdot)/du\n{}",
        lin.description,
        matrix_table(&rows, &state::LABELS, &a),
        matrix_table(&rows, lin.input_labels, &b),
    );
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
