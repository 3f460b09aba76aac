//! No evaluation allocates: a counting global allocator around `System`,
//! the suite's allocator. It counts per thread, so the tests running beside
//! this one on other threads add nothing to what it counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use drone_dynamics::{
    Quadrotor, QuadrotorParams, QuadrotorQuat, RigidBody, RigidBodyParams, blocks,
    euler_to_quaternion, quaternion_to_euler,
};

/// Counts every allocation and reallocation of the calling thread, then
/// defers to `System`.
struct CountingAllocator;

thread_local! {
    /// This thread's allocations and reallocations. A `const` `Cell` of no
    /// destructor: reading and bumping it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Counts one allocation on this thread.
fn count() {
    // `try_with` fails only once the thread is being torn down; nothing is
    // counted then.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds the
// `GlobalAlloc` contract; counting has no effect on the memory handed out.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations made on this thread while `f` runs.
fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.get();
    f();
    ALLOCATIONS.get() - before
}

#[test]
fn evaluation_does_not_allocate() {
    let quad = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let rigid = RigidBody::new(RigidBodyParams::default()).expect("valid");
    let params = quad.params().to_array();
    let x = [
        1.0, -2.0, -3.0, 0.1, -0.2, 0.3, 1.5, -0.5, 0.2, 0.3, -0.1, 0.05,
    ];
    let n = [70.0, 71.0, 72.0, 73.0];
    let w = [1.0, 2.0, -12.0, 0.1, -0.1, 0.01];
    let euler = [0.1, -0.2, 0.3];
    let v = [1.5, -0.5, 0.2];
    let rates = [0.3, -0.1, 0.05];
    let quat = QuadrotorQuat::new(QuadrotorParams::default()).expect("valid");
    let q = euler_to_quaternion(&euler);
    let xq = [
        1.0, -2.0, -3.0, q[0], q[1], q[2], q[3], 1.5, -0.5, 0.2, 0.3, -0.1, 0.05,
    ];

    let count = allocations_during(|| {
        for _ in 0..10 {
            black_box(quad.dynamics(black_box(&x), black_box(&n)));
            black_box(quad.jacobians(black_box(&x), black_box(&n)));
            black_box(quad.dynamics_and_jacobians(black_box(&x), black_box(&n)));
            let (mut f, mut a, mut b) = ([0.0; 12], [0.0; 144], [0.0; 48]);
            quad.jacobians_into(black_box(&x), black_box(&n), &mut a, &mut b);
            quad.dynamics_and_jacobians_into(black_box(&x), black_box(&n), &mut f, &mut a, &mut b);
            black_box((&f, &a, &b));
            black_box(quad.checked_dynamics(black_box(&x), black_box(&n)).ok());
            black_box(quad.hover_trim());
            black_box(quat.dynamics(black_box(&xq), black_box(&n)));
            black_box(quat.jacobians(black_box(&xq), black_box(&n)));
            black_box(
                quat.checked_dynamics_and_jacobians(black_box(&xq), black_box(&n))
                    .ok(),
            );
            black_box(euler_to_quaternion(black_box(&euler)));
            black_box(quaternion_to_euler(black_box(&q)));
            black_box(quad.step(black_box(&x), black_box(&n), black_box(0.01)));
            black_box(quad.step_and_jacobians(black_box(&x), black_box(&n), black_box(0.01)));
            black_box(
                quad.checked_step_and_jacobians(black_box(&x), black_box(&n), 0.01)
                    .ok(),
            );
            black_box(rigid.step_and_jacobians(black_box(&x), black_box(&w), black_box(0.01)));
            black_box(rigid.dynamics(black_box(&x), black_box(&w)));
            black_box(rigid.jacobians(black_box(&x), black_box(&w)));
            black_box(rigid.dynamics_and_jacobians(black_box(&x), black_box(&w)));
            black_box(blocks::rotation_earth_to_body(black_box(&euler)));
            black_box(blocks::euler_rate_matrix(black_box(&euler)));
            black_box(blocks::euler_rate_matrix_inverse(black_box(&euler)));
            black_box(blocks::gravity_body(
                black_box(&euler),
                black_box(&[1.2, 9.81]),
            ));
            black_box(blocks::velocity_ned(black_box(&euler), black_box(&v)));
            black_box(blocks::drag_force(
                black_box(&v),
                black_box(&n),
                black_box(&params),
            ));
            black_box(blocks::rotor_thrust_torque(
                black_box(&n),
                black_box(&v),
                black_box(&params),
            ));
            black_box(blocks::rotor_forces_moments(
                black_box(&n),
                black_box(&v),
                black_box(&params),
            ));
            black_box(blocks::angular_momentum(
                black_box(&rates),
                black_box(&n),
                black_box(&params),
            ));
        }
    });
    // Sanity: the counter sees allocations at all.
    let boxed = allocations_during(|| {
        black_box(Box::new(black_box(1u64)));
    });
    assert_eq!(boxed, 1, "the counting allocator must see a Box");
    assert_eq!(count, 0, "evaluation allocated {count} times");
}
