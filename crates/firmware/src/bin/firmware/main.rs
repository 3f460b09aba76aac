//! The f32 models on a Cortex-M4F (QEMU's mps2-an386, `make embedded`):
//! every model of the registry evaluated at the fixed points of the
//! library (`R` lines, checked bit for bit on the host), CasADi's float C
//! of the anchors at the same points (`C` lines), and per model and
//! function the instructions per call, the stack high-water mark and the
//! function's address (`K` lines, for the flash sizes read from the ELF),
//! then the TinyMPC hover controller's solves (`P` lines), and `E` at the
//! end. Output over semihosting; the host check (`src/bin/check`) reads it.
#![no_std]
#![no_main]

mod casadi;
mod counter;
mod mpc;
mod stack;

use core::fmt::{self, Write};
use core::hint::black_box;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use drone_dynamics::f32::{self as single, Array, Model, ParameterSet, TypeVisitor, discrete};
use dronegen_firmware::{POINTS, STEP, model, point, result_line, results};

use crate::casadi::{Anchor, Function, SparseOutputs};
use crate::counter::Counter;

/// Calls per instruction count.
const CALLS: u32 = 128;

/// The largest parameter vector of an anchor.
const MAX_PARAMS: usize = 64;

#[entry]
fn main() -> ! {
    let status = match run() {
        Ok(()) => debug::EXIT_SUCCESS,
        Err(fmt::Error) => debug::EXIT_FAILURE,
    };
    debug::exit(status);
    #[allow(clippy::empty_loop, reason = "semihosting exit does not return")]
    loop {}
}

/// A panic is reported over semihosting and ends QEMU with a failure.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    if let Ok(mut out) = hio::hstdout() {
        // Nothing is left to do when the report itself fails.
        let _ = writeln!(out, "panic: {info}");
    }
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop, reason = "semihosting exit does not return")]
    loop {}
}

fn run() -> fmt::Result {
    let mut out = hio::hstdout().map_err(|()| fmt::Error)?;
    let peripherals = cortex_m::Peripherals::take().ok_or(fmt::Error)?;
    let counter = Counter::start(peripherals.SYST);
    let (instructions, ticks) = counter.calibration();
    writeln!(out, "N {instructions} {ticks}")?;
    results(&mut out)?;
    for name in single::MODELS {
        let visit = Measure {
            out: &mut out,
            counter: &counter,
        };
        single::visit_model_type(name, visit).unwrap_or(Err(fmt::Error))?;
    }
    mpc::run(&mut out, &counter)?;
    writeln!(out, "E")
}

// One function per call kind and model type, never inlined: the
// instruction counts are of these calls, and their addresses (the `K`
// lines) name the code whose flash the check adds up.

#[inline(never)]
fn dynamics<M: Model>(m: &M, x: &M::State, u: &M::Input) -> M::State {
    m.dynamics(x, u)
}

#[inline(never)]
fn jacobians<M: Model>(m: &M, x: &M::State, u: &M::Input) -> (M::StateJacobian, M::InputJacobian) {
    m.jacobians(x, u)
}

#[inline(never)]
fn dynamics_and_jacobians<M: Model>(
    m: &M,
    x: &M::State,
    u: &M::Input,
) -> (M::State, M::StateJacobian, M::InputJacobian) {
    m.dynamics_and_jacobians(x, u)
}

/// `(A, B)` into `a`, `b`: only the structural non-zeros, as CasADi writes
/// its sparse outputs.
#[inline(never)]
fn jacobians_into<M: Model>(
    m: &M,
    x: &M::State,
    u: &M::Input,
    ab: &mut (M::StateJacobian, M::InputJacobian),
) {
    m.jacobians_into(x, u, &mut ab.0, &mut ab.1);
}

/// `(f, A, B)` into `fab` (the structural non-zeros of `A`, `B`).
#[inline(never)]
fn dynamics_and_jacobians_into<M: Model>(
    m: &M,
    x: &M::State,
    u: &M::Input,
    fab: &mut (M::State, M::StateJacobian, M::InputJacobian),
) {
    m.dynamics_and_jacobians_into(x, u, &mut fab.0, &mut fab.1, &mut fab.2);
}

#[inline(never)]
fn step_and_jacobians<M: Model>(
    m: &M,
    x: &M::State,
    u: &M::Input,
) -> (M::State, M::StateJacobian, M::InputJacobian) {
    m.step_and_jacobians(x, u, STEP)
}

