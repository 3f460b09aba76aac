//! CSV output: `t`, the state labels (12 or 13), the rotor labels `n1..nN`;
//! one row per sample.

use crate::run::Trajectory;
use crate::state::FlightState;
use std::io::{self, Write};

/// The header row of an `N`-state run with rotors `rotor_labels`: `t`, the
/// state labels, the rotor labels.
#[must_use]
pub fn csv_header<const N: usize>(rotor_labels: &[&str]) -> String
where
    [f64; N]: FlightState,
{
    let mut columns = vec!["t"];
    columns.extend(<[f64; N] as FlightState>::LABELS);
    columns.extend(rotor_labels);
    columns.join(",")
}

/// Writes the trajectory as CSV (SI units, angles in rad, the quaternion as
/// is, rotor speeds in rev/s); numbers are written so that they read back bit
/// for bit.
pub fn write_csv<const N: usize, const NU: usize, W: Write>(
    trajectory: &Trajectory<N, NU>,
    mut out: W,
) -> io::Result<()>
where
    [f64; N]: FlightState,
{
    writeln!(out, "{}", csv_header::<N>(&trajectory.rotor_labels))?;
    for s in &trajectory.samples {
        write!(out, "{:?}", s.t)?;
        for v in s.x.iter().chain(s.u.iter()) {
            write!(out, ",{v:?}")?;
        }
        writeln!(out)?;
    }
    out.flush()
}
