//! wrenfold's generated Rust of the quadrotor (`wrenfold/quadrotor.rs`,
//! written by `codegen/export_wrenfold.py` from docs/model.md in wrenfold's
//! symbolic API, independently of the CasADi derivation), with the
//! signatures of the raw generated functions of `drone_dynamics::quadrotor`.
//!
//! wrenfold's functions are generic over its `Span2D` / `OutputSpan2D`
//! traits, which `wrenfold-traits` implements for nalgebra only; the views
//! below give them the workspace's flat column-major arrays. Like the
//! generated Rust, wrenfold writes every entry of `A` and `B`, zeros included.

use drone_dynamics::{QuadrotorParams, state};
use wrenfold_traits::{OutputSpan2D, Span2D};

const NX: usize = state::LEN;
const NU: usize = 4;
const NP: usize = QuadrotorParams::LEN;

mod generated {
    include!("../wrenfold/quadrotor.rs");
}

/// Read-only view of a flat column-major `ROWS x COLS` array (`LEN = ROWS * COLS`).
struct ColumnMajor<'a, const ROWS: usize, const COLS: usize, const LEN: usize>(&'a [f64; LEN]);

/// Writable view of a flat column-major `ROWS x COLS` array (`LEN = ROWS * COLS`).
struct ColumnMajorMut<'a, const ROWS: usize, const COLS: usize, const LEN: usize>(
    &'a mut [f64; LEN],
);

impl<'a, const ROWS: usize, const COLS: usize, const LEN: usize> ColumnMajor<'a, ROWS, COLS, LEN> {
    const SHAPE: () = assert!(ROWS * COLS == LEN, "LEN must be ROWS * COLS");

    #[inline(always)]
    const fn new(values: &'a [f64; LEN]) -> Self {
        let () = Self::SHAPE;
        Self(values)
    }
}

impl<'a, const ROWS: usize, const COLS: usize, const LEN: usize>
    ColumnMajorMut<'a, ROWS, COLS, LEN>
{
    const SHAPE: () = assert!(ROWS * COLS == LEN, "LEN must be ROWS * COLS");

    #[inline(always)]
    const fn new(values: &'a mut [f64; LEN]) -> Self {
        let () = Self::SHAPE;
        Self(values)
    }
}

impl<const ROWS: usize, const COLS: usize, const LEN: usize> Span2D<ROWS, COLS>
    for ColumnMajor<'_, ROWS, COLS, LEN>
{
    type ValueType = f64;

    #[inline(always)]
    fn get(&self, i: usize, j: usize) -> f64 {
        self.0[i + ROWS * j]
    }
}

impl<const ROWS: usize, const COLS: usize, const LEN: usize> OutputSpan2D<ROWS, COLS>
    for ColumnMajorMut<'_, ROWS, COLS, LEN>
{
    type ValueType = f64;

    #[inline(always)]
    fn set(&mut self, i: usize, j: usize, value: f64) {
        self.0[i + ROWS * j] = value;
    }
}

/// A column vector.
type Column<'a, const LEN: usize> = ColumnMajor<'a, LEN, 1, LEN>;

/// `x_dot = f(x, u)` for the parameters `params` (docs/model.md order).
#[must_use]
#[inline]
pub fn dynamics(x: &[f64; NX], u: &[f64; NU], params: &[f64; NP]) -> [f64; NX] {
    let mut xdot = [0.0; NX];
    generated::dynamics(
        &Column::new(x),
        &Column::new(u),
        &Column::new(params),
        &mut ColumnMajorMut::<NX, 1, NX>::new(&mut xdot),
    );
    xdot
}

/// `(x_dot, A, B)` in one call, `A` and `B` dense column-major (`A[row + 12 * col]`).
#[must_use]
#[inline]
pub fn dynamics_and_jacobians(
    x: &[f64; NX],
    u: &[f64; NU],
    params: &[f64; NP],
) -> ([f64; NX], [f64; NX * NX], [f64; NX * NU]) {
    let mut out = ([0.0; NX], [0.0; NX * NX], [0.0; NX * NU]);
    generated::dynamics_and_jacobians(
        &Column::new(x),
        &Column::new(u),
        &Column::new(params),
        &mut ColumnMajorMut::<NX, 1, NX>::new(&mut out.0),
        &mut ColumnMajorMut::<NX, NX, { NX * NX }>::new(&mut out.1),
        &mut ColumnMajorMut::<NX, NU, { NX * NU }>::new(&mut out.2),
    );
    out
}
