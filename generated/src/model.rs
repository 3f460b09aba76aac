//! Model types: validated parameters plus the generated functions.
//!
//! Controllers hold a model value and call its methods with `x` and `u` only.
//! `new` is the one place where parameter-only work happens, so moving more of
//! it there (hoisting) changes no caller.

use nalgebra::{SMatrix, SVector};

use super::params::ParameterSet;
use super::scalar::{Real, wide};
use super::{
    QuadrotorParams, RigidBodyParams, math, quadrotor, quadrotor_quat, rigid_body, rotor, state,
};
use crate::error::{InputError, ParamError};

// By path, so that the file is found when this module is compiled as
// `f32::model` too.
#[path = "model/batch.rs"]
mod batch;
pub use batch::BATCH_LANES;

/// Below this `|cos(theta)|` the checked APIs report gimbal lock: `1e-9`
/// in `f64`; `1e-6` in `f32`, where the nearest value to pi/2 has a cosine
/// of `-4.4e-8`.
pub const SINGULAR_COS_THETA: Real = super::scalar::SINGULAR_COS_THETA;

/// What every model type offers regardless of its input size: construction
/// from validated parameters. Lets code be generic over models.
pub trait DynamicsModel: Sized {
    /// The model's parameter set.
    type Params: ParameterSet;
    /// Number of inputs.
    const INPUTS: usize;
    /// Validates the parameters once and builds the model.
    fn new(params: Self::Params) -> Result<Self, ParamError>;
    /// The validated parameters.
    fn params(&self) -> &Self::Params;
}

/// Largest `| |q| - 1 |` the checked APIs of [`QuadrotorQuat`] accept for the
/// attitude quaternion `q = x[3..7]`.
///
/// The model's rotation `R_b^E(q)` is written for `|q| = 1`; off the unit
/// sphere it is off by `(|q|^2 - 1) (R - I)`, so this bound keeps gravity in
/// body axes and the position rate within about `4e-6` (relative) of their
/// values at `q / |q|`: far below what any parameter is known to. An integrator that renormalises
/// after each step stays within a few `1e-16`; the stages inside a step drift by
/// `(h |omega|)^2 / 8` and are evaluated unchecked. A quaternion typed by hand
/// needs about 7 significant digits (or normalising first). `1e-6` in `f64`;
/// `1e-5` in `f32`, whose unit roundoff is `6e-8`: a quaternion normalised
/// in `f32` is within a few of those, a typed one within its 7 digits.
pub const QUATERNION_NORM_TOLERANCE: Real = super::scalar::QUATERNION_NORM_TOLERANCE;

