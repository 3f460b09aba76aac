//! The crate's `sin_cos` against std's and libm's, on arguments uniform in
//! [-pi, pi] (seeded, precomputed), as attitude angles vary call to call.
//!
//! - `call_1024/*`: one call per iteration, cycling through 1024 arguments
//!   (through `black_box`, so nothing is constant-folded): the time of one
//!   call whose result is needed, as in generated code.
//! - `call_65536/*`: the same over 65 536 arguments. Branchy implementations
//!   (glibc's, libm's: they branch on the size of `x`) look faster on 1024
//!   arguments cycled, because the branch predictor learns a pattern that
//!   repeats every 1024 calls; 65 536 are too many to learn, as for states
//!   that really vary. This crate's fast path has no data-dependent branch.
//! - `array/*`: the 1024 arguments per iteration, into output arrays, time
//!   per element (criterion's throughput): what a batch of states costs; the
//!   compiler may vectorise what it inlines. `ours_lanes_1024` is one
//!   `sin_cos_lanes::<1024>` call, `ours_lanes_8` 128 calls of
//!   `sin_cos_lanes::<8>`.
//! - `f32_call_65536/*`, `f32_array/*`: the same for the single-precision
//!   `sin_cos_f32` and `sin_cos_lanes_f32` against libm's `sincosf` and std's
//!   `f32::sin_cos`, on the same arguments rounded to `f32`. On x86-64 this
//!   is no measure of the Cortex-M4F they are for, only of their relative
//!   cost and of how they vectorise.
//!
//! `make bench-sincos` (`cargo bench -p dronegen-bench --bench sincos`); the
//! numbers are in docs/performance.md, "The sine/cosine pair".

use std::hint::black_box;
use std::time::Duration;

use criterion::{
    BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime,
};
use dronegen_sincos::{sin_cos, sin_cos_f32, sin_cos_lanes, sin_cos_lanes_f32};

const N: usize = 1024;

/// `len` arguments uniform in [-pi, pi] (xorshift64).
fn arguments(len: usize) -> Vec<f64> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    (0..len)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            std::f64::consts::PI * (2.0 * unit - 1.0)
        })
        .collect()
}

fn std_sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

fn std_sin_and_cos(x: f64) -> (f64, f64) {
    (x.sin(), x.cos())
}

fn libm_sin_and_cos(x: f64) -> (f64, f64) {
    (libm::sin(x), libm::cos(x))
}

/// `arguments(len)` rounded to `f32`.
fn arguments_f32(len: usize) -> Vec<f32> {
    arguments(len).iter().map(|&x| x as f32).collect()
}

fn std_sin_cos_f32(x: f32) -> (f32, f32) {
    x.sin_cos()
}

fn call(c: &mut Criterion, len: usize) {
    assert!(len.is_power_of_two());
    let xs = arguments(len);
    let mut group = c.benchmark_group(format!("call_{len}"));
    configure(&mut group);
    // Each closure below names its function directly (no fn pointer), so it
    // is inlined as it would be in generated code.
    macro_rules! one_call {
        ($name:expr, $f:expr) => {
            group.bench_function($name, |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) & (len - 1);
                    black_box($f(black_box(xs[i])))
                });
            });
        };
    }
    one_call!("std_sin_cos", std_sin_cos);
    one_call!("std_sin+cos", std_sin_and_cos);
    one_call!("libm_sin+cos", libm_sin_and_cos);
    one_call!("libm_sincos", libm::sincos);
    one_call!("ours_sin_cos", sin_cos);
    group.finish();
}

fn call_1024(c: &mut Criterion) {
    call(c, 1024);
}

fn call_65536(c: &mut Criterion) {
    call(c, 65_536);
}

fn array(c: &mut Criterion) {
    let xs: [f64; N] = arguments(N).try_into().expect("N arguments");
    let mut group = c.benchmark_group("array");
    configure(&mut group);
    group.throughput(Throughput::Elements(N as u64));
    macro_rules! over_array {
        ($name:expr, $f:expr) => {
            group.bench_function($name, |b| {
                let mut s = [0.0; N];
                let mut c = [0.0; N];
                b.iter(|| {
                    let xs = black_box(&xs);
                    for ((x, s), c) in xs.iter().zip(&mut s).zip(&mut c) {
                        (*s, *c) = $f(*x);
                    }
                    black_box((&s, &c));
                });
            });
        };
    }
    over_array!("std_sin_cos", std_sin_cos);
    over_array!("std_sin+cos", std_sin_and_cos);
    over_array!("libm_sin+cos", libm_sin_and_cos);
    over_array!("libm_sincos", libm::sincos);
    over_array!("ours_sin_cos", sin_cos);
    group.bench_function("ours_lanes_1024", |b| {
        b.iter(|| {
            let out = sin_cos_lanes(black_box(&xs));
            black_box(&out);
        });
    });
    group.bench_function("ours_lanes_8", |b| {
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        b.iter(|| {
            let xs = black_box(&xs);
            for ((x, s), c) in xs
                .chunks_exact(8)
                .zip(s.chunks_exact_mut(8))
                .zip(c.chunks_exact_mut(8))
            {
                let (ls, lc) = sin_cos_lanes::<8>(x.try_into().expect("chunks of 8"));
                s.copy_from_slice(&ls);
                c.copy_from_slice(&lc);
            }
            black_box((&s, &c));
        });
    });
    group.finish();
}

fn configure(group: &mut BenchmarkGroup<'_, WallTime>) {
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
}

fn f32_call_65536(c: &mut Criterion) {
    const LEN: usize = 65_536;
    let xs = arguments_f32(LEN);
    let mut group = c.benchmark_group("f32_call_65536");
    configure(&mut group);
    macro_rules! one_call {
        ($name:expr, $f:expr) => {
            group.bench_function($name, |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) & (LEN - 1);
                    black_box($f(black_box(xs[i])))
                });
            });
        };
    }
    one_call!("std_sin_cos", std_sin_cos_f32);
    one_call!("libm_sincosf", libm::sincosf);
    one_call!("ours_sin_cos_f32", sin_cos_f32);
    group.finish();
}

fn f32_array(c: &mut Criterion) {
    let xs: [f32; N] = arguments_f32(N).try_into().expect("N arguments");
    let mut group = c.benchmark_group("f32_array");
    configure(&mut group);
    group.throughput(Throughput::Elements(N as u64));
    macro_rules! over_array {
        ($name:expr, $f:expr) => {
            group.bench_function($name, |b| {
                let mut s = [0.0; N];
                let mut c = [0.0; N];
                b.iter(|| {
                    let xs = black_box(&xs);
                    for ((x, s), c) in xs.iter().zip(&mut s).zip(&mut c) {
                        (*s, *c) = $f(*x);
                    }
                    black_box((&s, &c));
                });
            });
        };
    }
    over_array!("std_sin_cos", std_sin_cos_f32);
    over_array!("libm_sincosf", libm::sincosf);
    over_array!("ours_sin_cos_f32", sin_cos_f32);
    group.bench_function("ours_lanes_1024", |b| {
        b.iter(|| {
            let out = sin_cos_lanes_f32(black_box(&xs));
            black_box(&out);
        });
    });
    group.finish();
}

criterion_group!(
    benches,
    call_1024,
    call_65536,
    array,
    f32_call_65536,
    f32_array
);
criterion_main!(benches);
