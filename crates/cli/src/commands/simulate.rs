//! `dronegen simulate --scenario NAME ...`: a closed-loop run, CSV and SVG.

use crate::ParamArgs;
use crate::error::CliError;
use crate::input::parse_number;
use crate::params_source::load_model;
use drone_dynamics::Quadrotor;
use dronegen_sim::{Progress, Scenario, SimConfig, SimError, plot_svg, run_scenario, write_csv};
use std::io::{BufWriter, Write};

/// Runs of at least this many integration steps report progress on stderr.
pub const PROGRESS_MIN_STEPS: f64 = 20_000.0;

/// The subcommand's options, as typed.
pub struct Options<'a> {
    /// Scenario name.
    pub scenario: &'a str,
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

fn write_csv_file(path: &str, trajectory: &dronegen_sim::Trajectory) -> Result<(), CliError> {
    let io = |source| {
        CliError::Sim(SimError::Io {
            path: path.to_string(),
            source,
        })
    };
    let file = std::fs::File::create(path).map_err(io)?;
    write_csv(trajectory, BufWriter::new(file)).map_err(io)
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
    let config = SimConfig {
        duration: parse_number("--duration", options.duration)?,
        dt: parse_number("--dt", options.dt)?,
        controller_rate: parse_number("--rate", options.rate)?,
        ..SimConfig::default()
    };
    let quad = load_model::<Quadrotor>(params)?;
    let show = !options.quiet && config.duration / config.dt >= PROGRESS_MIN_STEPS;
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
    let trajectory = run_scenario(&quad, scenario, &config, &mut progress)?;
    if let Some(path) = options.csv {
        write_csv_file(path, &trajectory)?;
    }
    if let Some(path) = options.plot {
        plot_svg(&trajectory, path)?;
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
        "{scenario}: t = {:.3} s, final position error {:.3e} m, attitude error {:.3e} deg, within 5 cm and 0.5 deg from {settled}",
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