/// Checks the entries of a state for finite values.
fn check_finite_state(x: &[Real], labels: &[&'static str]) -> Result<(), InputError> {
    for (index, (&value, &label)) in x.iter().zip(labels).enumerate() {
        if !value.is_finite() {
            return Err(InputError::StateNotFinite {
                index,
                label,
                value: wide(value),
            });
        }
    }
    Ok(())
}

/// Checks an Euler-angle state for finite values and a defined Euler kinematics.
fn check_euler_state(x: &[Real; state::LEN]) -> Result<(), InputError> {
    check_finite_state(x, &state::LABELS)?;
    let theta = x[state::THETA];
    if math::fabs(math::cos(theta)) < SINGULAR_COS_THETA {
        return Err(InputError::SingularAttitude { theta: wide(theta) });
    }
    Ok(())
}

/// Checks a quaternion state for finite values and a unit quaternion
/// (within [`QUATERNION_NORM_TOLERANCE`]).
fn check_quaternion_state(x: &[Real; quadrotor_quat::state::LEN]) -> Result<(), InputError> {
    use quadrotor_quat::state::{LABELS, Q_W, Q_Z};
    check_finite_state(x, &LABELS)?;
    let norm = math::sqrt(x[Q_W..=Q_Z].iter().map(|v| v * v).sum());
    // The entries are finite, so the norm is a number (infinite on overflow).
    if math::fabs(norm - 1.0) > QUATERNION_NORM_TOLERANCE {
        return Err(InputError::QuaternionNotUnit { norm: wide(norm) });
    }
    Ok(())
}

/// Checks an input vector for finite values.
fn check_finite_input(u: &[Real], labels: &[&'static str]) -> Result<(), InputError> {
    for (index, (&value, &label)) in u.iter().zip(labels).enumerate() {
        if !value.is_finite() {
            return Err(InputError::InputNotFinite {
                index,
                label,
                value: wide(value),
            });
        }
    }
    Ok(())
}

/// The parts shared by the model types; `$check_state` and `$check_input` are the
/// model's own state and input checks.
macro_rules! model_type {
    (
        $(#[$doc:meta])*
        $name:ident, $params:ty, $module:ident, input = $input:ident,
        check_state = $check_state:expr,
        check_input = $check_input:expr
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name {
            params: $params,
            values: [Real; <$params>::LEN],
            // The parameter-only work of each function, done once by `new`.
            dynamics: [Real; $module::DYNAMICS_PREPARED_LEN],
            jacobians: [Real; $module::JACOBIANS_PREPARED_LEN],
            dynamics_and_jacobians: [Real; $module::DYNAMICS_AND_JACOBIANS_PREPARED_LEN],
        }

        impl $name {
            /// Number of inputs.
            pub const INPUTS: usize = { $module::$input::LEN };

            /// Validates the parameters once and does the parameter-only work of
            /// every function (the generated `prepare_*`); every evaluation after
            /// that is unchecked and does only the per-call work.
            pub fn new(params: $params) -> Result<Self, ParamError> {
                params.validate()?;
                let values = params.to_array();
                Ok(Self {
                    params,
                    values,
                    dynamics: $module::prepare_dynamics(&values),
                    jacobians: $module::prepare_jacobians(&values),
                    dynamics_and_jacobians: $module::prepare_dynamics_and_jacobians(&values),
                })
            }

            /// The validated parameters.
            #[must_use]
            pub const fn params(&self) -> &$params {
                &self.params
            }

            /// The parameter array passed to the generated functions.
            #[must_use]
            pub const fn param_array(&self) -> &[Real; <$params>::LEN] {
                &self.values
            }

            /// State derivative `x_dot = f(x, u)`, in state order.
            #[inline]
            #[must_use]
            pub fn dynamics(&self, x: &[Real; $module::state::LEN], u: &[Real; { $module::$input::LEN }]) -> [Real; $module::state::LEN] {
                $module::dynamics_prepared(x, u, &self.dynamics)
            }

            /// `(A, B)` with `A = df/dx` (NX x NX) and `B = df/du` (NX x NU), flat
            /// column-major: `A[row + NX*col]`.
            #[inline]
            #[must_use]
            pub fn jacobians(&self, x: &[Real; $module::state::LEN], u: &[Real; { $module::$input::LEN }]) -> ([Real; $module::JACOBIANS_A_LEN], [Real; $module::JACOBIANS_B_LEN]) {
                $module::jacobians_prepared(x, u, &self.jacobians)
            }

            /// `(f, A, B)` in one pass that shares intermediate terms.
            #[inline]
            #[must_use]
            pub fn dynamics_and_jacobians(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; { $module::$input::LEN }],
            ) -> ([Real; $module::state::LEN], [Real; $module::JACOBIANS_A_LEN], [Real; $module::JACOBIANS_B_LEN]) {
                $module::dynamics_and_jacobians_prepared(x, u, &self.dynamics_and_jacobians)
            }

            /// [`Self::jacobians`] into caller-owned arrays, writing only the
            /// structural non-zeros: zero `a` and `b` once (`[0.0; N]`), then
            /// call this as often as needed; the entries it never writes stay
            /// zero. Cheaper than [`Self::jacobians`], which writes every entry.
            #[inline]
            pub fn jacobians_into(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; { $module::$input::LEN }],
                a: &mut [Real; $module::JACOBIANS_A_LEN],
                b: &mut [Real; $module::JACOBIANS_B_LEN],
            ) {
                $module::jacobians_prepared_into(x, u, &self.jacobians, a, b);
            }

            /// [`Self::dynamics_and_jacobians`] into caller-owned arrays, writing
            /// only the structural non-zeros of `a` and `b` (zero them once; see
            /// [`Self::jacobians_into`]) and every entry of `f`.
            #[inline]
            pub fn dynamics_and_jacobians_into(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; { $module::$input::LEN }],
                f: &mut [Real; $module::state::LEN],
                a: &mut [Real; $module::JACOBIANS_A_LEN],
                b: &mut [Real; $module::JACOBIANS_B_LEN],
            ) {
                $module::dynamics_and_jacobians_prepared_into(x, u, &self.dynamics_and_jacobians, f, a, b);
            }

            /// Checks `x` and `u`: finite values and the model's state and input
            /// rules (see the type's documentation).
            pub fn check(x: &[Real; $module::state::LEN], u: &[Real; { $module::$input::LEN }]) -> Result<(), InputError> {
                let check_state: fn(&[Real; $module::state::LEN]) -> Result<(), InputError> = $check_state;
                check_state(x)?;
                check_finite_input(u, &$module::$input::LABELS)?;
                let check_input: fn(&[Real; { $module::$input::LEN }]) -> Result<(), InputError> = $check_input;
                check_input(u)
            }

            /// [`Self::dynamics`] after [`Self::check`].
            pub fn checked_dynamics(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; { $module::$input::LEN }],
            ) -> Result<[Real; $module::state::LEN], InputError> {
                Self::check(x, u)?;
                Ok(self.dynamics(x, u))
            }

            /// [`Self::jacobians`] after [`Self::check`].
            pub fn checked_jacobians(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; { $module::$input::LEN }],
            ) -> Result<([Real; $module::JACOBIANS_A_LEN], [Real; $module::JACOBIANS_B_LEN]), InputError> {
                Self::check(x, u)?;
                Ok(self.jacobians(x, u))
            }

            /// [`Self::dynamics_and_jacobians`] after [`Self::check`].
            pub fn checked_dynamics_and_jacobians(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; { $module::$input::LEN }],
            ) -> Result<([Real; $module::state::LEN], [Real; $module::JACOBIANS_A_LEN], [Real; $module::JACOBIANS_B_LEN]), InputError> {
                Self::check(x, u)?;
                Ok(self.dynamics_and_jacobians(x, u))
            }

            /// [`Self::dynamics`] on nalgebra vectors.
            #[must_use]
            pub fn dynamics_vector(
                &self,
                x: &SVector<Real, { $module::state::LEN }>,
                u: &SVector<Real, { $module::$input::LEN }>,
            ) -> SVector<Real, { $module::state::LEN }> {
                SVector::from(self.dynamics(&(*x).into(), &(*u).into()))
            }

            /// [`Self::jacobians`] as nalgebra matrices `(A, B)`.
            #[must_use]
            pub fn jacobian_matrices(
                &self,
                x: &SVector<Real, { $module::state::LEN }>,
                u: &SVector<Real, { $module::$input::LEN }>,
            ) -> (SMatrix<Real, { $module::state::LEN }, { $module::state::LEN }>, SMatrix<Real, { $module::state::LEN }, { $module::$input::LEN }>) {
                let (a, b) = self.jacobians(&(*x).into(), &(*u).into());
                // Both sides are column-major, so the flat arrays are the storage.
                (SMatrix::from_column_slice(&a), SMatrix::from_column_slice(&b))
            }
        }

        impl DynamicsModel for $name {
            type Params = $params;
            const INPUTS: usize = { $module::$input::LEN };

            fn new(params: $params) -> Result<Self, ParamError> {
                Self::new(params)
            }

            fn params(&self) -> &$params {
                Self::params(self)
            }
        }
    };
}

