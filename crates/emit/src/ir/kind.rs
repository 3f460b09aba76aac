//! What a model is ([`ModelKind`], the IR's `kind`): a multirotor flown by
//! rotor speeds, a rigid body flown by a wrench, or a set of functions
//! (blocks); its attitude representation, airframe and twin, and a
//! multirotor's rotor table. The generated crate's build step reads these
//! to register each model; the emitter itself prints nothing from them.

use serde::Deserialize;

/// The three kinds of IR file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KindType {
    /// Rotor-speed input, a rotor table: `dynamics`, `jacobians`,
    /// `dynamics_and_jacobians` over `(x, u, params)` and
    /// `allocation_matrix(params)`.
    Multirotor,
    /// Force-and-moment input: `dynamics`, `jacobians`,
    /// `dynamics_and_jacobians` over `(x, u, params)`.
    RigidBody,
    /// Functions with no model type (the derivation's building blocks).
    Blocks,
}

impl KindType {
    /// The IR spelling.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            KindType::Multirotor => "multirotor",
            KindType::RigidBody => "rigid_body",
            KindType::Blocks => "blocks",
        }
    }

    /// Whether the model has a state, an input and the dynamics functions.
    #[must_use]
    pub const fn has_dynamics(self) -> bool {
        !matches!(self, KindType::Blocks)
    }
}

/// How a model's state holds the attitude.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Representation {
    /// Z-Y-X Euler angles `[phi, theta, psi]`: singular at `cos(theta) = 0`.
    Euler,
    /// A unit quaternion `[q_w, q_x, q_y, q_z]`.
    Quaternion,
}

impl Representation {
    /// The IR spelling.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Representation::Euler => "euler",
            Representation::Quaternion => "quaternion",
        }
    }

    /// The number of state entries the attitude takes.
    #[must_use]
    pub const fn len(self) -> usize {
        match self {
            Representation::Euler => 3,
            Representation::Quaternion => 4,
        }
    }

    /// Never true: an attitude has entries.
    #[must_use]
    pub const fn is_empty(self) -> bool {
        false
    }

    /// The other representation (a twin's).
    #[must_use]
    pub const fn other(self) -> Self {
        match self {
            Representation::Euler => Representation::Quaternion,
            Representation::Quaternion => Representation::Euler,
        }
    }
}

/// The attitude of a model's state: its representation and where its
/// entries are (`[phi, theta, psi]` or `[q_w, q_x, q_y, q_z]`, 0-based).
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Attitude {
    /// Euler angles or a quaternion.
    pub representation: Representation,
    /// The state entries, in the representation's order.
    pub state_entries: Vec<usize>,
}

/// One coordinate of a rotor position: `scale * params[parameter]` (m).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coordinate {
    /// A label of the model's parameter vector.
    pub parameter: String,
    /// The factor on the parameter's value (1 for a coordinate in metres,
    /// `+-1/2` for the seed quadrotor's `l/2`, 0 for a coordinate that is 0).
    pub scale: f64,
}

/// One rotor of a multirotor's table (PX4's conventions, body axes FRD).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// Where its force acts: `x, y, z`.
    pub position: [Coordinate; 3],
    /// The unit thrust axis (`[0, 0, -1]` pushes up).
    pub axis: [f64; 3],
    /// `+1` counter-clockwise seen from where the thrust points (PX4's
    /// positive `CA_ROTOR{i}_KM`), `-1` clockwise.
    pub turning: i8,
    /// PX4's motor number (output `Motor M`, parameters `CA_ROTOR{M-1}_*`), 1-based.
    pub px4_motor: u32,
}

/// What a model is (see the module documentation).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelKind {
    /// Multirotor, rigid body or blocks.
    #[serde(rename = "type")]
    pub kind: KindType,
    /// The attitude of the state (models with dynamics), else `None`.
    pub attitude: Option<Attitude>,
    /// The airframe a multirotor flies (its `codegen/airframes/` file).
    pub airframe: Option<String>,
    /// The model of the same airframe with the other attitude representation.
    pub twin: Option<String>,
    /// The rotor table of a multirotor, one row per rotor-speed input; empty otherwise.
    pub rotors: Vec<Rotor>,
}

impl ModelKind {
    /// A set of functions with no model type, the kind of a file without `kind`.
    #[must_use]
    pub fn blocks() -> Self {
        ModelKind {
            kind: KindType::Blocks,
            attitude: None,
            airframe: None,
            twin: None,
            rotors: Vec::new(),
        }
    }
}

impl Default for ModelKind {
    fn default() -> Self {
        Self::blocks()
    }
}
