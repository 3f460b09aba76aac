//! CasADi's own C code of the quadrotor (`casadi/quadrotor.c`) and of its
//! RK4 step (`casadi/quadrotor_step.c`), behind a safe wrapper over CasADi's
//! C calling convention. The crate's only `unsafe`.
//!
//! The file is linked twice (`build.rs`): as written, `casadi_real` being
//! `double` (the `quadrotor_*` symbols, [`QUADROTOR_DYNAMICS`], ...), and
//! with `casadi_real` defined as `float` (the same names prefixed
//! `quadrotor_f32_*`, [`QUADROTOR_F32_DYNAMICS`], ...). [`Function`] is
//! generic over the [`Real`] the library it calls was compiled with.
//!
//! For a generated function `F`, CasADi's convention is
//! `int F(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem)`:
//!
//! - `arg[i]` points to the structural non-zeros of input `i` (null reads as
//!   zeros), `res[i]` to those of output `i` (null: not wanted);
//! - `F_work` gives the lengths of `arg`, `res`, `iw` and `w` that `F` may use;
//!   `arg` and `res` past the inputs and outputs are scratch for nested calls;
//! - `F_sparsity_in(i)` / `F_sparsity_out(i)` point to compressed-column
//!   patterns in static storage ([`Sparsity::from_casadi`]);
//! - `F_incref`/`F_decref` bracket the use of `F`, `F_checkout`/`F_release`
//!   hand out the memory slot `mem`;
//! - `F` returns 0 on success.
//!
//! [`Function`] allocates `arg`, `res`, `iw`, `w` once and checks every input
//! and output slice against the patterns before each call, so the call itself
//! reads and writes only memory the wrapper owns or borrows.

use std::ffi::c_int;
use std::fmt;
use std::ptr;

use crate::sparsity::{Sparsity, SparsityError};

/// `casadi_int`: `codegen/export_c.py` sets it to `long long int`.
pub type CasadiInt = i64;

/// `casadi_real`: `f64` for the file as written, `f32` for the copy
/// compiled with `-Dcasadi_real=float`.
pub trait Real: Copy + Default + fmt::Debug + sealed::Sealed + 'static {}

impl Real for f64 {}
impl Real for f32 {}

mod sealed {
    /// Only the two types the C file is compiled with.
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for f32 {}
}

/// Signature of a generated function's evaluation.
type Eval<T> =
    unsafe extern "C" fn(*mut *const T, *mut *mut T, *mut CasadiInt, *mut T, c_int) -> c_int;

/// The C entry points of one generated function, compiled with `casadi_real` `T`.
pub struct EntryPoints<T: Real> {
    name: &'static str,
    eval: Eval<T>,
    /// `sizeof(casadi_int)` and `sizeof(casadi_real)` of the library `eval` is in.
    int_size: extern "C" fn() -> c_int,
    real_size: extern "C" fn() -> c_int,
    n_in: unsafe extern "C" fn() -> CasadiInt,
    n_out: unsafe extern "C" fn() -> CasadiInt,
    sparsity_in: unsafe extern "C" fn(CasadiInt) -> *const CasadiInt,
    sparsity_out: unsafe extern "C" fn(CasadiInt) -> *const CasadiInt,
    work: unsafe extern "C" fn(
        *mut CasadiInt,
        *mut CasadiInt,
        *mut CasadiInt,
        *mut CasadiInt,
    ) -> c_int,
    incref: unsafe extern "C" fn(),
    decref: unsafe extern "C" fn(),
    checkout: unsafe extern "C" fn() -> c_int,
    release: unsafe extern "C" fn(c_int),
}

impl<T: Real> Clone for EntryPoints<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T: Real> Copy for EntryPoints<T> {}

