//! What every call returns ([`DronegenStatus`]), the message a failing call
//! leaves ([`dronegen_last_error`]), and the guard that turns a failure or a
//! panic into both, so that nothing unwinds into C.

use core::cell::UnsafeCell;
use core::ffi::c_char;
use core::fmt::{self, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The result of every call.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(
    non_camel_case_types,
    reason = "the C names, as the header spells them"
)]
pub enum DronegenStatus {
    /// Success.
    DRONEGEN_OK = 0,
    /// A pointer argument is null (or not aligned for its type).
    DRONEGEN_NULL_POINTER = 1,
    /// A length argument is not the model's length of that buffer.
    DRONEGEN_BAD_LENGTH = 2,
    /// A parameter name the model does not have.
    DRONEGEN_UNKNOWN_PARAMETER = 3,
    /// A parameter that breaks the model's rules (a negative mass, ...).
    DRONEGEN_INVALID_PARAMETER = 4,
    /// A state, input or step length the model refuses (not finite, gimbal
    /// lock, a quaternion that is not unit, a negative rotor speed, `dt <= 0`).
    DRONEGEN_INVALID_INPUT = 5,
    /// A defect of the library: a panic, caught at the boundary.
    DRONEGEN_PANIC = 6,
}

/// A compressed-column sparsity pattern, as CasADi's C describes its
/// outputs: the non-zeros of column `j` are `colind[j]..colind[j + 1]`, in
/// the rows `row[k]` of that range, increasing; `colind` has `cols + 1`
/// entries, `row` has `nnz`. The arrays are static: never free them.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct DronegenSparsity {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Number of structural non-zeros.
    pub nnz: usize,
    /// Column pointers, `cols + 1` entries.
    pub colind: *const u16,
    /// Row indices, `nnz` entries.
    pub row: *const u16,
}

/// Bytes of the last-error message, its NUL included.
const MESSAGE_CAPACITY: usize = 256;

/// `bytes` of a message: at most `MESSAGE_CAPACITY - 1` bytes, NUL
/// terminated, cut at a character boundary.
struct Message {
    bytes: [u8; MESSAGE_CAPACITY],
}

thread_local! {
    // Per thread, so that calls on one handle from several threads never
    // share a message; a fixed buffer, so that a failure does not allocate.
    static LAST_ERROR: UnsafeCell<Message> = const {
        UnsafeCell::new(Message { bytes: [0; MESSAGE_CAPACITY] })
    };
}

/// Writes `args` into `buffer` (`capacity` bytes), cut at a character
/// boundary to leave room for the NUL, which it appends.
struct Truncating<'a> {
    buffer: &'a mut [u8],
    len: usize,
}

impl Write for Truncating<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for c in s.chars() {
            let mut utf8 = [0; 4];
            let encoded = c.encode_utf8(&mut utf8).as_bytes();
            if self.len + encoded.len() >= self.buffer.len() {
                break;
            }
            self.buffer[self.len..self.len + encoded.len()].copy_from_slice(encoded);
            self.len += encoded.len();
        }
        Ok(())
    }
}

/// `args` into `buffer`, truncated and NUL terminated; nothing for an empty
/// buffer.
fn write_into(buffer: &mut [u8], args: fmt::Arguments<'_>) {
    if buffer.is_empty() {
        return;
    }
    let mut writer = Truncating { buffer, len: 0 };
    // `Truncating` never fails; a `Display` impl that does leaves what it wrote.
    let _ = writer.write_fmt(args);
    let end = writer.len;
    writer.buffer[end] = 0;
}

fn set_last_error(args: fmt::Arguments<'_>) {
    LAST_ERROR.with(|message| {
        // SAFETY: the buffer is this thread's; the only other access is the
        // pointer `dronegen_last_error` hands out, which the header says a
        // later failing call on the thread overwrites.
        let message = unsafe { &mut *message.get() };
        write_into(&mut message.bytes, args);
    });
}

