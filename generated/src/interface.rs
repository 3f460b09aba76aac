//! The one model interface: the [`Model`] trait every model type
//! implements, [`Rotorcraft`] on top of it for the rotor-speed models, and
//! [`Multirotor`], the same seen with the sizes as const parameters (for
//! code on nalgebra's fixed-size matrices). The impls are generated from
//! the IR (build.rs), one per model; nothing here names a model.
//!
//! For callers that hold a model name rather than a type, [`crate::AnyModel`]
//! (an enum over every compiled model, over slices) and the visitors
//! ([`ModelVisitor`], [`TypeVisitor`]) reach the same impls.

use nalgebra::SMatrix;

use super::params::ParameterSet;
use super::scalar::Real;
use crate::error::{BatchLengthError, InputError, ParamError};
use crate::kind::{Attitude, ModelType, RotorGeometry};

/// A fixed-length vector or flat matrix of the model's scalar: `[Real; N]`.
pub trait Array:
    Copy + core::fmt::Debug + PartialEq + AsRef<[Real]> + AsMut<[Real]> + for<'a> TryFrom<&'a [Real]>
{
    /// Every entry zero.
    const ZERO: Self;
    /// `slice` seen as this array, when it has the array's length (no copy).
    fn from_slice(slice: &[Real]) -> Option<&Self>;
    /// `slice` seen as this array, mutably, when it has the array's length.
    fn from_slice_mut(slice: &mut [Real]) -> Option<&mut Self>;
    /// The array of the same length in `f32`.
    #[cfg(feature = "f32")]
    type Single: crate::f32::Array;
    /// The array of the same length in `f32`.
    #[cfg(not(feature = "f32"))]
    type Single;
}

impl<const N: usize> Array for [Real; N] {
    const ZERO: Self = [0.0; N];
    #[inline]
    fn from_slice(slice: &[Real]) -> Option<&Self> {
        slice.try_into().ok()
    }
    #[inline]
    fn from_slice_mut(slice: &mut [Real]) -> Option<&mut Self> {
        slice.try_into().ok()
    }
    type Single = [f32; N];
}

