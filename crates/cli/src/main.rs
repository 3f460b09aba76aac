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

use clap::{Parser, Subcommand};
use params_source::ParamArgs;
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
    Eval {
        /// A model of `dronegen models`: `quadrotor`, `quadrotor_quat`,
        /// `rigid_body`, `quad_x`, `quad_x_quat`, `hex_x`, ...
        model: String,
        /// The state values (SI, rad): 12, p_n,p_e,p_d,phi,theta,psi,u,v,w,p,q,r;
        /// for a quaternion model (`*_quat`) 13, p_n,p_e,p_d,q_w,q_x,q_y,q_z,u,v,w,p,q,r
        /// with a unit quaternion (an error names the tolerance).
        #[arg(long, value_name = "V0,...", allow_hyphen_values = true)]
        x: String,
        /// The inputs: the rotor speeds n1..nN in rev/s, or X,Y,Z,L,M,N (rigid_body).
        #[arg(long, value_name = "V0,...", allow_hyphen_values = true)]
        u: String,
        /// Evaluate the single-precision model (what a flight controller
        /// runs): parameters, x and u rounded once to f32, results printed
        /// as the f32 values.
        #[arg(long = "f32")]
        single: bool,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// One RK4 step of length --dt with the input held: x_next and its
    /// Jacobians F = d x_next / dx, G = d x_next / du as JSON.
    Step {
        /// A model of `dronegen models`.
        model: String,
        /// The state values (12, or 13 for a quaternion model; SI, rad).
        #[arg(long, value_name = "V0,...,V11", allow_hyphen_values = true)]
        x: String,
        /// The inputs, held over the step: n1..nN in rev/s, or X,Y,Z,L,M,N (rigid_body).
        #[arg(long, value_name = "V0,...", allow_hyphen_values = true)]
        u: String,
        /// Step length, s (finite, positive).
        #[arg(long, value_name = "S", allow_hyphen_values = true)]
        dt: String,
        /// Step the single-precision model: parameters, x, u and dt rounded
        /// once to f32, results printed as the f32 values.
        #[arg(long = "f32")]
        single: bool,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// Trim a rotor-speed model: hover (least-norm squared speeds), or steady
    /// flight (Newton) with --w or --velocity; prints {"x": [...], "u": [...]}
    /// as JSON (x in the model's state layout).
    Trim {
        /// A rotor-speed model (see `dronegen models`); default `quadrotor`.
        model: Option<String>,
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
    /// A and B at a trim point: hover (default), steady flight (--velocity,
    /// --climb, --yaw; Newton), or at rest with u = [0, 0, -m g, 0, 0, 0]
    /// (rigid_body); with --dt also the discrete Ad, Bd (zero-order hold); a
    /// table, or JSON with --json.
    Linearize {
        /// A model of `dronegen models` (a quaternion model: A 13x13, the
        /// trim of its Euler-angle twin converted to a quaternion).
        model: String,
        /// Trim in steady rectilinear flight at this NED velocity, m/s.
        #[arg(
            long,
            value_name = "VN,VE,VD",
            allow_hyphen_values = true,
            conflicts_with = "climb"
        )]
        velocity: Option<String>,
        /// Trim in a steady vertical climb at this rate, m/s (positive up,
        /// negative descends: the state's w is -RATE).
        #[arg(long, value_name = "RATE", allow_hyphen_values = true)]
        climb: Option<String>,
        /// Heading of the trim, rad (steady-flight trim; default 0).
        #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
        yaw: Option<String>,
        /// Also print the discrete Ad, Bd of a zero-order hold over this
        /// sample time, s (in addition to A and B).
        #[arg(long, value_name = "DT", allow_hyphen_values = true)]
        dt: Option<String>,
        /// Print JSON {"model", "trim", "x", "u", "A", "B"} (with --dt also
        /// "dt", "Ad", "Bd") instead of tables.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// List the models, with the rotor table of each multirotor (number,
    /// position, turning direction, PX4 motor number).
    Models,
    /// Print the parameters (defaults, or as modified) as TOML for --params,
    /// or with --to-px4 the rotor geometry as PX4 `param set` lines.
    Params {
        /// A model of `dronegen models` (default `quadrotor`; a quaternion model
        /// has the parameters of its airframe).
        model: Option<String>,
        /// Print PX4's control-allocation parameters (CA_ROTOR_COUNT,
        /// CA_ROTOR{i}_PX/PY/PZ/AX/AY/AZ/KM) instead of TOML.
        #[arg(long = "to-px4")]
        to_px4: bool,
        #[command(flatten)]
        params: ParamArgs,
    },
    /// Simulate a scenario with the hover LQR (or the TinyMPC hover MPC) in
    /// the loop (for the flip: a scripted backflip, then the LQR), on the
    /// Euler or the quaternion model; CSV and SVG output.
    Simulate {
        /// `hover-recovery`, `step` or `flip` (a backflip through theta = 90
        /// deg: quaternion models only).
        #[arg(long, value_name = "NAME")]
        scenario: String,
        /// A rotor-speed model: `quadrotor`, `quad_x`, `hex_x`, `octa_cox`
        /// (Euler angles, 12 states) or their `*_quat` twins (unit quaternion,
        /// 13 states, renormalised after every step).
        #[arg(long, value_name = "MODEL", default_value = "quadrotor")]
        model: String,
        /// Simulated time, s.
        #[arg(
            long,
            value_name = "S",
            default_value = "10",
            allow_hyphen_values = true
        )]
        duration: String,
        /// Write the trajectory as CSV (t, the 12 or 13 states, n1..nN) to this file.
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
        /// The controller in the loop: `lqr` (the hover LQR) or `tinympc` (the
        /// hover MPC of dronegen-mpc, rotor speeds boxed; Euler-angle models).
        #[arg(long, value_name = "NAME", default_value = "lqr")]
        controller: String,
        /// Also fly this controller (`lqr` or `tinympc`) in the same scenario,
        /// print its summary and draw it thin behind the run in --plot.
        #[arg(long, value_name = "NAME")]
        compare: Option<String>,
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
            single,
            params,
        } => commands::eval::run(
            &model,
            (&x, &u),
            &params,
            evaluation::Precision::from_flag(single),
            out,
        ),
        Command::Step {
            model,
            x,
            u,
            dt,
            single,
            params,
        } => commands::step::run(
            &commands::step::Options {
                model: &model,
                x: &x,
                u: &u,
                dt: &dt,
            },
            &params,
            evaluation::Precision::from_flag(single),
            out,
        ),
        Command::Trim {
            model,
            w,
            velocity,
            yaw,
            params,
        } => commands::trim::run(
            model.as_deref().unwrap_or("quadrotor"),
            (w.as_deref(), velocity.as_deref(), yaw.as_deref()),
            &params,
            out,
        ),
        Command::Linearize {
            model,
            velocity,
            climb,
            yaw,
            dt,
            json,
            params,
        } => commands::linearize::run(
            &commands::linearize::Options {
                model: &model,
                velocity: velocity.as_deref(),
                climb: climb.as_deref(),
                yaw: yaw.as_deref(),
                dt: dt.as_deref(),
                json,
            },
            &params,
            out,
        ),
        Command::Models => commands::models::run(out),
        Command::Params {
            model,
            to_px4,
            params,
        } => commands::params::run(
            model.as_deref().unwrap_or("quadrotor"),
            to_px4,
            &params,
            out,
        ),
        Command::Simulate {
            scenario,
            model,
            duration,
            out: csv,
            plot,
            dt,
            rate,
            quiet,
            controller,
            compare,
            params,
        } => commands::simulate::run(
            &commands::simulate::Options {
                scenario: &scenario,
                model: &model,
                duration: &duration,
                csv: csv.as_deref(),
                plot: plot.as_deref(),
                dt: &dt,
                rate: &rate,
                quiet,
                controller: &controller,
                compare: compare.as_deref(),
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
