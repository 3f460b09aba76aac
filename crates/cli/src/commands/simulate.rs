//! `dronegen simulate --scenario NAME [--model MODEL] ...`: a closed-loop run,
//! CSV and SVG.
//!
//! `--model quadrotor` (default), `quad_x`, `hex_x`, `octa_cox` fly an
//! Euler-angle model, `quadrotor_quat`, `quad_x_quat`, ... the quaternion
//! model of the same airframe (RK4, the quaternion renormalised after every
//! step); the hover LQR is designed on the Euler model of the airframe either
//! way. The `flip` scenario needs a quaternion model.

use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, for_model, parse_number};
use crate::params_source::{build_model, load, load_model};
use drone_dynamics::DynamicsModel;
use dronegen_sim::{
    FlightState, Progress, Scenario, SimConfig, SimError, Trajectory, plot_svg, run_scenario,
    run_scenario_quaternion, write_csv,
};
use std::io::{BufWriter, Write};

/// Runs of at least this many integration steps report progress on stderr.
pub const PROGRESS_MIN_STEPS: f64 = 20_000.0;

/// The subcommand's options, as typed.
pub struct Options<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// Model name.
    pub model: &'a str,
    /// Simulated time, s.
    pub duration: &'a str,
    /// CSV output file.
    pub csv: Option<&'a str>,
    /// SVG output file.
    pub plot: Option<&'a str>,
    /// Integration step, s.
    pub dt: &'a str,
    /// Controller rate, Hz.
    pub rate: &'a str,
    /// No progress lines.
    pub quiet: bool,
}

fn write_csv_file<const N: usize, const NU: usize>(
    path: &str,
    trajectory: &Trajectory<N, NU>,
) -> Result<(), CliError>
where
    [f64; N]: FlightState,
{
    let io = |source| {
        CliError::Sim(SimError::Io {
            path: path.to_string(),
            source,
        })
    };
    let file = std::fs::File::create(path).map_err(io)?;
    write_csv(trajectory, BufWriter::new(file)).map_err(io)
}

/// Writes the files and the summary of a finished run; `extra` is appended
/// to the summary line.
fn report<const N: usize, const NU: usize>(
    scenario: Scenario,
    trajectory: &Trajectory<N, NU>,
    extra: &str,
    options: &Options<'_>,
    out: &mut dyn Write,
) -> Result<(), CliError>
where
    [f64; N]: FlightState,
{
    if let Some(path) = options.csv {
        write_csv_file(path, trajectory)?;
    }
    if let Some(path) = options.plot {
        plot_svg(trajectory, path)?;
    }
    let Some(last) = trajectory.last() else {
        return Ok(());
    };
    let settled = match trajectory.settling_time(0.05, 0.5) {
        Some(t) => format!("{t:.3} s"),
        None => "not yet".to_string(),
    };
    writeln!(
        out,
        "{scenario}: t = {:.3} s, final position error {:.3e} m, attitude error {:.3e} deg, within 5 cm and 0.5 deg from {settled}{extra}",
        last.t,
        trajectory.position_error(last),
        trajectory.attitude_error_deg(last),
    )
    .map_err(CliError::Stdout)?;
    for (what, path) in [("csv", options.csv), ("plot", options.plot)] {
        if let Some(path) = path {
            writeln!(out, "{what}: {path}").map_err(CliError::Stdout)?;
        }
    }
    Ok(())
}

/// The run's settings `(duration, dt, controller rate)` with the default LQR
/// weights of a vehicle with `NU` rotors.
fn sim_config<const NU: usize>((duration, dt, controller_rate): (f64, f64, f64)) -> SimConfig<NU> {
    SimConfig {
        duration,
        dt,
        controller_rate,
        ..SimConfig::default()
    }
}

/// Runs the subcommand; a summary goes to `out`, progress to stderr.
pub fn run(options: &Options<'_>, params: &ParamArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let scenario: Scenario =
        options
            .scenario
            .parse()
            .map_err(|e: dronegen_sim::UnknownScenario| CliError::BadValue {
                origin: "--scenario".to_string(),
                message: e.to_string(),
            })?;
    let model = Model::parse(options.model)?;
    let (duration, dt, controller_rate) = (
        parse_number("--duration", options.duration)?,
        parse_number("--dt", options.dt)?,
        parse_number("--rate", options.rate)?,
    );
    let settings = (duration, dt, controller_rate);
    let show = !options.quiet && duration / dt >= PROGRESS_MIN_STEPS;
    let mut progress = |p: Progress| {
        if show {
            eprintln!(
                "simulate: {:>3.0}% (t = {:.3} s of {:.3} s)",
                p.fraction * 100.0,
                p.t,
                p.duration
            );
        }
    };
    for_model!(
        model,
        euler: |E| {
            let vehicle = load_model::<E>(params)?;
            let trajectory = run_scenario(&vehicle, scenario, &sim_config(settings), &mut progress)?;
            report(scenario, &trajectory, "", options, out)
        },
        quaternion: |Q, E| {
            let airframe = load::<<Q as DynamicsModel>::Params>(params)?;
            let quat = build_model::<Q>(airframe)?;
            let design = build_model::<E>(airframe)?;
            let trajectory =
                run_scenario_quaternion(&quat, &design, scenario, &sim_config(settings), &mut progress)?;
            let max_pitch = trajectory
                .unwrapped_pitch()
                .into_iter()
                .fold(f64::NEG_INFINITY, f64::max);
            let extra = format!(
                "; max pitch {:.1} deg (unwrapped), | |q| - 1 | <= {:.1e}",
                max_pitch.to_degrees(),
                trajectory.max_quaternion_norm_error()
            );
            report(scenario, &trajectory, &extra, options, out)
        },
        rigid_body => Err(CliError::UnsupportedModel {
            command: "simulate",
            model: model.name(),
            supported: "the rotor-speed models (every model but rigid_body)",
        }),
    )
}
