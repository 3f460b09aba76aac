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
//! `--controller mppi` flies MPPI (sampling-based MPC on the batch step,
//! `dronegen_mpc::Mppi`, K = 1024 sequences of H = 25 steps at 50 Hz); its
//! summary adds K, H and the host time per control period.
//! `--compare lqr|tinympc|mppi` flies the other controller too, prints its summary
//! and draws it thin behind the run in `--plot`.

mod controller;
mod report;

use crate::error::CliError;
use crate::input::{NUMBER, Parsed, ValueError};
use crate::params_source::{ParamArgs, build_model, load, load_model};
use controller::{CONTROLLER, ControllerKind, fly};
use drone_dynamics::{Attitude, Model, Multirotor, TypeVisitor};
use dronegen_sim::{Progress, Scenario, SimConfig, run_scenario_quaternion};
use report::{Files, report};
use std::io::Write;

/// Runs of at least this many integration steps report progress on stderr.
pub const PROGRESS_MIN_STEPS: f64 = 20_000.0;

/// The value parser of `--scenario`.
const SCENARIO: Parsed<Scenario> = Parsed(scenario);

fn scenario(flag: &str, name: &str) -> Result<Scenario, ValueError> {
    name.parse().map_err(|source| ValueError::Scenario {
        flag: flag.to_string(),
        source,
    })
}

/// The flags of `dronegen simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// `hover-recovery`, `step` or `flip` (a backflip through theta = 90
    /// deg: quaternion models only).
    #[arg(long, value_name = "NAME", value_parser = SCENARIO)]
    pub scenario: Scenario,
    /// A rotor-speed model: `quadrotor`, `quad_x`, `hex_x`, `octa_cox`
    /// (Euler angles, 12 states) or their `*_quat` twins (unit quaternion,
    /// 13 states, renormalised after every step).
    #[arg(long, value_name = "MODEL", default_value = "quadrotor")]
    pub model: String,
    /// Simulated time, s.
    #[arg(
        long,
        value_name = "S",
        default_value = "10",
        allow_hyphen_values = true,
        value_parser = NUMBER
    )]
    pub duration: f64,
    /// Write the trajectory as CSV (t, the 12 or 13 states, n1..nN) to this file.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<String>,
    /// Draw position, attitude and rotor speeds as SVG into this file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<String>,
    /// Integration step, s.
    #[arg(
        long,
        value_name = "S",
        default_value = "0.001",
        allow_hyphen_values = true,
        value_parser = NUMBER
    )]
    pub dt: f64,
    /// Controller rate, Hz (its period must be a multiple of --dt).
    #[arg(
        long,
        value_name = "HZ",
        default_value = "200",
        allow_hyphen_values = true,
        value_parser = NUMBER
    )]
    pub rate: f64,
    /// No progress lines on stderr (shown for runs of 20000 steps or more).
    #[arg(long)]
    pub quiet: bool,
    /// The controller in the loop: `lqr` (the hover LQR), `tinympc` (the
    /// hover MPC of dronegen-mpc, rotor speeds boxed) or `mppi` (sampling
    /// MPC on the batch step, the same box); the MPCs fly Euler-angle models.
    #[arg(long, value_name = "NAME", default_value = "lqr", value_parser = CONTROLLER)]
    pub controller: ControllerKind,
    /// Also fly this controller (`lqr`, `tinympc` or `mppi`) in the same scenario,
    /// print its summary and draw it thin behind the run in --plot.
    #[arg(long, value_name = "NAME", value_parser = CONTROLLER)]
    pub compare: Option<ControllerKind>,
    #[command(flatten)]
    pub params: ParamArgs,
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
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let model = crate::evaluation::info(&args.model)?.name;
    let settings = (args.duration, args.dt, args.rate);
    let show = !args.quiet && args.duration / args.dt >= PROGRESS_MIN_STEPS;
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
    if args.compare == Some(args.controller) {
        return Err(CliError::SameController {
            name: args.controller.name(),
        });
    }
    let run = Run {
        scenario: args.scenario,
        controller: args.controller,
        compare: args.compare,
        settings,
        files: Files {
            csv: args.out.as_deref(),
            plot: args.plot.as_deref(),
        },
        params: &args.params,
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
        if controller != ControllerKind::Lqr || compare.is_some() {
            return Err(CliError::UnsupportedModel {
                command: "simulate --controller tinympc|mppi (or --compare)",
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
