//! The single-precision evaluation path, each function called from its own
//! `f32_probe` instantiation, for `tests/no_double.py` to read in the
//! optimized LLVM IR (`make nostd`): every function the probes reach must
//! compute in `f32` only, with no `double` and no call to an `f64` routine,
//! so that nothing falls back to soft-float on a single-precision FPU.
//!
//! ```text
//! cargo rustc --release -p drone-dynamics --example f32_probe \
//!     --no-default-features --features libm,f32,airframes -- --emit=llvm-ir
//! python3 tests/no_double.py target/release/examples/f32_probe-*.ll
//! ```
//!
//! Construction (`new`: the parameter checks and their errors, which carry
//! `f64`) happens outside the probes: it runs once per model, not per call.
//! With `--cfg dronegen_probe_f64` one probe widens a result to `f64` on
//! purpose, to see the check fail.

use std::hint::black_box;

use drone_dynamics::f32 as single;
use drone_dynamics::f32::Model;

/// Runs `f` once; never inlined, so that each closure's body is one
/// function of the IR named after this one.
#[inline(never)]
fn f32_probe<F: FnMut()>(mut f: F) {
    f();
}

/// `[0.01 k]` over the entries: some value for every input.
#[allow(clippy::cast_precision_loss)]
fn ramp<const N: usize>() -> [f32; N] {
    core::array::from_fn(|k| black_box(0.01 * k as f32 + 0.5))
}

/// The probes of one model type (a concrete type, for its inherent methods);
/// `batch` for the types with `dynamics_batch`.
macro_rules! probes {
    ($model:ty $(, $batch:ident)?) => {{
        let model = <$model>::new(Default::default()).expect("default parameters are valid");
        let (x, u) = (ramp(), ramp());
        f32_probe(|| {
            black_box(model.dynamics(black_box(&x), black_box(&u)));
        });
        f32_probe(|| {
            black_box(model.jacobians(black_box(&x), black_box(&u)));
        });
        f32_probe(|| {
            black_box(model.dynamics_and_jacobians(black_box(&x), black_box(&u)));
        });
        f32_probe(|| {
            let (mut a, mut b) = (ramp(), ramp());
            model.jacobians_into(black_box(&x), black_box(&u), &mut a, &mut b);
            black_box((a, b));
        });
        f32_probe(|| {
            let (mut f, mut a, mut b) = (ramp(), ramp(), ramp());
            model.dynamics_and_jacobians_into(black_box(&x), black_box(&u), &mut f, &mut a, &mut b);
            black_box((f, a, b));
        });
        f32_probe(|| {
            black_box(Model::step(&model, black_box(&x), black_box(&u), black_box(0.01)));
        });
        f32_probe(|| {
            black_box(Model::step_and_jacobians(
                &model,
                black_box(&x),
                black_box(&u),
                black_box(0.01),
            ));
        });
        $(
            let $batch = ();
            f32_probe(|| {
                let _ = $batch;
                let states = [x; 70];
                let inputs = [u; 70];
                let mut out = [x; 70];
                let result = model.dynamics_batch(black_box(&states), black_box(&inputs), &mut out);
                black_box((result.is_ok(), out));
            });
        )?
        #[cfg(dronegen_probe_f64)]
        f32_probe(|| {
            let f = model.dynamics(black_box(&x), black_box(&u));
            black_box(f64::from(f[0]) * black_box(1.5));
        });
    }};
}

fn main() {
    probes!(single::Quadrotor, batch);
    probes!(single::RigidBody, batch);
    for name in drone_dynamics::MULTIROTORS {
        drone_dynamics::for_multirotor_f32!(
            name,
            euler: |S, _W| probes!(S),
            quaternion: |S, _W| probes!(S),
            other => panic!("{name}: not a rotor-speed model"),
        );
    }
}