/// The message of the last failing call on this thread (`""` before the
/// first), NUL terminated, at most 255 bytes. It stays valid for the
/// thread's lifetime and is overwritten by the next failing call on the
/// thread; never free it.
#[unsafe(no_mangle)]
pub extern "C" fn dronegen_last_error() -> *const c_char {
    LAST_ERROR.with(|message| message.get().cast::<c_char>().cast_const())
}

/// A failed call: its status, its message already in the thread's last error.
#[derive(Debug)]
pub struct Failure(DronegenStatus);

impl Failure {
    /// A failure with the status `status` and the message `args`.
    // Off the path of a call that succeeds.
    #[cold]
    #[inline(never)]
    pub fn new(status: DronegenStatus, args: fmt::Arguments<'_>) -> Self {
        set_last_error(args);
        Self(status)
    }

    /// A parameter set of `model` that breaks a rule.
    pub fn invalid_parameter(model: &str, error: &dyn fmt::Display) -> Self {
        Self::new(
            DronegenStatus::DRONEGEN_INVALID_PARAMETER,
            format_args!("invalid {model} parameters: {error}"),
        )
    }

    /// The status.
    #[must_use]
    pub const fn status(&self) -> DronegenStatus {
        self.0
    }
}

/// Runs `call`, its failure or a panic as the status (and the last error).
pub fn guard(call: impl FnOnce() -> Result<(), Failure>) -> DronegenStatus {
    match catch_unwind(AssertUnwindSafe(call)) {
        Ok(Ok(())) => DronegenStatus::DRONEGEN_OK,
        Ok(Err(failure)) => failure.status(),
        Err(panic) => {
            let text = panic
                .downcast_ref::<&str>()
                .copied()
                .or_else(|| panic.downcast_ref::<String>().map(String::as_str))
                .unwrap_or("(no message)");
            Failure::new(
                DronegenStatus::DRONEGEN_PANIC,
                format_args!("dronegen: internal error (a panic, please report it): {text}"),
            )
            .status()
        }
    }
}

/// `ptr` checked to be non-null and aligned, for the message `model: name`.
pub fn non_null<T>(model: &str, name: &str, ptr: *const T) -> Result<(), Failure> {
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(Failure::new(
            DronegenStatus::DRONEGEN_NULL_POINTER,
            format_args!("{model}: `{name}` is a null (or misaligned) pointer"),
        ));
    }
    Ok(())
}

/// `len` checked to be `expected`, for the message `model: name`.
pub fn length(model: &str, name: &str, len: usize, expected: usize) -> Result<(), Failure> {
    if len != expected {
        return Err(Failure::new(
            DronegenStatus::DRONEGEN_BAD_LENGTH,
            format_args!("{model}: `{name}` has length {len}, expected {expected}"),
        ));
    }
    Ok(())
}

/// The parameter set `P` of `model` with the values `values`, in `P`'s order.
///
/// # Errors
///
/// A value the set refuses by name (none: the names are `P`'s own).
pub fn params_from<P: drone_dynamics::ParameterSet>(
    model: &str,
    values: &[f64],
) -> Result<P, Failure> {
    let mut params = P::default();
    for (&name, &value) in P::NAMES.iter().zip(values) {
        params
            .set(name, value)
            .map_err(|e| Failure::invalid_parameter(model, &e))?;
    }
    Ok(params)
}

