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

mod controller;
mod report;

use crate::error::CliError;
use crate::input::parse_number;
use crate::params_source::{ParamArgs, build_model, load, load_model};
use controller::{ControllerKind, fly};
use drone_dynamics::{Attitude, Model, Multirotor, TypeVisitor};
use dronegen_sim::{Progress, Scenario, SimConfig, run_scenario_quaternion};
use report::{Files, report};
use std::io::Write;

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
        files: Files {
            csv: options.csv,
            plot: options.plot,
        },
        params,
        progress: &mut progress,
        out,
    };
    drone_dynamics::visit_model_type(model, run)
        .ok_or_else(|| CliError::UnknownModel(model.to_string()))?
}

/// One run of the subcommand, for the model type it visits.
struct Run<'a> {
    scenario: Scenario,
    controller: ControllerKind,
    compare: Option<ControllerKind>,
    settings: (f64, f64, f64),
    files: Files<'a>,
    params: &'a ParamArgs,
    progress: &'a mut dyn FnMut(Progress),
    out: &'a mut dyn Write,
}

impl TypeVisitor for Run<'_> {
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
            files,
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
            return report(scenario, &trajectory, &extra, comparison, &files, out);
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
        report(scenario, &trajectory, &extra, None, &files, out)
    }
}
