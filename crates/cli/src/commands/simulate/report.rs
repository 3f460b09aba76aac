//! What a finished run leaves: the CSV and SVG files asked for, and the
//! summary lines on stdout.

use crate::error::CliError;
use drone_dynamics::state;
use dronegen_sim::{
    FlightState, Scenario, SimError, Trajectory, plot_svg, plot_svg_compare, write_csv,
};
use std::io::{BufWriter, Write};

/// The files of a run: `--out` (CSV) and `--plot` (SVG).
pub struct Files<'a> {
    /// The CSV file.
    pub csv: Option<&'a str>,
    /// The SVG file.
    pub plot: Option<&'a str>,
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

/// The summary line of a finished run.
fn summary<const N: usize, const NU: usize>(
    scenario: Scenario,
    trajectory: &Trajectory<N, NU>,
) -> Option<String>
where
    [f64; N]: FlightState,
{
    let last = trajectory.last()?;
    let settled = match trajectory.settling_time(0.05, 0.5) {
        Some(t) => format!("{t:.3} s"),
        None => "not yet".to_string(),
    };
    Some(format!(
        "{scenario}: t = {:.3} s, final position error {:.3e} m, attitude error {:.3e} deg, within 5 cm and 0.5 deg from {settled}",
        last.t,
        trajectory.position_error(last),
        trajectory.attitude_error_deg(last),
    ))
}

/// A second run of the same scenario (`--compare`): its name, the run and
/// what its summary adds.
pub type Comparison<'a, const NU: usize> = (&'a str, &'a Trajectory<{ state::LEN }, NU>, &'a str);

/// Writes the files and the summary of a finished run; `extra` is appended
/// to the summary line. A comparison gets its own summary line and is drawn
/// behind the run.
pub fn report<const N: usize, const NU: usize>(
    scenario: Scenario,
    trajectory: &Trajectory<N, NU>,
    extra: &str,
    comparison: Option<Comparison<'_, NU>>,
    files: &Files<'_>,
    out: &mut dyn Write,
) -> Result<(), CliError>
where
    [f64; N]: FlightState,
{
    if let Some(path) = files.csv {
        write_csv_file(path, trajectory)?;
    }
    if let Some(path) = files.plot {
        match comparison {
            Some((name, other, _)) => {
                plot_svg_compare::<N, { state::LEN }, NU>(trajectory, other, name, path)?
            }
            None => plot_svg(trajectory, path)?,
        }
    }
    let Some(line) = summary(scenario, trajectory) else {
        return Ok(());
    };
    writeln!(out, "{line}{extra}").map_err(CliError::Stdout)?;
    if let Some((name, other, other_extra)) = comparison
        && let Some(line) = summary::<{ state::LEN }, NU>(scenario, other)
    {
        writeln!(out, "compare {name}: {line}{other_extra}").map_err(CliError::Stdout)?;
    }
    for (what, path) in [("csv", files.csv), ("plot", files.plot)] {
        if let Some(path) = path {
            writeln!(out, "{what}: {path}").map_err(CliError::Stdout)?;
        }
    }
    Ok(())
}
