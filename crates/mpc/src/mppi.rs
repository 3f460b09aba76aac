//! Model predictive path integral control (MPPI) on the generated model's
//! batch RK4 step: every period, `K` rotor-speed sequences of `H` steps are
//! sampled around the warm-started plan, rolled out at once
//! (`Model::step_batch`, one call per step of the horizon over all `K`
//! samples), weighed by `exp(-(cost - min cost) / lambda)`, and the weighted
//! plan's first input is applied; the plan shifts by one period.
//!
//! The stage cost is the hover LQR's quadratic form on the
//! [`hover_deviation`] (the position error in the heading frame, the wrapped
//! heading error) and on the rotor speeds' deviation from hover, each
//! weight per state entry; the terminal cost is `TERMINAL` times the last
//! stage's. Rotor speeds are clipped to `[0, n_max]`, the TinyMPC
//! controller's box (`n_max = sqrt(thrust_to_weight) n_h`). docs/mpc.md has
//! the design and the measured behaviour.

use drone_dynamics::{Multirotor, Num, state};
use dronegen_control::{HoverReference, Trim, hover_deviation, hover_trim};
use dronegen_sim::Controller;
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, StandardNormal};

/// The terminal cost over the stage cost, at the horizon's last state.
const TERMINAL: f64 = 10.0;

/// What MPPI is designed with, besides the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MppiSettings {
    /// Sampled input sequences per period, `K`.
    pub samples: usize,
    /// Steps of the horizon, `H`, each one period long.
    pub horizon: usize,
    /// Controller rate, Hz: the period is the rollouts' step.
    pub rate: f64,
    /// Standard deviation of the sampled rotor speeds, as a fraction of
    /// each rotor's hover speed.
    pub noise: f64,
    /// Temperature `lambda` of the weights, in units of the cost.
    pub temperature: f64,
    /// Stage-cost weights of the hover deviation, per state entry
    /// ([`state`] order: position, Euler angles, body velocity, rates).
    pub state_weights: [f64; state::LEN],
    /// Stage-cost weight of the rotor speeds' deviation from hover,
    /// relative to the hover speed squared.
    pub input_weight: f64,
    /// The thrust of all rotors at the speed limit over the weight (the
    /// limit is `sqrt(thrust_to_weight) n_h`), as the TinyMPC controller's.
    pub thrust_to_weight: f64,
    /// The seed of the sampling noise (runs are reproducible).
    pub seed: u64,
}

impl Default for MppiSettings {
    /// `K = 1024`, `H = 25` at 50 Hz (a 0.5 s horizon), noise 4 % of hover,
    /// `lambda = 1`, the weights below, thrust-to-weight 1.4.
    ///
    /// The heading weight (200) is ten times the roll and pitch weights:
    /// the yaw moment is the rotors' drag torque, weak against the thrust
    /// moments, and a lighter heading weight leaves the heading drifting
    /// for seconds after the roll and pitch have settled.
    fn default() -> Self {
        Self {
            samples: 1024,
            horizon: 25,
            rate: 50.0,
            noise: 0.04,
            temperature: 1.0,
            state_weights: [
                40.0, 40.0, 40.0, 20.0, 20.0, 200.0, 4.0, 4.0, 4.0, 1.0, 1.0, 10.0,
            ],
            input_weight: 0.5,
            thrust_to_weight: 1.4,
            seed: 0x6d70_7069,
        }
    }
}

/// Why MPPI could not be designed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MppiError {
    /// A setting is out of range.
    #[error("MPPI: {name} must be {requirement}, got {}", Num(*.value))]
    Setting {
        /// The setting.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The value.
        value: f64,
    },
    /// The model has no hover trim to sample around.
    #[error("MPPI: {0}")]
    Trim(#[from] dronegen_control::TrimError),
}

/// What the periods did so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MppiStats {
    /// Periods (commands).
    pub periods: usize,
    /// Periods whose rollouts the model refused (a sampled state beyond the
    /// Euler angles' range): the plan was shifted without an update.
    pub refused: usize,
}

