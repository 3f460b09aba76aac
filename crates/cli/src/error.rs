//! The CLI's errors: each says what was wrong and where, on one line.

use crate::input::ValueError;
use crate::px4::Px4Error;
use drone_dynamics::{InputError, LengthError, Num, ParamError};
use dronegen_control::{DiscretizeError, TrimError};
use dronegen_sim::SimError;
use std::fmt;

/// Everything that makes `dronegen` exit with status 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// MODEL is not a model name.
    #[error("unknown model `{0}` (expected one of: {names})", names = drone_dynamics::MODELS.join(", "))]
    UnknownModel(String),
    /// A model the subcommand does not offer (yet).
    #[error("{command} does not support model `{model}` (supported: {supported})")]
    UnsupportedModel {
        /// The subcommand.
        command: &'static str,
        /// The model.
        model: &'static str,
        /// The models it supports.
        supported: &'static str,
    },
    /// A parameter name the model does not have.
    #[error("{origin}: unknown {model} parameter `{name}` (known: {})", .known.join(", "))]
    UnknownParam {
        /// Where the name came from.
        origin: Origin,
        /// The model.
        model: &'static str,
        /// The name.
        name: String,
        /// The model's parameter names.
        known: &'static [&'static str],
    },
    /// A value typed on the command line that its flag does not take.
    #[error(transparent)]
    Value(#[from] ValueError),
    /// A file of `--params` or `--px4` cannot be read.
    #[error("{flag} {path}: cannot read: {source}")]
    ReadFile {
        /// `--params` or `--px4`.
        flag: &'static str,
        /// The file.
        path: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// The `--params` file is not TOML.
    #[error(
        "--params {path}: {}{}",
        Position(*.at),
        .source.message().trim().replace('\n', " ")
    )]
    ParamsToml {
        /// The file.
        path: String,
        /// 1-based line and column of the error, where TOML gives one.
        at: Option<(usize, usize)>,
        /// The TOML error (boxed, like [`CliError::Px4`]'s).
        source: Box<toml::de::Error>,
    },
    /// A `--params` entry that is not a number.
    #[error("--params {path}: `{name}` must be a number, got a {found}")]
    ParamNotANumber {
        /// The file.
        path: String,
        /// The entry.
        name: String,
        /// The TOML type it has (`string`).
        found: &'static str,
    },
    /// The `--px4` file is malformed, or does not fit the model.
    #[error("--px4 {path}: {source}")]
    Px4 {
        /// The file.
        path: String,
        /// What is wrong, with the line and the parameter (boxed: it is
        /// large, and every `Result` of the CLI carries the error's size).
        source: Box<Px4Error>,
    },
    /// `--px4` for a model without rotors.
    #[error("--px4 {path}: {model} has no rotors to map")]
    Px4NoRotors {
        /// The file.
        path: String,
        /// The model.
        model: &'static str,
    },
    /// The parameters are not physical (drone_dynamics validation).
    #[error("invalid {model} parameters ({sources}): {source}")]
    InvalidParams {
        /// The model.
        model: &'static str,
        /// Which sources were applied, or which step refused them.
        sources: Sources,
        /// The validation failure.
        source: ParamError,
    },
    /// The model rejected x or u.
    #[error("{command}: {source}")]
    Input {
        /// The subcommand.
        command: &'static str,
        /// What the model rejected.
        source: InputError,
    },
    /// A slice of another length than the model's, where the lengths were
    /// checked before (the run-time interface checks again).
    #[error("{}: {source}", .source.argument)]
    Length {
        /// The argument and both lengths.
        source: LengthError,
    },
    /// `step --dt` is a step length the model refuses.
    #[error("--dt: {source}")]
    StepLength {
        /// Why.
        source: InputError,
    },
    /// `linearize --dt`: the zero-order hold failed.
    #[error("--dt: {source}")]
    Discretize {
        /// Why.
        source: DiscretizeError,
    },
    /// `linearize --dt`: a sample time that is not positive and finite.
    #[error(
        "--dt: the sample time must be positive and finite, got {} s",
        Num(*.dt)
    )]
    SampleTime {
        /// The sample time, s.
        dt: f64,
    },
    /// A flight condition for a model without a trim solver.
    #[error(
        "{flag}: {model} has no trim solver and is linearized at rest; flight conditions are for quadrotor and quadrotor_quat"
    )]
    NoTrimSolver {
        /// The flag (`--velocity`, `--climb`, `--yaw`).
        flag: &'static str,
        /// The model.
        model: &'static str,
    },
    /// `simulate --compare` names the controller of `--controller`.
    #[error("--compare: `{name}` is the --controller already: compare with the other one")]
    SameController {
        /// The controller.
        name: &'static str,
    },
    /// A result is not finite (input far out of range).
    #[error(
        "{command}: {output}[{index}] is not finite ({}); the input is out of the model's range",
        Num(*.value)
    )]
    NotFinite {
        /// The subcommand.
        command: &'static str,
        /// Which output (`xdot`, `A (column-major)`).
        output: String,
        /// The entry's position in it.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// No trim found.
    #[error("{0}")]
    Trim(#[from] TrimError),
    /// The simulation failed.
    #[error("{0}")]
    Sim(#[from] SimError),
    /// The MPC could not be designed.
    #[error("{0}")]
    Mpc(#[from] dronegen_mpc::MpcError),
    /// MPPI could not be designed.
    #[error("{0}")]
    Mppi(#[from] dronegen_mpc::MppiError),
    /// JSON serialization failed.
    #[error("cannot serialize the output: {0}")]
    Json(#[from] serde_json::Error),
    /// Writing to stdout failed.
    #[error("cannot write to stdout: {0}")]
    Stdout(std::io::Error),
}

/// Where a parameter value came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// The `--params` file.
    File(String),
    /// The `--px4` file.
    Px4(String),
    /// One `--param NAME=VALUE`, as typed.
    Override(String),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::File(path) => write!(f, "--params {path}"),
            Origin::Px4(path) => write!(f, "--px4 {path}"),
            Origin::Override(item) => write!(f, "--param {item}"),
        }
    }
}

/// What made the parameters that validation refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sources {
    /// The defaults with these sources applied, in order (none: `defaults`).
    Applied(Vec<Origin>),
    /// The model built from parameters that were valid as a set.
    Validated,
    /// The parameters rounded to `f32` by name (`--f32`).
    RoundedToF32,
    /// The `f32` model built from the rounded parameters.
    RoundedAndValidated,
}

impl fmt::Display for Sources {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Sources::Applied(origins) if origins.is_empty() => f.write_str("defaults"),
            Sources::Applied(origins) => {
                for (i, origin) in origins.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{origin}")?;
                }
                Ok(())
            }
            Sources::Validated => f.write_str("validated"),
            Sources::RoundedToF32 => f.write_str("rounded to f32"),
            Sources::RoundedAndValidated => f.write_str("rounded to f32 and validated"),
        }
    }
}

/// `line L, column C: ` of a TOML error, where it has a position.
struct Position(Option<(usize, usize)>);

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some((line, column)) => write!(f, "line {line}, column {column}: "),
            None => Ok(()),
        }
    }
}
