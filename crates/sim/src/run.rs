//! Closed-loop runs: the integrator, the controller at its own rate, the record.

use crate::controller::Controller;
use crate::flip::FlipManeuver;
use crate::plant::Plant;
use crate::scenario::Scenario;
use crate::state::{FlightState, unwrapped_pitch};
use core::f64::consts::PI;
use drone_dynamics::{InputError, Multirotor, Num, quadrotor_quat, state};
use dronegen_control::{ControllerError, HoverLqr, HoverReference, LqrWeights, wrap_angle};

/// Settings of a closed-loop run of a vehicle with `NU` rotors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig<const NU: usize = 4> {
    /// Simulated time, s (rounded to a whole number of integration steps).
    pub duration: f64,
    /// Integration step, s.
    pub dt: f64,
    /// Controller rate, Hz; its period must be a whole number of steps `dt`.
    /// The built-in controllers are designed for it; a controller with a
    /// [`Controller::design_rate`] is called at that rate instead.
    pub controller_rate: f64,
    /// LQR weights of the hover controller.
    pub weights: LqrWeights<NU>,
}

impl<const NU: usize> Default for SimConfig<NU> {
    /// 10 s, 1 ms steps, the controller at 200 Hz, default weights.
    fn default() -> Self {
        Self {
            duration: 10.0,
            dt: 1e-3,
            controller_rate: 200.0,
            weights: LqrWeights::default(),
        }
    }
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A setting is out of range.
    #[error("simulate: {0}")]
    InvalidConfig(String),
    /// The controller could not be designed.
    #[error("simulate: {0}")]
    Controller(#[from] ControllerError),
    /// The state left the model's domain (diverged, gimbal lock).
    #[error("simulate: at t = {} s the run left the model's domain: {source}", Num(*.t))]
    Diverged {
        /// Simulated time, s.
        t: f64,
        /// What the model rejected.
        source: InputError,
    },
    /// The controller commanded rotor speeds the model refuses (negative or
    /// not finite).
    #[error("simulate: at t = {} s the controller commanded an input the model refuses: {source}", Num(*.t))]
    Command {
        /// Simulated time, s.
        t: f64,
        /// What the model rejected.
        source: InputError,
    },
    /// The scenario passes `theta = 90 deg`, where the Euler-angle model is
    /// singular.
    #[error(
        "simulate: the {scenario} scenario pitches through theta = 90 deg, where an Euler-angle model is singular (gimbal lock): fly it with the quaternion model (quadrotor_quat, quad_x_quat, ...)"
    )]
    SingularScenario {
        /// The scenario.
        scenario: Scenario,
    },
    /// Writing an output file failed.
    #[error("simulate: cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Drawing the plot failed.
    #[error("simulate: cannot draw the plot {path}: {message}")]
    Plot {
        /// The file.
        path: String,
        /// The cause, as plotters put it.
        message: String,
    },
}

/// One recorded instant: time, state and the rotor speeds applied from then on.
/// `N` is the state size: 12 ([`drone_dynamics::state`]) or 13
/// ([`drone_dynamics::quadrotor_quat::state`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize = { state::LEN }, const NU: usize = 4> {
    /// Time, s.
    pub t: f64,
    /// State, in the order of the model's state labels.
    pub x: [f64; N],
    /// Rotor speeds held until the next sample, rev/s.
    pub u: [f64; NU],
}

/// The record of a run: one sample per controller update, and the last state.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory<const N: usize = { state::LEN }, const NU: usize = 4> {
    /// The hover point the controller held.
    pub reference: HoverReference,
    /// The rotor labels `n1, ..., nN`, as the model names them.
    pub rotor_labels: [&'static str; NU],
    /// The samples, in time order; the first is the initial state.
    pub samples: Vec<Sample<N, NU>>,
}

/// Progress of a run, reported at every tenth of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Fraction done, `0.1, 0.2, ..., 1.0`.
    pub fraction: f64,
    /// Simulated time reached, s.
    pub t: f64,
    /// Simulated time in all, s.
    pub duration: f64,
}

impl<const N: usize, const NU: usize> Trajectory<N, NU> {
    /// The last sample (a trajectory always has at least the initial one).
    #[must_use]
    pub fn last(&self) -> Option<&Sample<N, NU>> {
        self.samples.last()
    }

