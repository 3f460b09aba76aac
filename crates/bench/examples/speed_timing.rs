//! Best-of-rounds timing of the `Quadrotor` methods against CasADi's C and
//! wrenfold, interleaved in one process: steadier than criterion on a loaded
//! machine, for comparing passes. Not a benchmark of record (`make bench` is).
//!
//! ```text
//! cargo run --release -p dronegen-bench --example speed_timing [ROUNDS]
//! ```
//!
//! Each call takes the next point of the 64-point ring. The model is copied
//! to 16 places in memory (its offset from the stack-allocated outputs
//! changes, and with it store-to-load aliasing); per place and function, the
//! best of `ROUNDS` rounds of 256 calls; printed: the median over the places.

use std::hint::black_box;
use std::time::Instant;

use drone_dynamics::Quadrotor;
use dronegen_bench::operating_point::Ring;
use dronegen_bench::{CasadiQuadrotor, OperatingPoint, wrenfold_quadrotor};

const CALLS: usize = 256;
const PLACES: usize = 16;

type Points = Vec<([f64; 12], [f64; 4])>;

/// Nanoseconds per call of `call` over one round.
fn round(points: &Points, mut call: impl FnMut(&[f64; 12], &[f64; 4])) -> f64 {
    let start = Instant::now();
    for k in 0..CALLS {
        let (x, u) = &points[k % points.len()];
        call(black_box(x), black_box(u));
    }
    start.elapsed().as_nanos() as f64 / CALLS as f64
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let point = OperatingPoint::new();
    let params = point.param_array();
    let mut casadi = CasadiQuadrotor::new(point.model.params()).expect("CasADi metadata");
    let points: Points = Ring::new().points().map(|(x, u)| (*x, *u)).collect();
    // Places 0, 1, ... of a vector whose element size is not a multiple of 64.
    let models: Vec<Quadrotor> = vec![point.model; PLACES * 3];
    let names = [
        "f ours",
        "f casadi",
        "f wrenfold",
        "A_B ours",
        "A_B ours _into",
        "A_B casadi",
        "f_A_B ours",
        "f_A_B ours _into",
        "f_A_B casadi",
        "f_A_B wrenfold",
    ];
    let mut medians: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut a = [0.0; 144];
    let mut b = [0.0; 48];
    let mut f = [0.0; 12];
    for place in 0..PLACES {
        let model = &models[place * 3];
        let mut best = vec![f64::INFINITY; names.len()];
        for _ in 0..rounds {
            let t = [
                round(&points, |x, u| {
                    black_box(&black_box(model).dynamics(x, u));
                }),
                round(&points, |x, u| {
                    black_box(&casadi.dynamics(x, u));
                }),
                round(&points, |x, u| {
                    black_box(&wrenfold_quadrotor::dynamics(x, u, black_box(&params)));
                }),
                round(&points, |x, u| {
                    black_box(&black_box(model).jacobians(x, u));
                }),
                round(&points, |x, u| {
                    black_box(model).jacobians_into(x, u, &mut a, &mut b);
                    black_box((&a, &b));
                }),
                round(&points, |x, u| {
                    black_box(&casadi.jacobian_nonzeros(x, u).map(|(a, _)| a.len()));
                }),
                round(&points, |x, u| {
                    black_box(&black_box(model).dynamics_and_jacobians(x, u));
                }),
                round(&points, |x, u| {
                    black_box(model).dynamics_and_jacobians_into(x, u, &mut f, &mut a, &mut b);
                    black_box((&f, &a, &b));
                }),
                round(&points, |x, u| {
                    black_box(
                        &casadi
                            .dynamics_and_jacobian_nonzeros(x, u)
                            .map(|(f, ..)| f.len()),
                    );
                }),
                round(&points, |x, u| {
                    black_box(&wrenfold_quadrotor::dynamics_and_jacobians(
                        x,
                        u,
                        black_box(&params),
                    ));
                }),
            ];
            for (best, t) in best.iter_mut().zip(t) {
                *best = best.min(t);
            }
        }
        for (median, best) in medians.iter_mut().zip(best) {
            median.push(best);
        }
    }
    let medians: Vec<f64> = medians.into_iter().map(median).collect();
    let casadi_of = |name: &str| -> f64 {
        let function = name.split(' ').next().unwrap_or("");
        names
            .iter()
            .position(|n| *n == format!("{function} casadi"))
            .map_or(f64::NAN, |i| medians[i])
    };
    for (name, value) in names.iter().zip(&medians) {
        println!(
            "{name:<18} {value:7.1} ns  {:.2}x CasADi C",
            value / casadi_of(name)
        );
    }
}