/// The stage cost of `x` with `u` held: the weighted squares of the hover
/// deviation and of the rotor speeds' deviation from hover.
fn stage_cost<const NU: usize>(
    trim: &Trim<NU>,
    settings: &MppiSettings,
    input_weights: &[f64; NU],
    x: &[f64; state::LEN],
    u: &[f64; NU],
    reference: &HoverReference,
) -> f64 {
    let dx = hover_deviation(&trim.x, x, reference);
    let state: f64 = dx
        .iter()
        .zip(&settings.state_weights)
        .map(|(d, w)| w * d * d)
        .sum();
    let input: f64 = u
        .iter()
        .zip(&trim.u)
        .zip(input_weights)
        .map(|((n, h), w)| w * (n - h) * (n - h))
        .sum();
    state + input
}

/// MPPI for a vehicle with `NU` rotors on the Euler-angle model `M`.
#[derive(Debug)]
pub struct Mppi<M, const NU: usize> {
    model: M,
    settings: MppiSettings,
    trim: Trim<NU>,
    max_rotor_speed: f64,
    sigma: [f64; NU],
    input_weights: [f64; NU],
    rng: SmallRng,
    /// The plan: one input per step of the horizon.
    plan: Vec<[f64; NU]>,
    /// The sampled inputs, step after step: `inputs[t * K + k]`.
    inputs: Vec<[f64; NU]>,
    states: Vec<[f64; state::LEN]>,
    next: Vec<[f64; state::LEN]>,
    costs: Vec<f64>,
    stats: MppiStats,
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), MppiError> {
    if ok {
        Ok(())
    } else {
        Err(MppiError::Setting {
            name,
            requirement,
            value,
        })
    }
}

impl<M: Multirotor<{ state::LEN }, NU>, const NU: usize> Mppi<M, NU> {
    /// Designs MPPI for the Euler-angle model `model`, sampling around its
    /// hover trim.
    ///
    /// # Errors
    ///
    /// [`MppiError`]: a setting out of range, or no hover trim.
    #[allow(clippy::cast_precision_loss, reason = "counts far below 2^52")]
    pub fn new(model: &M, settings: &MppiSettings) -> Result<Self, MppiError> {
        let s = settings;
        let positive = |v: f64| v.is_finite() && v > 0.0;
        check("samples", s.samples as f64, s.samples >= 2, "at least 2")?;
        check("horizon", s.horizon as f64, s.horizon >= 1, "at least 1")?;
        check("rate", s.rate, positive(s.rate), "positive and finite")?;
        check("noise", s.noise, positive(s.noise), "positive and finite")?;
        check(
            "temperature",
            s.temperature,
            positive(s.temperature),
            "positive and finite",
        )?;
        check(
            "input weight",
            s.input_weight,
            s.input_weight.is_finite() && s.input_weight >= 0.0,
            "finite and not negative",
        )?;
        check(
            "thrust_to_weight",
            s.thrust_to_weight,
            s.thrust_to_weight.is_finite() && s.thrust_to_weight > 1.0,
            "above 1 and finite",
        )?;
        for &w in &s.state_weights {
            check(
                "a state weight",
                w,
                w.is_finite() && w >= 0.0,
                "finite and not negative",
            )?;
        }
        let trim = hover_trim(model)?;
        let hover_max = trim.u.iter().copied().fold(0.0, f64::max);
        let (k, h) = (s.samples, s.horizon);
        Ok(Self {
            model: *model,
            settings: *s,
            trim,
            max_rotor_speed: s.thrust_to_weight.sqrt() * hover_max,
            sigma: trim.u.map(|n| s.noise * n),
            input_weights: trim.u.map(|n| s.input_weight / (n * n)),
            rng: SmallRng::seed_from_u64(s.seed),
            plan: vec![trim.u; h],
            inputs: vec![trim.u; h * k],
            states: vec![[0.0; state::LEN]; k],
            next: vec![[0.0; state::LEN]; k],
            costs: vec![0.0; k],
            stats: MppiStats::default(),
        })
    }

