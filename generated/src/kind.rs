//! What a model is, as the IR states it (`generated/ir/README.md`,
//! "KIND"): its type, attitude representation and, for a multirotor, the
//! rotor table. Shared by both precisions: the table's numbers are exact
//! in `f64`.

/// The kinds of model with a model type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelType {
    /// Rotor-speed input (rev/s), a rotor table.
    Multirotor,
    /// Body-axis force and moment input.
    RigidBody,
}

/// How the state holds the attitude.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Attitude {
    /// Z-Y-X Euler angles `[phi, theta, psi]` (rad); singular at `cos(theta) = 0`.
    Euler,
    /// A unit quaternion `[q_w, q_x, q_y, q_z]`; no singular attitude.
    Quaternion,
}

impl Attitude {
    /// `"euler"` or `"quaternion"`, the IR's spelling.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Attitude::Euler => "euler",
            Attitude::Quaternion => "quaternion",
        }
    }
}

/// One coordinate of a rotor position: `scale * params[parameter]` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coordinate {
    /// The parameter's index in the model's parameter array.
    pub parameter: usize,
    /// The parameter's name.
    pub name: &'static str,
    /// The factor on its value: 1 for a coordinate in metres, `+-1/2` for
    /// the seed quadrotor's `l/2`, 0 for a coordinate that is 0.
    pub scale: f64,
}

impl Coordinate {
    /// The coordinate (m) for the parameter array `params`.
    #[must_use]
    pub fn value(&self, params: &[f64]) -> f64 {
        self.scale * params[self.parameter]
    }
}

/// One rotor of a multirotor's table, PX4's conventions (body axes FRD).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorGeometry {
    /// Where its force acts: `x, y, z`, each a parameter times a scale.
    pub position: [Coordinate; 3],
    /// The unit thrust axis (`[0, 0, -1]` pushes up).
    pub axis: [f64; 3],
    /// `+1` counter-clockwise seen from where the thrust points (PX4's
    /// positive `CA_ROTOR{i}_KM`), `-1` clockwise.
    pub turning: i8,
    /// PX4's motor number (output `Motor M`, parameters `CA_ROTOR{M-1}_*`).
    pub px4_motor: u32,
}

impl RotorGeometry {
    /// The position (m, body axes FRD) for the parameter array `params`.
    #[must_use]
    pub fn position(&self, params: &[f64]) -> [f64; 3] {
        self.position.map(|c| c.value(params))
    }

    /// Whether the rotor turns counter-clockwise seen from where its thrust points.
    #[must_use]
    pub const fn counter_clockwise(&self) -> bool {
        self.turning > 0
    }
}

/// The type, attitude, sizes and names of a model (`AnyModel::info`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelInfo {
    /// The model's name.
    pub name: &'static str,
    /// Multirotor or rigid body.
    pub model_type: ModelType,
    /// How the state holds the attitude.
    pub attitude: Attitude,
    /// State labels and units.
    pub state_labels: &'static [&'static str],
    /// State units.
    pub state_units: &'static [&'static str],
    /// Input labels.
    pub input_labels: &'static [&'static str],
    /// Input units.
    pub input_units: &'static [&'static str],
    /// Parameter names.
    pub param_names: &'static [&'static str],
    /// Parameter units.
    pub param_units: &'static [&'static str],
}

impl ModelInfo {
    /// Number of states.
    #[must_use]
    pub const fn state_len(&self) -> usize {
        self.state_labels.len()
    }
    /// Number of inputs.
    #[must_use]
    pub const fn input_len(&self) -> usize {
        self.input_labels.len()
    }
}
