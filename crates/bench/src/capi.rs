//! The C library's quadrotor (`crates/capi`, `include/dronegen.h`) called
//! through its C ABI: the functions declared here as a C caller's header
//! declares them (`extern "C"`, no inlining across the boundary), the
//! symbols linked from the `dronegen-capi` library. Every call checks its
//! pointers, lengths and inputs, as a C caller gets them.

use core::ffi::c_char;

use dronegen_capi::{
    DRONEGEN_QUADROTOR_A_NNZ, DRONEGEN_QUADROTOR_B_NNZ, DRONEGEN_QUADROTOR_NP,
    DRONEGEN_QUADROTOR_NU, DRONEGEN_QUADROTOR_NX, DronegenStatus,
};

/// The opaque handle as the header declares it (an incomplete type).
#[repr(C)]
#[derive(Debug)]
pub struct DronegenQuadrotor {
    _opaque: [u8; 0],
}

/// The opaque single-precision handle.
#[repr(C)]
#[derive(Debug)]
pub struct DronegenQuadrotorF32 {
    _opaque: [u8; 0],
}

/// Number of states.
const NX: usize = DRONEGEN_QUADROTOR_NX;
/// Number of rotors.
const NU: usize = DRONEGEN_QUADROTOR_NU;

// The declarations of include/dronegen.h, as a C caller sees them.
unsafe extern "C" {
    fn dronegen_quadrotor_new(
        params: *const f64,
        params_len: usize,
        status: *mut DronegenStatus,
        msg: *mut c_char,
        msg_len: usize,
    ) -> *mut DronegenQuadrotor;
    fn dronegen_quadrotor_free(model: *mut DronegenQuadrotor);
    fn dronegen_quadrotor_dynamics(
        model: *const DronegenQuadrotor,
        x: *const f64,
        x_len: usize,
        u: *const f64,
        u_len: usize,
        xdot: *mut f64,
        xdot_len: usize,
    ) -> DronegenStatus;
    fn dronegen_quadrotor_jacobians_into(
        model: *const DronegenQuadrotor,
        x: *const f64,
        x_len: usize,
        u: *const f64,
        u_len: usize,
        a_nz: *mut f64,
        a_nz_len: usize,
        b_nz: *mut f64,
        b_nz_len: usize,
    ) -> DronegenStatus;
    fn dronegen_quadrotor_step_and_jacobians(
        model: *const DronegenQuadrotor,
        x: *const f64,
        x_len: usize,
        u: *const f64,
        u_len: usize,
        dt: f64,
        x_next: *mut f64,
        x_next_len: usize,
        f: *mut f64,
        f_len: usize,
        g: *mut f64,
        g_len: usize,
    ) -> DronegenStatus;
    fn dronegen_quadrotor_new_f32(
        params: *const f64,
        params_len: usize,
        status: *mut DronegenStatus,
        msg: *mut c_char,
        msg_len: usize,
    ) -> *mut DronegenQuadrotorF32;
    fn dronegen_quadrotor_free_f32(model: *mut DronegenQuadrotorF32);
    fn dronegen_quadrotor_dynamics_f32(
        model: *const DronegenQuadrotorF32,
        x: *const f32,
        x_len: usize,
        u: *const f32,
        u_len: usize,
        xdot: *mut f32,
        xdot_len: usize,
    ) -> DronegenStatus;
}

/// The status of a call that is not `DRONEGEN_OK`.
fn ok(status: DronegenStatus) -> Result<(), DronegenStatus> {
    if status == DronegenStatus::DRONEGEN_OK {
        Ok(())
    } else {
        Err(status)
    }
}

