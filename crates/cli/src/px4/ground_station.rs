//! The rows of a QGroundControl parameter file: tab-separated `vehicle-id
//! component-id NAME VALUE type`, the type a MAVLink `MAV_PARAM_TYPE`.

use super::line::{NotFinite, Setting, is_name, value};

/// The fields of a row, for messages.
const FIELDS: &str = "vehicle-id, component-id, name, value, type";

/// `MAV_PARAM_TYPE_REAL32`: QGroundControl writes the `f32` with 18
/// digits; the value meant is the shortest decimal of that `f32` (`0.13`,
/// not `0.129999995...`).
const REAL32: u32 = 9;

/// What is wrong with a row.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GroundStationError {
    /// Not five fields.
    #[error(
        "a QGroundControl parameter line has 5 tab-separated fields ({fields}), this one {count}",
        fields = FIELDS
    )]
    FieldCount {
        /// The number of fields of the row.
        count: usize,
    },
    /// A component id that is not a whole number.
    #[error("component-id `{text}` is not a whole number ({fields})", fields = FIELDS)]
    Component {
        /// The field as written.
        text: String,
    },
    /// A name field that is not a parameter name.
    #[error("`{name}` is not a parameter name ({fields})", fields = FIELDS)]
    NotAName {
        /// The field as written.
        name: String,
    },
    /// A value that is not a finite number.
    #[error(transparent)]
    Value(#[from] NotFinite),
    /// A type field that is not a number.
    #[error("{name}: type `{text}` is not a MAVLink parameter type number")]
    Type {
        /// The parameter.
        name: String,
        /// The field as written.
        text: String,
    },
}

/// The tab-separated fields of `line` (trimmed), each trimmed.
fn fields(line: &str) -> Vec<&str> {
    line.split('\t').map(str::trim).collect()
}

/// Whether `line` (trimmed) is a row: two tab-separated fields or more,
/// the first a vehicle id. Anything else (shell lines such as
/// `. ${R}etc/init.d/rc.mc_defaults`) is not.
pub fn is_row(line: &str) -> bool {
    let fields = fields(line);
    fields.len() >= 2 && fields[0].parse::<u32>().is_ok()
}

/// The parameter a row (trimmed, [`is_row`]) sets.
pub fn parse_row(line: &str) -> Result<Setting<'_>, GroundStationError> {
    let fields = fields(line);
    let &[_, component, name, text, kind] = fields.as_slice() else {
        return Err(GroundStationError::FieldCount {
            count: fields.len(),
        });
    };
    if component.parse::<u32>().is_err() {
        return Err(GroundStationError::Component {
            text: component.to_string(),
        });
    }
    if !is_name(name) {
        return Err(GroundStationError::NotAName {
            name: name.to_string(),
        });
    }
    let value = value(name, text)?;
    let Ok(kind) = kind.parse::<u32>() else {
        return Err(GroundStationError::Type {
            name: name.to_string(),
            text: kind.to_string(),
        });
    };
    let value = if kind == REAL32 {
        (value as f32).to_string().parse().unwrap_or(value)
    } else {
        value
    };
    Ok(Setting { name, value })
}
