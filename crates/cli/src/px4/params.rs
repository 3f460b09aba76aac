//! A PX4 parameter file read line by line, either format on any line: the
//! parameters it sets, each once, with the line that set it.

use super::error::{LineError, Px4Error};
use super::line::Setting;
use super::{ground_station, script};
use std::collections::HashMap;

/// One parameter read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Px4Entry {
    /// PX4's name, as written (`CA_ROTOR0_PX`).
    pub name: String,
    /// Its value. A QGroundControl entry of type REAL32 (9) is the shortest
    /// decimal of its `f32`: `0.129999995231628418` reads as `0.13`.
    pub value: f64,
    /// The 1-based line it is on.
    pub line: usize,
}

/// The PX4 parameters of one file, each name once, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Px4Params {
    origin: String,
    entries: Vec<Px4Entry>,
    index: HashMap<String, usize>,
}

impl Px4Params {
    /// Where the parameters come from (the file name given to [`parse`]).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The entry of parameter `name`, if the file sets it.
    pub fn entry(&self, name: &str) -> Option<&Px4Entry> {
        self.index.get(name).map(|&i| &self.entries[i])
    }

    /// The value of parameter `name`, if the file sets it.
    #[cfg(test)]
    pub fn get(&self, name: &str) -> Option<f64> {
        self.entry(name).map(|e| e.value)
    }

    /// Every parameter, in the order of the lines that first set it.
    pub fn entries(&self) -> &[Px4Entry] {
        &self.entries
    }

    /// The number of distinct parameters.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the file sets no parameter.
    #[cfg(test)]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// The parameter one line sets, `None` for a line that sets nothing.
fn parse_line(line: &str) -> Result<Option<Setting<'_>>, LineError> {
    let trimmed = line.trim();
    if trimmed.is_empty() || trimmed.starts_with('#') {
        Ok(None)
    } else if script::is_param_command(trimmed) {
        Ok(script::parse_line(trimmed)?)
    } else if ground_station::is_row(trimmed) {
        Ok(Some(ground_station::parse_row(trimmed)?))
    } else {
        Ok(None)
    }
}

/// Parses PX4 parameters from `text`, read from `origin` (a file name, for
/// messages). Each line is one of:
///
/// - an airframe-script line `param set NAME VALUE` or `param set-default
///   NAME VALUE` (PX4's optional `fail` and a `# comment` may follow);
/// - a QGroundControl parameter-file line, tab-separated
///   `vehicle-id component-id NAME VALUE type` (a REAL32 value, type 9, is
///   the shortest decimal of its `f32`);
/// - anything else (blank, `#` comments, shell lines, other `param`
///   commands), ignored.
///
/// # Errors
///
/// A parameter line that is malformed ([`Px4Error::Syntax`], naming the
/// line), or one name set twice with different values
/// ([`Px4Error::Conflict`], naming both lines).
pub fn parse(text: &str, origin: &str) -> Result<Px4Params, Px4Error> {
    let mut params = Px4Params {
        origin: origin.to_string(),
        entries: Vec::new(),
        index: HashMap::new(),
    };
    for (i, line) in text.lines().enumerate() {
        let line_number = i + 1;
        let parsed = parse_line(line).map_err(|error| Px4Error::Syntax {
            origin: origin.to_string(),
            line: line_number,
            error,
        })?;
        let Some(Setting { name, value }) = parsed else {
            continue;
        };
        if let Some(first) = params.entry(name) {
            if first.value != value {
                return Err(Px4Error::Conflict {
                    origin: origin.to_string(),
                    name: name.to_string(),
                    first_line: first.line,
                    first: first.value,
                    second_line: line_number,
                    second: value,
                });
            }
            continue;
        }
        params.index.insert(name.to_string(), params.entries.len());
        params.entries.push(Px4Entry {
            name: name.to_string(),
            value,
            line: line_number,
        });
    }
    Ok(params)
}
