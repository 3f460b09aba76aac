//! The model types' discrete-time step: one RK4 step `x_next = step(x, u, dt)`
//! with its Jacobians `F = d x_next / dx` and `G = d x_next / du`
//! (docs/model.md "Discrete step"), and the [`DiscreteModel`] trait for code
//! generic over models.
//!
//! The step is composed at run time from the generated `dynamics_and_jacobians`
//! by the chain rule through the four stages ([`crate::discrete`]). The
//! derivation also exports the same step derived in CasADi
//! (`quadrotor::step`, `quadrotor::step_and_jacobians`); both are exact to
//! rounding (they agree to 1e-12 per column, `tests/tests/suite/step.rs`), and the
//! composition is about twice as fast (`crates/bench`, groups `step` and
//! `step_x`; docs/performance.md): the derived function is one straight line
//! of about 9500 scalar operations, larger than the instruction cache, where
//! the composition runs the small fused `dynamics_and_jacobians` four times
//! and the chain rule as dense column operations the compiler vectorizes.
//! So the composition is what the methods call, and a model gets its step
//! from one line at the end of this file.

use nalgebra::{SMatrix, SVector};

use super::discrete;
use super::model::DynamicsModel;
use super::scalar::{Real, wide};
use super::{Quadrotor, QuadrotorQuat, RigidBody, quadrotor, quadrotor_quat, rigid_body};
use crate::error::InputError;

/// Checks a step length: finite and positive.
pub fn check_step_length(dt: Real) -> Result<(), InputError> {
    if !dt.is_finite() {
        Err(InputError::StepLengthNotFinite { dt: wide(dt) })
    } else if dt <= 0.0 {
        Err(InputError::StepLengthNotPositive { dt: wide(dt) })
    } else {
        Ok(())
    }
}

/// What every model type with a discrete step offers, for code generic over
/// models (the CLI's `dronegen step`): the arrays of one model as associated
/// types, and the step functions on them.
pub trait DiscreteModel: DynamicsModel {
    /// The state, `[f64; NX]`.
    type State: Copy + AsRef<[Real]> + for<'a> TryFrom<&'a [Real]>;
    /// The input, `[f64; NU]`.
    type Input: Copy + AsRef<[Real]> + for<'a> TryFrom<&'a [Real]>;
    /// `F = d x_next / dx`, flat column-major `[f64; NX * NX]` (`F[row + NX * col]`).
    type StateJacobian: Copy + AsRef<[Real]>;
    /// `G = d x_next / du`, flat column-major `[f64; NX * NU]` (`G[row + NX * col]`).
    type InputJacobian: Copy + AsRef<[Real]>;
    /// State labels, in state order.
    const STATE_LABELS: &'static [&'static str];
    /// Input labels, in input order.
    const INPUT_LABELS: &'static [&'static str];
    /// One RK4 step of length `dt` (s), the input held: `x_next`.
    fn step(&self, x: &Self::State, u: &Self::Input, dt: Real) -> Self::State;
    /// `(x_next, F, G)` of one RK4 step.
    fn step_and_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
        dt: Real,
    ) -> (Self::State, Self::StateJacobian, Self::InputJacobian);
    /// [`DiscreteModel::step`] after checking `dt`, `x` and `u`.
    fn checked_step(
        &self,
        x: &Self::State,
        u: &Self::Input,
        dt: Real,
    ) -> Result<Self::State, InputError>;
    /// [`DiscreteModel::step_and_jacobians`] after checking `dt`, `x` and `u`.
    #[allow(
        clippy::type_complexity,
        reason = "the triple is the API: x_next, F, G"
    )]
    fn checked_step_and_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
        dt: Real,
    ) -> Result<(Self::State, Self::StateJacobian, Self::InputJacobian), InputError>;
}

