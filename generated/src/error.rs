//! Errors of the hand-written API: non-physical parameters and bad inputs.
//!
//! Numbers in messages go through [`Num`] (no 300-digit floats).

use crate::display::Num;
use crate::kind::RotorGeometry;

/// Non-physical or unknown parameters.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A name that is not one of the model's parameters (see `NAMES`).
    #[error("unknown parameter name")]
    UnknownName,
    /// NaN or infinite.
    #[error("parameter `{name}` is not finite ({})", Num(*.value))]
    NotFinite {
        /// docs/model.md name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Must be strictly positive.
    #[error("parameter `{name}` must be positive, got {}", Num(*.value))]
    NotPositive {
        /// docs/model.md name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Must not be negative.
    #[error("parameter `{name}` must not be negative, got {}", Num(*.value))]
    Negative {
        /// docs/model.md name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Outside its declared range.
    #[error("parameter `{name}` must be in [{}, {}], got {}", Num(*.min), Num(*.max), Num(*.value))]
    OutOfRange {
        /// docs/model.md name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// `Jx Jz <= Jxz^2`: the inertia matrix is not positive definite.
    #[error("inertia is not positive definite: Jx*Jz = {} <= Jxz^2 = {}", Num(.jx * .jz), Num(.jxz * .jxz))]
    InertiaNotPositiveDefinite {
        /// `Jx` (kg m^2).
        jx: f64,
        /// `Jz` (kg m^2).
        jz: f64,
        /// `Jxz` (kg m^2).
        jxz: f64,
    },
    /// Two rotors of a multirotor in one plane (their heights within `D/10`)
    /// closer than a propeller diameter: their discs overlap.
    #[error(
        "rotors {first} and {second} overlap: their centres are {} m apart in the body x-y plane, less than D = {} m ({})",
        Num(*.distance),
        Num(*.d),
        ParameterList([first_rotor, second_rotor])
    )]
    RotorDiscsOverlap {
        /// The first rotor's number (from 1).
        first: usize,
        /// The second rotor's number.
        second: usize,
        /// Their distance in the body x-y plane (m).
        distance: f64,
        /// Propeller diameter (m).
        d: f64,
        /// The first rotor's row of the table (its position's parameters).
        first_rotor: &'static RotorGeometry,
        /// The second rotor's row.
        second_rotor: &'static RotorGeometry,
    },
    /// Each value is in range, but together they put the hover rotor speed
    /// `sqrt(m g / (4 rho D^4 CT0))` beyond `f64` (overflow or underflow).
    #[error(
        "parameters out of range: the hover rotor speed sqrt(m g / (4 rho D^4 CT0)) = {} rev/s is not a positive finite number",
        Num(*.rotor_speed)
    )]
    HoverOutOfRange {
        /// The hover rotor speed the parameters give (rev/s).
        rotor_speed: f64,
    },
}

/// A state, input or step length the checked evaluation APIs refuse.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A state entry is NaN or infinite.
    #[error("state x[{index}] ({label}) is not finite ({})", Num(*.value))]
    StateNotFinite {
        /// Index in the state vector.
        index: usize,
        /// State label.
        label: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input entry is NaN or infinite.
    #[error("input u[{index}] ({label}) is not finite ({})", Num(*.value))]
    InputNotFinite {
        /// Index in the input vector.
        index: usize,
        /// Input label.
        label: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A rotor speed below zero (thrust goes with `n^2`, so this is not a reversed rotor).
    #[error("rotor speed u[{index}] ({label}) is negative ({} rev/s)", Num(*.value))]
    NegativeRotorSpeed {
        /// Index in the input vector.
        index: usize,
        /// Input label.
        label: &'static str,
        /// The offending value.
        value: f64,
    },
    /// `cos(theta)` is (numerically) zero: the Euler kinematics are singular (gimbal lock).
    #[error(
        "singular attitude: theta = {} rad makes cos(theta) = 0 (gimbal lock)",
        Num(*.theta)
    )]
    SingularAttitude {
        /// The pitch angle (rad).
        theta: f64,
    },
    /// The attitude quaternion `[q_w, q_x, q_y, q_z]` of a quaternion state is not
    /// of unit norm (beyond [`QUATERNION_NORM_TOLERANCE`](crate::QUATERNION_NORM_TOLERANCE)).
    #[error(
        "attitude quaternion [q_w, q_x, q_y, q_z] has norm {}, not 1 within {}: divide it by its norm",
        Num(*.norm),
        Num(crate::QUATERNION_NORM_TOLERANCE)
    )]
    QuaternionNotUnit {
        /// The norm `|q|`.
        norm: f64,
    },
    /// The step length `dt` of a discrete step is NaN or infinite.
    #[error("step length dt = {} s is not finite", Num(*.dt))]
    StepLengthNotFinite {
        /// The offending step length (s).
        dt: f64,
    },
    /// The step length `dt` of a discrete step is zero or negative.
    #[error("step length dt = {} s must be positive", Num(*.dt))]
    StepLengthNotPositive {
        /// The offending step length (s).
        dt: f64,
    },
}

