//! Parsing what the user typed: model names, numbers, comma-separated vectors.

use crate::error::CliError;

/// The models of docs/model.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// Four rotors, rotor-speed input.
    Quadrotor,
    /// The quadrotor with a unit-quaternion attitude (13 states).
    QuadrotorQuat,
    /// Any aircraft, force and moment input.
    RigidBody,
}

impl Model {
    /// Parses `quadrotor`, `quadrotor_quat` or `rigid_body`.
    pub fn parse(name: &str) -> Result<Self, CliError> {
        match name {
            "quadrotor" => Ok(Model::Quadrotor),
            "quadrotor_quat" => Ok(Model::QuadrotorQuat),
            "rigid_body" => Ok(Model::RigidBody),
            _ => Err(CliError::UnknownModel(name.to_string())),
        }
    }

    /// The name, as in docs/model.md.
    pub fn name(self) -> &'static str {
        match self {
            Model::Quadrotor => "quadrotor",
            Model::QuadrotorQuat => "quadrotor_quat",
            Model::RigidBody => "rigid_body",
        }
    }
}

/// Parses one number given to `origin` (a flag, or `--param NAME=...`).
pub fn parse_number(origin: &str, text: &str) -> Result<f64, CliError> {
    let t = text.trim();
    t.parse::<f64>().map_err(|_| CliError::BadValue {
        origin: origin.to_string(),
        message: if t.is_empty() {
            "expected a number, got nothing".to_string()
        } else {
            format!("`{t}` is not a number")
        },
    })
}

/// Parses `v0,v1,...` given to `flag`, exactly `labels.len()` numbers.
pub fn parse_vector<const N: usize>(
    flag: &str,
    text: &str,
    what: &str,
    labels: &[&str; N],
) -> Result<[f64; N], CliError> {
    parse_array(flag, text, what, labels)
}

/// Parses `v0,v1,...` given to `flag` into `T`, an array of exactly
/// `labels.len()` numbers (for code generic over models, whose arrays are
/// associated types).
pub fn parse_array<T: for<'a> TryFrom<&'a [f64]>>(
    flag: &str,
    text: &str,
    what: &str,
    labels: &[&str],
) -> Result<T, CliError> {
    let items: Vec<&str> = text.split(',').collect();
    let wrong_length = || CliError::BadValue {
        origin: flag.to_string(),
        message: format!(
            "{what} expects {} comma-separated values ({}), got {}",
            labels.len(),
            labels.join(", "),
            items.len()
        ),
    };
    if items.len() != labels.len() {
        return Err(wrong_length());
    }
    let mut values = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        values.push(parse_number(
            &format!("{flag} value {i} ({})", labels[i]),
            item,
        )?);
    }
    // `labels` has the array's length, so this converts; if a model's labels
    // ever disagreed with its array, the message would still be the length's.
    T::try_from(values.as_slice()).map_err(|_| wrong_length())
}