impl<T: Real> fmt::Debug for EntryPoints<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("EntryPoints")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// Declares the C symbols `$c_name`, `$c_name_n_in`, ... of one generated
/// function, and the type sizes of its library (`$prefix` followed by
/// `casadi_int_size`, `casadi_real_size`), and collects them into an
/// [`EntryPoints`] constant for `casadi_real` `$real`.
macro_rules! entry_points {
    ($(#[$doc:meta])* $constant:ident: $real:ty = $prefix:literal, $c_name:literal) => {
        $(#[$doc])*
        pub const $constant: EntryPoints<$real> = {
            unsafe extern "C" {
                #[link_name = $c_name]
                fn eval(arg: *mut *const $real, res: *mut *mut $real, iw: *mut CasadiInt, w: *mut $real, mem: c_int) -> c_int;
                #[link_name = concat!($prefix, "casadi_int_size")]
                safe fn int_size() -> c_int;
                #[link_name = concat!($prefix, "casadi_real_size")]
                safe fn real_size() -> c_int;
                #[link_name = concat!($c_name, "_n_in")]
                fn n_in() -> CasadiInt;
                #[link_name = concat!($c_name, "_n_out")]
                fn n_out() -> CasadiInt;
                #[link_name = concat!($c_name, "_sparsity_in")]
                fn sparsity_in(i: CasadiInt) -> *const CasadiInt;
                #[link_name = concat!($c_name, "_sparsity_out")]
                fn sparsity_out(i: CasadiInt) -> *const CasadiInt;
                #[link_name = concat!($c_name, "_work")]
                fn work(sz_arg: *mut CasadiInt, sz_res: *mut CasadiInt, sz_iw: *mut CasadiInt, sz_w: *mut CasadiInt) -> c_int;
                #[link_name = concat!($c_name, "_incref")]
                fn incref();
                #[link_name = concat!($c_name, "_decref")]
                fn decref();
                #[link_name = concat!($c_name, "_checkout")]
                fn checkout() -> c_int;
                #[link_name = concat!($c_name, "_release")]
                fn release(mem: c_int);
            }
            EntryPoints {
                name: $c_name,
                eval,
                int_size,
                real_size,
                n_in,
                n_out,
                sparsity_in,
                sparsity_out,
                work,
                incref,
                decref,
                checkout,
                release,
            }
        };
    };
}

entry_points! {
    /// `quadrotor_dynamics(x, u, params) -> (xdot)`, dense.
    QUADROTOR_DYNAMICS: f64 = "quadrotor_", "quadrotor_dynamics"
}

entry_points! {
    /// `quadrotor_jacobians(x, u, params) -> (A, B)`, sparse.
    QUADROTOR_JACOBIANS: f64 = "quadrotor_", "quadrotor_jacobians"
}

entry_points! {
    /// `quadrotor_dynamics_and_jacobians(x, u, params) -> (xdot, A, B)`, sparse.
    QUADROTOR_DYNAMICS_AND_JACOBIANS: f64 = "quadrotor_", "quadrotor_dynamics_and_jacobians"
}

entry_points! {
    /// `quadrotor_step(x, u, params, dt[1]) -> (x_next)`, dense (`casadi/quadrotor_step.c`).
    QUADROTOR_STEP: f64 = "quadrotor_step_", "quadrotor_step"
}

entry_points! {
    /// `quadrotor_step_and_jacobians(x, u, params, dt[1]) -> (x_next, F, G)`, sparse.
    QUADROTOR_STEP_AND_JACOBIANS: f64 = "quadrotor_step_", "quadrotor_step_and_jacobians"
}

entry_points! {
    /// [`QUADROTOR_DYNAMICS`] in single precision.
    QUADROTOR_F32_DYNAMICS: f32 = "quadrotor_f32_", "quadrotor_f32_dynamics"
}

entry_points! {
    /// [`QUADROTOR_JACOBIANS`] in single precision.
    QUADROTOR_F32_JACOBIANS: f32 = "quadrotor_f32_", "quadrotor_f32_jacobians"
}

entry_points! {
    /// [`QUADROTOR_DYNAMICS_AND_JACOBIANS`] in single precision.
    QUADROTOR_F32_DYNAMICS_AND_JACOBIANS: f32 = "quadrotor_f32_", "quadrotor_f32_dynamics_and_jacobians"
}

/// What went wrong with a CasADi function, naming it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CasadiError {
    /// The C file was compiled with other integer or real types than this wrapper's.
    TypeSizes {
        /// C function name.
        function: &'static str,
        /// `sizeof(casadi_int)` in C.
        int: c_int,
        /// `sizeof(casadi_real)` in C.
        real: c_int,
        /// The size of the wrapper's real type.
        expected_real: usize,
    },
    /// A size or pattern the C code reports is unusable.
    BadMetadata {
        /// C function name.
        function: &'static str,
        /// What was wrong.
        message: String,
    },
    /// A slice passed to [`Function::call`] does not match the function's pattern.
    Shape {
        /// C function name.
        function: &'static str,
        /// What was wrong.
        message: String,
    },
    /// The C function returned a non-zero status.
    Failed {
        /// C function name.
        function: &'static str,
        /// Its return value.
        status: c_int,
    },
}

impl fmt::Display for CasadiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TypeSizes {
                function,
                int,
                real,
                expected_real,
            } => write!(
                f,
                "{function}: casadi/quadrotor.c was compiled with sizeof(casadi_int) = {int}, \
                 sizeof(casadi_real) = {real}; the wrapper needs 8 and {expected_real} \
                 (codegen/export_c.py options, build.rs)"
            ),
            Self::BadMetadata { function, message } => write!(f, "{function}: {message}"),
            Self::Shape { function, message } => write!(f, "{function}: {message}"),
            Self::Failed { function, status } => write!(f, "{function}: returned status {status}"),
        }
    }
}

