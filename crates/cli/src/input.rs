//! Parsing what the user typed: numbers, comma-separated vectors.

use crate::error::CliError;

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

/// Parses `v0,v1,...` given to `flag`, exactly `labels.len()` numbers.
pub fn parse_values(
    flag: &str,
    text: &str,
    what: &str,
    labels: &[&str],
) -> Result<Vec<f64>, CliError> {
    parse_array::<Vec<f64>>(flag, text, what, labels)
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
