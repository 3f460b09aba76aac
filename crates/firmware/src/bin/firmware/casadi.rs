//! CasADi's C of the anchors (`crates/bench/casadi/NAME.c`, compiled by
//! build.rs with `casadi_real` as `float`), over CasADi's calling
//! convention: `F(arg, res, iw, w, mem)`, `arg[i]` the structural non-zeros
//! of input `i`, `res[i]` those of output `i`; `F_sparsity_out(i)` the
//! output's compressed-column pattern `[rows, cols, colind[cols + 1],
//! row[nnz]]`. The firmware's only C.

use core::ffi::c_int;
use core::mem::MaybeUninit;
use core::ptr;

/// `casadi_int` (`codegen/export_c.py`: `long long int`).
type CasadiInt = i64;

/// A generated function's evaluation.
pub type Eval = unsafe extern "C" fn(
    *const *const f32,
    *const *mut f32,
    *mut CasadiInt,
    *mut f32,
    c_int,
) -> c_int;

/// A generated function's output patterns.
type SparsityOut = unsafe extern "C" fn(CasadiInt) -> *const CasadiInt;

/// Its work vector sizes.
type Work =
    unsafe extern "C" fn(*mut CasadiInt, *mut CasadiInt, *mut CasadiInt, *mut CasadiInt) -> c_int;

/// One generated C function.
#[derive(Clone, Copy)]
pub struct Function {
    /// Its evaluation.
    pub eval: Eval,
    sparsity_out: SparsityOut,
    work: Work,
}

/// The three functions of one anchor, CasADi's names `MODEL_dynamics`, ...
#[derive(Clone, Copy)]
pub struct Anchor {
    /// The model (its IR file, and the f32 registry's name).
    pub model: &'static str,
    /// `(x, u, params) -> (xdot)`.
    pub dynamics: Function,
    /// `(x, u, params) -> (A, B)`.
    pub jacobians: Function,
    /// `(x, u, params) -> (xdot, A, B)`.
    pub dynamics_and_jacobians: Function,
}

macro_rules! function {
    ($name:expr) => {{
        unsafe extern "C" {
            #[link_name = $name]
            fn eval(
                arg: *const *const f32,
                res: *const *mut f32,
                iw: *mut CasadiInt,
                w: *mut f32,
                mem: c_int,
            ) -> c_int;
            #[link_name = concat!($name, "_sparsity_out")]
            fn sparsity_out(i: CasadiInt) -> *const CasadiInt;
            #[link_name = concat!($name, "_work")]
            fn work(
                sz_arg: *mut CasadiInt,
                sz_res: *mut CasadiInt,
                sz_iw: *mut CasadiInt,
                sz_w: *mut CasadiInt,
            ) -> c_int;
        }
        Function {
            eval,
            sparsity_out,
            work,
        }
    }};
}

macro_rules! anchor {
    ($model:literal) => {
        Anchor {
            model: $model,
            dynamics: function!(concat!($model, "_dynamics")),
            jacobians: function!(concat!($model, "_jacobians")),
            dynamics_and_jacobians: function!(concat!($model, "_dynamics_and_jacobians")),
        }
    };
}

/// The anchors the C files define.
pub const ANCHORS: [Anchor; 2] = [anchor!("quadrotor"), anchor!("hex_x")];

/// The anchor of the model `name`, if there is one.
pub fn anchor(name: &str) -> Option<&'static Anchor> {
    ANCHORS.iter().find(|anchor| anchor.model == name)
}

/// An output's compressed-column pattern.
struct Pattern {
    rows: usize,
    cols: usize,
    /// `colind`, `row`; `None` when every entry is structural.
    sparse: Option<(&'static [CasadiInt], &'static [CasadiInt])>,
}

/// Scratch for the sparse outputs, floats per output.
pub const SPARSE: usize = 256;

/// One evaluation through CasADi's convention: `arg` the inputs' pointers,
/// `res` the sparse outputs'. Never inlined: the instruction count is of
/// this call.
#[inline(never)]
pub fn call(eval: Eval, arg: &[*const f32; 3], res: &[*mut f32; 3]) -> c_int {
    // SAFETY: `arg` points to the three dense inputs of the lengths the
    // function reads (its inputs are dense: the models' x, u, params);
    // `res` to buffers of `SPARSE` floats, more than any output's non-zeros;
    // the function needs no `iw`, `w` (both checked by `Function::check`).
    unsafe {
        eval(
            arg.as_ptr(),
            res.as_ptr(),
            ptr::null_mut(),
            ptr::null_mut(),
            0,
        )
    }
}

