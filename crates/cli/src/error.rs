//! The CLI's errors: each says what was wrong and where, on one line.

use drone_dynamics::{InputError, Num, ParamError};
use dronegen_control::TrimError;
use dronegen_sim::SimError;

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
    #[error("{origin}: unknown {model} parameter `{name}` (known: {known})")]
    UnknownParam {
        /// Where the name came from (`--param ...` or the file).
        origin: String,
        /// The model.
        model: &'static str,
        /// The name.
        name: String,
        /// The model's parameter names.
        known: String,
    },
    /// Malformed command-line input (not a number, wrong length, bad syntax).
    #[error("{origin}: {message}")]
    BadValue {
        /// The flag or file position.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// The parameter file cannot be read or parsed.
    #[error("--params {path}: {message}")]
    ParamsFile {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The PX4 parameter file of `--px4` cannot be read, or does not fit
    /// the model.
    #[error("--px4 {path}: {message}")]
    Px4File {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The parameters are not physical (drone_dynamics validation).
    #[error("invalid {model} parameters ({origin}): {source}")]
    InvalidParams {
        /// The model.
        model: &'static str,
        /// Which sources were applied.
        origin: String,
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
    /// A result is not finite (input far out of range).
    #[error(
        "{command}: {what} is not finite ({}); the input is out of the model's range",
        Num(*.value)
    )]
    NotFinite {
        /// The subcommand.
        command: &'static str,
        /// Which output entry.
        what: String,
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
    /// JSON serialization failed.
    #[error("cannot serialize the output: {0}")]
    Json(#[from] serde_json::Error),
    /// Writing to stdout failed.
    #[error("cannot write to stdout: {0}")]
    Stdout(std::io::Error),
}