/// A model type: validated parameters plus the generated functions of one
/// IR file, with its sizes, vectors and attitude as associated items.
///
/// Matrices are flat column-major (`A[row + NX * col]`), as the generated
/// functions return them; every evaluation is unchecked (see
/// [`Model::check`]) and allocation-free.
pub trait Model: Copy + core::fmt::Debug + PartialEq {
    /// The model's name, its IR file `generated/ir/NAME.json`.
    const NAME: &'static str;
    /// Multirotor or rigid body.
    const TYPE: ModelType;
    /// How the state holds the attitude.
    const ATTITUDE: Attitude;
    /// The state entries of the attitude (`[phi, theta, psi]` or `[q_w, q_x, q_y, q_z]`).
    const ATTITUDE_ENTRIES: &'static [usize];
    /// Number of states.
    const STATE_LEN: usize;
    /// Number of inputs.
    const INPUT_LEN: usize;
    /// Number of parameters.
    const PARAMS_LEN: usize;
    /// State labels, in state order.
    const STATE_LABELS: &'static [&'static str];
    /// State units.
    const STATE_UNITS: &'static [&'static str];
    /// Input labels, in input order.
    const INPUT_LABELS: &'static [&'static str];
    /// Input units.
    const INPUT_UNITS: &'static [&'static str];
    /// The state of level rest at the origin, heading 0 (zero angles, or
    /// the identity quaternion).
    const REST: Self::State;
    /// The structural non-zeros of `A` in compressed-column form, CasADi's
    /// sparsity pattern of the IR's `jacobians` output `A`: the non-zeros
    /// of column `j` are `A_COLIND[j]..A_COLIND[j + 1]` (`STATE_LEN + 1`
    /// entries, the last the number of non-zeros), in the rows
    /// [`Model::A_ROW`] of that range, increasing. The non-zeros in this
    /// order are what CasADi's generated C writes; an entry of `A` outside
    /// the pattern is exactly zero at every point.
    const A_COLIND: &'static [u16];
    /// The row of each structural non-zero of `A`, column after column
    /// (see [`Model::A_COLIND`]).
    const A_ROW: &'static [u16];
    /// The column pointers of `B`'s structural non-zeros (`INPUT_LEN + 1`
    /// entries), as [`Model::A_COLIND`] for `A`.
    const B_COLIND: &'static [u16];
    /// The row of each structural non-zero of `B`, column after column.
    const B_ROW: &'static [u16];

    /// The parameter set.
    type Params: ParameterSet;
    /// The state `[Real; STATE_LEN]`.
    type State: Array;
    /// The input `[Real; INPUT_LEN]`.
    type Input: Array;
    /// `A = df/dx` (or a step's `F`), flat `[Real; STATE_LEN * STATE_LEN]`.
    type StateJacobian: Array;
    /// `B = df/du` (or a step's `G`), flat `[Real; STATE_LEN * INPUT_LEN]`.
    type InputJacobian: Array;
    /// The same model in single precision (`crate::f32`), of the same
    /// sizes; itself there.
    #[cfg(feature = "f32")]
    type Single: crate::f32::Model<
            State = <Self::State as Array>::Single,
            Input = <Self::Input as Array>::Single,
            StateJacobian = <Self::StateJacobian as Array>::Single,
            InputJacobian = <Self::InputJacobian as Array>::Single,
        >;

    /// Validates the parameters once and does the parameter-only work of
    /// every function; every evaluation after that does only the per-call work.
    ///
    /// # Errors
    ///
    /// The first parameter rule broken.
    fn new(params: Self::Params) -> Result<Self, ParamError>;
    /// The validated parameters.
    fn params(&self) -> &Self::Params;
    /// The same physical state from the Euler-angle state
    /// ([`crate::state`]): position, body velocity and rates as they are,
    /// the attitude converted (the generated `euler_to_quaternion`).
    fn from_euler_state(x: &[Real; crate::state::LEN]) -> Self::State;
    /// The Euler-angle state of `x` (the inverse of
    /// [`Model::from_euler_state`] up to the angle ranges of the generated
    /// `quaternion_to_euler`).
    fn to_euler_state(x: &Self::State) -> [Real; crate::state::LEN];
    /// The model as the run-time interface's value (its variant of
    /// [`crate::AnyModel`], or of `crate::f32::AnyModel` in `f32`).
    fn into_any(self) -> super::AnyModel;
    /// Checks `x` and `u`: finite values, the attitude rule (no gimbal
    /// lock, a unit quaternion), the input rule (no negative rotor speed).
    ///
    /// # Errors
    ///
    /// The first entry refused.
    fn check(x: &Self::State, u: &Self::Input) -> Result<(), InputError>;
    /// `x_dot = f(x, u)`.
    fn dynamics(&self, x: &Self::State, u: &Self::Input) -> Self::State;
    /// `(A, B)`.
    fn jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
    ) -> (Self::StateJacobian, Self::InputJacobian);
    /// `(x_dot, A, B)` in one pass.
    fn dynamics_and_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
    ) -> (Self::State, Self::StateJacobian, Self::InputJacobian);
    /// [`Model::jacobians`] into `a`, `b`, writing only the structural
    /// non-zeros (zero them once).
    fn jacobians_into(
        &self,
        x: &Self::State,
        u: &Self::Input,
        a: &mut Self::StateJacobian,
        b: &mut Self::InputJacobian,
    );
    /// [`Model::dynamics_and_jacobians`] into `f`, `a`, `b` (only the
    /// structural non-zeros of `a`, `b`).
    fn dynamics_and_jacobians_into(
        &self,
        x: &Self::State,
        u: &Self::Input,
        f: &mut Self::State,
        a: &mut Self::StateJacobian,
        b: &mut Self::InputJacobian,
    );
    /// [`Model::dynamics`] of every state, bit for bit the per-call results.
    ///
    /// # Errors
    ///
    /// [`BatchLengthError`] when `x`, `u` and `out` differ in length.
    fn dynamics_batch(
        &self,
        x: &[Self::State],
        u: &[Self::Input],
        out: &mut [Self::State],
    ) -> Result<(), BatchLengthError>;
    /// [`Model::step`] of every state with its input held, one `dt`, bit
    /// for bit the per-call results.
    ///
    /// # Errors
    ///
    /// [`BatchLengthError`] when `x`, `u` and `out` differ in length.
    fn step_batch(
        &self,
        x: &[Self::State],
        u: &[Self::Input],
        dt: Real,
        out: &mut [Self::State],
    ) -> Result<(), BatchLengthError>;
    /// One classical RK4 step of length `dt` (s), the input held.
    fn step(&self, x: &Self::State, u: &Self::Input, dt: Real) -> Self::State;
    /// `(x_next, F, G)` of one RK4 step, exact to rounding.
    fn step_and_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
        dt: Real,
    ) -> (Self::State, Self::StateJacobian, Self::InputJacobian);

    /// Checks a step's arguments: `dt` finite and positive, then `x` and `u`.
    ///
    /// # Errors
    ///
    /// The first argument refused.
    fn check_step(x: &Self::State, u: &Self::Input, dt: Real) -> Result<(), InputError> {
        super::step::check_step_length(dt)?;
        Self::check(x, u)
    }

    /// [`Model::dynamics`] after [`Model::check`].
    ///
    /// # Errors
    ///
    /// What [`Model::check`] refuses.
    fn checked_dynamics(
        &self,
        x: &Self::State,
        u: &Self::Input,
    ) -> Result<Self::State, InputError> {
        Self::check(x, u)?;
        Ok(self.dynamics(x, u))
    }

    /// [`Model::jacobians`] after [`Model::check`].
    ///
    /// # Errors
    ///
    /// What [`Model::check`] refuses.
    fn checked_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
    ) -> Result<(Self::StateJacobian, Self::InputJacobian), InputError> {
        Self::check(x, u)?;
        Ok(self.jacobians(x, u))
    }

    /// [`Model::dynamics_and_jacobians`] after [`Model::check`].
    ///
    /// # Errors
    ///
    /// What [`Model::check`] refuses.
    #[allow(clippy::type_complexity, reason = "the triple is the API: f, A, B")]
    fn checked_dynamics_and_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
    ) -> Result<(Self::State, Self::StateJacobian, Self::InputJacobian), InputError> {
        Self::check(x, u)?;
        Ok(self.dynamics_and_jacobians(x, u))
    }

    /// [`Model::step`] after [`Model::check_step`].
    ///
    /// # Errors
    ///
    /// What [`Model::check_step`] refuses.
    fn checked_step(
        &self,
        x: &Self::State,
        u: &Self::Input,
        dt: Real,
    ) -> Result<Self::State, InputError> {
        Self::check_step(x, u, dt)?;
        Ok(self.step(x, u, dt))
    }

    /// [`Model::step_and_jacobians`] after [`Model::check_step`].
    ///
    /// # Errors
    ///
    /// What [`Model::check_step`] refuses.
    #[allow(
        clippy::type_complexity,
        reason = "the triple is the API: x_next, F, G"
    )]
    fn checked_step_and_jacobians(
        &self,
        x: &Self::State,
        u: &Self::Input,
        dt: Real,
    ) -> Result<(Self::State, Self::StateJacobian, Self::InputJacobian), InputError> {
        Self::check_step(x, u, dt)?;
        Ok(self.step_and_jacobians(x, u, dt))
    }
}

