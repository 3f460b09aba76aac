//! `dronegen linearize MODEL [--velocity VN,VE,VD | --climb RATE] [--yaw RAD]
//! [--dt DT] [--json]`: `A`, `B` at a trim point, and with `--dt` the discrete
//! `Ad`, `Bd` as well.
//!
//! The trim point: hover in closed form by default; with `--velocity`,
//! `--climb` or `--yaw`, the Newton trim of `dronegen_control::steady_trim`
//! (`--climb RATE` is the vertical flight of `climb_trim`,
//! `V^E = [0, 0, -RATE]`). `quadrotor_quat` is trimmed on the Euler-angle
//! model of the same airframe and its state converted with the generated
//! `euler_to_quaternion`; `rigid_body` has no trim solver and is linearized
//! at rest ([`at_trim`]).
//!
//! The discrete forms are built in [`discrete`]: the zero-order hold
//! `Ad`, `Bd` of the continuous `(A, B)` and the RK4 step's `F`, `G`.

mod at_trim;
mod discrete;

use crate::error::CliError;
use crate::input::{parse_number, parse_vector};
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
use crate::table::matrix_table;
use at_trim::{TrimPoint, linearize};
use drone_dynamics::{ModelInfo, ModelType, Num};
use dronegen_control::SteadyFlight;
use serde_json::json;
use std::io::Write;

/// The subcommand's options, as typed.
pub struct Options<'a> {
    /// Model name.
    pub model: &'a str,
    /// `--velocity VN,VE,VD`, m/s (NED).
    pub velocity: Option<&'a str>,
    /// `--climb RATE`, m/s (positive up).
    pub climb: Option<&'a str>,
    /// `--yaw RAD`.
    pub yaw: Option<&'a str>,
    /// `--dt DT`, s.
    pub dt: Option<&'a str>,
    /// JSON instead of tables.
    pub json: bool,
}

/// The steady flight of the flags (`None`: hover); a model without rotors
/// (`rigid_body`) takes none.
fn flight(info: &ModelInfo, options: &Options<'_>) -> Result<Option<SteadyFlight>, CliError> {
    let velocity = match (options.velocity, options.climb) {
        (Some(v), _) => Some(parse_vector(
            "--velocity",
            v,
            "the NED velocity",
            &["v_n", "v_e", "v_d"],
        )?),
        (None, Some(rate)) => Some([0.0, 0.0, -parse_number("--climb", rate)?]),
        (None, None) => None,
    };
    let yaw = options.yaw.map(|y| parse_number("--yaw", y)).transpose()?;
    if info.model_type != ModelType::Multirotor {
        let flag = [
            ("--velocity", options.velocity),
            ("--climb", options.climb),
            ("--yaw", options.yaw),
        ]
        .into_iter()
        .find_map(|(flag, value)| value.map(|_| flag));
        if let Some(flag) = flag {
            return Err(CliError::BadValue {
                origin: flag.to_string(),
                message: format!(
                    "{} has no trim solver and is linearized at rest; flight conditions are for quadrotor and quadrotor_quat",
                    info.name
                ),
            });
        }
        return Ok(None);
    }
    Ok(match (velocity, yaw) {
        (None, None) => None,
        (velocity, yaw) => Some(SteadyFlight {
            velocity_ned: velocity.unwrap_or([0.0; 3]),
            yaw: yaw.unwrap_or(0.0),
        }),
    })
}

/// `--dt`: a positive, finite sample time.
fn sample_time(dt: Option<&str>) -> Result<Option<f64>, CliError> {
    let Some(text) = dt else {
        return Ok(None);
    };
    let dt = parse_number("--dt", text)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(CliError::BadValue {
            origin: "--dt".to_string(),
            message: format!(
                "the sample time must be positive and finite, got {} s",
                Num(dt)
            ),
        });
    }
    Ok(Some(dt))
}

/// The `trim` object of the JSON output.
fn trim_json(trim: &TrimPoint) -> serde_json::Value {
    json!({
        "condition": trim.condition,
        "velocity_ned": trim.velocity_ned,
        "yaw": trim.yaw,
        "iterations": trim.iterations,
        "residual": trim.residual,
    })
}

/// Runs the subcommand.
pub fn run(options: &Options<'_>, params: &ParamArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let info = crate::evaluation::info(options.model)?;
    let dt = sample_time(options.dt)?;
    let flight = flight(&info, options)?;
    let lin = linearize(options.model, flight, dt, params)?;
    ensure_finite("linearize", "A (column-major)", &lin.a)?;
    ensure_finite("linearize", "B (column-major)", &lin.b)?;
    for d in &lin.discrete {
        ensure_finite("linearize", &format!("{} (column-major)", d.a_key), &d.a)?;
        ensure_finite("linearize", &format!("{} (column-major)", d.b_key), &d.b)?;
    }
    let (nx, nu) = (lin.state_labels.len(), lin.input_labels.len());
    if options.json {
        let mut fields = vec![
            ("model", json!(info.name)),
            ("trim", trim_json(&lin.trim)),
            ("x", json!(lin.trim.x)),
            ("u", json!(lin.trim.u)),
            ("A", json!(row_major(&lin.a, nx, nx))),
            ("B", json!(row_major(&lin.b, nx, nu))),
        ];
        if let Some(dt) = dt {
            fields.push(("dt", json!(dt)));
        }
        for d in &lin.discrete {
            fields.push((d.a_key, json!(row_major(&d.a, nx, nx))));
            fields.push((d.b_key, json!(row_major(&d.b, nx, nu))));
        }
        return print_json(out, &fields);
    }
    let rows: Vec<String> = lin
        .state_labels
        .iter()
        .map(|l| format!("{l}_dot"))
        .collect();
    let mut text = format!(
        "{}\n\nA = d(xdot)/dx\n{}\nB = d(xdot)/du\n{}",
        lin.trim.description,
        matrix_table(&rows, &lin.state_labels, &row_major(&lin.a, nx, nx)),
        matrix_table(&rows, &lin.input_labels, &row_major(&lin.b, nx, nu)),
    );
    let next: Vec<String> = lin.state_labels.iter().map(|l| format!("{l}+")).collect();
    for d in &lin.discrete {
        text.push_str(&format!(
            "\n{}\n{}\n{}\n{}",
            d.a_title,
            matrix_table(&next, &lin.state_labels, &row_major(&d.a, nx, nx)),
            d.b_title,
            matrix_table(&next, &lin.input_labels, &row_major(&d.b, nx, nu)),
        ));
    }
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
