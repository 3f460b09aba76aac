//! The rotor parameters that have no counterpart in the model: each kind
//! is one note, so that nothing the file says is dropped silently.

use super::motors::{Field, Motors};
use crate::px4::layout::Px4Layout;
use crate::px4::params::Px4Entry;
use drone_dynamics::Num;

/// `a, b and c` of a list of names.
fn listing(names: &[String]) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// The entries of field `wanted` of every motor, in motor order.
fn of_field<'p>(motors: &Motors<'p>, wanted: fn(Field) -> bool) -> Vec<&'p Px4Entry> {
    motors
        .motors
        .iter()
        .flat_map(|motor| motor.fields.iter())
        .filter(|(field, _)| wanted(*field))
        .map(|&(_, entry)| entry)
        .collect()
}

/// `CA_ROTOR{i}_CT` is thrust per normalised actuator command, a property
/// of motor, ESC and battery: `C_T(J)` of the propeller does not give it.
pub fn ct_note(motors: &Motors) -> Option<String> {
    let cts: Vec<String> = of_field(motors, |f| f == Field::Ct)
        .iter()
        .map(|e| e.name.clone())
        .collect();
    if cts.is_empty() {
        return None;
    }
    let (verb, what) = if cts.len() == 1 {
        ("has", "")
    } else {
        ("have", "s")
    };
    Some(format!(
        "{} (thrust per normalised command) {verb} no counterpart in C_T(J); not used (thrust coefficient{what} of PX4's mixer, not of the propeller)",
        listing(&cts)
    ))
}

/// A non-zero `CA_ROTOR{i}_TILT`: tilt servos, which the model's fixed
/// axes do not have.
pub fn tilt_note(layout: &Px4Layout, motors: &Motors) -> Option<String> {
    let tilts: Vec<String> = of_field(motors, |f| f == Field::Tilt)
        .iter()
        .filter(|e| e.value != 0.0)
        .map(|e| format!("{} = {}", e.name, Num(e.value)))
        .collect();
    (!tilts.is_empty()).then(|| {
        format!(
            "{}: tilt servos are not modelled (`{}`'s axes are fixed); not used",
            listing(&tilts),
            layout.model
        )
    })
}

/// `CA_ROTOR*` names dronegen does not know: first those that are not
/// `CA_ROTOR{i}_*` (file order), then the unknown suffixes (motor order).
pub fn unknown_note(motors: &Motors) -> Option<String> {
    let unknown: Vec<String> = motors
        .unknown
        .iter()
        .copied()
        .chain(of_field(motors, |f| f == Field::Other))
        .map(|e| e.name.clone())
        .collect();
    (!unknown.is_empty()).then(|| {
        format!(
            "{}: not a rotor-geometry parameter dronegen knows; not used",
            listing(&unknown)
        )
    })
}

/// The parameters of motors beyond `CA_ROTOR_COUNT`, which PX4 ignores too
/// (a ground-station dump has every instance).
pub fn beyond_note(motors: &Motors) -> Option<String> {
    let count = motors.count.filter(|_| !motors.beyond.is_empty())?;
    let n = motors.beyond.len();
    Some(format!(
        "{n} parameter{} of motors beyond CA_ROTOR_COUNT = {} (line {}) ignored, as PX4 does",
        if n == 1 { "" } else { "s" },
        Num(count.value),
        count.line
    ))
}
