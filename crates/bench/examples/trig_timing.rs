use std::hint::black_box;
use std::time::Instant;
fn main() {
    let xs: Vec<[f64; 4]> = (0..64)
        .map(|i| {
            let a = i as f64 * 0.37;
            [(a).sin() * 0.6, (a * 1.3).cos() * 0.5, a * 0.9 - 3.0, 0.0]
        })
        .collect();
    let mut best = [f64::INFINITY; 5];
    for _ in 0..300 {
        let reps = 500;
        let mut t = [0.0; 5];
        let s = Instant::now();
        for k in 0..reps {
            let x = black_box(&xs[k % 64]);
            black_box((x[0].sin_cos(), x[1].sin_cos(), x[2].sin_cos()));
        }
        t[0] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let x = black_box(&xs[k % 64]);
            black_box((
                dronegen_sincos::sin_cos(x[0]),
                dronegen_sincos::sin_cos(x[1]),
                dronegen_sincos::sin_cos(x[2]),
            ));
        }
        t[1] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let x = black_box(&xs[k % 64]);
            black_box(dronegen_sincos::sin_cos_lanes(&[x[0], x[1], x[2]]));
        }
        t[2] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let x = black_box(&xs[k % 64]);
            black_box(dronegen_sincos::sin_cos_lanes(x));
        }
        t[3] = s.elapsed().as_nanos() as f64 / reps as f64;
        let s = Instant::now();
        for k in 0..reps {
            let x = black_box(&xs[k % 64]);
            black_box((libm::sincos(x[0]), libm::sincos(x[1]), libm::sincos(x[2])));
        }
        t[4] = s.elapsed().as_nanos() as f64 / reps as f64;
        for i in 0..5 {
            best[i] = best[i].min(t[i]);
        }
    }
    println!(
        "std x3 {:.1}  ours x3 {:.1}  lanes3 {:.1}  lanes4 {:.1}  libm sincos x3 {:.1}",
        best[0], best[1], best[2], best[3], best[4]
    );
}
