//! Parsing what the user typed: numbers and comma-separated vectors, as
//! clap value parsers whose errors name the flag ([`Parsed`]), and the
//! length of a vector checked against what it holds ([`fixed_length`]).

use clap::builder::TypedValueParser;
use std::ffi::OsStr;

/// What is wrong with the text of one number.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NumberError {
    /// Nothing but blanks.
    #[error("expected a number, got nothing")]
    Empty,
    /// Text that `f64` does not read.
    #[error("`{0}` is not a number")]
    NotANumber(String),
}

/// What is wrong with a `NAME=VALUE` override.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OverrideError {
    /// No `=`.
    #[error("expected NAME=VALUE")]
    NoEquals,
    /// The value is not a number.
    #[error(transparent)]
    Value(NumberError),
}

/// A value typed on the command line that is not what its flag takes: not
/// a number, a vector of the wrong length, an unknown name.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValueError {
    /// A flag's number.
    #[error("{flag}: {problem}")]
    Number {
        /// The flag (`--dt`).
        flag: String,
        /// What is wrong.
        problem: NumberError,
    },
    /// One value of a comma-separated vector.
    #[error("{flag} value {index}{}: {problem}", Label(*.label))]
    Item {
        /// The flag (`--x`).
        flag: String,
        /// The value's 0-based position.
        index: usize,
        /// What the value is (`q`), where known: the model's label.
        label: Option<&'static str>,
        /// What is wrong.
        problem: NumberError,
    },
    /// A vector of another length than what it holds has.
    #[error(
        "{flag}: {what} expects {} comma-separated values ({}), got {got}",
        .labels.len(),
        .labels.join(", ")
    )]
    Length {
        /// The flag.
        flag: String,
        /// What the vector holds (`the state`, `quadrotor input`).
        what: String,
        /// The label of each value.
        labels: &'static [&'static str],
        /// The number of values given.
        got: usize,
    },
    /// A value that fits an `f64` but is beyond the range of `f32` (`--f32`).
    #[error("{flag} value {index}: {value} is beyond the range of f32")]
    BeyondF32 {
        /// The flag.
        flag: &'static str,
        /// The value's 0-based position.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A parameter override that is not `NAME=VALUE` with a number.
    #[error("{flag} {item}: {problem}")]
    Override {
        /// The flag (`--param`).
        flag: String,
        /// The override as typed.
        item: String,
        /// What is wrong.
        problem: OverrideError,
    },
    /// A name that is not one of a flag's choices.
    #[error("{flag}: unknown {kind} `{name}` (expected one of: {})", .known.join(", "))]
    UnknownName {
        /// The flag (`--controller`).
        flag: String,
        /// What the flag names (`controller`).
        kind: &'static str,
        /// The name typed.
        name: String,
        /// The names it takes.
        known: &'static [&'static str],
    },
    /// An unknown scenario name.
    #[error("{flag}: {source}")]
    Scenario {
        /// The flag (`--scenario`).
        flag: String,
        /// The name and the scenarios there are.
        source: dronegen_sim::UnknownScenario,
    },
}

/// ` (label)` when the label is known.
struct Label(Option<&'static str>);

impl std::fmt::Display for Label {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(label) => write!(f, " ({label})"),
            None => Ok(()),
        }
    }
}

/// A clap value parser of `T` from the text given to a flag: `parse(flag,
/// text)`, the flag named as typed (`--dt`) so that the error says where
/// it is. The error reaches `main` as the source of clap's
/// [`ErrorKind::ValueValidation`](clap::error::ErrorKind::ValueValidation)
/// error, and is printed as the CLI's one line.
#[derive(Clone, Copy)]
pub struct Parsed<T>(pub fn(&str, &str) -> Result<T, ValueError>);

impl<T: Clone + Send + Sync + 'static> TypedValueParser for Parsed<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        let flag = arg
            .and_then(clap::Arg::get_long)
            .map_or_else(String::new, |long| format!("--{long}"));
        let parse = self.0;
        // clap's own parser of `&str` refuses text that is not UTF-8 and
        // carries this error as the source of its own
        (move |text: &str| parse(&flag, text)).parse_ref(cmd, arg, value)
    }
}

/// The value parser of a number flag.
pub const NUMBER: Parsed<f64> = Parsed(number_flag);

/// The value parser of a comma-separated vector flag of any length: its
/// length is checked against the model with [`fixed_length`].
pub const VECTOR: Parsed<Vec<f64>> = Parsed(vector);

/// The value parser of `--velocity VN,VE,VD`.
pub const VELOCITY: Parsed<[f64; 3]> = Parsed(velocity);

