//! Code generic over the rotor-speed models: [`Multirotor`].
//!
//! Every model flown by rotor speeds (the seed's quadrotor and each airframe
//! of `codegen/airframes/`, in both attitude representations) implements
//! `Multirotor<NX, NU>`: `NX` states (12 with Euler angles, 13 with a unit
//! quaternion) and `NU` rotors. Trims, controllers, the simulator and the CLI
//! are written once against it, so a new airframe needs no code of theirs.

use nalgebra::SMatrix;

use super::model::DynamicsModel;
use super::scalar::Real;
use super::{Quadrotor, QuadrotorQuat, blocks, quadrotor, quadrotor_quat};
use crate::error::InputError;

/// How the rotor positions of a model are parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RotorPositions {
    /// Each coordinate is a parameter: `x{k}, y{k}, z{k}` (m, body axes FRD)
    /// for rotor `k` (the airframes of `codegen/airframes/`).
    PerRotor,
    /// The seed's quadrotor: the rotors sit at `corners` (one `(x, y)` per
    /// rotor, in units of `l/2`, at height 0), the side `l` the one parameter.
    Square {
        /// Rotor positions `(x, y)` in units of `l/2`, one per rotor.
        corners: &'static [[Real; 2]],
    },
}

/// A model with `NX` states whose input is the speeds of `NU` rotors (rev/s).
pub trait Multirotor<const NX: usize, const NU: usize>: DynamicsModel {
    /// The model's name (its IR file, `generated/ir/NAME.json`).
    const NAME: &'static str;
    /// The airframe it flies: the name of its Euler-angle model
    /// (`quad_x` for `quad_x_quat`).
    const AIRFRAME: &'static str;
    /// Per rotor: turning counter-clockwise seen from above (PX4's positive
    /// `CA_ROTOR{i}_KM`), else clockwise.
    const COUNTER_CLOCKWISE: [bool; NU];
    /// Per rotor: its PX4 motor number (output `Motor M`, parameters
    /// `CA_ROTOR{M-1}_*`).
    const PX4_MOTOR: [Real; NU];
    /// Per rotor: the unit thrust axis in body axes FRD (`[0, 0, -1]` up).
    const AXIS: [[Real; 3]; NU];
    /// How the rotor positions are parameters.
    const POSITIONS: RotorPositions;
    /// State labels, in state order.
    const STATE_LABELS: [&'static str; NX];
    /// Rotor-speed labels `n1, ..., nN`.
    const ROTOR_LABELS: [&'static str; NU];
    /// The state of level rest at the origin, heading 0 (zero angles, or the
    /// identity quaternion).
    const REST: [Real; NX];

    /// Checks `x` and `u` with the model's rules (finite values, the
    /// attitude rule, no negative rotor speed).
    fn check(x: &[Real; NX], u: &[Real; NU]) -> Result<(), InputError>;
    /// `x_dot = f(x, u)`.
    fn dynamics(&self, x: &[Real; NX], u: &[Real; NU]) -> [Real; NX];
    /// `(A, B)`, the generated `jacobians` (without `x_dot`).
    fn jacobians(
        &self,
        x: &[Real; NX],
        u: &[Real; NU],
    ) -> (SMatrix<Real, NX, NX>, SMatrix<Real, NX, NU>);
    /// `(x_dot, A, B)` in one pass.
    fn linearize(
        &self,
        x: &[Real; NX],
        u: &[Real; NU],
    ) -> ([Real; NX], SMatrix<Real, NX, NX>, SMatrix<Real, NX, NU>);
    /// The allocation matrix `G` (4 x `NU`) of the generated
    /// `allocation_matrix`: `[T, L, M, N] = G [n_1^2, ..., n_N^2]` at zero
    /// inflow (N and N m per (rev/s)^2).
    fn allocation(&self) -> SMatrix<Real, 4, NU>;
    /// The weight `m g`, N: the thrust of level hover.
    fn weight(&self) -> Real;
}

/// `Multirotor` for a model type of the generated module `$module`, whose
/// allocation matrix is `$allocation(&params)`.
macro_rules! multirotor {
    (
        $model:ty, $module:ident, $allocation:path, rest = $rest:expr,
        airframe = $airframe:ident, table = $table:ident!($($args:tt)*)
    ) => {
        impl Multirotor<{ $module::state::LEN }, { $module::rotor::LEN }> for $model {
            const NAME: &'static str = stringify!($module);
            const AIRFRAME: &'static str = stringify!($airframe);
            $table!($($args)*);
            const STATE_LABELS: [&'static str; $module::state::LEN] = $module::state::LABELS;
            const ROTOR_LABELS: [&'static str; $module::rotor::LEN] = $module::rotor::LABELS;
            const REST: [Real; $module::state::LEN] = $rest;

            fn check(
                x: &[Real; $module::state::LEN],
                u: &[Real; $module::rotor::LEN],
            ) -> Result<(), InputError> {
                <$model>::check(x, u)
            }

            fn dynamics(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; $module::rotor::LEN],
            ) -> [Real; $module::state::LEN] {
                <$model>::dynamics(self, x, u)
            }

            fn jacobians(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; $module::rotor::LEN],
            ) -> (
                SMatrix<Real, { $module::state::LEN }, { $module::state::LEN }>,
                SMatrix<Real, { $module::state::LEN }, { $module::rotor::LEN }>,
            ) {
                let (a, b) = <$model>::jacobians(self, x, u);
                (SMatrix::from_column_slice(&a), SMatrix::from_column_slice(&b))
            }

            fn linearize(
                &self,
                x: &[Real; $module::state::LEN],
                u: &[Real; $module::rotor::LEN],
            ) -> (
                [Real; $module::state::LEN],
                SMatrix<Real, { $module::state::LEN }, { $module::state::LEN }>,
                SMatrix<Real, { $module::state::LEN }, { $module::rotor::LEN }>,
            ) {
                let (f, a, b) = self.dynamics_and_jacobians(x, u);
                // Both sides are column-major, so the flat arrays are the storage.
                (
                    f,
                    SMatrix::from_column_slice(&a),
                    SMatrix::from_column_slice(&b),
                )
            }

            fn allocation(&self) -> SMatrix<Real, 4, { $module::rotor::LEN }> {
                SMatrix::from_column_slice(&$allocation(self.param_array()))
            }

            fn weight(&self) -> Real {
                self.params().m * self.params().g
            }
        }
    };
}

/// Level rest in the Euler-angle state: every entry zero.
const EULER_REST: [Real; quadrotor::state::LEN] = [0.0; quadrotor::state::LEN];

/// Level rest in the quaternion state: the identity quaternion.
const QUATERNION_REST: [Real; quadrotor_quat::state::LEN] = {
    let mut x = [0.0; quadrotor_quat::state::LEN];
    x[quadrotor_quat::state::Q_W] = 1.0;
    x
};

/// Per entry: `values[i] > 0` (or `< 0` with `negate`).
const fn signs<const N: usize>(values: [Real; N], negate: bool) -> [bool; N] {
    let mut out = [false; N];
    let mut i = 0;
    while i < N {
        out[i] = if negate {
            values[i] < 0.0
        } else {
            values[i] > 0.0
        };
        i += 1;
    }
    out
}

/// `1, 2, ..., N`.
const fn one_to<const N: usize>() -> [Real; N] {
    let mut out = [0.0; N];
    let mut i = 0;
    while i < N {
        out[i] = (i + 1) as Real;
        i += 1;
    }
    out
}

/// The seed quadrotor's rotor table: the corners of the square, spin
/// `s_i = +1` clockwise seen from above (docs/model.md), rotor `k` PX4's
/// motor `k`, vertical thrust.
macro_rules! quadrotor_table {
    () => {
        const COUNTER_CLOCKWISE: [bool; quadrotor::rotor::LEN] =
            signs(quadrotor::rotor::SPIN, true);
        const PX4_MOTOR: [Real; quadrotor::rotor::LEN] = one_to();
        const AXIS: [[Real; 3]; quadrotor::rotor::LEN] = [[0.0, 0.0, -1.0]; quadrotor::rotor::LEN];
        const POSITIONS: RotorPositions = RotorPositions::Square {
            corners: &quadrotor::rotor::POSITION,
        };
    };
}

/// The rotor table of an airframe's generated module `$module`.
// unused when no airframe is compiled in
#[allow(unused_macros)]
macro_rules! airframe_table {
    ($module:ident) => {
        const COUNTER_CLOCKWISE: [bool; $module::rotor::LEN] =
            signs($module::rotor::TURNING, false);
        const PX4_MOTOR: [Real; $module::rotor::LEN] = $module::rotor::PX4_MOTOR;
        const AXIS: [[Real; 3]; $module::rotor::LEN] = $module::rotor::AXIS;
        const POSITIONS: RotorPositions = RotorPositions::PerRotor;
    };
}

/// The blocks' allocation matrix of the quadrotor's parameter array.
fn quadrotor_allocation(params: &[Real; quadrotor::params::LEN]) -> [Real; 16] {
    blocks::allocation_matrix(params)
}

multirotor!(
    Quadrotor,
    quadrotor,
    quadrotor_allocation,
    rest = EULER_REST,
    airframe = quadrotor,
    table = quadrotor_table!()
);
multirotor!(
    QuadrotorQuat,
    quadrotor_quat,
    quadrotor_allocation,
    rest = QUATERNION_REST,
    airframe = quadrotor,
    table = quadrotor_table!()
);

/// `Multirotor` for an airframe's two model types ([`for_each_airframe`]).
// unused when no airframe is compiled in
#[allow(unused_macros)]
macro_rules! airframe_multirotors {
    ($module:ident, $quat_module:ident, $euler:ident, $quat:ident, $params:ident) => {
        use super::{$module, $quat_module};
        multirotor!(
            super::model::$euler,
            $module,
            super::$module::allocation_matrix,
            rest = EULER_REST,
            airframe = $module,
            table = airframe_table!($module)
        );
        multirotor!(
            super::model::$quat,
            $quat_module,
            super::$quat_module::allocation_matrix,
            rest = QUATERNION_REST,
            airframe = $module,
            table = airframe_table!($module)
        );
    };
}

for_each_airframe!(airframe_multirotors);
