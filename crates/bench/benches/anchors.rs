//! The generated quadrotor functions against their anchors, one criterion
//! group per quantity: `f`, `A_B` (both Jacobians), `f_A_B` (all three).
//!
//! - `rust_raw`: `drone_dynamics::quadrotor::*` over `&[f64; N]`;
//! - `rust_model`: the same through `Quadrotor`'s methods;
//! - `casadi_c`: CasADi's C code (`-O3`) through FFI, writing only the 60 + 24
//!   structural non-zeros of `A` and `B` into buffers it is handed, as CasADi
//!   does (the Rust returns all 144 + 48 entries, zeros included);
//! - `handwritten`: `f` written by hand from MODEL.md, on `f64`;
//! - `finite_diff`: central differences, 2 * (12 + 4) calls of the generated `f`;
//! - `forward_ad`: one evaluation of the hand-written `f` on 16-wide dual numbers.
//!
//! Inputs pass through `black_box`, the model too, so that no parameter is
//! constant-folded into the inlined generated code. Outputs are kept alive by
//! `black_box(&out)`, which takes their address without copying them: CasADi's
//! C writes into buffers it is handed, the Rust returns arrays by value, and
//! neither should pay for moving a 1.6 kB result around.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use drone_dynamics::quadrotor;
use dronegen_bench::{CasadiQuadrotor, OperatingPoint, finite_difference, forward_ad, reference};

/// Keeps `out` observable without moving it.
#[inline(always)]
fn consume<T>(out: T) {
    black_box(&out);
}

fn casadi(point: &OperatingPoint) -> CasadiQuadrotor {
    CasadiQuadrotor::new(point.model.params()).expect("CasADi C metadata")
}

fn dynamics(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = casadi(&point);
    let (x, u, model) = (&point.x, &point.u, &point.model);
    let mut group = c.benchmark_group("f");
    group.bench_function("rust_raw", |b| {
        b.iter(|| {
            consume(quadrotor::dynamics(
                black_box(x),
                black_box(u),
                black_box(&params),
            ))
        });
    });
    group.bench_function("rust_model", |b| {
        b.iter(|| consume(black_box(model).dynamics(black_box(x), black_box(u))));
    });
    group.bench_function("casadi_c", |b| {
        b.iter(|| {
            consume(
                casadi
                    .dynamics(black_box(x), black_box(u))
                    .expect("CasADi C call"),
            )
        });
    });
    group.bench_function("handwritten", |b| {
        b.iter(|| {
            consume(reference::dynamics(
                black_box(x),
                black_box(u),
                black_box(model).params(),
            ))
        });
    });
    group.finish();
}

fn jacobians(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = casadi(&point);
    let (x, u, model) = (&point.x, &point.u, &point.model);
    let mut group = c.benchmark_group("A_B");
    group.bench_function("rust_raw", |b| {
        b.iter(|| {
            consume(quadrotor::jacobians(
                black_box(x),
                black_box(u),
                black_box(&params),
            ))
        });
    });
    group.bench_function("rust_model", |b| {
        b.iter(|| consume(black_box(model).jacobians(black_box(x), black_box(u))));
    });
    group.bench_function("casadi_c", |b| {
        b.iter(|| {
            consume(
                casadi
                    .jacobian_nonzeros(black_box(x), black_box(u))
                    .expect("CasADi C call"),
            )
        });
    });
    group.bench_function("finite_diff", |b| {
        b.iter(|| {
            consume(finite_difference::jacobians(
                black_box(model),
                black_box(x),
                black_box(u),
            ))
        });
    });
    group.bench_function("forward_ad", |b| {
        b.iter(|| {
            consume(forward_ad::jacobians(
                black_box(x),
                black_box(u),
                black_box(model).params(),
            ))
        });
    });
    group.finish();
}

fn dynamics_and_jacobians(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = casadi(&point);
    let (x, u, model) = (&point.x, &point.u, &point.model);
    let mut group = c.benchmark_group("f_A_B");
    group.bench_function("rust_raw", |b| {
        b.iter(|| {
            consume(quadrotor::dynamics_and_jacobians(
                black_box(x),
                black_box(u),
                black_box(&params),
            ))
        });
    });
    group.bench_function("rust_model", |b| {
        b.iter(|| consume(black_box(model).dynamics_and_jacobians(black_box(x), black_box(u))));
    });
    group.bench_function("casadi_c", |b| {
        b.iter(|| {
            consume(
                casadi
                    .dynamics_and_jacobian_nonzeros(black_box(x), black_box(u))
                    .expect("CasADi C call"),
            );
        });
    });
    group.bench_function("forward_ad", |b| {
        b.iter(|| {
            consume(forward_ad::dynamics_and_jacobians(
                black_box(x),
                black_box(u),
                black_box(model).params(),
            ))
        });
    });
    group.finish();
}

fn config() -> Criterion {
    // Sub-microsecond functions: short windows still give millions of
    // iterations, and the whole run stays near a minute on 2 cores.
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = anchors;
    config = config();
    targets = dynamics, jacobians, dynamics_and_jacobians
}
criterion_main!(anchors);