/// The labels of `--velocity`.
const VELOCITY_LABELS: [&str; 3] = ["v_n", "v_e", "v_d"];

/// One number, blanks around it allowed.
pub fn number(text: &str) -> Result<f64, NumberError> {
    let t = text.trim();
    t.parse::<f64>().map_err(|_| {
        if t.is_empty() {
            NumberError::Empty
        } else {
            NumberError::NotANumber(t.to_string())
        }
    })
}

fn number_flag(flag: &str, text: &str) -> Result<f64, ValueError> {
    number(text).map_err(|problem| ValueError::Number {
        flag: flag.to_string(),
        problem,
    })
}

/// `v0,v1,...`, each value a number; an error names the first that is not
/// (unlabelled: what the values are depends on the model, which `main`
/// adds to the message).
pub fn vector(flag: &str, text: &str) -> Result<Vec<f64>, ValueError> {
    text.split(',')
        .enumerate()
        .map(|(index, item)| {
            number(item).map_err(|problem| ValueError::Item {
                flag: flag.to_string(),
                index,
                label: None,
                problem,
            })
        })
        .collect()
}

/// `VN,VE,VD`: the length first, then each value, named by its label.
fn velocity(flag: &str, text: &str) -> Result<[f64; 3], ValueError> {
    let count = text.split(',').count();
    if count != VELOCITY_LABELS.len() {
        return Err(length_error(
            flag,
            "the NED velocity",
            &VELOCITY_LABELS,
            count,
        ));
    }
    let values = vector(flag, text).map_err(|error| match error {
        ValueError::Item {
            flag,
            index,
            problem,
            ..
        } => ValueError::Item {
            flag,
            index,
            label: Some(VELOCITY_LABELS[index]),
            problem,
        },
        other => other,
    })?;
    fixed_length(flag, &values, "the NED velocity", &VELOCITY_LABELS)
}

fn length_error(flag: &str, what: &str, labels: &'static [&'static str], got: usize) -> ValueError {
    ValueError::Length {
        flag: flag.to_string(),
        what: what.to_string(),
        labels,
        got,
    }
}

/// `values` given to `flag` as `T`, an array of exactly `labels.len()`
/// numbers (for code generic over models, whose arrays are associated
/// types), or `Vec<f64>` of that length.
pub fn fixed_length<T: for<'a> TryFrom<&'a [f64]>>(
    flag: &str,
    values: &[f64],
    what: &str,
    labels: &'static [&'static str],
) -> Result<T, ValueError> {
    let wrong_length = || length_error(flag, what, labels, values.len());
    if values.len() != labels.len() {
        return Err(wrong_length());
    }
    // `labels` has the array's length, so this converts; if a model's labels
    // ever disagreed with its array, the message would still be the length's.
    T::try_from(values).map_err(|_| wrong_length())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_allow_blanks_and_name_what_is_wrong() {
        assert_eq!(number(" -0.5 "), Ok(-0.5));
        assert_eq!(number("  "), Err(NumberError::Empty));
        assert_eq!(
            number_flag("--dt", "fast").unwrap_err().to_string(),
            "--dt: `fast` is not a number"
        );
    }

    #[test]
    fn a_vector_names_its_first_bad_value_by_position() {
        assert_eq!(vector("--x", "1, 2,3"), Ok(vec![1.0, 2.0, 3.0]));
        assert_eq!(
            vector("--x", "1,,x").unwrap_err().to_string(),
            "--x value 1: expected a number, got nothing"
        );
    }

    #[test]
    fn a_velocity_is_checked_for_length_then_named_by_label() {
        assert_eq!(velocity("--velocity", "1,-2,3"), Ok([1.0, -2.0, 3.0]));
        assert_eq!(
            velocity("--velocity", "a,b").unwrap_err().to_string(),
            "--velocity: the NED velocity expects 3 comma-separated values (v_n, v_e, v_d), got 2"
        );
        assert_eq!(
            velocity("--velocity", "0,up,0").unwrap_err().to_string(),
            "--velocity value 1 (v_e): `up` is not a number"
        );
    }

    #[test]
    fn a_vector_of_the_wrong_length_names_both_lengths() {
        let labels: &'static [&'static str] = &["n1", "n2"];
        let error = fixed_length::<[f64; 2]>("--u", &[1.0], "quad input", labels).unwrap_err();
        assert_eq!(
            error.to_string(),
            "--u: quad input expects 2 comma-separated values (n1, n2), got 1"
        );
        assert_eq!(
            fixed_length::<Vec<f64>>("--u", &[1.0, 2.0], "quad input", labels),
            Ok(vec![1.0, 2.0])
        );
    }
}
