//! `dronegen linearize MODEL [--velocity VN,VE,VD | --climb RATE] [--yaw RAD]
//! [--dt DT] [--json]`: `A`, `B` at a trim point, and with `--dt` the discrete
//! forms as well.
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
use crate::input::{NUMBER, VELOCITY};
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
use crate::table::matrix_table;
use at_trim::{TrimPoint, linearize};
use drone_dynamics::{ModelInfo, ModelType};
use dronegen_control::SteadyFlight;
use serde_json::json;
use std::io::Write;

/// The flags of `dronegen linearize`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A model of `dronegen models` (a quaternion model: A 13x13, the
    /// trim of its Euler-angle twin converted to a quaternion).
    pub model: String,
    /// Trim in steady rectilinear flight at this NED velocity, m/s.
    #[arg(
        long,
        value_name = "VN,VE,VD",
        allow_hyphen_values = true,
        conflicts_with = "climb",
        value_parser = VELOCITY
    )]
    pub velocity: Option<[f64; 3]>,
    /// Trim in a steady vertical climb at this rate, m/s (positive up,
    /// negative descends: the state's w is -RATE).
    #[arg(long, value_name = "RATE", allow_hyphen_values = true, value_parser = NUMBER)]
    pub climb: Option<f64>,
    /// Heading of the trim, rad (steady-flight trim; default 0).
    #[arg(long, value_name = "RAD", allow_hyphen_values = true, value_parser = NUMBER)]
    pub yaw: Option<f64>,
    /// Also print the discrete Ad, Bd of a zero-order hold over this
    /// sample time, s (in addition to A and B).
    #[arg(long, value_name = "DT", allow_hyphen_values = true, value_parser = NUMBER)]
    pub dt: Option<f64>,
    /// Print JSON {"model", "trim", "x", "u", "A", "B"} (with --dt also
    /// "dt", "Ad", "Bd") instead of tables.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// The steady flight of the flags (`None`: hover); a model without rotors
/// (`rigid_body`) takes none.
fn flight(info: &ModelInfo, args: &Args) -> Result<Option<SteadyFlight>, CliError> {
    if info.model_type != ModelType::Multirotor {
        let given = [
            ("--velocity", args.velocity.is_some()),
            ("--climb", args.climb.is_some()),
            ("--yaw", args.yaw.is_some()),
        ];
        return match given.into_iter().find(|&(_, given)| given) {
            Some((flag, _)) => Err(CliError::NoTrimSolver {
                flag,
                model: info.name,
            }),
            None => Ok(None),
        };
    }
    let velocity = match (args.velocity, args.climb) {
        (Some(v), _) => Some(v),
        (None, Some(rate)) => Some([0.0, 0.0, -rate]),
        (None, None) => None,
    };
    Ok(match (velocity, args.yaw) {
        (None, None) => None,
        (velocity, yaw) => Some(SteadyFlight {
            velocity_ned: velocity.unwrap_or([0.0; 3]),
            yaw: yaw.unwrap_or(0.0),
        }),
    })
}

/// `--dt`: a positive, finite sample time.
fn sample_time(dt: Option<f64>) -> Result<Option<f64>, CliError> {
    match dt {
        Some(dt) if !(dt.is_finite() && dt > 0.0) => Err(CliError::SampleTime { dt }),
        dt => Ok(dt),
    }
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
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let info = crate::evaluation::info(&args.model)?;
    let dt = sample_time(args.dt)?;
    let flight = flight(&info, args)?;
    let lin = linearize(&args.model, flight, dt, &args.params)?;
    ensure_finite("linearize", "A (column-major)", &lin.a)?;
    ensure_finite("linearize", "B (column-major)", &lin.b)?;
    for d in &lin.discrete {
        ensure_finite("linearize", &format!("{} (column-major)", d.a_key), &d.a)?;
        ensure_finite("linearize", &format!("{} (column-major)", d.b_key), &d.b)?;
    }
    let (nx, nu) = (lin.state_labels.len(), lin.input_labels.len());
    if args.json {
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
