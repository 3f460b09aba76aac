//! The generated quadrotor functions against their anchors, one criterion
//! group per quantity: `f`, `A_B` (both Jacobians), `f_A_B` (all three),
//! and the RK4 step: `step` (`x_next`, `F`, `G`), `step_x` (`x_next`), see [`step`].
//!
//! - `rust_raw`: `drone_dynamics::quadrotor::*` over `&[f64; N]`;
//! - `rust_model`: the same through `Quadrotor`'s methods;
//! - `rust_model_into`: `Quadrotor::jacobians_into` and
//!   `dynamics_and_jacobians_into`, writing only the structural non-zeros
//!   into buffers zeroed once, like CasADi's C;
//! - `rust_model_checked` (in `f`): `Quadrotor::checked_dynamics`, the typed
//!   call with the checks of the C library's;
//! - `c_api`: the workspace's C library (`crates/capi`) through its C ABI:
//!   `dronegen_quadrotor_dynamics`, `_jacobians_into` (the structural
//!   non-zeros, as CasADi) and `_step_and_jacobians`, each checking its
//!   pointers, lengths, state and input, into buffers it is handed;
//! - `casadi_c`: CasADi's C code (`-O3`) through FFI, writing only the 60 + 24
//!   structural non-zeros of `A` and `B` into buffers it is handed, as CasADi
//!   does (the Rust returns all 144 + 48 entries, zeros included);
//! - `wrenfold`: wrenfold's generated Rust of docs/model.md, returning all entries
//!   like the generated Rust (`dynamics` and the fused `dynamics_and_jacobians`;
//!   it has no function for `A` and `B` alone);
//! - `handwritten`: `f` written by hand from docs/model.md, on `f64`;
//! - `finite_diff`: central differences, 2 * (12 + 4) calls of the generated `f`;
//! - `forward_ad`: one evaluation of the hand-written `f` on 16-wide dual numbers.
//!
//! In single precision, in `f` and `f_A_B` beside the above (the same ring,
//! rounded to `f32`, [`RingF32`]):
//!
//! - `rust_model_f32`, `rust_model_into_f32`: `drone_dynamics::f32::Quadrotor`'s
//!   methods, the parameters rounded to `f32`;
//! - `c_api_f32` (in `f`): the C library's `dronegen_quadrotor_dynamics_f32`;
//! - `casadi_c_f32`: the same C file compiled with `casadi_real` as `float`
//!   (`build.rs`), through the same FFI, writing only the structural non-zeros.
//!
//! Every call takes the next state and rotor speeds of a [`Ring`] of 64
//! varied operating points, the same sequence for every anchor, so that no
//! anchor is timed on one input over and over. Inputs pass through
//! `black_box`, the model and parameters too, so that nothing is
//! constant-folded into the inlined generated code. Outputs are kept alive by
//! `black_box(&out)`, which takes their address without copying them:
//! CasADi's C writes into buffers it is handed, the Rust returns arrays by
//! value, and neither should pay for moving a 1.6 kB result around.
//!
//! The `batch` group times `f` over the [`BATCH_LEN`] states of a [`Batch`]
//! per iteration (the table divides by it): `rust_batch`,
//! `Quadrotor::dynamics_batch` on the slices; `rust_model`,
//! `Quadrotor::dynamics` once per state; `casadi_c`, CasADi's C once per
//! state; all three writing into the same output slice; `rust_columns`,
//! `Quadrotor::dynamics_batch_columns` over the same states in entry-major
//! chunks of `BATCH_LANES`; `rust_batch_f32`,
//! `f32::Quadrotor::dynamics_batch` over the same states rounded to `f32`
//! ([`BatchF32`]), `f32::BATCH_LANES` at a time, and `rust_columns_f32`
//! over those in chunks of `f32::BATCH_LANES`.
//!
//! The `large_batch` group times `f` over [`LARGE_BATCH`] states (the
//! batch the Python package's benchmark passes, crates/python/bench), the
//! [`Batch`]'s points over and over: `rust_batch`, the typed
//! `Quadrotor::dynamics_batch`; `rust_any_model`, `AnyModel::check_batch`
//! then `AnyModel::dynamics_batch` on flat slices, the calls the Python
//! package makes for a batch.
//!
//! The `airframes` group times `f` and `f_A_B` of every Euler-angle
//! rotor-speed model the generated crate registers, each at its default
//! parameters on a [`RotorRing`] around its hover speed (the table puts
//! each next to the quadrotor's).
//!
//! `make bench` runs this, then `bench_table` (`src/bin/bench_table.rs`)
//! prints the medians side by side.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use drone_dynamics::math::Columns;
use drone_dynamics::{Attitude, BATCH_LANES, Model, Multirotor, TypeVisitor, f32, quadrotor};
use dronegen_bench::operating_point::{BATCH_LEN, Batch, BatchF32, Ring, RingF32, RotorRing};
use dronegen_bench::{
    CapiQuadrotor, CapiQuadrotorF32, CasadiQuadrotor, CasadiQuadrotorF32, CasadiStep,
    OperatingPoint, finite_difference, forward_ad, reference, wrenfold_quadrotor,
};
use dronegen_capi::{DRONEGEN_QUADROTOR_A_NNZ, DRONEGEN_QUADROTOR_B_NNZ};