/// A model flown by rotor speeds: its rotor table and allocation (and,
/// with the feature `f32`, a single-precision twin that is one too).
pub trait Rotorcraft: super::scalar::SingleRotorcraft {
    /// The Euler-angle model of the same airframe (itself for an Euler model).
    type Euler: Rotorcraft<
            State = [Real; crate::state::LEN],
            Input = Self::Input,
            Params = Self::Params,
            Allocation = Self::Allocation,
        >;
    /// The quaternion model of the same airframe (itself for a quaternion model).
    type Quaternion: Rotorcraft<
            State = [Real; crate::quadrotor_quat::state::LEN],
            Input = Self::Input,
            Params = Self::Params,
            Allocation = Self::Allocation,
        >;
    /// The allocation matrix, flat column-major `[Real; 6 * INPUT_LEN]`.
    type Allocation: Array;
    /// The airframe (`codegen/airframes/NAME.toml`).
    const AIRFRAME: &'static str;
    /// How the rotor positions are parameters.
    const POSITIONS: super::multirotor::RotorPositions;
    /// The rotor table, one row per rotor speed.
    const ROTORS: &'static [RotorGeometry];
    /// The generated `allocation_matrix`: `[X, Y, Z, L, M, N] = G [n_1^2,
    /// ...]` at zero inflow (N and N m per (rev/s)^2, body axes FRD), PX4's
    /// effectiveness matrix of the table.
    fn allocation_matrix(&self) -> Self::Allocation;
}

