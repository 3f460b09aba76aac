//! Best-of-rounds timing of the `Quadrotor` methods against CasADi's C,
//! interleaved in one process (300 rounds of 200 calls over the ring): the
//! quick check while changing the emitter. Not a benchmark of record
//! (`make bench` is).
use dronegen_bench::{CasadiQuadrotor, OperatingPoint};
use std::hint::black_box;
use std::time::Instant;
fn main() {
    let point = OperatingPoint::new();
    let model = point.model;
    let mut casadi = CasadiQuadrotor::new(model.params()).unwrap();
    let ring = dronegen_bench::operating_point::Ring::new();
    let pts: Vec<([f64; 12], [f64; 4])> = ring.points().map(|(x, u)| (*x, *u)).collect();
    let n = pts.len();
    let mut best = [f64::INFINITY; 6];
    for _round in 0..300 {
        let reps = 200;
        let mut t = [0.0; 6];
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&model.dynamics(black_box(x), black_box(u)));
        }
        t[0] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&casadi.dynamics(black_box(x), black_box(u)));
        }
        t[1] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&model.jacobians(black_box(x), black_box(u)));
        }
        t[2] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(
                &casadi
                    .jacobian_nonzeros(black_box(x), black_box(u))
                    .unwrap()
                    .0
                    .len(),
            );
        }
        t[3] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(&model.dynamics_and_jacobians(black_box(x), black_box(u)));
        }
        t[4] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let (x, u) = &pts[k % n];
            black_box(
                &casadi
                    .dynamics_and_jacobian_nonzeros(black_box(x), black_box(u))
                    .unwrap()
                    .0,
            );
        }
        t[5] = s.elapsed().as_nanos() as f64 / reps as f64;
        for i in 0..6 {
            best[i] = best[i].min(t[i]);
        }
    }
    println!(
        "f    ours {:6.1}  casadi {:6.1}  ratio {:.2}",
        best[0],
        best[1],
        best[0] / best[1]
    );
    println!(
        "A_B  ours {:6.1}  casadi {:6.1}  ratio {:.2}",
        best[2],
        best[3],
        best[2] / best[3]
    );
    println!(
        "fAB  ours {:6.1}  casadi {:6.1}  ratio {:.2}",
        best[4],
        best[5],
        best[4] / best[5]
    );
}
