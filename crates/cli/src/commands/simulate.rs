//! `dronegen simulate --scenario NAME [--model MODEL] ...`: a closed-loop run,
//! CSV and SVG.
//!
//! `--model quadrotor` (default), `quad_x`, `hex_x`, `octa_cox` fly an
//! Euler-angle model, `quadrotor_quat`, `quad_x_quat`, ... the quaternion
//! model of the same airframe (RK4, the quaternion renormalised after every
//! step); the hover LQR is designed on the Euler model of the airframe either
//! way. The `flip` scenario needs a quaternion model.
//!
//! `--controller tinympc` flies the hover MPC of `dronegen-mpc` instead (the
//! Euler-angle models), with the LQR's weights at the same rate; its summary
//! adds the rotor speed bound, the ADMM iterations and the host time of one
//! solve (mean and max over the control periods, `std::time::Instant`).
//! `--compare lqr|tinympc` flies the other controller too, prints its summary
//! and draws it thin behind the run in `--plot`.

use crate::error::CliError;
use crate::input::parse_number;
use crate::params_source::ParamArgs;
use crate::params_source::{build_model, load, load_model};
use drone_dynamics::{Attitude, Model, Multirotor, TypeVisitor, state};
use dronegen_control::HoverReference;
use dronegen_mpc::{HoverMpc, MpcSettings};
use dronegen_sim::{
    Controller, FlightState, Progress, Scenario, SimConfig, SimError, Trajectory, plot_svg,
    plot_svg_compare, run_scenario, run_scenario_quaternion, run_scenario_with, write_csv,
};
use std::io::{BufWriter, Write};
use std::time::{Duration, Instant};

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
    /// `--controller`: `lqr` or `tinympc`.
    pub controller: &'a str,
    /// `--compare`: the other controller, if any.
    pub compare: Option<&'a str>,
}

/// The controllers `--controller` and `--compare` name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ControllerKind {
    Lqr,
    TinyMpc,
}

impl ControllerKind {
    const NAMES: [&'static str; 2] = ["lqr", "tinympc"];

    fn parse(flag: &str, name: &str) -> Result<Self, CliError> {
        match name {
            "lqr" => Ok(Self::Lqr),
            "tinympc" => Ok(Self::TinyMpc),
            _ => Err(CliError::BadValue {
                origin: flag.to_string(),
                message: format!(
                    "unknown controller `{name}` (expected one of: {})",
                    Self::NAMES.join(", ")
                ),
            }),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Lqr => Self::NAMES[0],
            Self::TinyMpc => Self::NAMES[1],
        }
    }
}

/// A controller whose every command is timed on the host.
struct Timed<'a, C> {
    inner: &'a mut C,
    times: Vec<Duration>,
}

impl<const N: usize, const NU: usize, C: Controller<N, NU>> Controller<N, NU> for Timed<'_, C> {
    fn command(&mut self, t: f64, x: &[f64; N], reference: &HoverReference) -> [f64; NU] {
        let start = Instant::now();
        let u = self.inner.command(t, x, reference);
        self.times.push(start.elapsed());
        u
    }

    fn design_rate(&self) -> Option<f64> {
        self.inner.design_rate()
    }
}

/// The largest rotor speed of a run, rev/s.
fn max_rotor_speed<const N: usize, const NU: usize>(trajectory: &Trajectory<N, NU>) -> f64 {
    trajectory
        .samples
        .iter()
        .flat_map(|s| s.u)
        .fold(0.0, f64::max)
}

