//! `dronegen models`: the generated models and the rotor table of each
//! multirotor (rotor number, position in body axes FRD at the default
//! parameters, turning direction, PX4 motor number).

use crate::error::CliError;
use crate::px4::rotor_position;
use crate::table::format_number;
use drone_dynamics::{Attitude, Model, Multirotor, RotorPositions, TypeVisitor, state};
use std::io::Write;

/// One rotor of a table: position (m), thrust axis, turning direction, PX4 motor.
struct Row {
    position: [f64; 3],
    axis: [f64; 3],
    counter_clockwise: bool,
    px4_motor: usize,
}

/// The rotor table of the Euler-angle model `E` at its default parameters:
/// positions from the parameters `x1, y1, z1, ...`, or for the seed's
/// quadrotor the corners of the square of side `l`.
fn table_rows<E: Multirotor<{ state::LEN }, NU>, const NU: usize>() -> Vec<Row> {
    let p = <E as Model>::Params::default();
    (0..NU)
        .map(|i| Row {
            position: rotor_position(E::POSITIONS, &p, i).unwrap_or_else(|| {
                panic!(
                    "`{}` has no position parameters of rotor {}",
                    E::NAME,
                    i + 1
                )
            }),
            axis: E::AXIS[i],
            counter_clockwise: E::COUNTER_CLOCKWISE[i],
            px4_motor: E::PX4_MOTOR[i] as usize,
        })
        .collect()
}

/// The table; with the thrust axes when one is off `-z_b` (every axis is
/// `[0, 0, -1]` otherwise, as the footer says).
fn write_table(text: &mut String, labels: &[&str], rows: &[Row]) {
    let tilted = rows.iter().any(|r| r.axis != [0.0, 0.0, -1.0]);
    text.push_str("  rotor       x (m)       y (m)       z (m)  turning  PX4 motor");
    text.push_str(if tilted { "  axis (body FRD)\n" } else { "\n" });
    for (label, row) in labels.iter().zip(rows) {
        let [x, y, z] = row.position.map(format_number);
        let turning = if row.counter_clockwise { "ccw" } else { "cw" };
        text.push_str(&format!(
            "  {label:<5} {x:>11} {y:>11} {z:>11}  {turning:<7}  {:>9}",
            row.px4_motor
        ));
        if tilted {
            let [ax, ay, az] = row.axis.map(|a| format!("{a:.6}"));
            text.push_str(&format!("  [{ax}, {ay}, {az}]"));
        }
        text.push('\n');
    }
}

/// The listing of a model type: the rotor table of an Euler-angle rotor-speed
/// model (its quaternion twin shares it), the input of the others.
struct Listing<'a>(&'a mut String);

impl TypeVisitor for Listing<'_> {
    type Output = ();
    fn visit<M: Model>(self) {
        self.0.push_str(&format!(
            "{}: any aircraft, input {} (N, N m)\n\n",
            M::NAME,
            M::INPUT_LABELS.join(", ")
        ));
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) {
        if M::ATTITUDE != Attitude::Euler {
            return;
        }
        let text = self.0;
        let rows = table_rows::<M::Euler, NU>();
        let twin = <M::Quaternion as Model>::NAME;
        let parameters = match M::POSITIONS {
            RotorPositions::PerRotor => {
                "positions: parameters x1, y1, z1, ... (these their defaults)"
            }
            RotorPositions::Square { .. } => {
                "positions: the corners of the square of side l (default l)"
            }
        };
        text.push_str(&format!(
            "{}, {twin}: {} rotors; {parameters}\n",
            M::NAME,
            rows.len()
        ));
        write_table(text, M::INPUT_LABELS, &rows);
        text.push('\n');
    }
}

/// Runs the subcommand.
pub fn run(out: &mut dyn Write) -> Result<(), CliError> {
    let mut text = String::new();
    for name in drone_dynamics::MODELS {
        drone_dynamics::visit_model_type(name, Listing(&mut text));
    }
    text.push_str(
        "Turning direction seen from above (PX4's sign of CA_ROTOR{i}_KM: ccw positive); \
         thrust axes [0, 0, -1] (up) unless listed. \
         eval, step, linearize and params take every model; trim and simulate every rotor-speed model.\n",
    );
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