/// Keeps `out` observable without moving it.
#[inline(always)]
fn consume<T>(out: T) {
    black_box(&out);
}

/// Benchmarks `call` as `name`, on the next point of a fresh [`Ring`] at every iteration.
fn on_ring(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    mut call: impl FnMut(&[f64; 12], &[f64; 4]),
) {
    let mut ring = Ring::new();
    group.bench_function(name, |b| {
        b.iter(|| {
            let (x, u) = ring.advance();
            call(black_box(x), black_box(u));
        });
    });
}

/// [`on_ring`] in `f32`, on [`RingF32`].
fn on_ring_f32(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    mut call: impl FnMut(&[f32; 12], &[f32; 4]),
) {
    let mut ring = RingF32::new();
    group.bench_function(name, |b| {
        b.iter(|| {
            let (x, u) = ring.advance();
            call(black_box(x), black_box(u));
        });
    });
}

fn casadi(point: &OperatingPoint) -> CasadiQuadrotor {
    CasadiQuadrotor::new(point.model.params()).expect("CasADi C metadata")
}

/// The single-precision C, with the `f32` model's parameters.
fn casadi_f32(model: &drone_dynamics::f32::Quadrotor) -> CasadiQuadrotorF32 {
    CasadiQuadrotorF32::from_array(&model.params().to_array()).expect("CasADi C metadata")
}

fn dynamics(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = casadi(&point);
    let model = &point.model;
    let mut group = c.benchmark_group("f");
    on_ring(&mut group, "rust_raw", |x, u| {
        consume(quadrotor::dynamics(x, u, black_box(&params)));
    });
    on_ring(&mut group, "rust_model", |x, u| {
        consume(black_box(model).dynamics(x, u));
    });
    // The same model by name, over slices (lengths checked per call).
    let any = drone_dynamics::AnyModel::Quadrotor(*model);
    let mut out = [0.0; 12];
    on_ring(&mut group, "rust_any_model", |x, u| {
        black_box(&any)
            .dynamics(x, u, &mut out)
            .expect("the quadrotor's lengths");
        consume(out);
    });
    // The typed call with the checks every C call makes (finite values, the
    // attitude's `cos(theta)`, no negative rotor speed): what of the C
    // call's cost is the check, and what the boundary.
    on_ring(&mut group, "rust_model_checked", |x, u| {
        consume(
            black_box(model)
                .checked_dynamics(x, u)
                .expect("a valid point"),
        );
    });
    // The C library's call through its C ABI (checked, into a buffer).
    let capi = CapiQuadrotor::new(&params).expect("the C library's quadrotor");
    on_ring(&mut group, "c_api", |x, u| {
        black_box(&capi)
            .dynamics(x, u, &mut out)
            .expect("the C library's call");
        consume(out);
    });
    on_ring(&mut group, "casadi_c", |x, u| {
        consume(casadi.dynamics(x, u).expect("CasADi C call"));
    });
    on_ring(&mut group, "wrenfold", |x, u| {
        consume(wrenfold_quadrotor::dynamics(x, u, black_box(&params)));
    });
    on_ring(&mut group, "handwritten", |x, u| {
        consume(reference::dynamics(x, u, black_box(model).params()));
    });
    let model = &point.model_f32();
    let mut casadi = casadi_f32(model);
    on_ring_f32(&mut group, "rust_model_f32", |x, u| {
        consume(black_box(model).dynamics(x, u));
    });
    let capi = CapiQuadrotorF32::new(&params).expect("the C library's quadrotor");
    let mut out = [0.0_f32; 12];
    on_ring_f32(&mut group, "c_api_f32", |x, u| {
        black_box(&capi)
            .dynamics(x, u, &mut out)
            .expect("the C library's call");
        consume(out);
    });
    on_ring_f32(&mut group, "casadi_c_f32", |x, u| {
        consume(casadi.dynamics(x, u).expect("CasADi C call"));
    });
    group.finish();
}

