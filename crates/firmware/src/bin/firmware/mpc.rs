//! The TinyMPC hover controller on the core.

use core::fmt::{self, Write};

use crate::counter::Counter;

/// Solves of the hover controller (`P` lines).
pub fn run<W: Write>(_out: &mut W, _counter: &Counter) -> fmt::Result {
    Ok(())
}
