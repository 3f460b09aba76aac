//! The hover MPC: TinyMPC (ADMM with a cached LQR) on the [`HoverModel`],
//! the rotor speeds boxed in `[0, n_max]`.

use crate::hover_model::{HoverModel, HoverModelError, hover_model};
use crate::solver::{HoverSolver, SolverDesign};
use drone_dynamics::nalgebra as na;
use drone_dynamics::{Multirotor, Num, state};
use dronegen_control::{
    DareOptions, HoverReference, LqrWeights, RiccatiError, Trim, dlqr, hover_deviation,
};
use dronegen_sim::Controller;

/// What the MPC is designed with, besides the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcSettings<const NU: usize = 4> {
    /// Controller rate, Hz: the model's step is one period.
    pub rate: f64,
    /// Stage costs `Q`, `R` (the hover LQR's, so the two compare).
    pub weights: LqrWeights<NU>,
    /// The thrust of all rotors at the speed limit over the weight: the
    /// limit is `n_max = sqrt(thrust_to_weight) n_h` (thrust ~ n^2), `n_h`
    /// the largest hover speed of the trim.
    pub thrust_to_weight: f64,
    /// ADMM penalty `rho`, (rev/s)^-2 like `R`.
    pub rho: f64,
    /// ADMM iterations per solve, at most.
    pub max_iterations: usize,
    /// Primal and dual residual tolerance, rev/s.
    pub tolerance: f64,
}

impl<const NU: usize> Default for MpcSettings<NU> {
    /// 200 Hz (the simulator's default controller rate), the LQR's default
    /// weights, thrust-to-weight 1.4, `rho = 1e-3`, 100 iterations,
    /// 1e-2 rev/s.
    ///
    /// `rho` is a tenth of the LQR's `R` (1e-2): TinyMPC's cached LQR, the
    /// terminal cost, is that of `R + rho I`, so a small `rho` keeps the
    /// unconstrained MPC close to the LQR (the step's peak rotor speed 1.21
    /// `n_h` against the LQR's 1.20; `rho = R` gives 1.24); on the bound it
    /// needs at most about 80 iterations, against 20 for `rho = R`.
    ///
    /// Thrust-to-weight 1.4 (`n_max = 1.18 n_h`, 85.7 rev/s on the default
    /// airframe) is a heavily loaded vehicle: the project states no motor
    /// limit, and with this one the `step` scenario's climb meets the bound
    /// (the LQR peaks about 1.2 `n_h` there), which is what the box is for.
    fn default() -> Self {
        Self {
            rate: 200.0,
            weights: LqrWeights::default(),
            thrust_to_weight: 1.4,
            rho: 1e-3,
            max_iterations: 100,
            tolerance: 1e-2,
        }
    }
}

/// Why the MPC could not be designed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MpcError {
    /// A setting is out of range.
    #[error("MPC: {name} must be {requirement}, got {}", Num(*.value))]
    Setting {
        /// The setting.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The value.
        value: f64,
    },
    /// The prediction model could not be built.
    #[error("{0}")]
    Model(#[from] HoverModelError),
    /// The LQR of the hover model (`Q`, `R + rho I`) has no stabilizing solution.
    #[error("MPC: {0}")]
    Riccati(#[from] RiccatiError),
    /// TinyMPC refused the cached LQR (not invertible or not finite).
    #[error("MPC: TinyMPC could not cache the LQR of the hover model: {0:?}")]
    Policy(tinympc_rs::Error),
}

/// What the solves did so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MpcStats {
    /// Solves (controller periods).
    pub solves: usize,
    /// ADMM iterations, summed over the solves.
    pub iterations: usize,
    /// The most iterations of one solve.
    pub max_iterations: usize,
    /// Solves stopped at the iteration limit before the tolerances.
    pub unconverged: usize,
    /// Solves whose command has a rotor on the box's bound (within 1e-3 rev/s).
    pub on_bound: usize,
    /// The largest distance of the solver's first input beyond the box,
    /// rev/s, before the command is clamped into it (ADMM's primal iterate
    /// meets the box only at convergence).
    pub max_violation: f64,
}

