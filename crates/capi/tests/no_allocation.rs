//! Nothing allocates after `new`: the calls of the C library, succeeding
//! and failing (with their messages), under a counting global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ptr;

use dronegen_capi::{
    DRONEGEN_QUADROTOR_A_NNZ, DRONEGEN_QUADROTOR_B_NNZ, DronegenStatus, dronegen_last_error,
    dronegen_quadrotor_dynamics, dronegen_quadrotor_dynamics_f32, dronegen_quadrotor_free,
    dronegen_quadrotor_free_f32, dronegen_quadrotor_jacobians_into, dronegen_quadrotor_new,
    dronegen_quadrotor_new_f32, dronegen_quadrotor_step_and_jacobians,
};

/// Counts the allocations of the current thread.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to `System`; the count is a side effect.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn the_calls_after_new_do_not_allocate() {
    use DronegenStatus::{
        DRONEGEN_BAD_LENGTH, DRONEGEN_INVALID_INPUT, DRONEGEN_NULL_POINTER, DRONEGEN_OK,
    };
    let mut status = DronegenStatus::DRONEGEN_PANIC;
    // SAFETY: the defaults; `status` is ours, no message buffer.
    let model = unsafe { dronegen_quadrotor_new(ptr::null(), 0, &mut status, ptr::null_mut(), 0) };
    // SAFETY: as above.
    let single =
        unsafe { dronegen_quadrotor_new_f32(ptr::null(), 0, &mut status, ptr::null_mut(), 0) };
    assert!(!model.is_null() && !single.is_null() && status == DRONEGEN_OK);
    let (x, u, mut f) = ([0.1; 12], [60.0; 4], [0.0; 12]);
    let (mut a, mut b) = (
        [0.0; DRONEGEN_QUADROTOR_A_NNZ],
        [0.0; DRONEGEN_QUADROTOR_B_NNZ],
    );
    let (mut x_next, mut ff, mut g) = ([0.0; 12], [0.0; 144], [0.0; 48]);
    let (xs, us, mut fs) = ([0.1_f32; 12], [60.0_f32; 4], [0.0_f32; 12]);
    let nan = [f64::NAN; 12];
    let before = allocations();
    // SAFETY: a live handle and buffers of the lengths passed (or null, refused).
    let statuses = unsafe {
        [
            dronegen_quadrotor_dynamics(model, x.as_ptr(), 12, u.as_ptr(), 4, f.as_mut_ptr(), 12),
            dronegen_quadrotor_jacobians_into(
                model,
                x.as_ptr(),
                12,
                u.as_ptr(),
                4,
                a.as_mut_ptr(),
                a.len(),
                b.as_mut_ptr(),
                b.len(),
            ),
            dronegen_quadrotor_step_and_jacobians(
                model,
                x.as_ptr(),
                12,
                u.as_ptr(),
                4,
                0.01,
                x_next.as_mut_ptr(),
                12,
                ff.as_mut_ptr(),
                144,
                g.as_mut_ptr(),
                48,
            ),
            dronegen_quadrotor_dynamics_f32(
                single,
                xs.as_ptr(),
                12,
                us.as_ptr(),
                4,
                fs.as_mut_ptr(),
                12,
            ),
            dronegen_quadrotor_dynamics(model, nan.as_ptr(), 12, u.as_ptr(), 4, f.as_mut_ptr(), 12),
            dronegen_quadrotor_dynamics(model, x.as_ptr(), 11, u.as_ptr(), 4, f.as_mut_ptr(), 12),
            dronegen_quadrotor_dynamics(
                ptr::null(),
                x.as_ptr(),
                12,
                u.as_ptr(),
                4,
                f.as_mut_ptr(),
                12,
            ),
        ]
    };
    let after = allocations();
    assert_eq!(
        statuses,
        [
            DRONEGEN_OK,
            DRONEGEN_OK,
            DRONEGEN_OK,
            DRONEGEN_OK,
            DRONEGEN_INVALID_INPUT,
            DRONEGEN_BAD_LENGTH,
            DRONEGEN_NULL_POINTER
        ]
    );
    assert_eq!(
        after - before,
        0,
        "the calls allocated {} times",
        after - before
    );
    // SAFETY: a NUL-terminated string of the library's.
    let message = unsafe { std::ffi::CStr::from_ptr(dronegen_last_error()) };
    assert!(
        message
            .to_bytes()
            .starts_with(b"quadrotor: `model` is a null"),
        "{message:?}"
    );
    // SAFETY: the handles `new` made, freed once.
    unsafe {
        dronegen_quadrotor_free(model);
        dronegen_quadrotor_free_f32(single);
    }
}