    /// The rotor speed limit, rev/s.
    #[must_use]
    pub fn max_rotor_speed(&self) -> f64 {
        self.max_rotor_speed
    }

    /// The settings it was designed with.
    #[must_use]
    pub fn settings(&self) -> &MppiSettings {
        &self.settings
    }

    /// What the periods did so far.
    #[must_use]
    pub fn stats(&self) -> MppiStats {
        self.stats
    }

    /// Samples the inputs around the plan (the first sample is the plan
    /// itself), rolls them out from `x` and returns whether the model took
    /// every rollout; `costs` then holds each sample's cost.
    fn roll_out(&mut self, x: &[f64; state::LEN], reference: &HoverReference) -> bool {
        let (k, dt) = (self.settings.samples, 1.0 / self.settings.rate);
        for (t, step) in self.inputs.chunks_exact_mut(k).enumerate() {
            let planned = self.plan[t];
            step[0] = planned;
            for sample in &mut step[1..] {
                *sample = core::array::from_fn(|i| {
                    let noise: f64 = StandardNormal.sample(&mut self.rng);
                    (planned[i] + self.sigma[i] * noise).clamp(0.0, self.max_rotor_speed)
                });
            }
        }
        self.states.fill(*x);
        self.costs.fill(0.0);
        for t in 0..self.settings.horizon {
            let inputs = &self.inputs[t * k..(t + 1) * k];
            // The model refuses only what it cannot step (gimbal lock, a
            // non-finite state): then this period keeps the shifted plan.
            if self
                .states
                .iter()
                .zip(inputs)
                .any(|(x, u)| M::check(x, u).is_err())
            {
                return false;
            }
            if self
                .model
                .step_batch(&self.states, inputs, dt, &mut self.next)
                .is_err()
            {
                return false;
            }
            core::mem::swap(&mut self.states, &mut self.next);
            let last = t + 1 == self.settings.horizon;
            let weight = if last { 1.0 + TERMINAL } else { 1.0 };
            let stages = self.states.iter().zip(inputs);
            for (cost, (x, u)) in self.costs.iter_mut().zip(stages) {
                *cost += weight
                    * stage_cost(
                        &self.trim,
                        &self.settings,
                        &self.input_weights,
                        x,
                        u,
                        reference,
                    );
            }
        }
        self.costs.iter().all(|c| c.is_finite())
    }

    /// The plan as the samples' average weighed by `exp(-(cost - min) / lambda)`.
    fn update_plan(&mut self) {
        let k = self.settings.samples;
        let least = self.costs.iter().copied().fold(f64::INFINITY, f64::min);
        let lambda = self.settings.temperature;
        for c in &mut self.costs {
            *c = (-(*c - least) / lambda).exp();
        }
        let total: f64 = self.costs.iter().sum();
        for (t, step) in self.inputs.chunks_exact(k).enumerate() {
            let mut sum = [0.0; NU];
            for (weight, u) in self.costs.iter().zip(step) {
                for (s, &n) in sum.iter_mut().zip(u) {
                    *s += weight * n;
                }
            }
            self.plan[t] = sum.map(|s| s / total);
        }
    }
}

impl<M: Multirotor<{ state::LEN }, NU>, const NU: usize> Controller<{ state::LEN }, NU>
    for Mppi<M, NU>
{
    fn command(&mut self, _t: f64, x: &[f64; state::LEN], reference: &HoverReference) -> [f64; NU] {
        self.stats.periods += 1;
        if self.roll_out(x, reference) {
            self.update_plan();
        } else {
            self.stats.refused += 1;
        }
        let u = self.plan[0];
        self.plan.rotate_left(1);
        if let Some(last) = self.plan.last_mut() {
            *last = self.trim.u;
        }
        u
    }

    fn design_rate(&self) -> Option<f64> {
        Some(self.settings.rate)
    }
}