/// A handle of one precision of the C library's `quadrotor`: the type, its
/// `new` (from the `f64` parameter array, the quadrotor's order), its
/// `dynamics` into a buffer, and `Drop`, over that precision's symbols.
macro_rules! handle {
    ($(#[$doc:meta])* $name:ident($raw:ty, $real:ty): $new:ident, $dynamics:ident, $free:ident) => {
        $(#[$doc])*
        #[derive(Debug)]
        pub struct $name(*mut $raw);

        impl $name {
            /// The model of the parameter array `params` (the quadrotor's order).
            ///
            /// # Errors
            ///
            /// The status the library's `new` returns.
            pub fn new(params: &[f64]) -> Result<Self, DronegenStatus> {
                parameter_count(params)?;
                let mut status = DronegenStatus::DRONEGEN_PANIC;
                // SAFETY: `params` holds `params.len()` values; `status` is
                // ours; no message buffer.
                let handle = unsafe {
                    $new(params.as_ptr(), params.len(), &mut status, core::ptr::null_mut(), 0)
                };
                ok(status)?;
                Ok(Self(handle))
            }

            /// `xdot = f(x, u)` into `xdot`.
            ///
            /// # Errors
            ///
            /// The status of the call.
            pub fn dynamics(
                &self,
                x: &[$real; NX],
                u: &[$real; NU],
                xdot: &mut [$real; NX],
            ) -> Result<(), DronegenStatus> {
                // SAFETY: a live handle; each buffer its length.
                ok(unsafe {
                    $dynamics(self.0, x.as_ptr(), NX, u.as_ptr(), NU, xdot.as_mut_ptr(), NX)
                })
            }
        }

        impl Drop for $name {
            fn drop(&mut self) {
                // SAFETY: the handle `new` made, freed once.
                unsafe { $free(self.0) }
            }
        }
    };
}

handle! {
    /// A handle of the C library's `quadrotor` in double precision.
    CapiQuadrotor(DronegenQuadrotor, f64):
        dronegen_quadrotor_new, dronegen_quadrotor_dynamics, dronegen_quadrotor_free
}

handle! {
    /// A handle of the C library's `quadrotor` in single precision.
    CapiQuadrotorF32(DronegenQuadrotorF32, f32):
        dronegen_quadrotor_new_f32, dronegen_quadrotor_dynamics_f32, dronegen_quadrotor_free_f32
}

/// `params` checked to be the quadrotor's count.
fn parameter_count(params: &[f64]) -> Result<(), DronegenStatus> {
    if params.len() == DRONEGEN_QUADROTOR_NP {
        Ok(())
    } else {
        Err(DronegenStatus::DRONEGEN_BAD_LENGTH)
    }
}

impl CapiQuadrotor {
    /// The structural non-zeros of `A` and `B`, in their patterns' order.
    ///
    /// # Errors
    ///
    /// The status of the call.
    pub fn jacobian_nonzeros(
        &self,
        x: &[f64; NX],
        u: &[f64; NU],
        a_nz: &mut [f64; DRONEGEN_QUADROTOR_A_NNZ],
        b_nz: &mut [f64; DRONEGEN_QUADROTOR_B_NNZ],
    ) -> Result<(), DronegenStatus> {
        // SAFETY: a live handle; each buffer its length.
        ok(unsafe {
            dronegen_quadrotor_jacobians_into(
                self.0,
                x.as_ptr(),
                NX,
                u.as_ptr(),
                NU,
                a_nz.as_mut_ptr(),
                a_nz.len(),
                b_nz.as_mut_ptr(),
                b_nz.len(),
            )
        })
    }

    /// One RK4 step of length `dt` with its dense `F`, `G`.
    ///
    /// # Errors
    ///
    /// The status of the call.
    pub fn step_and_jacobians(
        &self,
        x: &[f64; NX],
        u: &[f64; NU],
        dt: f64,
        x_next: &mut [f64; NX],
        f: &mut [f64; NX * NX],
        g: &mut [f64; NX * NU],
    ) -> Result<(), DronegenStatus> {
        // SAFETY: a live handle; each buffer its length.
        ok(unsafe {
            dronegen_quadrotor_step_and_jacobians(
                self.0,
                x.as_ptr(),
                NX,
                u.as_ptr(),
                NU,
                dt,
                x_next.as_mut_ptr(),
                NX,
                f.as_mut_ptr(),
                f.len(),
                g.as_mut_ptr(),
                g.len(),
            )
        })
    }
}
