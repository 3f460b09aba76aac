//! `dronegen`: evaluate, step, trim, linearize and simulate the generated drone models.
//!
//! The interface is the stable contract of DESIGN.md ("The CLI contract").
//! Every failure prints one line `error: ...` to stderr and exits with status 2
//! (clap's usage errors exit 2 as well).
#![warn(missing_docs)]

mod commands;
mod error;
mod evaluation;
mod input;
mod output;
mod params_source;
mod px4;
mod table;
mod usage;

use clap::{CommandFactory, Parser, Subcommand};
use commands::{eval, linearize, models, params, simulate, step, trim};
use std::ffi::OsString;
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

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate xdot = f(x, u) and the Jacobians A = df/dx, B = df/du as JSON.
    Eval(eval::Args),
    /// One RK4 step of length --dt with the input held: x_next and its
    /// Jacobians F = d x_next / dx, G = d x_next / du as JSON.
    Step(step::Args),
    /// Trim a rotor-speed model: hover (least-norm squared speeds), or steady
    /// flight (Newton) with --w or --velocity; prints {"x": [...], "u": [...]}
    /// as JSON (x in the model's state layout).
    Trim(trim::Args),
    /// A and B at a trim point: hover (default), steady flight (--velocity,
    /// --climb, --yaw; Newton), or at rest with u = [0, 0, -m g, 0, 0, 0]
    /// (rigid_body); with --dt also the discrete Ad, Bd (zero-order hold); a
    /// table, or JSON with --json.
    Linearize(linearize::Args),
    /// List the models, with the rotor table of each multirotor (number,
    /// position, turning direction, PX4 motor number).
    Models,
    /// Print the parameters (defaults, or as modified) as TOML for --params,
    /// or with --to-px4 the rotor geometry as PX4 `param set` lines.
    Params(params::Args),
    /// Simulate a scenario with the hover LQR (or the TinyMPC hover MPC) in
    /// the loop (for the flip: a scripted backflip, then the LQR), on the
    /// Euler or the quaternion model; CSV and SVG output.
    Simulate(simulate::Args),
}

fn run(cli: &Cli, out: &mut dyn Write) -> Result<(), error::CliError> {
    match &cli.command {
        Command::Eval(args) => eval::run(args, out),
        Command::Step(args) => step::run(args, out),
        Command::Trim(args) => trim::run(args, out),
        Command::Linearize(args) => linearize::run(args, out),
        Command::Models => models::run(out),
        Command::Params(args) => params::run(args, out),
        Command::Simulate(args) => simulate::run(args, out),
    }
}

/// Prints `error` as the one line of a failure; exit status 2.
fn fail(error: &error::CliError) -> ExitCode {
    // one line, whatever the message carries
    let message = error.to_string().replace('\n', " ");
    eprintln!("error: {message}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => match usage::value_error(&e, Cli::command(), &args) {
            Some(error) => return fail(&error),
            None => e.exit(),
        },
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = run(&cli, &mut out).and_then(|()| out.flush().map_err(error::CliError::Stdout));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(&e),
    }
}
