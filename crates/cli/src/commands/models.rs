//! `dronegen models`: the generated models and the rotor table of each
//! multirotor (rotor number, position in body axes FRD at the default
//! parameters, turning direction, PX4 motor number).

use crate::error::CliError;
use crate::px4::rotor_position;
use crate::table::format_number;
use drone_dynamics::{Model as ModelTrait, Multirotor, RotorPositions, Rotorcraft, state, wrench};
use std::io::Write;

/// One rotor of a table: position (m), turning direction, PX4 motor.
struct Row {
    position: [f64; 3],
    counter_clockwise: bool,
    px4_motor: usize,
}

/// The rotor table of the Euler-angle model `E` at its default parameters:
/// positions from the parameters `x1, y1, z1, ...`, or for the seed's
/// quadrotor the corners of the square of side `l`.
fn table_rows<E: Multirotor<{ state::LEN }, NU>, const NU: usize>() -> Vec<Row> {
    let p = <E as ModelTrait>::Params::default();
    (0..NU)
        .map(|i| Row {
            position: rotor_position(E::POSITIONS, &p, i).unwrap_or_else(|| {
                panic!(
                    "`{}` has no position parameters of rotor {}",
                    E::NAME,
                    i + 1
                )
            }),
            counter_clockwise: E::COUNTER_CLOCKWISE[i],
            px4_motor: E::PX4_MOTOR[i] as usize,
        })
        .collect()
}

fn write_table(text: &mut String, labels: &[&str], rows: &[Row]) {
    text.push_str("  rotor       x (m)       y (m)       z (m)  turning  PX4 motor\n");
    for (label, row) in labels.iter().zip(rows) {
        let [x, y, z] = row.position.map(format_number);
        let turning = if row.counter_clockwise { "ccw" } else { "cw" };
        text.push_str(&format!(
            "  {label:<5} {x:>11} {y:>11} {z:>11}  {turning:<7}  {:>9}\n",
            row.px4_motor
        ));
    }
}

/// Runs the subcommand.
pub fn run(out: &mut dyn Write) -> Result<(), CliError> {
    let mut text = String::new();
    for name in drone_dynamics::MULTIROTORS {
        let table = drone_dynamics::for_multirotor!(
            name,
            euler: |E| Some((E::ROTOR_LABELS.to_vec(), table_rows::<E, _>(), E::POSITIONS)),
            quaternion: |_Q, _E| None,
            other => None,
        );
        let Some((labels, rows, positions)) = table else {
            continue;
        };
        let twin = format!("{name}_quat");
        let models = if drone_dynamics::MULTIROTORS.contains(&twin.as_str()) {
            format!("{name}, {twin}")
        } else {
            name.to_string()
        };
        let parameters = match positions {
            RotorPositions::PerRotor => {
                "positions: parameters x1, y1, z1, ... (these their defaults)"
            }
            RotorPositions::Square { .. } => {
                "positions: the corners of the square of side l (default l)"
            }
        };
        text.push_str(&format!("{models}: {} rotors; {parameters}\n", rows.len()));
        write_table(&mut text, &labels, &rows);
        text.push('\n');
    }
    text.push_str(&format!(
        "rigid_body: any aircraft, input {} (N, N m)\n\n",
        wrench::LABELS.join(", ")
    ));
    text.push_str(
        "Turning direction seen from above (PX4's sign of CA_ROTOR{i}_KM: ccw positive). \
         eval, step, linearize and params take every model; trim and simulate every rotor-speed model.\n",
    );
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
