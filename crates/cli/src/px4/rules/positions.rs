//! `CA_ROTOR{i}_PX/PY/PZ`: the rotor positions, parameters `x{k}, y{k},
//! z{k}` of our rotor `k`, or for the seed quadrotor's square its side `l`.

use super::motors::{Field, Motors};
use super::square;
use crate::px4::error::Px4Error;
use crate::px4::layout::{Positions, Px4Layout};
use crate::px4::model_params::set;
use drone_dynamics::ParameterSet;

/// Sets the positions the file gives, as the layout's positions are
/// parameters; a note when the square's side moves rotors the file leaves
/// out.
pub fn apply_positions<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    motors: &Motors,
) -> Result<Option<String>, Px4Error> {
    match layout.positions {
        Positions::PerRotor => {
            per_rotor(params, motors);
            Ok(None)
        }
        Positions::Square { corners } => square::apply_square(params, layout, corners, motors),
    }
}

/// Each coordinate given sets `x{k}`, `y{k}` or `z{k}` of its rotor; the
/// others keep their values.
fn per_rotor<P: ParameterSet>(params: &mut P, motors: &Motors) {
    for motor in &motors.motors {
        let rotor = motor.rotor + 1;
        for &(field, entry) in &motor.fields {
            if let Field::Position(c) = field {
                let axis = ["x", "y", "z"][c];
                set(params, &format!("{axis}{rotor}"), entry.value);
            }
        }
    }
}