/// Rotor speeds must not be negative; `labels` name them in the error.
fn check_speeds<const N: usize>(
    u: &[Real; N],
    labels: &[&'static str; N],
) -> Result<(), InputError> {
    for (index, &value) in u.iter().enumerate() {
        if value < 0.0 {
            return Err(InputError::NegativeRotorSpeed {
                index,
                label: labels[index],
                value: wide(value),
            });
        }
    }
    Ok(())
}

/// The quadrotor's rotor speeds must not be negative.
fn check_rotor_speeds(u: &[Real; rotor::COUNT]) -> Result<(), InputError> {
    check_speeds(u, &rotor::LABELS)
}

model_type! {
    /// The `quadrotor` model (docs/model.md): four rotors, input `u = [n1, n2, n3, n4]` in rev/s.
    ///
    /// [`Self::check`] refuses non-finite values, gimbal lock
    /// (`|cos(theta)| < SINGULAR_COS_THETA`) and negative rotor speeds.
    Quadrotor, QuadrotorParams, quadrotor, input = rotor,
    check_state = check_euler_state,
    check_input = check_rotor_speeds
}

model_type! {
    /// The `quadrotor_quat` model (docs/model.md): the forces, moments, parameters and
    /// input of [`Quadrotor`], the attitude as a unit quaternion, so no attitude is
    /// singular. State (13) `[p_n, p_e, p_d, q_w, q_x, q_y, q_z, u, v, w, p, q, r]`,
    /// indices in [`quadrotor_quat::state`].
    ///
    /// [`Self::check`] refuses non-finite values, a quaternion whose norm is
    /// more than [`QUATERNION_NORM_TOLERANCE`] from 1 and negative rotor speeds.
    QuadrotorQuat, QuadrotorParams, quadrotor_quat, input = rotor,
    check_state = check_quaternion_state,
    check_input = check_rotor_speeds
}

model_type! {
    /// The `rigid_body` model (docs/model.md): any aircraft, input `u = [X, Y, Z, L, M, N]`,
    /// body-axis force (N) and moment (N m), gravity added by the model.
    ///
    /// [`Self::check`] refuses non-finite values and gimbal lock
    /// (`|cos(theta)| < SINGULAR_COS_THETA`).
    RigidBody, RigidBodyParams, rigid_body, input = wrench,
    check_state = check_euler_state,
    check_input = |_| Ok(())
}

/// The Euler and quaternion model types of an airframe of
/// `codegen/airframes/` ([`for_each_airframe`]: the registry of the IR
/// folder, an airframe compiled with the Cargo feature of its name).
// unused when no airframe is compiled in
#[allow(unused_macros)]
macro_rules! airframe_models {
    ($module:ident, $quat_module:ident, $euler:ident, $quat:ident, $params:ident) => {
        use super::{$module, $quat_module};
        model_type! {
            #[doc = concat!(
                "The `", stringify!($module), "` model (docs/model.md \"Multirotors from a rotor table\", ",
                "codegen/airframes/", stringify!($module), ".toml): input `u = [n1, ..., nN]` in rev/s, ",
                "Z-Y-X Euler angles, state indexed by [`crate::state`].\n\n",
                "[`Self::check`] refuses non-finite values, gimbal lock ",
                "(`|cos(theta)| < SINGULAR_COS_THETA`) and negative rotor speeds."
            )]
            $euler, super::$module::$params, $module, input = rotor,
            check_state = check_euler_state,
            check_input = |u| check_speeds(u, &super::$module::rotor::LABELS)
        }

        model_type! {
            #[doc = concat!(
                "The `", stringify!($quat_module), "` model: the forces, moments, parameters and input of [`",
                stringify!($euler), "`], the attitude as a unit quaternion (state indexed by ",
                "[`crate::quadrotor_quat::state`]).\n\n",
                "[`Self::check`] refuses non-finite values, a quaternion whose norm is more than ",
                "[`QUATERNION_NORM_TOLERANCE`] from 1 and negative rotor speeds."
            )]
            $quat, super::$module::$params, $quat_module, input = rotor,
            check_state = check_quaternion_state,
            check_input = |u| check_speeds(u, &super::$quat_module::rotor::LABELS)
        }
    };
}

