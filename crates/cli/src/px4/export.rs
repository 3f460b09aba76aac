//! The rotor table of a model written as PX4 `param set` lines.

use super::layout::Px4Layout;
use super::model_params::{km_magnitude, rotor_position};
use drone_dynamics::{Num, ParameterSet};
use std::fmt::Write as _;

/// A number as PX4's `param set` and people read it: the shortest decimal
/// that reads back to the same `f64`, scientific outside `[1e-4, 1e16)`,
/// `0` for either zero.
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    Num(v).to_string()
}

/// The `param set` lines of `params` (the parameters of `layout`'s model):
/// a comment header, `CA_ROTOR_COUNT`, then per PX4 motor in order
/// `CA_ROTOR{i}_PX/PY/PZ` (m, FRD), `_AX/_AY/_AZ` (always written, also
/// PX4's default `[0, 0, -1]`) and `_KM` (`D*CQ0/CT0`, positive for a
/// counter-clockwise rotor). `CA_ROTOR{i}_CT` is not written (thrust per
/// normalised command: not a property of the model). Numbers are the
/// shortest decimals that read back to the same `f64` ([`number`]).
///
/// # Panics
///
/// If `P` lacks a parameter the layout names: `P` is not the layout's model.
pub fn to_px4<P: ParameterSet>(params: &P, layout: &Px4Layout) -> String {
    let rotors = layout.rotor_count();
    let km = km_magnitude(params);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "# dronegen {}: rotor geometry as PX4 control-allocation parameters",
        layout.model
    );
    text.push_str(
        "# (PX4 src/modules/control_allocator/module.yaml; body axes FRD, metres; KM = D*CQ0/CT0, ccw positive).\n\
         # CA_ROTOR{i}_CT is not written: it is thrust per normalised actuator command,\n\
         # a property of motor, ESC and battery that C_T(J) does not give (docs/px4.md).\n",
    );
    let _ = writeln!(text, "param set CA_ROTOR_COUNT {rotors}");
    for index in 0..rotors {
        let rotor = layout.rotor_of_index(index);
        let position = rotor_position(layout.positions, params, rotor).unwrap_or_else(|| {
            panic!(
                "`{}` has no position parameters of rotor {}: not the layout's model",
                P::MODEL,
                rotor + 1
            )
        });
        let counter_clockwise = layout.counter_clockwise[rotor];
        let _ = writeln!(
            text,
            "# motor {}: rotor {} ({})",
            index + 1,
            layout.labels[rotor],
            if counter_clockwise { "ccw" } else { "cw" }
        );
        for (suffix, value) in ["PX", "PY", "PZ"].iter().zip(position) {
            let _ = writeln!(text, "param set CA_ROTOR{index}_{suffix} {}", number(value));
        }
        for (suffix, value) in ["AX", "AY", "AZ"].iter().zip(layout.axis[rotor]) {
            let _ = writeln!(text, "param set CA_ROTOR{index}_{suffix} {}", number(value));
        }
        let signed = if counter_clockwise { km } else { -km };
        let _ = writeln!(text, "param set CA_ROTOR{index}_KM {}", number(signed));
    }
    text
}