/// The body of `dronegen_MODEL_new`: the parameter values from `params`
/// (`params_len` of them, the count of `names`; or the defaults for a null
/// `params` and `0`), built into a boxed handle by `build`; the status into
/// `*status` and the message (`""` on success) into `msg` (`msg_len`
/// bytes, truncated, NUL terminated), each when not null. Null on failure.
///
/// # Safety
///
/// `params` is null or points to `params_len` readable `f64`; `status` is
/// null or writable; `msg` is null or points to `msg_len` writable bytes.
#[allow(
    clippy::too_many_arguments,
    reason = "the C signature's five, the model's name and parameter names, the builder"
)]
pub unsafe fn new_handle<H>(
    model: &str,
    names: &[&str],
    params: *const f64,
    params_len: usize,
    status: *mut DronegenStatus,
    msg: *mut c_char,
    msg_len: usize,
    build: impl FnOnce(&[f64]) -> Result<H, Failure>,
) -> *mut H {
    let mut handle = core::ptr::null_mut();
    let code = guard(|| {
        let values: &[f64] = if params.is_null() && params_len == 0 {
            &[]
        } else {
            non_null(model, "params", params)?;
            length(model, "params_len", params_len, names.len())?;
            // SAFETY: non-null, aligned and `params_len` long by the contract.
            unsafe { core::slice::from_raw_parts(params, params_len) }
        };
        let model = build(values)?;
        handle = Box::into_raw(Box::new(model));
        Ok(())
    });
    if !status.is_null() && status.is_aligned() {
        // SAFETY: writable by the contract.
        unsafe { status.write(code) };
    }
    if !msg.is_null() && msg_len > 0 {
        // SAFETY: `msg_len` writable bytes by the contract.
        let buffer = unsafe { core::slice::from_raw_parts_mut(msg.cast::<u8>(), msg_len) };
        if code == DronegenStatus::DRONEGEN_OK {
            write_into(buffer, format_args!(""));
        } else {
            LAST_ERROR.with(|message| {
                // SAFETY: this thread's buffer, read while nothing writes it.
                let message = unsafe { &*message.get() };
                let end = message.bytes.iter().position(|&b| b == 0).unwrap_or(0);
                let text = core::str::from_utf8(&message.bytes[..end]).unwrap_or("");
                write_into(buffer, format_args!("{text}"));
            });
        }
    }
    handle
}

/// The body of `dronegen_MODEL_free`: drops the handle; a null one is ignored.
///
/// # Safety
///
/// `handle` is null or a pointer that `new_handle` returned for `H`, not
/// freed before; it is dangling after the call.
pub unsafe fn free_handle<H>(handle: *mut H) {
    if !handle.is_null() {
        // SAFETY: a live box of `H`, by the contract.
        drop(unsafe { Box::from_raw(handle) });
    }
}

/// Names separated by commas, for a message.
struct Names<'a>(&'a [&'a str]);

impl fmt::Display for Names<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, name) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}

/// The body of `dronegen_MODEL_param_index`: the index of the parameter
/// called `name` (a NUL-terminated string) among `names`, into `*index`.
///
/// # Safety
///
/// `name` is null or a NUL-terminated string; `index` is null or writable.
pub unsafe fn param_index(
    model: &str,
    names: &[&str],
    name: *const c_char,
    index: *mut usize,
) -> DronegenStatus {
    guard(|| {
        non_null(model, "name", name)?;
        non_null(model, "index", index)?;
        // SAFETY: a NUL-terminated string by the contract.
        let name = unsafe { core::ffi::CStr::from_ptr(name) }.to_bytes();
        let found = names
            .iter()
            .position(|n| n.as_bytes() == name)
            .ok_or_else(|| {
                Failure::new(
                    DronegenStatus::DRONEGEN_UNKNOWN_PARAMETER,
                    format_args!(
                        "{model}: unknown parameter `{}`; the parameters are {}",
                        core::str::from_utf8(name).unwrap_or("(not UTF-8)"),
                        Names(names)
                    ),
                )
            })?;
        // SAFETY: checked non-null and aligned; writable by the contract.
        unsafe { index.write(found) };
        Ok(())
    })
}

/// The body of `dronegen_MODEL_default_params`: the defaults, in parameter
/// order, into `out` (`len` of them).
///
/// # Safety
///
/// `out` is null or points to `len` writable `f64`.
pub unsafe fn default_params<P: drone_dynamics::ParameterSet>(
    model: &str,
    out: *mut f64,
    len: usize,
) -> DronegenStatus {
    guard(|| {
        non_null(model, "out", out)?;
        length(model, "len", len, P::NAMES.len())?;
        let defaults = P::default();
        for (k, &name) in P::NAMES.iter().enumerate() {
            let value = defaults.get(name).unwrap_or(f64::NAN);
            // SAFETY: `k < len` writable values by the contract.
            unsafe { out.add(k).write(value) };
        }
        Ok(())
    })
}
