//! Closed-loop runs: the integrator, the controller at its own rate, the record.

use crate::integrate::rk4_step;
use crate::scenario::Scenario;
use core::f64::consts::PI;
use drone_dynamics::{InputError, Num, Quadrotor, state};
use dronegen_control::{ControllerError, HoverLqr, HoverReference, LqrWeights, wrap_angle};

/// Settings of a closed-loop run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Simulated time, s (rounded to a whole number of integration steps).
    pub duration: f64,
    /// Integration step, s.
    pub dt: f64,
    /// Controller rate, Hz; its period must be a whole number of steps `dt`.
    pub controller_rate: f64,
    /// LQR weights of the hover controller.
    pub weights: LqrWeights,
}

impl Default for SimConfig {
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// State, in the order of [`drone_dynamics::state`].
    pub x: [f64; 12],
    /// Rotor speeds held until the next sample, rev/s.
    pub u: [f64; 4],
}

/// The record of a run: one sample per controller update, and the last state.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The hover point the controller held.
    pub reference: HoverReference,
    /// The samples, in time order; the first is the initial state.
    pub samples: Vec<Sample>,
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

impl Trajectory {
    /// The last sample (a trajectory always has at least the initial one).
    #[must_use]
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }

    /// Attitude error of a sample, degrees: the largest of `|phi|`, `|theta|`
    /// and the wrapped heading error.
    #[must_use]
    pub fn attitude_error_deg(&self, sample: &Sample) -> f64 {
        let x = &sample.x;
        let psi = wrap_angle(x[state::PSI] - self.reference.yaw);
        [x[state::PHI], x[state::THETA], psi]
            .iter()
            .fold(0.0_f64, |m, a| m.max(a.abs()))
            * 180.0
            / PI
    }

    /// Position error of a sample: distance to the reference point, m.
    #[must_use]
    pub fn position_error(&self, sample: &Sample) -> f64 {
        (0..3)
            .map(|i| (sample.x[i] - self.reference.position[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// The first time after which every sample stays within `position` m and
    /// `attitude_deg` degrees of the reference; `None` if the last one does not.
    #[must_use]
    pub fn settling_time(&self, position: f64, attitude_deg: f64) -> Option<f64> {
        let within = |s: &Sample| {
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
}

/// Runs `controller` on `quad` from `x0` towards `reference`: RK4 steps of
/// `config.dt`, the control recomputed every controller period and held in
/// between (zero-order hold). `progress` is called at each tenth of the run.
pub fn simulate(
    quad: &Quadrotor,
    controller: &HoverLqr,
    x0: &[f64; 12],
    reference: &HoverReference,
    config: &SimConfig,
    progress: &mut dyn FnMut(Progress),
) -> Result<Trajectory, SimError> {
    let (steps, per_control) = step_counts(config, controller.rate())?;
    Quadrotor::check(x0, &controller.trim().u)
        .map_err(|source| SimError::Diverged { t: 0.0, source })?;
    let dt = config.dt;
    let duration = steps as f64 * dt;
    let mut samples = Vec::with_capacity(steps / per_control + 2);
    let mut x = *x0;
    let mut u = controller.control(&x, reference);
    samples.push(Sample { t: 0.0, x, u });
    let mut next_report = 1;
    for k in 1..=steps {
        x = rk4_step(quad, &x, &u, dt).map_err(|source| SimError::Diverged {
            t: k as f64 * dt,
            source,
        })?;
        let t = k as f64 * dt;
        if k % per_control == 0 || k == steps {
            if k % per_control == 0 {
                u = controller.control(&x, reference);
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
        samples,
    })
}

/// The most integration steps a run may take.
pub const MAX_STEPS: f64 = 1e8;
/// The most samples (controller updates) a run may record.
pub const MAX_SAMPLES: f64 = 1e6;

/// Number of integration steps, and steps per controller period.
fn step_counts(config: &SimConfig, rate: f64) -> Result<(usize, usize), SimError> {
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

/// Designs the hover controller for `quad` from `config` and runs `scenario`.
pub fn run_scenario(
    quad: &Quadrotor,
    scenario: Scenario,
    config: &SimConfig,
    progress: &mut dyn FnMut(Progress),
) -> Result<Trajectory, SimError> {
    let controller = HoverLqr::new(quad, &config.weights, config.controller_rate)?;
    simulate(
        quad,
        &controller,
        &scenario.initial_state(),
        &scenario.reference(),
        config,
        progress,
    )
}