/// Instructions per call, stack and address of one function:
/// `K MODEL FUNCTION SIDE ADDRESS INSTRUCTIONS STACK`.
fn kernel<W: Write, R>(
    out: &mut W,
    counter: &Counter,
    name: (&str, &str, &str),
    address: usize,
    mut f: impl FnMut() -> R,
) -> fmt::Result {
    let instructions = counter.per_call(CALLS, || {
        black_box(f());
    });
    let stack = stack::high_water(&mut f).ok_or(fmt::Error)?;
    let (model, function, side) = name;
    // Thumb function addresses have bit 0 set.
    let address = address & !1;
    writeln!(
        out,
        "K {model} {function} {side} {address:#x} {instructions} {stack}"
    )
}

/// Every function of one model type, and its anchor's when it has one.
struct Measure<'a, W> {
    out: &'a mut W,
    counter: &'a Counter,
}

impl<W: Write> TypeVisitor for Measure<'_, W> {
    type Output = fmt::Result;
    fn visit<M: Model>(self) -> fmt::Result {
        let (out, counter) = (self.out, self.counter);
        let m: M = model();
        let (x, u) = point::<M>(0);
        let args = || (black_box(&m), black_box(&x), black_box(&u));
        let name = M::NAME;
        type Call<M, R> = fn(&M, &<M as Model>::State, &<M as Model>::Input) -> R;
        let address: Call<M, M::State> = dynamics::<M>;
        kernel(
            out,
            counter,
            (name, "dynamics", "ours"),
            address as usize,
            || {
                let (m, x, u) = args();
                dynamics(m, x, u)
            },
        )?;
        let address: Call<M, (M::StateJacobian, M::InputJacobian)> = jacobians::<M>;
        kernel(
            out,
            counter,
            (name, "jacobians", "ours"),
            address as usize,
            || {
                let (m, x, u) = args();
                jacobians(m, x, u)
            },
        )?;
        let address: Call<M, (M::State, M::StateJacobian, M::InputJacobian)> =
            dynamics_and_jacobians::<M>;
        let fused = "dynamics_and_jacobians";
        kernel(
            out,
            counter,
            (name, fused, "ours"),
            address as usize,
            || {
                let (m, x, u) = args();
                dynamics_and_jacobians(m, x, u)
            },
        )?;
        type Into<M, T> = fn(&M, &<M as Model>::State, &<M as Model>::Input, &mut T);
        let mut ab = (M::StateJacobian::ZERO, M::InputJacobian::ZERO);
        let address: Into<M, (M::StateJacobian, M::InputJacobian)> = jacobians_into::<M>;
        kernel(
            out,
            counter,
            (name, "jacobians_into", "ours"),
            address as usize,
            || {
                let (m, x, u) = args();
                jacobians_into(m, x, u, black_box(&mut ab));
            },
        )?;
        let mut fab = (
            M::State::ZERO,
            M::StateJacobian::ZERO,
            M::InputJacobian::ZERO,
        );
        let address: Into<M, (M::State, M::StateJacobian, M::InputJacobian)> =
            dynamics_and_jacobians_into::<M>;
        let fused_into = "dynamics_and_jacobians_into";
        kernel(
            out,
            counter,
            (name, fused_into, "ours"),
            address as usize,
            || {
                let (m, x, u) = args();
                dynamics_and_jacobians_into(m, x, u, black_box(&mut fab));
            },
        )?;
        let address: Call<M, (M::State, M::StateJacobian, M::InputJacobian)> =
            step_and_jacobians::<M>;
        let step = "step_and_jacobians";
        kernel(out, counter, (name, step, "ours"), address as usize, || {
            let (m, x, u) = args();
            step_and_jacobians(m, x, u)
        })?;
        match casadi::anchor(name) {
            Some(anchor) => measure_anchor(out, counter, anchor, &m),
            None => Ok(()),
        }
    }
}

/// The parameters of `m` in the order of its IR (CasADi's third input).
fn params<M: Model>(m: &M) -> ([f32; MAX_PARAMS], usize) {
    let mut params = [0.0; MAX_PARAMS];
    let names = <M::Params as ParameterSet>::NAMES;
    for (value, name) in params.iter_mut().zip(names) {
        *value = m.params().get(name).unwrap_or(f32::NAN);
    }
    (params, names.len())
}