impl std::error::Error for CasadiError {}

fn metadata_error(function: &'static str, message: impl Into<String>) -> CasadiError {
    CasadiError::BadMetadata {
        function,
        message: message.into(),
    }
}

fn count(function: &'static str, what: &str, value: CasadiInt) -> Result<usize, CasadiError> {
    usize::try_from(value).map_err(|_| metadata_error(function, format!("{what} is {value}")))
}

/// Reads the pattern CasADi stores at `data`.
///
/// # Safety
/// `data` must be null or point to a pattern in CasADi's compact form that
/// stays valid (CasADi returns pointers into `static const` arrays).
unsafe fn read_sparsity(
    function: &'static str,
    data: *const CasadiInt,
) -> Result<Sparsity, CasadiError> {
    if data.is_null() {
        return Err(metadata_error(function, "null sparsity pattern"));
    }
    // SAFETY: the caller guarantees a compact pattern, which has at least 3 entries.
    let head = unsafe { std::slice::from_raw_parts(data, 3) };
    let cols = count(function, "column count", head[1])?;
    let len = if head[2] == 1 && cols > 0 {
        3
    } else {
        // SAFETY: a sparse pattern stores `colind[0..=cols]` from index 2 on.
        let nnz = unsafe { *data.add(2 + cols) };
        2 + cols + 1 + count(function, "non-zero count", nnz)?
    };
    // SAFETY: `len` is the length of the pattern just read from its header.
    let full = unsafe { std::slice::from_raw_parts(data, len) };
    Sparsity::from_casadi(full).map_err(|e: SparsityError| metadata_error(function, e.to_string()))
}

/// One generated CasADi function, ready to call: its patterns, and its `arg`,
/// `res`, `iw`, `w` arrays allocated once.
#[derive(Debug)]
pub struct Function<T: Real = f64> {
    entry: EntryPoints<T>,
    mem: c_int,
    sparsity_in: Vec<Sparsity>,
    sparsity_out: Vec<Sparsity>,
    arg: Vec<*const T>,
    res: Vec<*mut T>,
    iw: Vec<CasadiInt>,
    w: Vec<T>,
}

impl<T: Real> Function<T> {
    /// Reads the function's sizes and patterns, allocates its work arrays and
    /// checks out a memory slot.
    ///
    /// # Errors
    /// When the C file's types or metadata are not what the wrapper expects.
    pub fn new(entry: EntryPoints<T>) -> Result<Self, CasadiError> {
        let name = entry.name;
        let (int, real) = ((entry.int_size)(), (entry.real_size)());
        if usize::try_from(int).ok() != Some(size_of::<CasadiInt>())
            || usize::try_from(real).ok() != Some(size_of::<T>())
        {
            return Err(CasadiError::TypeSizes {
                function: name,
                int,
                real,
                expected_real: size_of::<T>(),
            });
        }
        // SAFETY: `EntryPoints` are only built by `entry_points!` from the
        // declarations of the generated file, whose signatures they copy.
        // Metadata functions take no pointers or write only the four given
        // out-parameters, which live on this stack frame.
        let (n_in, n_out, sizes) = unsafe {
            let n_in = (entry.n_in)();
            let n_out = (entry.n_out)();
            let mut sizes: [CasadiInt; 4] = [0; 4];
            let [sz_arg, sz_res, sz_iw, sz_w] = &mut sizes;
            let status = (entry.work)(sz_arg, sz_res, sz_iw, sz_w);
            if status != 0 {
                return Err(metadata_error(
                    name,
                    format!("{name}_work returned {status}"),
                ));
            }
            (n_in, n_out, sizes)
        };
        let n_in = count(name, "input count", n_in)?;
        let n_out = count(name, "output count", n_out)?;
        let [sz_arg, sz_res, sz_iw, sz_w] = sizes;
        let (sz_arg, sz_res) = (
            count(name, "sz_arg", sz_arg)?,
            count(name, "sz_res", sz_res)?,
        );
        let (sz_iw, sz_w) = (count(name, "sz_iw", sz_iw)?, count(name, "sz_w", sz_w)?);
        if sz_arg < n_in || sz_res < n_out {
            return Err(metadata_error(
                name,
                format!("sz_arg {sz_arg} / sz_res {sz_res} below {n_in} inputs / {n_out} outputs"),
            ));
        }
        let patterns = |get: unsafe extern "C" fn(CasadiInt) -> *const CasadiInt, n: usize| {
            (0..n)
                .map(|i| {
                    let i = CasadiInt::try_from(i)
                        .map_err(|_| metadata_error(name, "index overflow"))?;
                    // SAFETY: `get` is a `*_sparsity_in/out` entry point, called with an
                    // index below its count; it returns a pointer to a `static const` pattern.
                    unsafe { read_sparsity(name, get(i)) }
                })
                .collect::<Result<Vec<_>, _>>()
        };
        let sparsity_in = patterns(entry.sparsity_in, n_in)?;
        let sparsity_out = patterns(entry.sparsity_out, n_out)?;
        // SAFETY: reference counting and checkout take no arguments; `release`
        // in `Drop` returns the slot.
        let mem = unsafe {
            (entry.incref)();
            (entry.checkout)()
        };
        if mem < 0 {
            // SAFETY: balances the `incref` above.
            unsafe { (entry.decref)() };
            return Err(metadata_error(name, format!("checkout returned {mem}")));
        }
        Ok(Self {
            entry,
            mem,
            sparsity_in,
            sparsity_out,
            arg: vec![ptr::null(); sz_arg],
            res: vec![ptr::null_mut(); sz_res],
            iw: vec![0; sz_iw],
            w: vec![T::default(); sz_w],
        })
    }