/// A rotor-speed model seen with its sizes as const parameters: `NX`
/// states, `NU` rotors, for code on nalgebra's fixed-size matrices (trims,
/// mixer, LQR, simulator, MPC). Every [`Rotorcraft`] whose state and input
/// are `[Real; NX]` and `[Real; NU]` is one; there is nothing to implement.
pub trait Multirotor<const NX: usize, const NU: usize>:
    Rotorcraft<State = [Real; NX], Input = [Real; NU]>
{
    /// Per rotor: turning counter-clockwise seen from where its thrust points.
    const COUNTER_CLOCKWISE: [bool; NU] = {
        let mut out = [false; NU];
        let mut i = 0;
        while i < NU {
            out[i] = Self::ROTORS[i].counter_clockwise();
            i += 1;
        }
        out
    };
    /// The rotor-speed labels `n1, ..., nN` ([`Model::INPUT_LABELS`] as an array).
    const ROTOR_LABELS: [&'static str; NU] = {
        let mut out = [""; NU];
        let mut i = 0;
        while i < NU {
            out[i] = Self::INPUT_LABELS[i];
            i += 1;
        }
        out
    };
    /// Per rotor: its PX4 motor number.
    const PX4_MOTOR: [u32; NU] = {
        let mut out = [0; NU];
        let mut i = 0;
        while i < NU {
            out[i] = Self::ROTORS[i].px4_motor;
            i += 1;
        }
        out
    };
    /// Per rotor: the unit thrust axis, body axes FRD.
    const AXIS: [[f64; 3]; NU] = {
        let mut out = [[0.0; 3]; NU];
        let mut i = 0;
        while i < NU {
            out[i] = Self::ROTORS[i].axis;
            i += 1;
        }
        out
    };

    /// `(A, B)` as nalgebra matrices.
    fn ab(&self, x: &[Real; NX], u: &[Real; NU]) -> (SMatrix<Real, NX, NX>, SMatrix<Real, NX, NU>) {
        let (a, b) = self.jacobians(x, u);
        // Both sides are column-major, so the flat arrays are the storage.
        (
            SMatrix::from_column_slice(a.as_ref()),
            SMatrix::from_column_slice(b.as_ref()),
        )
    }

    /// `(x_dot, A, B)` in one pass, `A`, `B` as nalgebra matrices.
    fn linearize(
        &self,
        x: &[Real; NX],
        u: &[Real; NU],
    ) -> ([Real; NX], SMatrix<Real, NX, NX>, SMatrix<Real, NX, NU>) {
        let (f, a, b) = self.dynamics_and_jacobians(x, u);
        (
            f,
            SMatrix::from_column_slice(a.as_ref()),
            SMatrix::from_column_slice(b.as_ref()),
        )
    }

    /// The allocation matrix `G` (6 x `NU`): `[X, Y, Z, L, M, N] = G [n_1^2, ...]`.
    fn allocation(&self) -> SMatrix<Real, 6, NU> {
        SMatrix::from_column_slice(self.allocation_matrix().as_ref())
    }

    /// The weight `m g`, N: the thrust of level hover.
    fn weight(&self) -> Real {
        let p = self.params();
        p.get("m").unwrap_or(Real::NAN) * p.get("g").unwrap_or(Real::NAN)
    }
}

impl<const NX: usize, const NU: usize, M> Multirotor<NX, NU> for M where
    M: Rotorcraft<State = [Real; NX], Input = [Real; NU]>
{
}

/// Code generic over models, for a caller that has a model value of a type
/// it does not name ([`crate::AnyModel::visit`]).
pub trait ModelVisitor {
    /// What the visit returns.
    type Output;
    /// Any model.
    fn visit<M: Model>(self, model: &M) -> Self::Output;
    /// A rotor-speed model (by default [`ModelVisitor::visit`]).
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
        model: &M,
    ) -> Self::Output
    where
        Self: Sized,
    {
        self.visit(model)
    }
}

/// Code generic over model types, for a caller that has a model name
/// ([`crate::visit_model_type`]).
pub trait TypeVisitor {
    /// What the visit returns.
    type Output;
    /// Any model type.
    fn visit<M: Model>(self) -> Self::Output;
    /// A rotor-speed model type (by default [`TypeVisitor::visit`]).
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
    ) -> Self::Output
    where
        Self: Sized,
    {
        self.visit::<M>()
    }
}