fn jacobians(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = casadi(&point);
    let model = &point.model;
    let mut group = c.benchmark_group("A_B");
    on_ring(&mut group, "rust_raw", |x, u| {
        consume(quadrotor::jacobians(x, u, black_box(&params)));
    });
    on_ring(&mut group, "rust_model", |x, u| {
        consume(black_box(model).jacobians(x, u));
    });
    // The structural non-zeros only, into buffers zeroed once, as CasADi.
    let (mut a, mut b) = ([0.0; 144], [0.0; 48]);
    on_ring(&mut group, "rust_model_into", |x, u| {
        black_box(model).jacobians_into(x, u, &mut a, &mut b);
        consume((&a, &b));
    });
    // The C library's `_jacobians_into`: the structural non-zeros, as CasADi.
    let capi = CapiQuadrotor::new(&params).expect("the C library's quadrotor");
    let (mut a_nz, mut b_nz) = (
        [0.0; DRONEGEN_QUADROTOR_A_NNZ],
        [0.0; DRONEGEN_QUADROTOR_B_NNZ],
    );
    on_ring(&mut group, "c_api", |x, u| {
        black_box(&capi)
            .jacobian_nonzeros(x, u, &mut a_nz, &mut b_nz)
            .expect("the C library's call");
        consume((&a_nz, &b_nz));
    });
    on_ring(&mut group, "casadi_c", |x, u| {
        consume(casadi.jacobian_nonzeros(x, u).expect("CasADi C call"));
    });
    on_ring(&mut group, "finite_diff", |x, u| {
        consume(finite_difference::jacobians(black_box(model), x, u));
    });
    on_ring(&mut group, "forward_ad", |x, u| {
        consume(forward_ad::jacobians(x, u, black_box(model).params()));
    });
    group.finish();
}

fn dynamics_and_jacobians(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = casadi(&point);
    let model = &point.model;
    let mut group = c.benchmark_group("f_A_B");
    on_ring(&mut group, "rust_raw", |x, u| {
        consume(quadrotor::dynamics_and_jacobians(x, u, black_box(&params)));
    });
    on_ring(&mut group, "rust_model", |x, u| {
        consume(black_box(model).dynamics_and_jacobians(x, u));
    });
    let (mut f, mut a, mut b) = ([0.0; 12], [0.0; 144], [0.0; 48]);
    on_ring(&mut group, "rust_model_into", |x, u| {
        black_box(model).dynamics_and_jacobians_into(x, u, &mut f, &mut a, &mut b);
        consume((&f, &a, &b));
    });
    on_ring(&mut group, "casadi_c", |x, u| {
        consume(
            casadi
                .dynamics_and_jacobian_nonzeros(x, u)
                .expect("CasADi C call"),
        );
    });
    on_ring(&mut group, "wrenfold", |x, u| {
        consume(wrenfold_quadrotor::dynamics_and_jacobians(
            x,
            u,
            black_box(&params),
        ));
    });
    on_ring(&mut group, "forward_ad", |x, u| {
        consume(forward_ad::dynamics_and_jacobians(
            x,
            u,
            black_box(model).params(),
        ));
    });
    let model = &point.model_f32();
    let mut casadi = casadi_f32(model);
    on_ring_f32(&mut group, "rust_model_f32", |x, u| {
        consume(black_box(model).dynamics_and_jacobians(x, u));
    });
    let (mut f, mut a, mut b) = ([0.0; 12], [0.0; 144], [0.0; 48]);
    on_ring_f32(&mut group, "rust_model_into_f32", |x, u| {
        black_box(model).dynamics_and_jacobians_into(x, u, &mut f, &mut a, &mut b);
        consume((&f, &a, &b));
    });
    on_ring_f32(&mut group, "casadi_c_f32", |x, u| {
        consume(
            casadi
                .dynamics_and_jacobian_nonzeros(x, u)
                .expect("CasADi C call"),
        );
    });
    group.finish();
}