/// TinyMPC hover controller of a vehicle with `NU` rotors on the Euler-angle
/// state: it regulates the [`hover_deviation`] to zero over
/// [`crate::HORIZON`] periods, rotor speeds within `[0, n_max]`. The solver
/// and its box (the slack and dual variables, shifted by one period) persist
/// between calls: each solve is warm-started from the last.
pub struct HoverMpc<const NU: usize = 4> {
    model: HoverModel<NU>,
    rate: f64,
    max_rotor_speed: f64,
    design: SolverDesign<NU>,
    solver: HoverSolver<NU>,
    stats: MpcStats,
}

impl<const NU: usize> core::fmt::Debug for HoverMpc<NU> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("HoverMpc")
            .field("rate", &self.rate)
            .field("max_rotor_speed", &self.max_rotor_speed)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), MpcError> {
    if ok {
        Ok(())
    } else {
        Err(MpcError::Setting {
            name,
            requirement,
            value,
        })
    }
}

/// `value` as TinyMPC's scalar.
#[allow(clippy::cast_possible_truncation, reason = "f32 is TinyMPC's scalar")]
fn single(value: f64) -> f32 {
    value as f32
}

/// How many value iterations of the Riccati equation TinyMPC needs to cache
/// the LQR in `f32` (it iterates from `P = Q`, a fixed count). The error of
/// the iteration decays like the square of the closed loop's spectral radius
/// per step, so the `f64` DARE of the same model says how many: twice the
/// steps that take it below f32's epsilon (1860 for the slowest hover mode
/// at 200 Hz, about 9 per Hz).
fn riccati_iterations<const NU: usize>(
    hover: &HoverModel<NU>,
    settings: &MpcSettings<NU>,
) -> Result<usize, MpcError> {
    let a = na::SMatrix::<f64, 12, 12>::from_fn(|r, c| f64::from(hover.a[c][r]));
    let b = na::SMatrix::<f64, 12, NU>::from_fn(|r, c| f64::from(hover.b[c][r]));
    let q = na::SMatrix::<f64, 12, 12>::from_diagonal(&na::SVector::from(settings.weights.state));
    let r = na::SMatrix::<f64, NU, NU>::from_diagonal(&na::SVector::from(
        settings.weights.input.map(|w| w + settings.rho),
    ));
    let lqr = dlqr(&a, &b, &q, &r, &DareOptions::default())?;
    let steps = f64::from(f32::EPSILON).ln() / (2.0 * lqr.spectral_radius.ln());
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a positive count, clamped"
    )]
    Ok((2.0 * steps).ceil().clamp(100.0, 1e6) as usize)
}

