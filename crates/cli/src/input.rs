//! Parsing what the user typed: model names, numbers, comma-separated vectors.

use crate::error::CliError;

/// A model of docs/model.md by name: `rigid_body` or one of the rotor-speed
/// models the generated crate registers ([`drone_dynamics::MULTIROTORS`]:
/// the seed's quadrotor and every airframe of `codegen/airframes/`, each
/// with Euler angles and as `NAME_quat` with a unit quaternion).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Model(&'static str);

/// The model that is not flown by rotor speeds.
pub const RIGID_BODY: &str = "rigid_body";

impl Model {
    /// Every model, in the order `dronegen models` lists them: the
    /// rotor-speed models, then `rigid_body`.
    pub fn all() -> impl Iterator<Item = Model> {
        drone_dynamics::MULTIROTORS
            .into_iter()
            .chain([RIGID_BODY])
            .map(Model)
    }

    /// Parses a model name (`quadrotor`, `quad_x_quat`, ...).
    pub fn parse(name: &str) -> Result<Self, CliError> {
        Self::all()
            .find(|m| m.0 == name)
            .ok_or_else(|| CliError::UnknownModel(name.to_string()))
    }

    /// The name, as in docs/model.md.
    pub fn name(self) -> &'static str {
        self.0
    }

    /// `true` for `rigid_body`, the one model not flown by rotor speeds.
    pub fn is_rigid_body(self) -> bool {
        self.0 == RIGID_BODY
    }

    /// The names of every model, comma-separated (for messages).
    pub fn names() -> String {
        Self::all().map(Model::name).collect::<Vec<_>>().join(", ")
    }
}

/// The one place that maps a model to its types, through the generated
/// crate's registry ([`drone_dynamics::for_multirotor`]). Two forms:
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
    ) => {
        // a parsed model is a rotor-speed model or rigid_body
        drone_dynamics::for_multirotor!(
            $crate::input::Model::name($model),
            euler: |$eu| $euler,
            quaternion: |$q, $qe| $quaternion,
            other => $rigid,
        )
    };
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
    labels: &[&str],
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