/// Step length of the `step` group (s): a typical control period.
const STEP_DT: f64 = 0.01;

/// One RK4 step of length [`STEP_DT`] with its Jacobians `F = d x_next / dx`,
/// `G = d x_next / du` (group `step`), and the step alone (group `step_x`):
///
/// - `rust_model`: `Quadrotor::step_and_jacobians`, the generated
///   `dynamics_and_jacobians_into` at the four stages and the chain rule
///   over the structural non-zeros of `A`, printed per model
///   (`discrete::rk4_step_and_jacobians_sparse`); `Quadrotor::step` in
///   `step_x`;
/// - `rust_dense`: the same stages composed with dense products
///   (`discrete::rk4_step_and_jacobians` over `dynamics_and_jacobians`);
/// - `c_api`: the C library's `dronegen_quadrotor_step_and_jacobians`;
/// - `casadi_c`: CasADi's C of the same RK4, `dynamics` composed at the four
///   stages and differentiated by CasADi (`casadi/quadrotor_step.c`), writing
///   the 102 + 48 structural non-zeros of `F` and `G`; `quadrotor_step` in
///   `step_x`;
/// - `finite_diff`: RK4 over the generated `f`, `F` and `G` by central
///   differences of the step: 1 + 2 * (12 + 4) steps, four `f` each;
/// - `forward_ad`: forward AD through the oracle's RK4 step, four
///   evaluations of the hand-written `f` on 16-wide duals.
///
/// The `step_batch` group steps the [`BATCH_LEN`] states of a [`Batch`]
/// per iteration: `rust_batch`, `Quadrotor::step_batch`; `rust_model`,
/// `Quadrotor::step` once per state; `casadi_c`, CasADi's `quadrotor_step`
/// once per state.
fn step(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let model = &point.model;
    let mut casadi = CasadiStep::new(model.params()).expect("CasADi C metadata");
    let mut group = c.benchmark_group("step");
    on_ring(&mut group, "rust_model", |x, u| {
        consume(black_box(model).step_and_jacobians(x, u, black_box(STEP_DT)));
    });
    on_ring(&mut group, "rust_dense", |x, u| {
        let model = black_box(model);
        consume(drone_dynamics::discrete::rk4_step_and_jacobians(
            |x| model.dynamics_and_jacobians(x, u),
            x,
            black_box(STEP_DT),
        ));
    });
    on_ring(&mut group, "casadi_c", |x, u| {
        consume(
            casadi
                .step_and_jacobian_nonzeros(x, u, black_box(STEP_DT))
                .expect("CasADi C call"),
        );
    });
    let capi = CapiQuadrotor::new(&point.param_array()).expect("the C library's quadrotor");
    let (mut x_next, mut f, mut g) = ([0.0; 12], [0.0; 144], [0.0; 48]);
    on_ring(&mut group, "c_api", |x, u| {
        black_box(&capi)
            .step_and_jacobians(x, u, black_box(STEP_DT), &mut x_next, &mut f, &mut g)
            .expect("the C library's call");
        consume((&x_next, &f, &g));
    });
    on_ring(&mut group, "finite_diff", |x, u| {
        consume(finite_difference::step_jacobians(
            black_box(model),
            x,
            u,
            black_box(STEP_DT),
        ));
    });
    on_ring(&mut group, "forward_ad", |x, u| {
        consume(forward_ad::step_and_jacobians(
            x,
            u,
            black_box(model).params(),
            black_box(STEP_DT),
        ));
    });
    group.finish();
    let mut group = c.benchmark_group("step_x");
    on_ring(&mut group, "rust_model", |x, u| {
        consume(black_box(model).step(x, u, black_box(STEP_DT)));
    });
    on_ring(&mut group, "casadi_c", |x, u| {
        consume(
            casadi
                .step(x, u, black_box(STEP_DT))
                .expect("CasADi C call"),
        );
    });
    group.finish();
    let batch = Batch::new();
    let (states, inputs) = (&batch.states, &batch.inputs);
    let mut out = vec![[0.0; 12]; BATCH_LEN];
    let mut group = c.benchmark_group("step_batch");
    group.throughput(Throughput::Elements(BATCH_LEN as u64));
    group.bench_function("rust_batch", |b| {
        b.iter(|| {
            black_box(model)
                .step_batch(
                    black_box(states),
                    black_box(inputs),
                    black_box(STEP_DT),
                    &mut out,
                )
                .expect("one input and one output per state");
            consume(&mut out);
        });
    });
    group.bench_function("rust_model", |b| {
        b.iter(|| {
            let model = black_box(model);
            for ((x, u), out) in states.iter().zip(inputs).zip(&mut out) {
                *out = model.step(black_box(x), black_box(u), black_box(STEP_DT));
            }
            consume(&mut out);
        });
    });
    group.bench_function("casadi_c", |b| {
        b.iter(|| {
            for ((x, u), out) in states.iter().zip(inputs).zip(&mut out) {
                *out = casadi
                    .step(black_box(x), black_box(u), black_box(STEP_DT))
                    .expect("CasADi C call");
            }
            consume(&mut out);
        });
    });
    group.finish();
}

