//! What is wrong with a PX4 parameter file, or with applying it to a
//! model: each error one line naming the file, the line and the parameter.

use super::ground_station::GroundStationError;
use super::script::ScriptError;
use drone_dynamics::Num;

/// What is wrong with a PX4 parameter file, or with applying it to a model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Px4Error {
    /// A line that is a parameter line but malformed (no name, no value,
    /// a value that is not a finite number, a field missing).
    #[error("{origin} line {line}: {error}")]
    Syntax {
        /// The file.
        origin: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        error: LineError,
    },
    /// One parameter set twice with different values.
    #[error(
        "{origin}: {name} is set twice with different values, {} (line {first_line}) and {} (line {second_line})",
        Num(*.first),
        Num(*.second)
    )]
    Conflict {
        /// The file.
        origin: String,
        /// The parameter.
        name: String,
        /// Line of the first value.
        first_line: usize,
        /// The first value.
        first: f64,
        /// Line of the second value.
        second_line: usize,
        /// The second value.
        second: f64,
    },
    /// `CA_ROTOR_COUNT` is not the model's number of rotors.
    #[error("`{model}` has {rotors} rotors, {origin} sets CA_ROTOR_COUNT = {} (line {line})", Num(*.count))]
    RotorCount {
        /// The model.
        model: &'static str,
        /// Its number of rotors.
        rotors: usize,
        /// The file.
        origin: String,
        /// The file's `CA_ROTOR_COUNT`.
        count: f64,
        /// Its line.
        line: usize,
    },
    /// A `CA_ROTOR{i}_*` of a motor the model does not have (without
    /// `CA_ROTOR_COUNT`, which would say PX4 ignores it).
    #[error(
        "{origin} line {line}: {name} is of PX4 motor {motor}, but `{model}` has {rotors} rotors (motors 1 to {rotors}, CA_ROTOR0 to CA_ROTOR{last})",
        last = .rotors - 1
    )]
    NoSuchMotor {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// The parameter.
        name: String,
        /// Its PX4 motor number (index + 1).
        motor: usize,
        /// The model.
        model: &'static str,
        /// Its number of rotors.
        rotors: usize,
    },
    /// The sign of `CA_ROTOR{i}_KM` is not the model's turning direction.
    #[error(
        "motor {motor} of `{model}` turns {turning} (KM {sign} 0), {origin} line {line} has {name} = {}; the turning directions come from codegen/airframes/{model}.toml",
        Num(*.value),
        turning = if *.counter_clockwise { "counter-clockwise" } else { "clockwise" },
        sign = if *.counter_clockwise { ">" } else { "<" }
    )]
    Turning {
        /// PX4 motor number.
        motor: usize,
        /// The model.
        model: &'static str,
        /// The model's direction for that motor.
        counter_clockwise: bool,
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
    },
    /// `CA_ROTOR{i}_KM = 0`.
    #[error(
        "{origin} line {line}: {name} = 0 gives no turning direction and no yaw torque; `{model}` needs KM = D*CQ0/CT0 > 0 in magnitude, signed by the turning direction"
    )]
    ZeroKm {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// The parameter.
        name: String,
        /// The model.
        model: &'static str,
    },
    /// Two `|KM|` that differ: the model has one propeller for all rotors.
    #[error(
        "{origin}: |{first_name}| = {} (line {first_line}) and |{second_name}| = {} (line {second_line}) differ; `{model}` has one propeller, one CQ0, for all rotors",
        Num(*.first),
        Num(*.second)
    )]
    KmDiffers {
        /// The file.
        origin: String,
        /// The model.
        model: &'static str,
        /// The first KM parameter.
        first_name: String,
        /// Its line.
        first_line: usize,
        /// Its magnitude.
        first: f64,
        /// The KM parameter that differs.
        second_name: String,
        /// Its line.
        second_line: usize,
        /// Its magnitude.
        second: f64,
    },
    /// A thrust axis other than the model's.
    #[error(
        "{origin} line {line}: the thrust axis of motor {motor} is {file_axis}, `{model}`'s is {}: the axes are not parameters, they come from codegen/airframes/{model}.toml; other axes need a new airframe file",
        drone_dynamics::NumList(.model_axis)
    )]
    Axis {
        /// The file.
        origin: String,
        /// Line of the first axis component given.
        line: usize,
        /// PX4 motor number.
        motor: usize,
        /// The file's axis, normalised (PX4's defaults for components not
        /// given), and the components given: `[1, 0, 0] (CA_ROTOR0_AX = 1, ...)`.
        file_axis: String,
        /// The model's axis.
        model_axis: [f64; 3],
        /// The model.
        model: &'static str,
    },
    /// A position the seed quadrotor's square cannot have.
    #[error(
        "{origin} line {line}: {name} = {} does not fit the `{model}` model, whose rotors are the corners of a square of side l at height 0 ({why}); for another geometry use model quad_x, whose rotor positions are parameters",
        Num(*.value)
    )]
    NotSquare {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
        /// The model.
        model: &'static str,
        /// PX4 motor number.
        motor: usize,
        /// Where the model puts that motor and what the value should have
        /// been (`motor 1 at (l/2, l/2, 0): with l/2 = ...`).
        why: String,
    },
    /// A parameter value PX4 itself would refuse (a rotor count that is
    /// not a whole number).
    #[error("{origin} line {line}: {name} = {} {message}", Num(*.value))]
    BadValue {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
        /// What is wrong.
        message: String,
    },
}

/// A malformed parameter line, in the format it is in.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LineError {
    /// An airframe-script `param set` line.
    #[error(transparent)]
    Script(#[from] ScriptError),
    /// A QGroundControl row.
    #[error(transparent)]
    GroundStation(#[from] GroundStationError),
}
