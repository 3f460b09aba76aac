//! `dronegen models`: the generated models and the rotor table of each
//! multirotor (rotor number, position in body axes FRD at the default
//! parameters, turning direction, PX4 motor number).

use crate::error::CliError;
use crate::table::format_number;
use drone_dynamics::{
    HexXParams, OctaCoxParams, ParameterSet, QuadXParams, QuadrotorParams, hex_x, octa_cox, quad_x,
    quadrotor, wrench,
};
use std::io::Write;

/// One rotor of a table: position (m), turning direction, PX4 motor.
struct Row {
    position: [f64; 3],
    counter_clockwise: bool,
    px4_motor: usize,
}

/// The rows of an airframe whose positions are the parameters `x1, y1, z1, ...`.
fn table_rows<P: ParameterSet>(p: &P, turning: &[f64], px4_motor: &[f64]) -> Vec<Row> {
    let coordinate = |axis: &str, rotor: usize| {
        p.get(&format!("{axis}{rotor}"))
            .expect("the airframe's rotor positions are parameters")
    };
    turning
        .iter()
        .zip(px4_motor)
        .enumerate()
        .map(|(i, (&k, &motor))| Row {
            position: ["x", "y", "z"].map(|axis| coordinate(axis, i + 1)),
            counter_clockwise: k > 0.0,
            px4_motor: motor as usize,
        })
        .collect()
}

/// The quadrotor's rows: corners of the square of side `l` (the rotor
/// module's `POSITION` in units of `l/2`), spin `s_i` about `z_b` (`+1`
/// clockwise seen from above, docs/model.md), numbered as PX4's motors.
fn quadrotor_rows() -> Vec<Row> {
    let half = QuadrotorParams::default().l / 2.0;
    quadrotor::rotor::POSITION
        .iter()
        .zip(quadrotor::rotor::SPIN)
        .enumerate()
        .map(|(i, (corner, spin))| Row {
            position: [corner[0] * half, corner[1] * half, 0.0],
            counter_clockwise: spin < 0.0,
            px4_motor: i + 1,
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
    text.push_str(&format!(
        "rigid_body: any aircraft, input {} (N, N m)\n\n",
        wrench::LABELS.join(", ")
    ));
    let multirotors: [(&str, &[&str], Vec<Row>); 4] = [
        (
            "quadrotor, quadrotor_quat: the seed's quadrotor (square of side l), positions at l = default",
            &quadrotor::rotor::LABELS,
            quadrotor_rows(),
        ),
        (
            "quad_x, quad_x_quat: PX4's quad-X, the x500's dimensions",
            &quad_x::rotor::LABELS,
            table_rows(
                &QuadXParams::default(),
                &quad_x::rotor::TURNING,
                &quad_x::rotor::PX4_MOTOR,
            ),
        ),
        (
            "hex_x, hex_x_quat: PX4's hexa-X",
            &hex_x::rotor::LABELS,
            table_rows(
                &HexXParams::default(),
                &hex_x::rotor::TURNING,
                &hex_x::rotor::PX4_MOTOR,
            ),
        ),
        (
            "octa_cox, octa_cox_quat: PX4's coaxial octocopter",
            &octa_cox::rotor::LABELS,
            table_rows(
                &OctaCoxParams::default(),
                &octa_cox::rotor::TURNING,
                &octa_cox::rotor::PX4_MOTOR,
            ),
        ),
    ];
    for (what, labels, rows) in &multirotors {
        text.push_str(&format!("{what}; {} rotors\n", rows.len()));
        write_table(&mut text, labels, rows);
        text.push('\n');
    }
    text.push_str(
        "Turning direction seen from above (PX4's sign of CA_ROTOR{i}_KM: ccw positive); \
         the positions of quad_x, hex_x and octa_cox are parameters (x1, y1, z1, ...). \
         eval, step, linearize and params take every model; trim and simulate every rotor-speed model.\n",
    );
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