/// `vectors` in entry-major chunks of `L` (whole chunks: [`BATCH_LEN`] is a
/// multiple of both precisions' lanes).
fn columns<const M: usize, const L: usize>(vectors: &[[f64; M]]) -> Vec<Columns<M, L>> {
    vectors
        .chunks_exact(L)
        .map(|chunk| Columns::from_vectors(chunk.try_into().expect("whole chunks")))
        .collect()
}

/// [`columns`] in `f32`.
fn columns_f32<const M: usize, const L: usize>(
    vectors: &[[f32; M]],
) -> Vec<f32::math::Columns<M, L>> {
    vectors
        .chunks_exact(L)
        .map(|chunk| f32::math::Columns::from_vectors(chunk.try_into().expect("whole chunks")))
        .collect()
}

fn batch(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let mut casadi = casadi(&point);
    let model = &point.model;
    let batch = Batch::new();
    let (states, inputs) = (&batch.states, &batch.inputs);
    let mut out = vec![[0.0; 12]; BATCH_LEN];
    let mut group = c.benchmark_group("batch");
    group.throughput(Throughput::Elements(BATCH_LEN as u64));
    group.bench_function("rust_batch", |b| {
        b.iter(|| {
            black_box(model)
                .dynamics_batch(black_box(states), black_box(inputs), &mut out)
                .expect("one input and one output per state");
            consume(&mut out);
        });
    });
    group.bench_function("rust_model", |b| {
        b.iter(|| {
            let model = black_box(model);
            for ((x, u), out) in states.iter().zip(inputs).zip(&mut out) {
                *out = model.dynamics(black_box(x), black_box(u));
            }
            consume(&mut out);
        });
    });
    group.bench_function("casadi_c", |b| {
        b.iter(|| {
            for ((x, u), out) in states.iter().zip(inputs).zip(&mut out) {
                *out = casadi
                    .dynamics(black_box(x), black_box(u))
                    .expect("CasADi C call");
            }
            consume(&mut out);
        });
    });
    // The same states in entry-major chunks, as a caller keeps them for
    // `dynamics_batch_columns`.
    let (states, inputs) = (
        columns::<12, BATCH_LANES>(states),
        columns::<4, BATCH_LANES>(inputs),
    );
    let mut out = vec![Columns::ZERO; states.len()];
    group.bench_function("rust_columns", |b| {
        b.iter(|| {
            black_box(model)
                .dynamics_batch_columns(black_box(&states), black_box(&inputs), &mut out)
                .expect("one input and one output per state");
            consume(&mut out);
        });
    });
    let model = &point.model_f32();
    let batch = BatchF32::new();
    let (states, inputs) = (&batch.states, &batch.inputs);
    let mut out = vec![[0.0_f32; 12]; BATCH_LEN];
    group.bench_function("rust_batch_f32", |b| {
        b.iter(|| {
            black_box(model)
                .dynamics_batch(black_box(states), black_box(inputs), &mut out)
                .expect("one input and one output per state");
            consume(&mut out);
        });
    });
    let (states, inputs) = (
        columns_f32::<12, { f32::BATCH_LANES }>(states),
        columns_f32::<4, { f32::BATCH_LANES }>(inputs),
    );
    let mut out = vec![f32::math::Columns::ZERO; states.len()];
    group.bench_function("rust_columns_f32", |b| {
        b.iter(|| {
            black_box(model)
                .dynamics_batch_columns(black_box(&states), black_box(&inputs), &mut out)
                .expect("one input and one output per state");
            consume(&mut out);
        });
    });
    group.finish();
}