impl<const NU: usize> HoverMpc<NU> {
    /// Designs the MPC for the Euler-angle model `model`.
    pub fn new<M>(model: &M, settings: &MpcSettings<NU>) -> Result<Self, MpcError>
    where
        M: Multirotor<{ state::LEN }, NU>,
    {
        let s = settings;
        let finite_positive = |v: f64| v.is_finite() && v > 0.0;
        check(
            "rate",
            s.rate,
            finite_positive(s.rate),
            "positive and finite",
        )?;
        check(
            "thrust_to_weight",
            s.thrust_to_weight,
            s.thrust_to_weight.is_finite() && s.thrust_to_weight > 1.0,
            "finite and above 1 (room to climb)",
        )?;
        check("rho", s.rho, finite_positive(s.rho), "positive and finite")?;
        check(
            "tolerance",
            s.tolerance,
            finite_positive(s.tolerance),
            "positive and finite",
        )?;
        #[allow(clippy::cast_precision_loss, reason = "an iteration count")]
        let iterations = s.max_iterations as f64;
        check(
            "max_iterations",
            iterations,
            s.max_iterations > 0,
            "at least 1",
        )?;
        for (i, w) in s.weights.state.iter().enumerate() {
            check(
                state::LABELS[i],
                *w,
                w.is_finite() && *w >= 0.0,
                "a non-negative weight",
            )?;
        }
        for (i, w) in s.weights.input.iter().enumerate() {
            check(
                M::ROTOR_LABELS[i],
                *w,
                finite_positive(*w),
                "a positive weight",
            )?;
        }

        let hover = hover_model(model, 1.0 / s.rate)?;
        // TinyMPC caches the LQR of `Q + rho I`, `R + rho I`: the `rho I` on
        // `R` is ADMM's penalty on the boxed input, but the state has no
        // constraint here, so `Q - rho I` makes the state cost exactly `Q`.
        let rho = single(s.rho);
        let hover_speed = hover.trim.u.iter().fold(0.0_f64, |m, n| m.max(*n));
        let max_rotor_speed = s.thrust_to_weight.sqrt() * hover_speed;
        let design = SolverDesign {
            a: hover.a,
            b: hover.b,
            q: s.weights.state.map(|w| single(w) - rho),
            r: s.weights.input.map(single),
            rho,
            riccati_iterations: riccati_iterations(&hover, s)?,
            lower: hover.trim.u.map(|n| single(-n)),
            upper: hover.trim.u.map(|n| single(max_rotor_speed - n)),
            max_iterations: s.max_iterations,
            tolerance: single(s.tolerance),
        };
        let solver = HoverSolver::new(&design).map_err(MpcError::Policy)?;
        Ok(Self {
            model: hover,
            rate: s.rate,
            max_rotor_speed,
            design,
            solver,
            stats: MpcStats::default(),
        })
    }

    /// What the per-period solve runs on ([`HoverSolver::new`]): the
    /// flight code's share of the design, in `f32`.
    #[must_use]
    pub fn design(&self) -> &SolverDesign<NU> {
        &self.design
    }

    /// The prediction model (trim, `A`, `B`).
    #[must_use]
    pub fn model(&self) -> &HoverModel<NU> {
        &self.model
    }

    /// The hover trim it regulates about.
    #[must_use]
    pub fn trim(&self) -> &Trim<NU> {
        &self.model.trim
    }

    /// Controller rate, Hz.
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The rotor speed limit `n_max`, rev/s (the box is `[0, n_max]`).
    #[must_use]
    pub fn max_rotor_speed(&self) -> f64 {
        self.max_rotor_speed
    }

    /// What the solves did so far.
    #[must_use]
    pub fn stats(&self) -> &MpcStats {
        &self.stats
    }

    /// One solve from the Euler-angle state `x` towards `reference`: the
    /// rotor speeds of the plan's first input, clamped into `[0, n_max]`
    /// (rev/s). A NaN state gives a NaN command, for the model to refuse.
    pub fn control(&mut self, x: &[f64; 12], reference: &HoverReference) -> [f64; NU] {
        let dx = hover_deviation(&self.model.trim.x, x, reference);
        let solve = self.solver.solve(dx.map(single));
        let (du, iterations) = (solve.du, solve.iterations);
        let stats = &mut self.stats;
        stats.solves += 1;
        stats.iterations += iterations;
        stats.max_iterations = stats.max_iterations.max(iterations);
        if !solve.converged {
            stats.unconverged += 1;
        }
        let n_max = self.max_rotor_speed;
        let mut on_bound = false;
        let command = core::array::from_fn(|i| {
            let n = self.model.trim.u[i] + f64::from(du[i]);
            if n.is_nan() {
                return n;
            }
            let violation = (-n).max(n - n_max);
            stats.max_violation = stats.max_violation.max(violation);
            let clamped = n.clamp(0.0, n_max);
            on_bound |= clamped < 1e-3 || clamped > n_max - 1e-3;
            clamped
        });
        if on_bound {
            stats.on_bound += 1;
        }
        command
    }
}

impl<const NU: usize> Controller<12, NU> for HoverMpc<NU> {
    fn command(&mut self, _t: f64, x: &[f64; 12], reference: &HoverReference) -> [f64; NU] {
        self.control(x, reference)
    }

    fn design_rate(&self) -> Option<f64> {
        Some(self.rate)
    }
}
