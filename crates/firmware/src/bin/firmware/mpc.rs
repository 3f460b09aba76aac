//! The TinyMPC hover controller on the core: the host's design replayed
//! ([`dronegen_firmware::mpc::replay`]), each solve counted.

use core::fmt::{self, Write};

use dronegen_mpc::HoverSolver;

use crate::counter::Counter;

/// Solves of the hover controller (`P` lines), and the address of the
/// solve (`M` line, for the flash and the divisions it reaches).
pub fn run<W: Write>(out: &mut W, counter: &Counter) -> fmt::Result {
    let solve: fn(&mut HoverSolver<4>, [f32; 12]) -> dronegen_mpc::Solve<4> = HoverSolver::solve;
    writeln!(out, "M {:#x}", solve as usize & !1)?;
    dronegen_firmware::mpc::replay(out, |f| counter.per_call(1, f))
}