/// States per call of the `large_batch` group.
const LARGE_BATCH: usize = 100_000;

fn large_batch(c: &mut Criterion) {
    let point = OperatingPoint::new();
    let model = &point.model;
    let batch = Batch::new();
    let states: Vec<[f64; 12]> = batch
        .states
        .iter()
        .copied()
        .cycle()
        .take(LARGE_BATCH)
        .collect();
    let inputs: Vec<[f64; 4]> = batch
        .inputs
        .iter()
        .copied()
        .cycle()
        .take(LARGE_BATCH)
        .collect();
    let mut out = vec![[0.0; 12]; LARGE_BATCH];
    let mut group = c.benchmark_group("large_batch");
    group.throughput(Throughput::Elements(LARGE_BATCH as u64));
    group.bench_function("rust_batch", |b| {
        b.iter(|| {
            black_box(model)
                .dynamics_batch(black_box(&states), black_box(&inputs), &mut out)
                .expect("one input and one output per state");
            consume(&mut out);
        });
    });
    let any = model.into_any();
    let (x, u) = (states.as_flattened(), inputs.as_flattened());
    let flat = out.as_flattened_mut();
    group.bench_function("rust_any_model", |b| {
        b.iter(|| {
            let any = black_box(&any);
            any.check_batch(black_box(x), black_box(u))
                .expect("states the model takes");
            any.dynamics_batch(x, u, flat).expect("whole states");
            consume(&mut *flat);
        });
    });
    group.finish();
}

/// `f` and `f_A_B` of the Euler-angle model `E` at its default parameters,
/// as `airframes/NAME_f` and `airframes/NAME_f_A_B`, on a [`RotorRing`]
/// around its hover speed.
fn airframe<E: Multirotor<12, NU>, const NU: usize>(group: &mut BenchmarkGroup<'_, WallTime>) {
    let model = E::new(<E as Model>::Params::default()).expect("default airframe");
    // level hover with the rotors alike: n^2 = m g / the upward force of the
    // rotors at 1 (rev/s)^2 each (row Z of the allocation, FRD)
    let thrust_row: f64 = -model.allocation().row(2).sum();
    let mut ring = RotorRing::<NU>::new((model.weight() / thrust_row).sqrt());
    group.bench_function(format!("{}_f", E::NAME), |b| {
        b.iter(|| {
            let (x, u) = ring.advance();
            consume(black_box(&model).dynamics(black_box(x), black_box(u)));
        });
    });
    group.bench_function(format!("{}_f_A_B", E::NAME), |b| {
        b.iter(|| {
            let (x, u) = ring.advance();
            consume(black_box(&model).linearize(black_box(x), black_box(u)));
        });
    });
}

/// The `airframes` group: every registered Euler-angle rotor-speed model
/// (the seed's quadrotor and each rotor table) through the same
/// `Multirotor` calls, so that the per-call cost of a rotor table is read
/// next to the quadrotor's of the same run.
fn airframes(c: &mut Criterion) {
    let mut group = c.benchmark_group("airframes");
    for name in drone_dynamics::MODELS {
        drone_dynamics::visit_model_type(name, Airframe(&mut group)).expect("a registered model");
    }
    group.finish();
}

/// [`airframe`] for each Euler-angle rotor-speed model.
struct Airframe<'g, 'c>(&'g mut BenchmarkGroup<'c, WallTime>);

impl TypeVisitor for Airframe<'_, '_> {
    type Output = ();
    fn visit<M: Model>(self) {}
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) {
        if M::ATTITUDE == Attitude::Euler {
            airframe::<M::Euler, NU>(self.0);
        }
    }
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
    targets = dynamics, jacobians, dynamics_and_jacobians, step, batch, large_batch, airframes
}
criterion_main!(anchors);
