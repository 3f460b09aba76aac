//! Instructions executed, read from SysTick under `qemu -icount shift=0`.
//!
//! With `-icount shift=0` QEMU's virtual clock advances 1 ns per guest
//! instruction, and the mps2-an386's SysTick counts the 25 MHz system clock
//! from that clock: one tick per 40 instructions. [`Counter::calibrate`]
//! measures the ratio on a loop of known length instead of assuming it.

use core::arch::asm;
use core::hint::black_box;

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;

/// SysTick's 24-bit range.
const MASK: u32 = 0x00FF_FFFF;

/// Iterations of the calibration loop (two instructions each).
const CALIBRATION_ITERATIONS: u32 = 1_000_000;

/// SysTick, free-running down from its largest reload, with the number
/// of instructions per tick the calibration found.
pub struct Counter {
    /// Instructions of the calibration loop.
    loop_instructions: u64,
    /// Ticks it took.
    loop_ticks: u64,
}

impl Counter {
    /// Starts SysTick on the processor clock (no interrupt) and calibrates.
    pub fn start(mut syst: SYST) -> Self {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(MASK);
        syst.clear_current();
        syst.enable_counter();
        let mut counter = Self {
            loop_instructions: 1,
            loop_ticks: 1,
        };
        counter.calibrate();
        counter
    }

    /// Times `subs; bne` run [`CALIBRATION_ITERATIONS`] times: `2 n`
    /// instructions (the setup `mov` and the last fall-through are 2 more).
    fn calibrate(&mut self) {
        let ticks = ticks(|| {
            let mut n = black_box(CALIBRATION_ITERATIONS);
            // SAFETY: a register-only loop, no memory access.
            unsafe {
                asm!("2:", "subs {n}, #1", "bne 2b", n = inout(reg) n, options(nomem, nostack));
            }
            black_box(n);
        });
        self.loop_instructions = 2 * u64::from(CALIBRATION_ITERATIONS);
        self.loop_ticks = u64::from(ticks);
    }

    /// The calibration: `(instructions, ticks)` of the loop.
    pub fn calibration(&self) -> (u64, u64) {
        (self.loop_instructions, self.loop_ticks)
    }

    /// Instructions per call of `f`, over `calls` calls, less the same loop
    /// around an empty call.
    pub fn per_call(&self, calls: u32, mut f: impl FnMut()) -> u64 {
        let work = ticks(|| {
            for _ in 0..calls {
                f();
            }
        });
        let empty = ticks(|| {
            for _ in 0..calls {
                black_box(());
            }
        });
        let net = u64::from(work.saturating_sub(empty));
        (net * self.loop_instructions + self.loop_ticks * u64::from(calls) / 2)
            / (self.loop_ticks * u64::from(calls))
    }
}

/// SysTick ticks while `f` runs (it must take fewer than 2^24).
fn ticks(f: impl FnOnce()) -> u32 {
    let start = SYST::get_current();
    f();
    let end = SYST::get_current();
    start.wrapping_sub(end) & MASK
}
