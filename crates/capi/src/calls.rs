//! The generic bodies of the per-model evaluations, compiled once per
//! precision (`crate::double`, `crate::single`, which give `Real` and the
//! precision's `Model` and `Array`).
//!
//! Every body checks the handle, then every pointer (non-null, aligned)
//! and length, then the state and input with the model's rules, before it
//! writes anything; inputs are copied in before outputs are written, so an
//! output may be the same buffer as an input (`x_next = x`). No reference
//! into the caller's memory is made, and nothing allocates.

use core::ptr;

use super::{Array, Model, Real};
use crate::status::{DronegenSparsity, DronegenStatus, Failure, guard, length, non_null};

/// A per-model handle (the opaque struct `dronegen_MODEL_new` boxes): the
/// model type of this precision it holds.
pub trait Handle {
    /// The model type.
    type Model: Model;
    /// The model.
    fn model(&self) -> &Self::Model;
}

fn invalid_input(model: &str, error: &dyn core::fmt::Display) -> Failure {
    Failure::new(
        DronegenStatus::DRONEGEN_INVALID_INPUT,
        format_args!("{model}: {error}"),
    )
}

/// The model behind `handle`, checked to be non-null.
///
/// # Safety
///
/// `handle` is null or a live handle of `H`.
unsafe fn model_of<'h, H: Handle + 'h>(handle: *const H) -> Result<&'h H::Model, Failure> {
    non_null(<H::Model as Model>::NAME, "model", handle)?;
    // SAFETY: non-null and aligned; live by the contract.
    Ok(unsafe { &*handle }.model())
}

/// The array `A` copied from `ptr`, checked to hold `len` values, its length.
///
/// # Safety
///
/// `ptr` is null or points to `len` readable values.
unsafe fn read<A: Array>(
    model: &str,
    name: &str,
    ptr: *const Real,
    len: usize,
) -> Result<A, Failure> {
    non_null(model, name, ptr)?;
    let mut out = A::ZERO;
    let values = out.as_mut();
    length(model, name, len, values.len())?;
    // SAFETY: non-null, aligned and `len` readable values by the contract;
    // `values` is ours, so the two do not overlap.
    unsafe { ptr::copy_nonoverlapping(ptr, values.as_mut_ptr(), len) };
    Ok(out)
}

/// `ptr` checked for an output of `expected` values: non-null, `len` right.
fn writable(
    model: &str,
    name: &str,
    ptr: *mut Real,
    len: usize,
    expected: usize,
) -> Result<(), Failure> {
    non_null(model, name, ptr.cast_const())?;
    length(model, name, len, expected)
}

/// `values` into `ptr`.
///
/// # Safety
///
/// `ptr` was checked by [`writable`] for `values.len()` values, writable by
/// the contract.
unsafe fn write(ptr: *mut Real, values: &[Real]) {
    // SAFETY: see above; `values` is ours, so the two do not overlap.
    unsafe { ptr::copy_nonoverlapping(values.as_ptr(), ptr, values.len()) };
}

/// The entries of the dense column-major `dense` (`rows` rows) at the
/// pattern `colind`, `row`, in its order, into `ptr`.
///
/// # Safety
///
/// As [`write`], for `row.len()` values.
unsafe fn write_nonzeros(ptr: *mut Real, dense: &[Real], rows: usize, colind: &[u16], row: &[u16]) {
    for (col, range) in colind.windows(2).enumerate() {
        for k in usize::from(range[0])..usize::from(range[1]) {
            let value = dense[usize::from(row[k]) + rows * col];
            // SAFETY: `k < row.len()`, the length checked by `writable`.
            unsafe { ptr.add(k).write(value) };
        }
    }
}

/// `(x, u)` copied in, checked.
///
/// # Safety
///
/// As [`read`] for each.
unsafe fn point<M: Model>(
    x: *const Real,
    x_len: usize,
    u: *const Real,
    u_len: usize,
) -> Result<(M::State, M::Input), Failure> {
    // SAFETY: the caller's contract.
    let (x, u) = unsafe { (read(M::NAME, "x", x, x_len)?, read(M::NAME, "u", u, u_len)?) };
    Ok((x, u))
}

/// The body of `dronegen_MODEL_dynamics`: `xdot = f(x, u)`, checked.
///
/// # Safety
///
/// `handle` is null or live; each pointer null or valid for its length
/// (read for `x`, `u`; written for `xdot`).
pub unsafe fn dynamics<H: Handle>(
    handle: *const H,
    x: *const Real,
    x_len: usize,
    u: *const Real,
    u_len: usize,
    xdot: *mut Real,
    xdot_len: usize,
) -> DronegenStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let model = unsafe { model_of(handle)? };
        let name = <H::Model as Model>::NAME;
        // SAFETY: the caller's contract.
        let (x, u) = unsafe { point::<H::Model>(x, x_len, u, u_len)? };
        writable(name, "xdot", xdot, xdot_len, <H::Model as Model>::STATE_LEN)?;
        let f = model
            .checked_dynamics(&x, &u)
            .map_err(|e| invalid_input(name, &e))?;
        // SAFETY: checked by `writable`.
        unsafe { write(xdot, f.as_ref()) };
        Ok(())
    })
}