/// The anchor of `M` at the fixed points (`C` lines) and its functions' costs.
fn measure_anchor<W: Write, M: Model>(
    out: &mut W,
    counter: &Counter,
    anchor: &Anchor,
    m: &M,
) -> fmt::Result {
    let (params, len) = params(m);
    let p = &params[..len];
    anchor.dynamics.check(1);
    anchor.jacobians.check(2);
    anchor.dynamics_and_jacobians.check(3);
    let name = anchor.model;
    for k in 0..POINTS {
        let (x, u) = point::<M>(k);
        let (x, u) = (x.as_ref(), u.as_ref());
        let mut f = M::State::ZERO;
        let mut a = M::StateJacobian::ZERO;
        let mut b = M::InputJacobian::ZERO;
        anchor.dynamics.dense(x, u, p, &mut [f.as_mut()]);
        result_line(out, "C", name, "dynamics", k, "f", f.as_ref())?;
        anchor
            .jacobians
            .dense(x, u, p, &mut [a.as_mut(), b.as_mut()]);
        result_line(out, "C", name, "jacobians", k, "A", a.as_ref())?;
        result_line(out, "C", name, "jacobians", k, "B", b.as_ref())?;
        let fused = "dynamics_and_jacobians";
        anchor
            .dynamics_and_jacobians
            .dense(x, u, p, &mut [f.as_mut(), a.as_mut(), b.as_mut()]);
        result_line(out, "C", name, fused, k, "f", f.as_ref())?;
        result_line(out, "C", name, fused, k, "A", a.as_ref())?;
        result_line(out, "C", name, fused, k, "B", b.as_ref())?;
        let step = "step_and_jacobians";
        let (x_next, f, g) = anchor_step(&anchor.dynamics_and_jacobians, x, u, p)?;
        result_line(out, "C", name, step, k, "x_next", &x_next)?;
        result_line(out, "C", name, step, k, "F", &f)?;
        result_line(out, "C", name, step, k, "G", &g[..u.len() * 12])?;
    }

    let (x, u) = point::<M>(0);
    let arg = [x.as_ref().as_ptr(), u.as_ref().as_ptr(), p.as_ptr()];
    let mut scratch: SparseOutputs = [[0.0; casadi::SPARSE]; 3];
    let functions: [(&str, &Function); 3] = [
        ("dynamics", &anchor.dynamics),
        ("jacobians", &anchor.jacobians),
        ("dynamics_and_jacobians", &anchor.dynamics_and_jacobians),
    ];
    for (function, c) in functions {
        kernel(
            out,
            counter,
            (name, function, "casadi"),
            c.eval as usize,
            || c.sparse(black_box(&arg), &mut scratch),
        )?;
    }
    let address: StepFn = anchor_step;
    kernel(
        out,
        counter,
        (name, "step_and_jacobians", "casadi"),
        address as usize,
        || {
            anchor_step(
                black_box(&anchor.dynamics_and_jacobians),
                x.as_ref(),
                u.as_ref(),
                p,
            )
        },
    )
}

/// The step's result with `G` of the most rotors an anchor has.
type Step = ([f32; 12], [f32; 144], [f32; 12 * MAX_ROTORS]);

/// The largest rotor count of an anchor.
const MAX_ROTORS: usize = 6;

type StepFn = fn(&Function, &[f32], &[f32], &[f32]) -> Result<Step, fmt::Error>;

/// One RK4 step with `F`, `G` over CasADi's `dynamics_and_jacobians`
/// (dense), composed as the generated models compose theirs
/// (`drone_dynamics::f32::discrete::rk4_step_and_jacobians`).
#[inline(never)]
fn anchor_step(fab: &Function, x: &[f32], u: &[f32], p: &[f32]) -> Result<Step, fmt::Error> {
    let x: &[f32; 12] = x.try_into().map_err(|_| fmt::Error)?;
    let mut out: Step = ([0.0; 12], [0.0; 144], [0.0; 12 * MAX_ROTORS]);
    match u.len() {
        4 => {
            let (x_next, f, g) = rotors_step::<48>(fab, x, u, p);
            out.0 = x_next;
            out.1 = f;
            out.2[..48].copy_from_slice(&g);
        }
        6 => {
            let (x_next, f, g) = rotors_step::<72>(fab, x, u, p);
            out = (x_next, f, g);
        }
        _ => return Err(fmt::Error),
    }
    Ok(out)
}

/// [`anchor_step`] for `NG / 12` rotors.
#[inline(always)]
fn rotors_step<const NG: usize>(
    fab: &Function,
    x: &[f32; 12],
    u: &[f32],
    p: &[f32],
) -> ([f32; 12], [f32; 144], [f32; NG]) {
    discrete::rk4_step_and_jacobians(
        |x| {
            let (mut f, mut a, mut b) = ([0.0; 12], [0.0; 144], [0.0; NG]);
            fab.dense(x, u, p, &mut [&mut f, &mut a, &mut b]);
            (f, a, b)
        },
        x,
        STEP,
    )
}
