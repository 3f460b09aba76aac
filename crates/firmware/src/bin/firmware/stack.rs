//! Stack high-water mark of one call: the stack below the caller painted
//! with a pattern, the call run, the lowest word no longer the pattern found.

use core::hint::black_box;

/// The paint.
const PAINT: u32 = 0xA5C3_5A3C;

/// How far below the caller's stack pointer the paint reaches, bytes.
const SPAN: usize = 64 * 1024;

/// Left unpainted just below the caller's stack pointer, for [`paint`]'s
/// own frame, bytes.
const MARGIN: usize = 256;

/// Writes the paint over `[from, to)`.
#[inline(never)]
fn paint(from: usize, to: usize) {
    let mut p = from;
    while p < to {
        // SAFETY: `[from, to)` is unused stack below the caller's frame
        // (the RAM is 4 MiB, the stack starts at its top), and no interrupt
        // is enabled that could use it meanwhile.
        unsafe { (p as *mut u32).write_volatile(PAINT) };
        p += 4;
    }
}

/// The bytes of stack `f` used below the caller's stack pointer (its
/// frames and the call's), or `None` when it used all of [`SPAN`].
pub fn high_water<R>(f: impl FnOnce() -> R) -> Option<usize> {
    let sp = cortex_m::register::msp::read() as usize;
    let bottom = sp - SPAN;
    paint(bottom, sp - MARGIN);
    black_box(f());
    let mut p = bottom;
    // SAFETY: reads of the painted stack, all below the current frame.
    while p < sp - MARGIN && unsafe { (p as *const u32).read_volatile() } == PAINT {
        p += 4;
    }
    (p > bottom).then_some(sp - p)
}
