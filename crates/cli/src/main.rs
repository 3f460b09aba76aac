//! `dronegen`: evaluate, step, trim, linearize and simulate the generated drone models.
//!
//! The interface is the stable contract of DESIGN.md ("The CLI contract").
//! Every failure prints one line `error: ...` to stderr and exits with status 2
//! (clap's usage errors exit 2 as well).
#![warn(missing_docs)]

mod commands;
mod error;
mod input;
mod params_source;
mod table;

use clap::{Args, Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

/// Drone flight dynamics generated from a symbolic derivation: evaluate f, A
/// and B, one RK4 step with its Jacobians, trim, linearize, print parameters,
/// simulate the hover LQR.
#[derive(Debug, Parser)]
#[command(name = "dronegen", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Parameter sources shared by every subcommand.
#[derive(Debug, Args)]
pub struct ParamArgs {
    /// TOML file of `name = value` parameters (MODEL.md names), applied first.
    #[arg(long = "params", value_name = "FILE")]
    pub file: Option<String>,
    /// Override one parameter (MODEL.md name), after the file; repeatable.
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub overrides: Vec<String>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate xdot = f(x, u) and the Jacobians A = df/dx, B = df/du as JSON.
    Eval {
        /// `quadrotor` or `rigid_body`.
        model: String,
        /// The 12 state values p_n,p_e,p_d,phi,theta,psi,u,v,w,p,q,r (SI, rad).
        #[arg(long, value_name = "V0,...,V11", allow_hyphen_values = true)]
        x: String,
        /// The inputs: n1..n4 in rev/s (quadrotor) or X,Y,Z,L,M,N (rigid_body).
        #[arg(long, value_name = "V0,...", allow_hyphen_values = true)]
        u: String,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// One RK4 step of length --dt with the input held: x_next and its
    /// Jacobians F = d x_next / dx, G = d x_next / du as JSON.
    Step {
        /// `quadrotor` or `rigid_body`.
        model: String,
        /// The 12 state values p_n,p_e,p_d,phi,theta,psi,u,v,w,p,q,r (SI, rad).
        #[arg(long, value_name = "V0,...,V11", allow_hyphen_values = true)]
        x: String,
        /// The inputs, held over the step: n1..n4 in rev/s (quadrotor) or X,Y,Z,L,M,N (rigid_body).
        #[arg(long, value_name = "V0,...", allow_hyphen_values = true)]
        u: String,
        /// Step length, s (finite, positive).
        #[arg(long, value_name = "S", allow_hyphen_values = true)]
        dt: String,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// Trim the quadrotor: hover (closed form), or steady flight (Newton) with
    /// --w or --velocity; prints {"x": [...], "u": [...]} as JSON.
    Trim {
        /// Steady vertical flight at this down velocity, m/s (negative climbs).
        #[arg(
            long,
            value_name = "M_PER_S",
            allow_hyphen_values = true,
            conflicts_with = "velocity"
        )]
        w: Option<String>,
        /// Steady rectilinear flight at this NED velocity, m/s.
        #[arg(long, value_name = "VN,VE,VD", allow_hyphen_values = true)]
        velocity: Option<String>,
        /// Heading for --w / --velocity, rad.
        #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
        yaw: Option<String>,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// A and B at the model's equilibrium: hover (quadrotor) or at rest with
    /// u = [0, 0, -m g, 0, 0, 0] (rigid_body); a table, or JSON with --json.
    Linearize {
        /// `quadrotor` or `rigid_body`.
        model: String,
        /// Print JSON {"model", "x", "u", "A", "B"} instead of tables.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// Print the parameters (defaults, or as modified) as TOML for --params.
    Params {
        /// `quadrotor` (default) or `rigid_body`.
        model: Option<String>,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// Simulate a scenario with the hover LQR in the loop; CSV and SVG output.
    Simulate {
        /// `hover-recovery` or `step`.
        #[arg(long, value_name = "NAME")]
        scenario: String,
        /// Simulated time, s.
        #[arg(
            long,
            value_name = "S",
            default_value = "10",
            allow_hyphen_values = true
        )]
        duration: String,
        /// Write the trajectory as CSV (t, the 12 states, n1..n4) to this file.
        #[arg(long, value_name = "FILE.csv")]
        out: Option<String>,
        /// Draw position, attitude and rotor speeds as SVG into this file.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<String>,
        /// Integration step, s.
        #[arg(
            long,
            value_name = "S",
            default_value = "0.001",
            allow_hyphen_values = true
        )]
        dt: String,
        /// Controller rate, Hz (its period must be a multiple of --dt).
        #[arg(
            long,
            value_name = "HZ",
            default_value = "200",
            allow_hyphen_values = true
        )]
        rate: String,
        /// No progress lines on stderr (shown for runs of 20000 steps or more).
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        params: ParamArgs,
    },
}

fn run(cli: Cli, out: &mut dyn Write) -> Result<(), error::CliError> {
    match cli.command {
        Command::Eval {
            model,
            x,
            u,
            params,
        } => commands::eval::run(&model, &x, &u, &params, out),
        Command::Step {
            model,
            x,
            u,
            dt,
            params,
        } => commands::step::run(
            &commands::step::Options {
                model: &model,
                x: &x,
                u: &u,
                dt: &dt,
            },
            &params,
            out,
        ),
        Command::Trim {
            w,
            velocity,
            yaw,
            params,
        } => commands::trim::run(
            w.as_deref(),
            velocity.as_deref(),
            yaw.as_deref(),
            &params,
            out,
        ),
        Command::Linearize {
            model,
            json,
            params,
        } => commands::linearize::run(&model, json, &params, out),
        Command::Params { model, params } => {
            commands::params::run(model.as_deref().unwrap_or("quadrotor"), &params, out)
        }
        Command::Simulate {
            scenario,
            duration,
            out: csv,
            plot,
            dt,
            rate,
            quiet,
            params,
        } => commands::simulate::run(
            &commands::simulate::Options {
                scenario: &scenario,
                duration: &duration,
                csv: csv.as_deref(),
                plot: plot.as_deref(),
                dt: &dt,
                rate: &rate,
                quiet,
            },
            &params,
            out,
        ),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = run(cli, &mut out).and_then(|()| out.flush().map_err(error::CliError::Stdout));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // one line, whatever the message carries
            let message = e.to_string().replace('\n', " ");
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
