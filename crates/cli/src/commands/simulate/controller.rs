//! The controllers `simulate` flies: the hover LQR, the TinyMPC hover MPC
//! or MPPI, the MPCs timed on the host, and what each adds to the summary
//! line.

use crate::error::CliError;
use crate::input::{Parsed, ValueError};
use drone_dynamics::{Multirotor, state};
use dronegen_control::HoverReference;
use dronegen_mpc::{HoverMpc, MpcSettings, Mppi, MppiSettings};
use dronegen_sim::{
    Controller, Progress, Scenario, SimConfig, Trajectory, run_scenario, run_scenario_with,
};
use std::time::{Duration, Instant};

/// The controllers `--controller` and `--compare` name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerKind {
    /// The hover LQR.
    Lqr,
    /// The hover MPC of `dronegen-mpc`.
    TinyMpc,
    /// MPPI of `dronegen-mpc`, on the batch step.
    Mppi,
}

/// The value parser of `--controller` and `--compare`.
pub const CONTROLLER: Parsed<ControllerKind> = Parsed(ControllerKind::parse);

impl ControllerKind {
    const NAMES: [&'static str; 3] = ["lqr", "tinympc", "mppi"];

    /// The controller `name` given to `flag`.
    fn parse(flag: &str, name: &str) -> Result<Self, ValueError> {
        match name {
            "lqr" => Ok(Self::Lqr),
            "tinympc" => Ok(Self::TinyMpc),
            "mppi" => Ok(Self::Mppi),
            _ => Err(ValueError::UnknownName {
                flag: flag.to_string(),
                kind: "controller",
                name: name.to_string(),
                known: &Self::NAMES,
            }),
        }
    }

    /// The name `--controller` takes.
    pub fn name(self) -> &'static str {
        match self {
            Self::Lqr => Self::NAMES[0],
            Self::TinyMpc => Self::NAMES[1],
            Self::Mppi => Self::NAMES[2],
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

impl<C> Timed<'_, C> {
    /// The mean and the largest time of a command, in `unit` seconds.
    fn summary(&self, unit: f64) -> (f64, f64) {
        let scaled = |d: &Duration| d.as_secs_f64() / unit;
        let mean = self.times.iter().map(scaled).sum::<f64>() / self.times.len().max(1) as f64;
        (mean, self.times.iter().map(scaled).fold(0.0, f64::max))
    }
}

/// Flies `controller` on `vehicle`, timing each command on the host: the
/// run, and the mean and the largest command time in `unit` seconds.
fn fly_timed<E, C, const NU: usize>(
    vehicle: &E,
    controller: &mut C,
    scenario: Scenario,
    config: &SimConfig<NU>,
    progress: &mut dyn FnMut(Progress),
    unit: f64,
) -> Result<(Trajectory<{ state::LEN }, NU>, (f64, f64)), CliError>
where
    E: Multirotor<{ state::LEN }, NU>,
    C: Controller<{ state::LEN }, NU>,
{
    let mut timed = Timed {
        inner: controller,
        times: Vec::new(),
    };
    let trajectory = run_scenario_with(vehicle, &mut timed, scenario, config, progress)?;
    Ok((trajectory, timed.summary(unit)))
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
pub fn fly<E, const NU: usize>(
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
            let (trajectory, (mean, max)) =
                fly_timed(vehicle, &mut mpc, scenario, config, progress, 1e-6)?;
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
        ControllerKind::Mppi => {
            let settings = MppiSettings::default();
            let mut mppi = Mppi::new(vehicle, &settings)?;
            let (trajectory, (mean, max)) =
                fly_timed(vehicle, &mut mppi, scenario, config, progress, 1e-3)?;
            let stats = mppi.stats();
            let extra = format!(
                "; mppi: K = {}, H = {} at {} Hz, max rotor speed {:.2} rev/s of n_max {:.2} rev/s, host time per period mean {mean:.2} ms max {max:.2} ms (a 200 Hz loop has 5 ms), rollouts refused in {} of {} periods",
                settings.samples,
                settings.horizon,
                settings.rate,
                max_rotor_speed(&trajectory),
                mppi.max_rotor_speed(),
                stats.refused,
                stats.periods,
            );
            Ok((trajectory, extra))
        }
    }
}
