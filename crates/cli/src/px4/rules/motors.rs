//! The rotor count and the motor numbering: `CA_ROTOR{i}_*` is PX4 motor
//! `i + 1`, our rotor with that PX4 motor number; `CA_ROTOR_COUNT`, if
//! given, must be the model's and bounds the motors PX4 reads.

use crate::px4::error::Px4Error;
use crate::px4::layout::Px4Layout;
use crate::px4::params::{Px4Entry, Px4Params};

/// What a `CA_ROTOR{i}_*` parameter is about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field {
    /// `_PX`, `_PY`, `_PZ`: coordinate 0, 1, 2.
    Position(usize),
    /// `_AX`, `_AY`, `_AZ`: component 0, 1, 2.
    Axis(usize),
    /// `_KM`.
    Km,
    /// `_CT`.
    Ct,
    /// `_TILT`.
    Tilt,
    /// Any other suffix.
    Other,
}

/// `CA_ROTOR{index}_{field}`, or `None` for any other name.
fn rotor_parameter(name: &str) -> Option<(usize, Field)> {
    let rest = name.strip_prefix("CA_ROTOR")?;
    let (index, suffix) = rest.split_once('_')?;
    if index.is_empty() || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let index = index.parse().ok()?;
    let field = match suffix {
        "PX" => Field::Position(0),
        "PY" => Field::Position(1),
        "PZ" => Field::Position(2),
        "AX" => Field::Axis(0),
        "AY" => Field::Axis(1),
        "AZ" => Field::Axis(2),
        "KM" => Field::Km,
        "CT" => Field::Ct,
        "TILT" => Field::Tilt,
        _ => Field::Other,
    };
    Some((index, field))
}

/// The rotor parameters of one PX4 motor of the model.
#[derive(Clone, Debug)]
pub struct Motor<'p> {
    /// The PX4 motor index (0-based: the `i` of `CA_ROTOR{i}`).
    pub index: usize,
    /// Our rotor index (0-based) of that motor.
    pub rotor: usize,
    /// Its parameters, in file order.
    pub fields: Vec<(Field, &'p Px4Entry)>,
}

impl Motor<'_> {
    /// The PX4 motor number (1-based), as in messages.
    pub fn number(&self) -> usize {
        self.index + 1
    }
}

/// The `CA_ROTOR*` parameters of a file sorted by PX4 motor: what the
/// other rules read.
#[derive(Clone, Debug)]
pub struct Motors<'p> {
    /// Where the parameters come from.
    pub origin: &'p str,
    /// `CA_ROTOR_COUNT`, if the file sets it.
    pub count: Option<&'p Px4Entry>,
    /// Every motor of the model, in PX4 order, with its parameters.
    pub motors: Vec<Motor<'p>>,
    /// The `CA_ROTOR{i}_*` of motors beyond `CA_ROTOR_COUNT`, ignored.
    pub beyond: Vec<&'p Px4Entry>,
    /// The `CA_ROTOR*` names that are not `CA_ROTOR{i}_*`, in file order.
    pub unknown: Vec<&'p Px4Entry>,
}

/// `CA_ROTOR_COUNT`, if `px4` sets it: a whole number, the model's rotor
/// count.
pub fn rotor_count<'p>(
    layout: &Px4Layout,
    px4: &'p Px4Params,
) -> Result<Option<&'p Px4Entry>, Px4Error> {
    let Some(entry) = px4.entry("CA_ROTOR_COUNT") else {
        return Ok(None);
    };
    if entry.value.fract() != 0.0 || entry.value < 0.0 {
        return Err(Px4Error::NotACount {
            origin: px4.origin().to_string(),
            line: entry.line,
            name: entry.name.clone(),
            value: entry.value,
        });
    }
    let rotors = layout.rotor_count();
    if entry.value != rotors as f64 {
        return Err(Px4Error::RotorCount {
            model: layout.model,
            rotors,
            origin: px4.origin().to_string(),
            count: entry.value,
            line: entry.line,
        });
    }
    Ok(Some(entry))
}

/// The `CA_ROTOR*` parameters of `px4` by motor: a motor the model lacks
/// is ignored when `count` (the file's [`rotor_count`]) says PX4 reads
/// none beyond it, and an error without it.
pub fn by_motor<'p>(
    layout: &Px4Layout,
    px4: &'p Px4Params,
    count: Option<&'p Px4Entry>,
) -> Result<Motors<'p>, Px4Error> {
    let rotors = layout.rotor_count();
    let mut motors: Vec<Motor> = (0..rotors)
        .map(|index| Motor {
            index,
            rotor: layout.rotor_of_index(index),
            fields: Vec::new(),
        })
        .collect();
    let mut beyond = Vec::new();
    let mut unknown = Vec::new();
    for entry in px4.entries() {
        if !entry.name.starts_with("CA_ROTOR") || entry.name == "CA_ROTOR_COUNT" {
            continue;
        }
        let Some((index, field)) = rotor_parameter(&entry.name) else {
            unknown.push(entry);
            continue;
        };
        if index >= rotors {
            if count.is_none() {
                return Err(Px4Error::NoSuchMotor {
                    origin: px4.origin().to_string(),
                    line: entry.line,
                    name: entry.name.clone(),
                    motor: index + 1,
                    model: layout.model,
                    rotors,
                });
            }
            beyond.push(entry);
            continue;
        }
        motors[index].fields.push((field, entry));
    }
    Ok(Motors {
        origin: px4.origin(),
        count,
        motors,
        beyond,
        unknown,
    })
}
