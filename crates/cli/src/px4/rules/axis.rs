//! The thrust axes: they come from the airframe file, not from parameters,
//! so `CA_ROTOR{i}_AX/AY/AZ` must give the model's.

use super::motors::{Field, Motor, Motors};
use crate::px4::error::Px4Error;
use crate::px4::layout::Px4Layout;

/// PX4's axis for components not given: `[0, 0, -1]`, thrust up.
const DEFAULT_AXIS: [f64; 3] = [0.0, 0.0, -1.0];

/// Per component, how far a normalised axis may be from the model's.
const TOLERANCE: f64 = 1e-6;

/// `a` scaled to length 1; `None` for a zero or non-finite vector.
fn normalised(a: [f64; 3]) -> Option<[f64; 3]> {
    let length = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (length.is_finite() && length > 0.0).then(|| a.map(|c| c / length))
}

/// Every motor's axis, where the file gives one, is the model's.
pub fn check_axes(layout: &Px4Layout, motors: &Motors) -> Result<(), Px4Error> {
    motors
        .motors
        .iter()
        .try_for_each(|motor| check_axis(layout, motor, motors.origin))
}

/// The axis of `motor`, if the file gives a component of it, is the
/// model's after normalisation (PX4 normalises), with PX4's defaults for
/// the components not given.
fn check_axis(layout: &Px4Layout, motor: &Motor, origin: &str) -> Result<(), Px4Error> {
    let given: Vec<_> = motor
        .fields
        .iter()
        .filter_map(|&(field, entry)| match field {
            Field::Axis(c) => Some((c, entry)),
            _ => None,
        })
        .collect();
    let Some(&(_, first)) = given.first() else {
        return Ok(());
    };
    let mut axis = DEFAULT_AXIS;
    for &(c, entry) in &given {
        axis[c] = entry.value;
    }
    let model_axis = normalised(layout.axis[motor.rotor]).unwrap_or(layout.axis[motor.rotor]);
    let file_axis = normalised(axis);
    let same = file_axis.is_some_and(|a| {
        a.iter()
            .zip(model_axis)
            .all(|(x, y)| (x - y).abs() <= TOLERANCE)
    });
    if same {
        return Ok(());
    }
    Err(Px4Error::Axis {
        origin: origin.to_string(),
        line: first.line,
        motor: motor.number(),
        file_axis: file_axis.unwrap_or(axis),
        given: given
            .iter()
            .map(|(_, e)| (e.name.clone(), e.value))
            .collect(),
        model_axis,
        model: layout.model,
    })
}
