//! The crate's `sin_cos` against std's and libm's, on 1024 arguments uniform
//! in [-pi, pi] (seeded, precomputed), as attitude angles vary call to call.
//!
//! - `call/*`: one call per iteration, cycling through the arguments (the
//!   argument through `black_box`, so nothing is constant-folded): the time
//!   of one call where its result is needed at once, as in generated code.
//! - `array/*`: all 1024 arguments per iteration, into output arrays, time per
//!   element (criterion's throughput): what a batch of states costs; here the
//!   compiler may vectorise what it inlines. `lanes_1024` is one
//!   `sin_cos_lanes::<1024>` call, `lanes_8` 128 calls of `sin_cos_lanes::<8>`.
//!
//! `cargo bench -p dronegen-sincos`

use std::hint::black_box;
use std::time::Duration;

use criterion::{
    BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime,
};
use dronegen_sincos::{sin_cos, sin_cos_lanes};

const N: usize = 1024;

fn arguments() -> [f64; N] {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut xs = [0.0; N];
    for x in &mut xs {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
        *x = std::f64::consts::PI * (2.0 * unit - 1.0);
    }
    xs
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

fn call(c: &mut Criterion) {
    let xs = arguments();
    let mut group = c.benchmark_group("call");
    configure(&mut group);
    // Each closure below names its function directly (no fn pointer), so it
    // is inlined as it would be in generated code.
    macro_rules! one_call {
        ($name:expr, $f:expr) => {
            group.bench_function($name, |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) & (N - 1);
                    black_box($f(black_box(xs[i])))
                });
            });
        };
    }
    one_call!("std_sin_cos", std_sin_cos);
    one_call!("std_sin+cos", std_sin_and_cos);
    one_call!("libm_sin+cos", libm_sin_and_cos);
    one_call!("ours_sin_cos", sin_cos);
    group.finish();
}

fn array(c: &mut Criterion) {
    let xs = arguments();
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

criterion_group!(benches, call, array);
criterion_main!(benches);
