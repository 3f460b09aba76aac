//! Parsing what the user typed: model names, numbers, comma-separated vectors.

use crate::error::CliError;

/// The models of docs/model.md: the seed's quadrotor, the rigid body, and
/// the airframes of `codegen/airframes/`, each with Euler angles and with a
/// unit quaternion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// Four rotors, rotor-speed input.
    Quadrotor,
    /// The quadrotor with a unit-quaternion attitude (13 states).
    QuadrotorQuat,
    /// Any aircraft, force and moment input.
    RigidBody,
    /// PX4's quad-X, the x500's dimensions.
    QuadX,
    /// `quad_x` with a unit-quaternion attitude.
    QuadXQuat,
    /// PX4's hexa-X.
    HexX,
    /// `hex_x` with a unit-quaternion attitude.
    HexXQuat,
    /// PX4's coaxial octocopter.
    OctaCox,
    /// `octa_cox` with a unit-quaternion attitude.
    OctaCoxQuat,
}

impl Model {
    /// Every model with its name, in the order `dronegen models` lists them.
    pub const ALL: [(Model, &'static str); 9] = [
        (Model::Quadrotor, "quadrotor"),
        (Model::QuadrotorQuat, "quadrotor_quat"),
        (Model::RigidBody, "rigid_body"),
        (Model::QuadX, "quad_x"),
        (Model::QuadXQuat, "quad_x_quat"),
        (Model::HexX, "hex_x"),
        (Model::HexXQuat, "hex_x_quat"),
        (Model::OctaCox, "octa_cox"),
        (Model::OctaCoxQuat, "octa_cox_quat"),
    ];

    /// Parses a model name (`quadrotor`, `quad_x_quat`, ...).
    pub fn parse(name: &str) -> Result<Self, CliError> {
        Self::ALL
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(m, _)| *m)
            .ok_or_else(|| CliError::UnknownModel(name.to_string()))
    }

    /// The name, as in docs/model.md.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(m, _)| *m == self)
            .map_or("", |(_, n)| n)
    }

    /// The names of every model, comma-separated (for messages).
    pub fn names() -> String {
        Self::ALL.map(|(_, n)| n).join(", ")
    }
}

/// The one place that maps a model name to its types. Two forms:
///
/// - `for_model!(model, |M, E| body, rigid_body => other)`: `body` with the
///   type names `M` (the model type) and `E` (the Euler-angle model of the
///   same airframe, the one trims and controllers are designed on) bound,
///   for every rotor-speed model;
/// - `for_model!(model, euler: |E| body, quaternion: |Q, E| body,
///   rigid_body => other)`: one body for the Euler-angle models, one for the
///   quaternion models (`Q`, and `E` its Euler-angle twin).
macro_rules! for_model {
    ($model:expr, |$m:ident, $e:ident| $rotors:expr, rigid_body => $rigid:expr $(,)?) => {
        $crate::input::for_model!(
            $model,
            euler: |$e| {
                #[allow(dead_code)]
                type $m = $e;
                $rotors
            },
            quaternion: |$m, $e| $rotors,
            rigid_body => $rigid,
        )
    };
    (
        $model:expr,
        euler: |$eu:ident| $euler:expr,
        quaternion: |$q:ident, $qe:ident| $quaternion:expr,
        rigid_body => $rigid:expr $(,)?
    ) => {{
        use $crate::input::Model;
        match $model {
            Model::Quadrotor => {
                type $eu = drone_dynamics::Quadrotor;
                $euler
            }
            Model::QuadX => {
                type $eu = drone_dynamics::QuadX;
                $euler
            }
            Model::HexX => {
                type $eu = drone_dynamics::HexX;
                $euler
            }
            Model::OctaCox => {
                type $eu = drone_dynamics::OctaCox;
                $euler
            }
            Model::QuadrotorQuat => {
                type $q = drone_dynamics::QuadrotorQuat;
                type $qe = drone_dynamics::Quadrotor;
                $quaternion
            }
            Model::QuadXQuat => {
                type $q = drone_dynamics::QuadXQuat;
                type $qe = drone_dynamics::QuadX;
                $quaternion
            }
            Model::HexXQuat => {
                type $q = drone_dynamics::HexXQuat;
                type $qe = drone_dynamics::HexX;
                $quaternion
            }
            Model::OctaCoxQuat => {
                type $q = drone_dynamics::OctaCoxQuat;
                type $qe = drone_dynamics::OctaCox;
                $quaternion
            }
            Model::RigidBody => $rigid,
        }
    }};
}
pub(crate) use for_model;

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