impl Function {
    /// Panics unless the work vectors and every output fit the buffers.
    pub fn check(&self, outputs: usize) {
        let (mut arg, mut res, mut iw, mut w) = (0, 0, 0, 0);
        // SAFETY: the four pointers are to locals; the function writes one value each.
        let status = unsafe { (self.work)(&mut arg, &mut res, &mut iw, &mut w) };
        assert!(status == 0 && arg <= 3 && res <= 3, "CasADi work sizes");
        assert!(iw == 0 && w == 0, "CasADi work vectors (none expected)");
        for i in 0..outputs {
            assert!(self.nnz(i) <= SPARSE, "CasADi output size");
        }
    }

    /// Output `i`'s pattern: rows, columns, and `(colind, row)` unless dense.
    fn pattern(&self, i: usize) -> Pattern {
        // SAFETY: CasADi's patterns are static arrays, `[rows, cols, 1]` for
        // a dense one (a compressed pattern's `colind[0]` is 0), else
        // `[rows, cols, colind[cols + 1], row[nnz]]`, `nnz = colind[cols]`.
        unsafe {
            let p = (self.sparsity_out)(i as CasadiInt);
            let (rows, cols) = (*p as usize, *p.add(1) as usize);
            if *p.add(2) == 1 {
                return Pattern {
                    rows,
                    cols,
                    sparse: None,
                };
            }
            let colind = core::slice::from_raw_parts(p.add(2), cols + 1);
            let nnz = colind[cols] as usize;
            let row = core::slice::from_raw_parts(p.add(3 + cols), nnz);
            Pattern {
                rows,
                cols,
                sparse: Some((colind, row)),
            }
        }
    }

    /// Output `i`'s structural non-zeros.
    fn nnz(&self, i: usize) -> usize {
        let pattern = self.pattern(i);
        match pattern.sparse {
            Some((colind, _)) => colind[pattern.cols] as usize,
            None => pattern.rows * pattern.cols,
        }
    }

    /// Evaluates at `(x, u, params)` into the dense column-major `outputs`
    /// (each `rows * cols` entries), as a user of the C expands them.
    pub fn dense(&self, x: &[f32], u: &[f32], params: &[f32], outputs: &mut [&mut [f32]]) {
        let mut sparse = [[MaybeUninit::<f32>::uninit(); SPARSE]; 3];
        let mut res = [ptr::null_mut(); 3];
        for (slot, buffer) in res.iter_mut().zip(sparse.iter_mut()).take(outputs.len()) {
            *slot = buffer.as_mut_ptr().cast();
        }
        let status = call(self.eval, &[x.as_ptr(), u.as_ptr(), params.as_ptr()], &res);
        assert!(status == 0, "CasADi function failed");
        for (i, out) in outputs.iter_mut().enumerate() {
            let Pattern {
                rows,
                cols,
                sparse: pattern,
            } = self.pattern(i);
            assert!(out.len() == rows * cols, "output size");
            // SAFETY (both reads): the function wrote the non-zeros of output `i`.
            let Some((colind, row)) = pattern else {
                for (k, value) in out.iter_mut().enumerate() {
                    *value = unsafe { sparse[i][k].assume_init() };
                }
                continue;
            };
            out.fill(0.0);
            for col in 0..cols {
                for k in colind[col] as usize..colind[col + 1] as usize {
                    out[row[k] as usize + rows * col] = unsafe { sparse[i][k].assume_init() };
                }
            }
        }
    }

    /// Evaluates at `arg` into the sparse buffers only, for timing.
    pub fn sparse(&self, arg: &[*const f32; 3], sparse: &mut SparseOutputs) -> c_int {
        let [a, b, c] = sparse;
        call(
            self.eval,
            arg,
            &[a.as_mut_ptr(), b.as_mut_ptr(), c.as_mut_ptr()],
        )
    }
}

/// Scratch for [`Function::sparse`].
pub type SparseOutputs = [[f32; SPARSE]; 3];