for_each_airframe!(airframe_models);

/// A trimmed flight condition of a multirotor with `NU` rotors: the
/// Euler-angle state and the input with (up to `residual`) zero velocity and
/// rate derivatives.
///
/// [`Quadrotor::hover_trim`] gives the quadrotor's hover in closed form;
/// `dronegen_control`'s hover trim of any rotor table and its Newton trims
/// (steady climb, descent, level flight) return the same type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim<const NU: usize = { rotor::COUNT }> {
    /// Trim state, Euler angles ([`crate::state`]); the position is the origin.
    pub x: [Real; state::LEN],
    /// Trim input: rotor speeds, rev/s.
    pub u: [Real; NU],
    /// Newton iterations used (0 for the closed form).
    pub iterations: usize,
    /// Largest absolute velocity or rate derivative left at `(x, u)`
    /// (`x_dot[u..=r]`), m/s^2 or rad/s^2.
    pub residual: Real,
}

impl Quadrotor {
    /// The closed-form hover trim of docs/model.md: level, at rest at the origin,
    /// heading 0, every rotor at `n_h = sqrt(m g / (4 rho D^4 CT0))` (at rest
    /// the inflow is zero, so only `CT0` matters). The parameters were
    /// validated by [`Quadrotor::new`], so `n_h` is finite and positive.
    /// `residual` is measured on the generated dynamics at that point.
    #[must_use]
    pub fn hover_trim(&self) -> Trim {
        let x = [0.0; state::LEN];
        let u = [self.params.hover_rotor_speed(); rotor::COUNT];
        let xdot = self.dynamics(&x, &u);
        let residual = xdot[state::U..]
            .iter()
            .fold(0.0, |worst: Real, v| worst.max(math::fabs(*v)));
        Trim {
            x,
            u,
            iterations: 0,
            residual,
        }
    }
}
