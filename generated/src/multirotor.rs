//! Code generic over the rotor-speed models: [`Multirotor`].
//!
//! Every model flown by rotor speeds (the seed's quadrotor and each airframe
//! of `codegen/airframes/`, in both attitude representations) implements
//! `Multirotor<NX, NU>`: `NX` states (12 with Euler angles, 13 with a unit
//! quaternion) and `NU` rotors. Trims, controllers, the simulator and the CLI
//! are written once against it, so a new airframe needs no code of theirs.

use nalgebra::SMatrix;

use crate::error::InputError;
use crate::model::DynamicsModel;
#[cfg(feature = "hex_x")]
use crate::{HexX, HexXQuat, hex_x, hex_x_quat};
#[cfg(feature = "octa_cox")]
use crate::{OctaCox, OctaCoxQuat, octa_cox, octa_cox_quat};
#[cfg(feature = "quad_x")]
use crate::{QuadX, QuadXQuat, quad_x, quad_x_quat};
use crate::{Quadrotor, QuadrotorQuat, blocks, quadrotor, quadrotor_quat};

/// A model with `NX` states whose input is the speeds of `NU` rotors (rev/s).
pub trait Multirotor<const NX: usize, const NU: usize>: DynamicsModel {
    /// The model's name (its IR file, `generated/ir/NAME.json`).
    const NAME: &'static str;
    /// State labels, in state order.
    const STATE_LABELS: [&'static str; NX];
    /// Rotor-speed labels `n1, ..., nN`.
    const ROTOR_LABELS: [&'static str; NU];
    /// The state of level rest at the origin, heading 0 (zero angles, or the
    /// identity quaternion).
    const REST: [f64; NX];

    /// Checks `x` and `u` with the model's rules (finite values, the
    /// attitude rule, no negative rotor speed).
    fn check(x: &[f64; NX], u: &[f64; NU]) -> Result<(), InputError>;
    /// `x_dot = f(x, u)`.
    fn dynamics(&self, x: &[f64; NX], u: &[f64; NU]) -> [f64; NX];
    /// `(x_dot, A, B)` in one pass.
    fn linearize(
        &self,
        x: &[f64; NX],
        u: &[f64; NU],
    ) -> ([f64; NX], SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>);
    /// The allocation matrix `G` (4 x `NU`) of the generated
    /// `allocation_matrix`: `[T, L, M, N] = G [n_1^2, ..., n_N^2]` at zero
    /// inflow (N and N m per (rev/s)^2).
    fn allocation(&self) -> SMatrix<f64, 4, NU>;
    /// The weight `m g`, N: the thrust of level hover.
    fn weight(&self) -> f64;
}

/// `Multirotor` for a model type of the generated module `$module`, whose
/// allocation matrix is `$allocation(&params)`.
macro_rules! multirotor {
    ($model:ty, $module:ident, $allocation:path, rest = $rest:expr) => {
        impl Multirotor<{ $module::state::LEN }, { $module::rotor::LEN }> for $model {
            const NAME: &'static str = stringify!($module);
            const STATE_LABELS: [&'static str; $module::state::LEN] = $module::state::LABELS;
            const ROTOR_LABELS: [&'static str; $module::rotor::LEN] = $module::rotor::LABELS;
            const REST: [f64; $module::state::LEN] = $rest;

            fn check(
                x: &[f64; $module::state::LEN],
                u: &[f64; $module::rotor::LEN],
            ) -> Result<(), InputError> {
                <$model>::check(x, u)
            }

            fn dynamics(
                &self,
                x: &[f64; $module::state::LEN],
                u: &[f64; $module::rotor::LEN],
            ) -> [f64; $module::state::LEN] {
                <$model>::dynamics(self, x, u)
            }

            fn linearize(
                &self,
                x: &[f64; $module::state::LEN],
                u: &[f64; $module::rotor::LEN],
            ) -> (
                [f64; $module::state::LEN],
                SMatrix<f64, { $module::state::LEN }, { $module::state::LEN }>,
                SMatrix<f64, { $module::state::LEN }, { $module::rotor::LEN }>,
            ) {
                let (f, a, b) = self.dynamics_and_jacobians(x, u);
                // Both sides are column-major, so the flat arrays are the storage.
                (
                    f,
                    SMatrix::from_column_slice(&a),
                    SMatrix::from_column_slice(&b),
                )
            }

            fn allocation(&self) -> SMatrix<f64, 4, { $module::rotor::LEN }> {
                SMatrix::from_column_slice(&$allocation(self.param_array()))
            }

            fn weight(&self) -> f64 {
                self.params().m * self.params().g
            }
        }
    };
}

/// Level rest in the Euler-angle state: every entry zero.
const EULER_REST: [f64; quadrotor::state::LEN] = [0.0; quadrotor::state::LEN];

/// Level rest in the quaternion state: the identity quaternion.
const QUATERNION_REST: [f64; quadrotor_quat::state::LEN] = {
    let mut x = [0.0; quadrotor_quat::state::LEN];
    x[quadrotor_quat::state::Q_W] = 1.0;
    x
};

/// The blocks' allocation matrix of the quadrotor's parameter array.
fn quadrotor_allocation(params: &[f64; quadrotor::params::LEN]) -> [f64; 16] {
    blocks::allocation_matrix(params)
}

multirotor!(
    Quadrotor,
    quadrotor,
    quadrotor_allocation,
    rest = EULER_REST
);
multirotor!(
    QuadrotorQuat,
    quadrotor_quat,
    quadrotor_allocation,
    rest = QUATERNION_REST
);
#[cfg(feature = "quad_x")]
multirotor!(QuadX, quad_x, quad_x::allocation_matrix, rest = EULER_REST);
#[cfg(feature = "quad_x")]
multirotor!(
    QuadXQuat,
    quad_x_quat,
    quad_x_quat::allocation_matrix,
    rest = QUATERNION_REST
);
#[cfg(feature = "hex_x")]
multirotor!(HexX, hex_x, hex_x::allocation_matrix, rest = EULER_REST);
#[cfg(feature = "hex_x")]
multirotor!(
    HexXQuat,
    hex_x_quat,
    hex_x_quat::allocation_matrix,
    rest = QUATERNION_REST
);
#[cfg(feature = "octa_cox")]
multirotor!(
    OctaCox,
    octa_cox,
    octa_cox::allocation_matrix,
    rest = EULER_REST
);
#[cfg(feature = "octa_cox")]
multirotor!(
    OctaCoxQuat,
    octa_cox_quat,
    octa_cox_quat::allocation_matrix,
    rest = QUATERNION_REST
);