    /// The C name.
    #[must_use]
    pub const fn name(&self) -> &'static str {
        self.entry.name
    }

    /// Pattern of input `i`.
    #[must_use]
    pub fn sparsity_in(&self, i: usize) -> Option<&Sparsity> {
        self.sparsity_in.get(i)
    }

    /// Pattern of output `i`.
    #[must_use]
    pub fn sparsity_out(&self, i: usize) -> Option<&Sparsity> {
        self.sparsity_out.get(i)
    }

    /// Evaluates the function: `inputs[i]` and `outputs[i]` hold the structural
    /// non-zeros of input and output `i`, in storage order.
    ///
    /// # Errors
    /// [`CasadiError::Shape`] when a count or length does not match the
    /// patterns (nothing is called then); [`CasadiError::Failed`] when the C
    /// code reports a failure.
    pub fn call(&mut self, inputs: &[&[T]], outputs: &mut [&mut [T]]) -> Result<(), CasadiError> {
        let function = self.entry.name;
        if inputs.len() != self.sparsity_in.len() || outputs.len() != self.sparsity_out.len() {
            return Err(CasadiError::Shape {
                function,
                message: format!(
                    "{} inputs and {} outputs given, it has {} and {}",
                    inputs.len(),
                    outputs.len(),
                    self.sparsity_in.len(),
                    self.sparsity_out.len()
                ),
            });
        }
        for (i, (slice, pattern)) in inputs.iter().zip(&self.sparsity_in).enumerate() {
            if slice.len() != pattern.nnz() {
                return Err(CasadiError::Shape {
                    function,
                    message: format!(
                        "input {i} has {} values, expected {}",
                        slice.len(),
                        pattern.nnz()
                    ),
                });
            }
            self.arg[i] = slice.as_ptr();
        }
        for (i, (slice, pattern)) in outputs.iter_mut().zip(&self.sparsity_out).enumerate() {
            if slice.len() != pattern.nnz() {
                return Err(CasadiError::Shape {
                    function,
                    message: format!(
                        "output {i} has {} values, expected {}",
                        slice.len(),
                        pattern.nnz()
                    ),
                });
            }
            self.res[i] = slice.as_mut_ptr();
        }
        // SAFETY: `arg` and `res` are the lengths `F_work` asked for; their first
        // entries point to borrowed slices of exactly the non-zero counts the
        // patterns give, alive and (for `res`) exclusively borrowed for this call;
        // the rest are null or scratch owned by `self`. `iw` and `w` are owned,
        // of the lengths `F_work` asked for, and `mem` is our checked-out slot.
        let status = unsafe {
            (self.entry.eval)(
                self.arg.as_mut_ptr(),
                self.res.as_mut_ptr(),
                self.iw.as_mut_ptr(),
                self.w.as_mut_ptr(),
                self.mem,
            )
        };
        if status == 0 {
            Ok(())
        } else {
            Err(CasadiError::Failed { function, status })
        }
    }
}

impl<T: Real> Drop for Function<T> {
    fn drop(&mut self) {
        // SAFETY: returns the slot checked out in `new` and balances its `incref`.
        unsafe {
            (self.entry.release)(self.mem);
            (self.entry.decref)();
        }
    }
}
