//! The JSON output of the subcommands: one field a line, each row of a
//! matrix on its own line, and no non-finite number (JSON has none).

use crate::error::CliError;
use std::io::Write;

/// Row-major nested rows of a flat column-major `rows x cols` matrix (the
/// storage of the generated functions): `result[i][j] = flat[j * rows + i]`.
pub fn row_major(flat: &[f64], rows: usize, cols: usize) -> Vec<Vec<f64>> {
    (0..rows)
        .map(|i| (0..cols).map(|j| flat[j * rows + i]).collect())
        .collect()
}

/// Fails on the first non-finite entry of `values` (JSON has no NaN).
pub fn ensure_finite(command: &'static str, name: &str, values: &[f64]) -> Result<(), CliError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(CliError::NotFinite {
            command,
            output: name.to_string(),
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// One field of a JSON object: its name and value.
pub type Field = (&'static str, serde_json::Value);

/// A JSON object of `fields`, in that order, each on its own line and each row
/// of a matrix (an array of arrays) on its own line; numbers round-trip exactly.
pub fn to_json(fields: &[Field]) -> Result<String, CliError> {
    let mut text = String::from("{\n");
    for (k, (name, field)) in fields.iter().enumerate() {
        text.push_str(&format!("  {}: ", serde_json::to_string(name)?));
        match field {
            serde_json::Value::Array(rows)
                if !rows.is_empty() && rows.iter().all(serde_json::Value::is_array) =>
            {
                text.push_str("[\n");
                for (i, row) in rows.iter().enumerate() {
                    let sep = if i + 1 < rows.len() { "," } else { "" };
                    text.push_str(&format!("    {}{sep}\n", serde_json::to_string(row)?));
                }
                text.push_str("  ]");
            }
            other => text.push_str(&serde_json::to_string(other)?),
        }
        text.push_str(if k + 1 < fields.len() { ",\n" } else { "\n" });
    }
    text.push_str("}\n");
    Ok(text)
}

/// [`to_json`] to `out`.
pub fn print_json(out: &mut dyn Write, fields: &[Field]) -> Result<(), CliError> {
    let text = to_json(fields)?;
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