    /// Position error of a sample: distance to the reference point, m.
    #[must_use]
    pub fn position_error(&self, sample: &Sample<N, NU>) -> f64 {
        (0..3)
            .map(|i| (sample.x[i] - self.reference.position[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

impl<const N: usize, const NU: usize> Trajectory<N, NU>
where
    [f64; N]: FlightState,
{
    /// Attitude error of a sample, degrees: the largest of `|phi|`, `|theta|`
    /// and the wrapped heading error (Euler angles, converted from the
    /// quaternion for the 13-state).
    #[must_use]
    pub fn attitude_error_deg(&self, sample: &Sample<N, NU>) -> f64 {
        let x = sample.x.to_euler_state();
        let psi = wrap_angle(x[state::PSI] - self.reference.yaw);
        [x[state::PHI], x[state::THETA], psi]
            .iter()
            .fold(0.0_f64, |m, a| m.max(a.abs()))
            * 180.0
            / PI
    }

    /// The first time after which every sample stays within `position` m and
    /// `attitude_deg` degrees of the reference; `None` if the last one does not.
    #[must_use]
    pub fn settling_time(&self, position: f64, attitude_deg: f64) -> Option<f64> {
        let within = |s: &Sample<N, NU>| {
            self.position_error(s) <= position && self.attitude_error_deg(s) <= attitude_deg
        };
        let mut settled = None;
        for s in self.samples.iter().rev() {
            if !within(s) {
                break;
            }
            settled = Some(s.t);
        }
        settled
    }

    /// [`crate::flip_pitch`] at every sample, unwrapped: past 90 deg
    /// through a flip, about 360 deg after one (rad).
    #[must_use]
    pub fn unwrapped_pitch(&self) -> Vec<f64> {
        unwrapped_pitch(self.samples.iter().map(|s| s.x))
    }
}

impl<const NU: usize> Trajectory<{ quadrotor_quat::state::LEN }, NU> {
    /// The largest `| |q| - 1 |` of the attitude quaternion over the samples
    /// (NaN if a norm is NaN); within [`crate::QUATERNION_NORM_BOUND`] for a
    /// run of [`simulate`].
    #[must_use]
    pub fn max_quaternion_norm_error(&self) -> f64 {
        use quadrotor_quat::state::{Q_W, Q_Z};
        self.samples
            .iter()
            .map(|s| (s.x[Q_W..=Q_Z].iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs())
            .fold(
                0.0,
                |worst: f64, e| if e.is_nan() { e } else { worst.max(e) },
            )
    }
}

/// The model's refusal at time `t`, as the controller's fault (a bad command)
/// or the run's (the state left the domain).
fn refused(t: f64, source: InputError) -> SimError {
    match source {
        InputError::InputNotFinite { .. } | InputError::NegativeRotorSpeed { .. } => {
            SimError::Command { t, source }
        }
        _ => SimError::Diverged { t, source },
    }
}

/// Runs `controller` on `plant` from `x0` towards `reference`: steps of
/// `config.dt` ([`Plant::step`]: RK4, the quaternion renormalised), the
/// command recomputed every controller period and held in between
/// (zero-order hold). The period is that of the controller's
/// [`Controller::design_rate`], else of `config.controller_rate`. `progress`
/// is called at each tenth of the run.
///
/// `N` is the state size: an Euler-angle model flies the 12-state, a
/// quaternion model the 13-state; the controller reads the same layout.
/// `NU` is the rotor count.
pub fn simulate<const N: usize, const NU: usize, P, C>(
    plant: &P,
    controller: &mut C,
    x0: &[f64; N],
    reference: &HoverReference,
    config: &SimConfig<NU>,
    progress: &mut dyn FnMut(Progress),
) -> Result<Trajectory<N, NU>, SimError>
where
    P: Plant<N, NU> + ?Sized,
    C: Controller<N, NU> + ?Sized,
{
    let rate = controller.design_rate().unwrap_or(config.controller_rate);
    let (steps, per_control) = step_counts(config, rate)?;
    let dt = config.dt;
    let duration = steps as f64 * dt;
    let mut samples = Vec::with_capacity(steps / per_control + 2);
    let mut x = *x0;
    let mut u = controller.command(0.0, &x, reference);
    plant.check(&x, &u).map_err(|source| refused(0.0, source))?;
    samples.push(Sample { t: 0.0, x, u });
    let mut next_report = 1;
    for k in 1..=steps {
        let t = k as f64 * dt;
        x = plant
            .step(&x, &u, dt)
            .map_err(|source| refused(t, source))?;
        if k % per_control == 0 || k == steps {
            if k % per_control == 0 {
                u = controller.command(t, &x, reference);
            }
            samples.push(Sample { t, x, u });
        }
        while next_report <= 10 && k * 10 >= next_report * steps {
            progress(Progress {
                fraction: next_report as f64 / 10.0,
                t,
                duration,
            });
            next_report += 1;
        }
    }
    Ok(Trajectory {
        reference: *reference,
        rotor_labels: P::ROTOR_LABELS,
        samples,
    })
}

/// The most integration steps a run may take.
pub const MAX_STEPS: f64 = 1e8;
/// The most samples (controller updates) a run may record.
pub const MAX_SAMPLES: f64 = 1e6;

/// Number of integration steps, and steps per controller period.
fn step_counts<const NU: usize>(
    config: &SimConfig<NU>,
    rate: f64,
) -> Result<(usize, usize), SimError> {
    let SimConfig { duration, dt, .. } = *config;
    let (duration_s, dt_s, rate_hz) = (Num(duration), Num(dt), Num(rate));
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SimError::InvalidConfig(format!(
            "time step must be positive and finite, got {dt_s} s"
        )));
    }
    if !(duration.is_finite() && duration > 0.0) {
        return Err(SimError::InvalidConfig(format!(
            "duration must be positive and finite, got {duration_s} s"
        )));
    }
    let steps = (duration / dt).round();
    if !(1.0..=MAX_STEPS).contains(&steps) {
        return Err(SimError::InvalidConfig(format!(
            "duration {duration_s} s with step {dt_s} s gives {} steps (allowed 1 to {MAX_STEPS:e})",
            Num(steps)
        )));
    }
    if !(rate.is_finite() && rate > 0.0) {
        return Err(SimError::InvalidConfig(format!(
            "controller rate must be positive and finite, got {rate_hz} Hz"
        )));
    }
    let period = 1.0 / rate;
    let per_control = (period / dt).round();
    if per_control < 1.0 || (per_control * dt - period).abs() > 1e-9 * period {
        return Err(SimError::InvalidConfig(format!(
            "controller period 1/{rate_hz} Hz = {} s must be a whole multiple of the time step {dt_s} s",
            Num(period)
        )));
    }
    let samples = steps / per_control;
    if samples > MAX_SAMPLES {
        return Err(SimError::InvalidConfig(format!(
            "duration {duration_s} s at {rate_hz} Hz would record {} samples (at most {MAX_SAMPLES:e}); shorten the run",
            Num(samples)
        )));
    }
    // both checked above to lie in 1..=MAX_STEPS
    Ok((steps as usize, per_control as usize))
}

/// Refuses a scenario the state layout cannot fly (the flip on Euler angles).
fn ensure_flyable<const N: usize>(scenario: Scenario) -> Result<(), SimError>
where
    [f64; N]: FlightState,
{
    if scenario.passes_gimbal_lock() && <[f64; N] as FlightState>::GIMBAL_LOCK {
        return Err(SimError::SingularScenario { scenario });
    }
    Ok(())
}

/// Runs `scenario` with a controller of one's own: its initial state (in the
/// plant's layout, [`FlightState::from_euler_state`]) and hover reference,
/// through [`simulate`]; the result goes to [`crate::write_csv`] and
/// [`crate::plot_svg`] like that of a built-in run. The flip on the 12-state
/// is [`SimError::SingularScenario`].
pub fn run_scenario_with<const N: usize, const NU: usize, P, C>(
    plant: &P,
    controller: &mut C,
    scenario: Scenario,
    config: &SimConfig<NU>,
    progress: &mut dyn FnMut(Progress),
) -> Result<Trajectory<N, NU>, SimError>
where
    P: Plant<N, NU> + ?Sized,
    C: Controller<N, NU> + ?Sized,
    [f64; N]: FlightState,
{
    ensure_flyable::<N>(scenario)?;
    let x0 = <[f64; N] as FlightState>::from_euler_state(&scenario.initial_state());
    simulate(
        plant,
        controller,
        &x0,
        &scenario.reference(),
        config,
        progress,
    )
}

/// Designs the hover LQR for the Euler-angle model `model` (any rotor
/// table) from `config` and runs `scenario` on it. The flip is
/// [`SimError::SingularScenario`]: fly it with [`run_scenario_quaternion`].
pub fn run_scenario<M: Multirotor<{ state::LEN }, NU>, const NU: usize>(
    model: &M,
    scenario: Scenario,
    config: &SimConfig<NU>,
    progress: &mut dyn FnMut(Progress),
) -> Result<Trajectory<{ state::LEN }, NU>, SimError> {
    ensure_flyable::<{ state::LEN }>(scenario)?;
    let mut controller = HoverLqr::new(model, &config.weights, config.controller_rate)?;
    run_scenario_with(model, &mut controller, scenario, config, progress)
}

/// Runs `scenario` on the quaternion model `quat` with the built-in
/// controller: the hover LQR, designed on the Euler-angle model `design`
/// (normally the same airframe: `Quadrotor::new(*quat.params())` for
/// `QuadrotorQuat`; another one flies a model mismatch) and fed the
/// quaternion state converted to Euler angles; for the flip, [`FlipManeuver`]
/// around it.
pub fn run_scenario_quaternion<Q, E, const NU: usize>(
    quat: &Q,
    design: &E,
    scenario: Scenario,
    config: &SimConfig<NU>,
    progress: &mut dyn FnMut(Progress),
) -> Result<Trajectory<{ quadrotor_quat::state::LEN }, NU>, SimError>
where
    Q: Multirotor<{ quadrotor_quat::state::LEN }, NU>,
    E: Multirotor<{ state::LEN }, NU>,
{
    let lqr = HoverLqr::new(design, &config.weights, config.controller_rate)?;
    match scenario {
        Scenario::Flip => run_scenario_with(
            quat,
            &mut FlipManeuver::new(lqr),
            scenario,
            config,
            progress,
        ),
        Scenario::HoverRecovery | Scenario::Step => {
            let mut lqr = lqr;
            run_scenario_with(quat, &mut lqr, scenario, config, progress)
        }
    }
}