/// The slices of a batch call (`dynamics_batch`) differ in length: there
/// must be one input and one output per state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "batch lengths differ: {states} states, {inputs} inputs, {outputs} outputs (one input and one output per state)"
)]
pub struct BatchLengthError {
    /// Length of the state slice.
    pub states: usize,
    /// Length of the input slice.
    pub inputs: usize,
    /// Length of the output slice.
    pub outputs: usize,
}

/// The parameters of two rotors' x-y positions: `parameters x1, y1, x2,
/// y2`, or `parameter l` when they are one.
struct ParameterList<'a>([&'a RotorGeometry; 2]);

impl core::fmt::Display for ParameterList<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let names = self.0.map(|r| [r.position[0].name, r.position[1].name]);
        let names = [names[0][0], names[0][1], names[1][0], names[1][1]];
        if names.iter().all(|p| *p == names[0]) {
            return write!(f, "parameter {}", names[0]);
        }
        f.write_str("parameters ")?;
        for (i, p) in names.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(p)?;
        }
        Ok(())
    }
}

/// Why a model could not be built by name ([`crate::AnyModel::new`]).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ModelError<'a> {
    /// No compiled model has this name.
    #[error("unknown model `{name}` (models: {})", NameList(known))]
    UnknownModel {
        /// The name asked for.
        name: &'a str,
        /// The models compiled in.
        known: &'static [&'static str],
    },
    /// The model has no parameter of this name.
    #[error(
        "model `{model}` has no parameter `{name}` (parameters: {})",
        NameList(known)
    )]
    UnknownParameter {
        /// The model.
        model: &'static str,
        /// The name given.
        name: &'a str,
        /// The model's parameter names.
        known: &'static [&'static str],
    },
    /// The parameters break a rule of the model.
    #[error("{0}")]
    Params(ParamError),
}

/// `a, b, c`.
struct NameList<'a>(&'a [&'static str]);

impl core::fmt::Display for NameList<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        for (i, name) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}

/// A slice handed to [`crate::AnyModel`] whose length is not the model's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("model `{model}`: `{argument}` has {got} values, expected {expected}")]
pub struct LengthError {
    /// The model.
    pub model: &'static str,
    /// The argument (`x`, `u`, `out`, `A`, ...).
    pub argument: &'static str,
    /// The length the model needs.
    pub expected: usize,
    /// The length given.
    pub got: usize,
}

/// What an evaluation through `AnyModel` (either precision) can refuse.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum CallError {
    /// A slice of the wrong length.
    #[error(transparent)]
    Length(#[from] LengthError),
    /// A state, input or step length the checked call refuses.
    #[error(transparent)]
    Input(#[from] InputError),
}

/// What a batch check through `AnyModel` (either precision) can refuse.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// Slices that are not whole states of one count.
    #[error(transparent)]
    Length(#[from] LengthError),
    /// The step length of a batch step.
    #[error(transparent)]
    StepLength(InputError),
    /// The first state and input the model refuses, and its row.
    #[error("row {row}: {source}")]
    Input {
        /// The index of the state in the batch.
        row: usize,
        /// What the model refuses.
        source: InputError,
    },
}
