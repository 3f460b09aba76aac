//! Best-of-rounds timing of the RK4 step against CasADi's derived step,
//! interleaved in one process (300 rounds of 100 calls over the ring):
//! `Quadrotor::step_and_jacobians` (the sparse chain rule), the dense chain
//! rule over the same stages, CasADi's `quadrotor_step_and_jacobians`, the
//! four `dynamics_and_jacobians_into` calls alone, and `step` against
//! CasADi's `quadrotor_step`. The quick check while changing the step; not
//! a benchmark of record (`make bench` is).
use dronegen_bench::{CasadiStep, OperatingPoint};
use std::hint::black_box;
use std::time::Instant;
fn main() {
    let point = OperatingPoint::new();
    let model = point.model;
    let mut casadi = CasadiStep::new(model.params()).unwrap();
    let ring = dronegen_bench::operating_point::Ring::new();
    let pts: Vec<([f64; 12], [f64; 4])> = ring.points().map(|(x, u)| (*x, *u)).collect();
    let n = pts.len();
    const K: usize = 6;
    let mut best = [f64::INFINITY; K];
    let dt = 0.01;
    for _round in 0..300 {
        let reps = 100;
        let mut t = [0.0; K];
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&model.step_and_jacobians(black_box(x), black_box(u), dt));
        }
        t[0] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&drone_dynamics::discrete::rk4_step_and_jacobians(
                |x| model.dynamics_and_jacobians(x, u),
                black_box(x),
                dt,
            ));
        }
        t[1] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(
                &casadi
                    .step_and_jacobian_nonzeros(black_box(x), black_box(u), dt)
                    .unwrap(),
            );
        }
        t[2] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        let (mut f, mut a, mut b) = ([0.0; 12], [0.0; 144], [0.0; 48]);
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            for _ in 0..4 {
                model.dynamics_and_jacobians_into(
                    black_box(x),
                    black_box(u),
                    &mut f,
                    &mut a,
                    &mut b,
                );
                black_box((&f, &a, &b));
            }
        }
        t[3] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&model.step(black_box(x), black_box(u), dt));
        }
        t[4] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&casadi.step(black_box(x), black_box(u), dt).unwrap());
        }
        t[5] = s.elapsed().as_nanos() as f64 / reps as f64;
        for i in 0..K {
            best[i] = best[i].min(t[i]);
        }
    }
    println!(
        "step_and_jacobians {:.0} ns, dense chain rule {:.0} ns, CasADi {:.0} ns ({:.2}x); \
         4 x dynamics_and_jacobians_into {:.0} ns; step {:.1} ns, CasADi {:.1} ns ({:.2}x)",
        best[0],
        best[1],
        best[2],
        best[0] / best[2],
        best[3],
        best[4],
        best[5],
        best[4] / best[5]
    );
}
