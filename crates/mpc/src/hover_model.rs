//! The prediction model of the MPC: the discrete-time model linearized at
//! the hover trim, in `f32`.
//!
//! `x_next ~ x_trim + A dx + B du` with `A = d x_next / dx` and
//! `B = d x_next / du` the exact Jacobians of one RK4 step of the generated
//! dynamics ([`DiscreteModel::step_and_jacobians`]) of length `dt` (the
//! controller period) from the trim, the input held over the step (zero-order
//! hold, as the simulator applies it). [`hover_model`] is the one place that
//! builds it: computed in `f64`, rounded to `f32` for TinyMPC.

use drone_dynamics::{DiscreteModel, InputError, Multirotor, state};
use dronegen_control::{Trim, TrimError, hover_trim};

/// The hover linearization of one RK4 step, `f32`, matrices as arrays of
/// columns (column-major, nalgebra's `From<[[T; R]; C]>` layout).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoverModel<const NU: usize = 4> {
    /// The `f64` trim it is linearized at (level, heading 0, origin; the
    /// least-norm squared speeds of [`hover_trim`]).
    pub trim: Trim<NU>,
    /// Step length, s.
    pub dt: f64,
    /// `A = d x_next / dx` at the trim, `a[col][row]`.
    pub a: [[f32; state::LEN]; state::LEN],
    /// `B = d x_next / du` at the trim, `b[col][row]`, per rev/s.
    pub b: [[f32; state::LEN]; NU],
}

/// Why the hover model could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HoverModelError {
    /// The airframe has no level hover with its rotors alike.
    #[error("MPC hover model: {0}")]
    Trim(#[from] TrimError),
    /// The step length, or the trim, was refused by the model.
    #[error("MPC hover model: {0}")]
    Step(#[from] InputError),
    /// A Jacobian entry is not finite in `f32` (`dt` far too long).
    #[error("MPC hover model: {what}[{row}, {col}] = {value} does not fit an f32 (dt = {dt} s)")]
    NotFinite {
        /// `"A"` or `"B"`.
        what: &'static str,
        /// Row.
        row: usize,
        /// Column.
        col: usize,
        /// The `f64` value.
        value: f64,
        /// The step length, s.
        dt: f64,
    },
}

/// The hover model of the Euler-angle model `model` for the sample time
/// `dt` (s): trim, then `(x_next, A, B)` of one RK4 step from it (`dt` and
/// the trim checked by [`DiscreteModel::checked_step_and_jacobians`]).
pub fn hover_model<M, const NU: usize>(
    model: &M,
    dt: f64,
) -> Result<HoverModel<NU>, HoverModelError>
where
    M: Multirotor<{ state::LEN }, NU> + DiscreteModel<State = [f64; state::LEN], Input = [f64; NU]>,
{
    let trim = hover_trim(model)?;
    let (_, a, b) = model.checked_step_and_jacobians(&trim.x, &trim.u, dt)?;
    let (a, b) = (a.as_ref(), b.as_ref());
    let mut out = HoverModel {
        trim,
        dt,
        a: [[0.0; state::LEN]; state::LEN],
        b: [[0.0; state::LEN]; NU],
    };
    let round = |what, flat: &[f64], row: usize, col: usize| {
        let value = flat[row + state::LEN * col];
        // rounding to nearest: the f32 model is the f64 one to half an ulp
        #[allow(clippy::cast_possible_truncation, reason = "f32 is TinyMPC's scalar")]
        let single = value as f32;
        if single.is_finite() {
            Ok(single)
        } else {
            Err(HoverModelError::NotFinite {
                what,
                row,
                col,
                value,
                dt,
            })
        }
    };
    for (col, column) in out.a.iter_mut().enumerate() {
        for (row, entry) in column.iter_mut().enumerate() {
            *entry = round("A", a, row, col)?;
        }
    }
    for (col, column) in out.b.iter_mut().enumerate() {
        for (row, entry) in column.iter_mut().enumerate() {
            *entry = round("B", b, row, col)?;
        }
    }
    Ok(out)
}
