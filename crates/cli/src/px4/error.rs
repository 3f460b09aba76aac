//! What is wrong with a PX4 parameter file, or with applying it to a
//! model: each error one line naming the file, the line and the parameter.

use super::export::number;
use super::ground_station::GroundStationError;
use super::script::ScriptError;
use drone_dynamics::{Num, NumList};
use std::fmt;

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
    /// `CA_ROTOR_COUNT` is not a whole number, which PX4 itself refuses.
    #[error("{origin} line {line}: {name} = {} is not a rotor count (a whole number)", Num(*.value))]
    NotACount {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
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
        "{origin} line {line}: the thrust axis of motor {motor} is {} ({}), `{model}`'s is {}: the axes are not parameters, they come from codegen/airframes/{model}.toml; other axes need a new airframe file",
        NumList(.file_axis),
        Assignments(.given),
        NumList(.model_axis)
    )]
    Axis {
        /// The file.
        origin: String,
        /// Line of the first axis component given.
        line: usize,
        /// PX4 motor number.
        motor: usize,
        /// The file's axis (PX4's defaults `0, 0, -1` for components not
        /// given), normalised as PX4 does, or as given when it has no
        /// direction.
        file_axis: [f64; 3],
        /// The components given, `(parameter, value)` in file order.
        given: Box<[(String, f64)]>,
        /// The model's axis.
        model_axis: [f64; 3],
        /// The model.
        model: &'static str,
    },
    /// A position the seed quadrotor's square cannot have.
    #[error(
        "{origin} line {line}: {name} = {} does not fit the `{model}` model, whose rotors are the corners of a square of side l at height 0 (motor {motor} at {}: {reason}); for another geometry use model quad_x, whose rotor positions are parameters",
        Num(*.value),
        Corner(*.corner)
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
        /// Where the model puts that motor: its corner in units of `l/2`.
        corner: [f64; 2],
        /// Why the value does not fit (boxed: the rarest error need not
        /// make every `Result` of the module larger).
        reason: Box<OffSquare>,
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

/// Why a position is off the seed quadrotor's square.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OffSquare {
    /// The coordinate that sets the half side `l/2` gives one that is not
    /// positive (a mirrored square).
    #[error("it gives l/2 = {}, not positive", Num(*.half))]
    HalfSide {
        /// The half side it gives.
        half: f64,
    },
    /// The coordinate is not its corner times the half side.
    #[error("with l/2 = {} from {from} it would be {}", Num(*.half), number(*.expected))]
    Coordinate {
        /// The half side `l/2`.
        half: f64,
        /// Where the half side comes from.
        from: HalfSideFrom,
        /// The coordinate it gives this one.
        expected: f64,
    },
}

/// Where the seed quadrotor's half side `l/2` comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum HalfSideFrom {
    /// The model's `l`, which the file leaves as it is.
    Current {
        /// The side.
        l: f64,
    },
    /// A coordinate of the file.
    Entry {
        /// The parameter.
        name: String,
        /// Its line.
        line: usize,
    },
}

impl fmt::Display for HalfSideFrom {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HalfSideFrom::Current { l } => write!(f, "the current l = {}", Num(*l)),
            HalfSideFrom::Entry { name, line } => write!(f, "{name} (line {line})"),
        }
    }
}

/// `A = 1, B = 2` of `(name, value)` pairs.
struct Assignments<'a>(&'a [(String, f64)]);

impl fmt::Display for Assignments<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (name, value)) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{name} = {}", Num(*value))?;
        }
        Ok(())
    }
}

/// A corner of the square in units of `l/2`, as `(l/2, -l/2, 0)`.
struct Corner([f64; 2]);

impl fmt::Display for Corner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let coordinate = |c: f64| {
            if c == 0.0 {
                "0".to_string()
            } else if c == 1.0 {
                "l/2".to_string()
            } else if c == -1.0 {
                "-l/2".to_string()
            } else {
                format!("{}*l/2", Num(c))
            }
        };
        write!(
            f,
            "({}, {}, 0)",
            coordinate(self.0[0]),
            coordinate(self.0[1])
        )
    }
}