/// The body of `dronegen_MODEL_jacobians_into`: the structural non-zeros
/// of `A` into `a_nz` and of `B` into `b_nz`, checked, in the order of the
/// patterns `Model::A_COLIND`, `A_ROW` and `B_COLIND`, `B_ROW`.
///
/// # Safety
///
/// As [`dynamics`].
#[allow(
    clippy::too_many_arguments,
    reason = "the C signature: a pointer and a length per buffer"
)]
pub unsafe fn jacobians_into<H: Handle>(
    handle: *const H,
    x: *const Real,
    x_len: usize,
    u: *const Real,
    u_len: usize,
    a_nz: *mut Real,
    a_nz_len: usize,
    b_nz: *mut Real,
    b_nz_len: usize,
) -> DronegenStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let model = unsafe { model_of(handle)? };
        let name = <H::Model as Model>::NAME;
        // SAFETY: the caller's contract.
        let (x, u) = unsafe { point::<H::Model>(x, x_len, u, u_len)? };
        type M<H> = <H as Handle>::Model;
        writable(name, "a_nz", a_nz, a_nz_len, M::<H>::A_ROW.len())?;
        writable(name, "b_nz", b_nz, b_nz_len, M::<H>::B_ROW.len())?;
        M::<H>::check(&x, &u).map_err(|e| invalid_input(name, &e))?;
        let mut a = <M<H> as Model>::StateJacobian::ZERO;
        let mut b = <M<H> as Model>::InputJacobian::ZERO;
        model.jacobians_into(&x, &u, &mut a, &mut b);
        let nx = M::<H>::STATE_LEN;
        // SAFETY: checked by `writable`.
        unsafe {
            write_nonzeros(a_nz, a.as_ref(), nx, M::<H>::A_COLIND, M::<H>::A_ROW);
            write_nonzeros(b_nz, b.as_ref(), nx, M::<H>::B_COLIND, M::<H>::B_ROW);
        }
        Ok(())
    })
}

/// The body of `dronegen_MODEL_step_and_jacobians`: one RK4 step of
/// length `dt` into `x_next`, with its dense Jacobians `F` (`nx * nx`) and
/// `G` (`nx * nu`), flat column-major; checked (`dt`, then `x`, `u`).
///
/// # Safety
///
/// As [`dynamics`].
#[allow(
    clippy::too_many_arguments,
    reason = "the C signature: a pointer and a length per buffer"
)]
pub unsafe fn step_and_jacobians<H: Handle>(
    handle: *const H,
    x: *const Real,
    x_len: usize,
    u: *const Real,
    u_len: usize,
    dt: Real,
    x_next: *mut Real,
    x_next_len: usize,
    f: *mut Real,
    f_len: usize,
    g: *mut Real,
    g_len: usize,
) -> DronegenStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let model = unsafe { model_of(handle)? };
        let name = <H::Model as Model>::NAME;
        // SAFETY: the caller's contract.
        let (x, u) = unsafe { point::<H::Model>(x, x_len, u, u_len)? };
        let (nx, nu) = (
            <H::Model as Model>::STATE_LEN,
            <H::Model as Model>::INPUT_LEN,
        );
        writable(name, "x_next", x_next, x_next_len, nx)?;
        writable(name, "F", f, f_len, nx * nx)?;
        writable(name, "G", g, g_len, nx * nu)?;
        let (xn, fx, gx) = model
            .checked_step_and_jacobians(&x, &u, dt)
            .map_err(|e| invalid_input(name, &e))?;
        // SAFETY: checked by `writable`.
        unsafe {
            write(x_next, xn.as_ref());
            write(f, fx.as_ref());
            write(g, gx.as_ref());
        }
        Ok(())
    })
}

fn pattern(rows: usize, colind: &'static [u16], row: &'static [u16]) -> DronegenSparsity {
    DronegenSparsity {
        rows,
        cols: colind.len() - 1,
        nnz: row.len(),
        colind: colind.as_ptr(),
        row: row.as_ptr(),
    }
}

/// The body of `dronegen_MODEL_a_sparsity`: the pattern of `A`.
#[must_use]
pub fn a_sparsity<M: Model>() -> DronegenSparsity {
    pattern(M::STATE_LEN, M::A_COLIND, M::A_ROW)
}

/// The body of `dronegen_MODEL_b_sparsity`: the pattern of `B`.
#[must_use]
pub fn b_sparsity<M: Model>() -> DronegenSparsity {
    pattern(M::STATE_LEN, M::B_COLIND, M::B_ROW)
}
