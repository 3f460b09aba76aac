//! The prediction model of the MPC: the discrete-time model linearized at
//! the hover trim, in `f32`.
//!
//! `x_next ~ x_trim + A dx + B du` with `A = d x_next / dx` and
//! `B = d x_next / du` the exact Jacobians of one RK4 step of the generated
//! dynamics ([`drone_dynamics::Model::step_and_jacobians`]) of length `dt` (the
//! controller period) from the trim, the input held over the step (zero-order
//! hold, as the simulator applies it). [`hover_model`] is the one place that
//! builds it: the trim in `f64`, the step's Jacobians on the generated `f32`
//! model (`drone_dynamics::f32`), TinyMPC's scalar.

use drone_dynamics::f32 as single;
use drone_dynamics::{InputError, Multirotor, ParamError, state};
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
    /// The parameters, rounded to `f32`, were refused by the `f32` model.
    #[error("MPC hover model: the parameters in f32: {0}")]
    Params(#[from] ParamError),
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
/// `dt` (s): the trim in `f64` ([`hover_trim`]), then `(x_next, A, B)` of
/// one RK4 step from it on the generated single-precision model of the
/// same name (`drone_dynamics::f32`, what a flight computer runs), its
/// parameters, the trim and `dt` rounded once (`dt` and the trim checked by
/// its `checked_step_and_jacobians`).
pub fn hover_model<M, const NU: usize>(
    model: &M,
    dt: f64,
) -> Result<HoverModel<NU>, HoverModelError>
where
    M: Multirotor<{ state::LEN }, NU>,
{
    let trim = hover_trim(model)?;
    let (a, b) = single_jacobians::<M, NU>(model, &trim, dt)?;
    let mut out = HoverModel {
        trim,
        dt,
        a: [[0.0; state::LEN]; state::LEN],
        b: [[0.0; state::LEN]; NU],
    };
    let check = |what, flat: &[f32], row: usize, col: usize| {
        let value = flat[row + state::LEN * col];
        if value.is_finite() {
            Ok(value)
        } else {
            Err(HoverModelError::NotFinite {
                what,
                row,
                col,
                value: f64::from(value),
                dt,
            })
        }
    };
    for (col, column) in out.a.iter_mut().enumerate() {
        for (row, entry) in column.iter_mut().enumerate() {
            *entry = check("A", &a, row, col)?;
        }
    }
    for (col, column) in out.b.iter_mut().enumerate() {
        for (row, entry) in column.iter_mut().enumerate() {
            *entry = check("B", &b, row, col)?;
        }
    }
    Ok(out)
}

/// `F`, `G` (flat, column-major) of one RK4 step of `M`'s `f32` twin at
/// the trim, its parameters `model`'s rounded by name.
#[allow(
    clippy::cast_possible_truncation,
    reason = "the rounding to f32 is the point"
)]
fn single_jacobians<M, const NU: usize>(
    model: &M,
    trim: &Trim<NU>,
    dt: f64,
) -> Result<(Vec<f32>, Vec<f32>), HoverModelError>
where
    M: Multirotor<{ state::LEN }, NU>,
{
    use single::Model as _;
    let single_model = M::Single::new(single::rounded_params(model.params())?)?;
    let x = trim.x.map(|v| v as f32);
    let u = trim.u.map(|v| v as f32);
    <M::Single as single::Model>::check_step(&x, &u, dt as f32)?;
    let (_, a, b) = single_model.step_and_jacobians(&x, &u, dt as f32);
    Ok((a.as_ref().to_vec(), b.as_ref().to_vec()))
}