/// Flies `kind` on the Euler-angle model `vehicle`: the run, and what the
/// summary adds for it.
fn fly<E, const NU: usize>(
    vehicle: &E,
    kind: ControllerKind,
    scenario: Scenario,
    config: &SimConfig<NU>,
    progress: &mut dyn FnMut(Progress),
) -> Result<(Trajectory<{ state::LEN }, NU>, String), CliError>
where
    E: Multirotor<{ state::LEN }, NU>,
{
    match kind {
        ControllerKind::Lqr => {
            let trajectory = run_scenario(vehicle, scenario, config, progress)?;
            let extra = format!(
                "; lqr: max rotor speed {:.2} rev/s",
                max_rotor_speed(&trajectory)
            );
            Ok((trajectory, extra))
        }
        ControllerKind::TinyMpc => {
            let settings = MpcSettings {
                rate: config.controller_rate,
                weights: config.weights,
                ..MpcSettings::default()
            };
            let mut mpc = HoverMpc::new(vehicle, &settings)?;
            let mut timed = Timed {
                inner: &mut mpc,
                times: Vec::new(),
            };
            let trajectory = run_scenario_with(vehicle, &mut timed, scenario, config, progress)?;
            let times = timed.times;
            let micros = |d: &Duration| d.as_secs_f64() * 1e6;
            let mean = times.iter().map(micros).sum::<f64>() / times.len().max(1) as f64;
            let max = times.iter().map(micros).fold(0.0, f64::max);
            let stats = mpc.stats();
            let extra = format!(
                "; tinympc: max rotor speed {:.2} rev/s of n_max {:.2} rev/s (thrust/weight {}), on the bound in {} of {} periods, ADMM iterations mean {:.2} max {} ({} at the limit), solve time mean {mean:.1} us max {max:.1} us (host)",
                max_rotor_speed(&trajectory),
                mpc.max_rotor_speed(),
                settings.thrust_to_weight,
                stats.on_bound,
                stats.solves,
                stats.iterations as f64 / stats.solves.max(1) as f64,
                stats.max_iterations,
                stats.unconverged,
            );
            Ok((trajectory, extra))
        }
    }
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
type Comparison<'a, const NU: usize> = (&'a str, &'a Trajectory<{ state::LEN }, NU>, &'a str);

/// Writes the files and the summary of a finished run; `extra` is appended
/// to the summary line. A comparison gets its own summary line and is drawn
/// behind the run.
fn report<const N: usize, const NU: usize>(
    scenario: Scenario,
    trajectory: &Trajectory<N, NU>,
    extra: &str,
    comparison: Option<Comparison<'_, NU>>,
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
    let model = crate::evaluation::info(options.model)?.name;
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
    let controller = ControllerKind::parse("--controller", options.controller)?;
    let compare = options
        .compare
        .map(|name| ControllerKind::parse("--compare", name))
        .transpose()?;
    if compare == Some(controller) {
        return Err(CliError::BadValue {
            origin: "--compare".to_string(),
            message: format!(
                "`{}` is the --controller already: compare with the other one",
                controller.name()
            ),
        });
    }
    let run = Run {
        scenario,
        controller,
        compare,
        settings,
        options,
        params,
        progress: &mut progress,
        out,
    };
    drone_dynamics::visit_model_type(model, run)
        .ok_or_else(|| CliError::UnknownModel(model.to_string()))?
}

/// One run of the subcommand, for the model type it visits.
struct Run<'a, 'o> {
    scenario: Scenario,
    controller: ControllerKind,
    compare: Option<ControllerKind>,
    settings: (f64, f64, f64),
    options: &'a Options<'o>,
    params: &'a ParamArgs,
    progress: &'a mut dyn FnMut(Progress),
    out: &'a mut dyn Write,
}

impl TypeVisitor for Run<'_, '_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model>(self) -> Self::Output {
        Err(CliError::UnsupportedModel {
            command: "simulate",
            model: M::NAME,
            supported: "the rotor-speed models (every model but rigid_body)",
        })
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
    ) -> Self::Output {
        let Run {
            scenario,
            controller,
            compare,
            settings,
            options,
            params,
            progress,
            out,
        } = self;
        if M::ATTITUDE == Attitude::Euler {
            let vehicle = load_model::<M::Euler>(params)?;
            let config = sim_config(settings);
            let (trajectory, extra) = fly(&vehicle, controller, scenario, &config, progress)?;
            let other = match compare {
                Some(kind) => Some((kind, fly(&vehicle, kind, scenario, &config, &mut |_| {})?)),
                None => None,
            };
            let comparison = other
                .as_ref()
                .map(|(kind, (run, extra))| (kind.name(), run, extra.as_str()));
            return report(scenario, &trajectory, &extra, comparison, options, out);
        }
        if controller == ControllerKind::TinyMpc || compare.is_some() {
            return Err(CliError::UnsupportedModel {
                command: "simulate --controller tinympc (or --compare tinympc)",
                model: M::NAME,
                supported: "the Euler-angle rotor-speed models: quadrotor, quad_x, hex_x, octa_cox",
            });
        }
        let airframe = load::<M::Params>(params)?;
        let quat = build_model::<M::Quaternion>(airframe)?;
        let design = build_model::<M::Euler>(airframe)?;
        let trajectory =
            run_scenario_quaternion(&quat, &design, scenario, &sim_config(settings), progress)?;
        let max_pitch = trajectory
            .unwrapped_pitch()
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        let extra = format!(
            "; max pitch {:.1} deg (unwrapped), | |q| - 1 | <= {:.1e}",
            max_pitch.to_degrees(),
            trajectory.max_quaternion_norm_error()
        );
        report(scenario, &trajectory, &extra, None, options, out)
    }
}
