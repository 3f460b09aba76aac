//! What the image computes and the host check computes again: every f32
//! model of the registry (`drone_dynamics::f32::MODELS`) at the same fixed
//! points, each result printed as the hex bit patterns of its `f32`
//! entries, so that the two sides compare bit for bit.
//!
//! [`mpc`] replays the TinyMPC hover controller's solves the same way.
//!
//! A result line is
//! `R MODEL FUNCTION POINT OUTPUT HEX...` (`OUTPUT` one of `f`, `A`, `B`,
//! `x_next`, `F`, `G`; matrices flat column-major, every entry).
#![no_std]

use core::fmt::{self, Write};

use drone_dynamics::f32::{self as single, Array, Model, TypeVisitor, state};

/// The fixed points per model.
pub const POINTS: usize = 3;

/// The RK4 step length, s (a 100 Hz control period).
pub const STEP: f32 = 0.01;

/// The Euler-angle state of point `k`: off the origin, tilted, turning,
/// moving; `k` moves every entry.
#[allow(clippy::cast_precision_loss, reason = "a small index")]
#[must_use]
pub fn euler_state(k: usize) -> [f32; state::LEN] {
    let k = k as f32;
    [
        1.5 + k,
        -2.0 + 0.5 * k,
        -10.0 - k,
        0.1 + 0.05 * k,
        -0.2 + 0.07 * k,
        0.3 + 0.4 * k,
        2.0 - 0.3 * k,
        -1.0 + 0.2 * k,
        0.5 + 0.1 * k,
        0.3 - 0.1 * k,
        -0.2 + 0.15 * k,
        0.1 + 0.05 * k,
    ]
}

/// Point `k` of the model `M`: [`euler_state`] in `M`'s attitude, and
/// inputs near a hover's rotor speeds (rev/s), or a wrench of that size.
#[allow(clippy::cast_precision_loss, reason = "small indices")]
#[must_use]
pub fn point<M: Model>(k: usize) -> (M::State, M::Input) {
    let x = M::from_euler_state(&euler_state(k));
    let mut u = M::Input::ZERO;
    for (i, v) in u.as_mut().iter_mut().enumerate() {
        *v = 60.0 + 3.0 * i as f32 + 5.0 * k as f32 + 0.25 * ((i * 7 + k) % 5) as f32;
    }
    (x, u)
}

/// The model `M` at its default parameters.
///
/// # Panics
///
/// When the defaults are refused: a generated model's are valid.
#[must_use]
pub fn model<M: Model>() -> M {
    M::new(Default::default()).expect("the default parameters are valid")
}

/// One result line: `R MODEL FUNCTION POINT OUTPUT HEX...`.
///
/// # Errors
///
/// What `out` returns.
pub fn result_line<W: Write>(
    out: &mut W,
    tag: &str,
    model: &str,
    function: &str,
    point: usize,
    output: &str,
    values: &[f32],
) -> fmt::Result {
    write!(out, "{tag} {model} {function} {point} {output}")?;
    for v in values {
        write!(out, " {:08x}", v.to_bits())?;
    }
    writeln!(out)
}

/// The result lines of every model, function and point.
///
/// # Errors
///
/// What `out` returns.
pub fn results<W: Write>(out: &mut W) -> fmt::Result {
    for name in single::MODELS {
        single::visit_model_type(name, Results { out }).unwrap_or(Err(fmt::Error))?;
    }
    Ok(())
}

/// The result lines of one model type.
struct Results<'a, W> {
    out: &'a mut W,
}

impl<W: Write> TypeVisitor for Results<'_, W> {
    type Output = fmt::Result;
    fn visit<M: Model>(self) -> fmt::Result {
        let model: M = model();
        let out = self.out;
        let name = M::NAME;
        for k in 0..POINTS {
            let (x, u) = point::<M>(k);
            let f = model.dynamics(&x, &u);
            result_line(out, "R", name, "dynamics", k, "f", f.as_ref())?;
            let (a, b) = model.jacobians(&x, &u);
            result_line(out, "R", name, "jacobians", k, "A", a.as_ref())?;
            result_line(out, "R", name, "jacobians", k, "B", b.as_ref())?;
            let (f, a, b) = model.dynamics_and_jacobians(&x, &u);
            let fused = "dynamics_and_jacobians";
            result_line(out, "R", name, fused, k, "f", f.as_ref())?;
            result_line(out, "R", name, fused, k, "A", a.as_ref())?;
            result_line(out, "R", name, fused, k, "B", b.as_ref())?;
            let (x_next, f, g) = model.step_and_jacobians(&x, &u, STEP);
            let step = "step_and_jacobians";
            result_line(out, "R", name, step, k, "x_next", x_next.as_ref())?;
            result_line(out, "R", name, step, k, "F", f.as_ref())?;
            result_line(out, "R", name, step, k, "G", g.as_ref())?;
        }
        Ok(())
    }
}

/// The TinyMPC hover controller on the design the host made
/// (`crates/mpc/examples/firmware_design.rs`, written by `make embedded`
/// to the file `DRONEGEN_MPC_DESIGN` names): `DESIGN`, and `RUNS`, the
/// deviations from the trim its solves were given in each run.
pub mod mpc {
    use core::fmt::{self, Write};

    use dronegen_mpc::{HoverSolver, SolverDesign};

    include!(env!("DRONEGEN_MPC_DESIGN"));

    /// Replays every run on a fresh solver, one line per solve:
    /// `P RUN INDEX ITERATIONS CONVERGED INSTRUCTIONS DU-HEX...`, where
    /// `measure` runs the solve and returns its instructions (0 on the host).
    ///
    /// # Errors
    ///
    /// What `out` returns, or TinyMPC's refusal of the design.
    pub fn replay<W: Write>(
        out: &mut W,
        mut measure: impl FnMut(&mut dyn FnMut()) -> u64,
    ) -> fmt::Result {
        for (run, deviations) in RUNS {
            let mut solver = HoverSolver::new(&DESIGN).map_err(|_| fmt::Error)?;
            for (k, dx) in deviations.iter().enumerate() {
                let mut solve = None;
                let instructions = measure(&mut || solve = Some(solver.solve(*dx)));
                let solve = solve.ok_or(fmt::Error)?;
                let (iterations, converged) = (solve.iterations, solve.converged);
                write!(out, "P {run} {k} {iterations} {converged} {instructions}")?;
                for v in solve.du {
                    write!(out, " {:08x}", v.to_bits())?;
                }
                writeln!(out)?;
            }
        }
        Ok(())
    }
}
