//! CSV output: `t`, the 12 state labels, `n1..n4`; one row per sample.

use crate::run::Trajectory;
use drone_dynamics::{rotor, state};
use std::io::{self, Write};

/// The header row: `t`, the state labels, the rotor labels.
#[must_use]
pub fn csv_header() -> String {
    let mut columns = vec!["t"];
    columns.extend(state::LABELS);
    columns.extend(rotor::LABELS);
    columns.join(",")
}

/// Writes the trajectory as CSV (SI units, angles in rad, rotor speeds in rev/s);
/// numbers are written so that they read back bit for bit.
pub fn write_csv<W: Write>(trajectory: &Trajectory, mut out: W) -> io::Result<()> {
    writeln!(out, "{}", csv_header())?;
    for s in &trajectory.samples {
        write!(out, "{:?}", s.t)?;
        for v in s.x.iter().chain(s.u.iter()) {
            write!(out, ",{v:?}")?;
        }
        writeln!(out)?;
    }
    out.flush()
}
