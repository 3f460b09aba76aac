//! Best-of-rounds timing of the RK4 step, interleaved on the ring of
//! operating points: a quick check beside the criterion groups `step` and
//! `step_x` of `benches/anchors.rs`, steadier than a median on a loaded
//! machine (each number is the fastest of 300 rounds of 200 calls).
//!
//! `cargo run --release -p dronegen-bench --example step_timing`
use drone_dynamics::quadrotor;
use dronegen_bench::operating_point::Ring;
use dronegen_bench::{CasadiStep, OperatingPoint, finite_difference, forward_ad};
use std::cell::RefCell;
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 300;
const CALLS: usize = 200;
const DT: f64 = 0.01;

type Call<'a> = Box<dyn Fn(&[f64; 12], &[f64; 4]) + 'a>;

fn main() {
    let model = OperatingPoint::new().model;
    let params = model.param_array();
    let prepared_step = quadrotor::prepare_step(params);
    let prepared_jacobians = quadrotor::prepare_step_and_jacobians(params);
    let casadi = RefCell::new(CasadiStep::new(model.params()).expect("CasADi C metadata"));
    let points: Vec<([f64; 12], [f64; 4])> = Ring::new().points().map(|(x, u)| (*x, *u)).collect();
    let m = &model;
    let calls: Vec<(&str, Call<'_>)> = vec![
        (
            "step + F + G, chain rule (Quadrotor)",
            Box::new(|x, u| {
                black_box(&black_box(m).step_and_jacobians(x, u, black_box(DT)));
            }),
        ),
        (
            "step + F + G, CasADi-derived Rust",
            Box::new(|x, u| {
                black_box(&quadrotor::step_and_jacobians_prepared(
                    x,
                    u,
                    &[black_box(DT)],
                    &prepared_jacobians,
                ));
            }),
        ),
        (
            "step + F + G, CasADi's C",
            Box::new(|x, u| {
                let mut casadi = casadi.borrow_mut();
                black_box(
                    &casadi
                        .step_and_jacobian_nonzeros(x, u, black_box(DT))
                        .expect("CasADi C call"),
                );
            }),
        ),
        (
            "step + F + G, RK4 + central differences",
            Box::new(|x, u| {
                black_box(&finite_difference::step_jacobians(
                    black_box(m),
                    x,
                    u,
                    black_box(DT),
                ));
            }),
        ),
        (
            "step + F + G, forward AD (oracle)",
            Box::new(|x, u| {
                black_box(&forward_ad::step_and_jacobians(
                    x,
                    u,
                    black_box(m).params(),
                    black_box(DT),
                ));
            }),
        ),
        (
            "step, 4 f (Quadrotor)",
            Box::new(|x, u| {
                black_box(&black_box(m).step(x, u, black_box(DT)));
            }),
        ),
        (
            "step, CasADi-derived Rust",
            Box::new(|x, u| {
                black_box(&quadrotor::step_prepared(
                    x,
                    u,
                    &[black_box(DT)],
                    &prepared_step,
                ));
            }),
        ),
        (
            "4 x dynamics_and_jacobians",
            Box::new(|x, u| {
                for _ in 0..4 {
                    black_box(&black_box(m).dynamics_and_jacobians(x, u));
                }
            }),
        ),
    ];
    let mut best = vec![f64::INFINITY; calls.len()];
    for _ in 0..ROUNDS {
        for (slot, (_, call)) in calls.iter().enumerate() {
            let start = Instant::now();
            for k in 0..CALLS {
                let (x, u) = &points[k % points.len()];
                call(black_box(x), black_box(u));
            }
            best[slot] = best[slot].min(start.elapsed().as_nanos() as f64 / CALLS as f64);
        }
    }
    for ((name, _), ns) in calls.iter().zip(best) {
        println!("{name:42} {ns:9.1} ns");
    }
}