/// The step methods and the [`DiscreteModel`] impl of a model type made by
/// `model_type!` (its `dynamics`, `dynamics_and_jacobians` and `check`), whose
/// generated module is `$module` with the state vector `$state` and the input
/// vector `$input`.
macro_rules! discrete_step {
    ($name:ident, $module:ident, state = $state:ident, input = $input:ident) => {
        impl $name {
            /// One classical RK4 step of length `dt` (s) with the input `u`
            /// held: `x_next = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)` over
            /// [`Self::dynamics`], in state order. Unchecked, like
            /// [`Self::dynamics`]; see [`Self::checked_step`].
            #[inline]
            #[must_use]
            pub fn step(
                &self,
                x: &[Real; $module::$state::LEN],
                u: &[Real; $module::$input::LEN],
                dt: Real,
            ) -> [Real; $module::$state::LEN] {
                discrete::rk4_step(|x| self.dynamics(x, u), x, dt)
            }

            /// `(x_next, F, G)` of one RK4 step: `F = d x_next / dx`
            /// (NX x NX) and `G = d x_next / du` (NX x NU), flat column-major
            /// (`F[row + NX * col]`), exact to rounding: the chain rule
            /// through the four stages of [`Self::dynamics_and_jacobians`].
            #[inline]
            #[must_use]
            pub fn step_and_jacobians(
                &self,
                x: &[Real; $module::$state::LEN],
                u: &[Real; $module::$input::LEN],
                dt: Real,
            ) -> (
                [Real; $module::$state::LEN],
                [Real; $module::$state::LEN * $module::$state::LEN],
                [Real; $module::$state::LEN * $module::$input::LEN],
            ) {
                discrete::rk4_step_and_jacobians(|x| self.dynamics_and_jacobians(x, u), x, dt)
            }

            /// Checks a step's arguments: `dt` finite and positive
            /// ([`check_step_length`]), then `x` and `u` as [`Self::check`] does.
            pub fn check_step(
                x: &[Real; $module::$state::LEN],
                u: &[Real; $module::$input::LEN],
                dt: Real,
            ) -> Result<(), InputError> {
                check_step_length(dt)?;
                Self::check(x, u)
            }

            /// [`Self::step`] after [`Self::check_step`].
            pub fn checked_step(
                &self,
                x: &[Real; $module::$state::LEN],
                u: &[Real; $module::$input::LEN],
                dt: Real,
            ) -> Result<[Real; $module::$state::LEN], InputError> {
                Self::check_step(x, u, dt)?;
                Ok(self.step(x, u, dt))
            }

            /// [`Self::step_and_jacobians`] after [`Self::check_step`].
            pub fn checked_step_and_jacobians(
                &self,
                x: &[Real; $module::$state::LEN],
                u: &[Real; $module::$input::LEN],
                dt: Real,
            ) -> Result<
                (
                    [Real; $module::$state::LEN],
                    [Real; $module::$state::LEN * $module::$state::LEN],
                    [Real; $module::$state::LEN * $module::$input::LEN],
                ),
                InputError,
            > {
                Self::check_step(x, u, dt)?;
                Ok(self.step_and_jacobians(x, u, dt))
            }

            /// [`Self::step_and_jacobians`] on nalgebra vectors: `(x_next, F, G)`.
            #[must_use]
            pub fn step_and_jacobian_matrices(
                &self,
                x: &SVector<Real, { $module::$state::LEN }>,
                u: &SVector<Real, { $module::$input::LEN }>,
                dt: Real,
            ) -> (
                SVector<Real, { $module::$state::LEN }>,
                SMatrix<Real, { $module::$state::LEN }, { $module::$state::LEN }>,
                SMatrix<Real, { $module::$state::LEN }, { $module::$input::LEN }>,
            ) {
                let (x_next, f, g) = self.step_and_jacobians(&(*x).into(), &(*u).into(), dt);
                // Both sides are column-major, so the flat arrays are the storage.
                (
                    SVector::from(x_next),
                    SMatrix::from_column_slice(&f),
                    SMatrix::from_column_slice(&g),
                )
            }
        }

        impl DiscreteModel for $name {
            type State = [Real; $module::$state::LEN];
            type Input = [Real; $module::$input::LEN];
            type StateJacobian = [Real; $module::$state::LEN * $module::$state::LEN];
            type InputJacobian = [Real; $module::$state::LEN * $module::$input::LEN];
            const STATE_LABELS: &'static [&'static str] = &$module::$state::LABELS;
            const INPUT_LABELS: &'static [&'static str] = &$module::$input::LABELS;

            fn step(&self, x: &Self::State, u: &Self::Input, dt: Real) -> Self::State {
                Self::step(self, x, u, dt)
            }

            fn step_and_jacobians(
                &self,
                x: &Self::State,
                u: &Self::Input,
                dt: Real,
            ) -> (Self::State, Self::StateJacobian, Self::InputJacobian) {
                Self::step_and_jacobians(self, x, u, dt)
            }

            fn checked_step(
                &self,
                x: &Self::State,
                u: &Self::Input,
                dt: Real,
            ) -> Result<Self::State, InputError> {
                Self::checked_step(self, x, u, dt)
            }

            fn checked_step_and_jacobians(
                &self,
                x: &Self::State,
                u: &Self::Input,
                dt: Real,
            ) -> Result<(Self::State, Self::StateJacobian, Self::InputJacobian), InputError> {
                Self::checked_step_and_jacobians(self, x, u, dt)
            }
        }
    };
}

// One line per model type.
discrete_step!(Quadrotor, quadrotor, state = state, input = rotor);
discrete_step!(QuadrotorQuat, quadrotor_quat, state = state, input = rotor);
discrete_step!(RigidBody, rigid_body, state = state, input = wrench);

/// The steps of an airframe's two model types ([`for_each_airframe`]).
// unused when no airframe is compiled in
#[allow(unused_macros)]
macro_rules! airframe_steps {
    ($module:ident, $quat_module:ident, $euler:ident, $quat:ident, $params:ident) => {
        use super::model::{$euler, $quat};
        use super::{$module, $quat_module};
        discrete_step!($euler, $module, state = state, input = rotor);
        discrete_step!($quat, $quat_module, state = state, input = rotor);
    };
}

for_each_airframe!(airframe_steps);
