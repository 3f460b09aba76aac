//! The single-precision evaluation path, each function called from its own
//! `f32_probe` instantiation, for `tests/no_double.py` to read in the
//! optimized LLVM IR (`make nostd`): every function the probes reach must
//! compute in `f32` only, with no `double` and no call to an `f64` routine,
//! so that nothing falls back to soft-float on a single-precision FPU.
//!
//! ```text
//! cargo rustc --release -p drone-dynamics --example f32_probe \
//!     --no-default-features --features libm,f32 -- --emit=llvm-ir
//! python3 tests/no_double.py target/release/examples/f32_probe-*.ll
//! ```
//!
//! Construction (`new`: the parameter checks and their errors, which carry
//! `f64`) happens outside the probes: it runs once per model, not per call.
//! With `--cfg dronegen_probe_f64` one probe widens a result to `f64` on
//! purpose, to see the check fail.

use std::hint::black_box;

use drone_dynamics::f32 as single;
use drone_dynamics::f32::{Array, Model, TypeVisitor};

/// Runs `f` once; never inlined, so that each closure's body is one
/// function of the IR named after this one.
#[inline(never)]
fn f32_probe<F: FnMut()>(mut f: F) {
    f();
}

/// `0.01 k + 0.5` in entry `k`: some value for every input.
#[allow(clippy::cast_precision_loss)]
fn ramp<T: Array>() -> T {
    let mut out = T::ZERO;
    for (k, v) in out.as_mut().iter_mut().enumerate() {
        *v = black_box(0.01 * k as f32 + 0.5);
    }
    out
}

/// The probes of every function of one model type.
struct Probes;

impl TypeVisitor for Probes {
    type Output = ();
    fn visit<M: Model>(self) {
        let model = M::new(Default::default()).expect("default parameters are valid");
        let (x, u): (M::State, M::Input) = (ramp(), ramp());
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
            black_box(model.step(black_box(&x), black_box(&u), black_box(0.01)));
        });
        f32_probe(|| {
            black_box(model.step_and_jacobians(black_box(&x), black_box(&u), black_box(0.01)));
        });
        f32_probe(|| {
            let states = [x; 70];
            let inputs = [u; 70];
            let mut out = [x; 70];
            let result = model.dynamics_batch(black_box(&states), black_box(&inputs), &mut out);
            black_box((result.is_ok(), out));
        });
        #[cfg(dronegen_probe_f64)]
        f32_probe(|| {
            let f = model.dynamics(black_box(&x), black_box(&u));
            black_box(f64::from(f.as_ref()[0]) * black_box(1.5));
        });
    }
}

fn main() {
    for name in single::MODELS {
        single::visit_model_type(name, Probes).expect("a registered model");
    }
}
