//! `dronegen eval|step MODEL ... --f32`: the single-precision model through
//! the binary, against the library's `f32` model (the same bits, so the
//! rounding of the inputs and the printing lose nothing) and near the `f64`
//! results; its bad input.

use drone_dynamics::f32 as single;
use drone_dynamics::{QuadrotorParams, rotor, state};

use crate::common;

use common::{assert_error, csv, dronegen, json, matrix, vector};

const X: [f64; state::LEN] = [
    1.0, -2.0, -3.0, 0.1, -0.2, 0.3, 1.5, -0.4, 0.3, 0.2, -0.1, 0.05,
];
const U: [f64; rotor::COUNT] = [70.0, 72.5, 68.0, 71.0];

/// The library's `f32` quadrotor of the default parameters.
fn model() -> single::Quadrotor {
    single::Quadrotor::new(single::QuadrotorParams::from_f64(
        &QuadrotorParams::default().to_array(),
    ))
    .expect("the default parameters are valid in f32")
}

/// `x` rounded once to `f32`.
#[allow(clippy::cast_possible_truncation)]
fn narrow<const N: usize>(x: &[f64; N]) -> [f32; N] {
    x.map(|v| v as f32)
}

/// Each printed number as `f32`: it must be the shortest decimal of that
/// `f32` (so that it reads back exactly).
#[allow(clippy::cast_possible_truncation)]
fn as_f32(values: &[f64]) -> Vec<f32> {
    values
        .iter()
        .map(|&v| {
            let single = v as f32;
            let shortest: f64 = format!("{single:?}").parse().unwrap_or(f64::NAN);
            assert_eq!(
                shortest.to_bits(),
                v.to_bits(),
                "{v} is not an f32's shortest decimal"
            );
            single
        })
        .collect()
}

#[test]
fn eval_f32_prints_the_library_f32_results_exactly() {
    let args = [
        "eval",
        "quadrotor",
        "--x",
        &csv(&X),
        "--u",
        &csv(&U),
        "--f32",
    ];
    let v = json(&args);
    assert_eq!(v["precision"], "f32");
    let (f, a, b) = model().dynamics_and_jacobians(&narrow(&X), &narrow(&U));
    assert_eq!(as_f32(&vector(&v["xdot"])), f.to_vec());
    let printed_a = matrix(&v["A"]);
    let printed_b = matrix(&v["B"]);
    for row in 0..state::LEN {
        for col in 0..state::LEN {
            assert_eq!(
                as_f32(&[printed_a[row][col]])[0],
                a[row + state::LEN * col],
                "A[{row}][{col}]"
            );
        }
        for col in 0..rotor::COUNT {
            assert_eq!(
                as_f32(&[printed_b[row][col]])[0],
                b[row + state::LEN * col],
                "B[{row}][{col}]"
            );
        }
    }
    // The shortest form: `0.1` for 0.1f32, not its 17-digit f64 expansion.
    let text = String::from_utf8_lossy(&dronegen(&args).stdout).into_owned();
    let longest = text
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .map(|number| number.trim_start_matches('-').replace('.', "").len())
        .max()
        .unwrap_or(0);
    assert!(
        longest <= 12,
        "an f32 printed with {longest} digits:\n{text}"
    );
}

#[test]
fn eval_f32_is_near_the_f64_results() {
    let u = "90,91,92,93,94,95";
    let x = {
        // a unit quaternion, normalised here in f64
        let q: [f64; 4] = [0.9, 0.1, -0.3, 0.2];
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        let q = q.map(|v| v / n);
        format!(
            "0,0,0,{},{},{},{},3,-1,0.5,0.2,-0.1,0.3",
            q[0], q[1], q[2], q[3]
        )
    };
    let wide = json(&["eval", "hex_x_quat", "--x", &x, "--u", u]);
    let narrow = json(&["eval", "hex_x_quat", "--x", &x, "--u", u, "--f32"]);
    for key in ["xdot", "A", "B"] {
        let (w, s): (Vec<f64>, Vec<f64>) = if key == "xdot" {
            (vector(&wide[key]), vector(&narrow[key]))
        } else {
            (matrix(&wide[key]).concat(), matrix(&narrow[key]).concat())
        };
        let size = w.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (i, (w, s)) in w.iter().zip(&s).enumerate() {
            // a few f32 roundings of the largest entry (docs/f32.md)
            assert!((w - s).abs() <= 1e-5 * size, "{key}[{i}]: f64 {w}, f32 {s}");
        }
    }
}

#[test]
fn step_f32_is_the_library_f32_step() {
    let args = [
        "step",
        "quadrotor",
        "--x",
        &csv(&X),
        "--u",
        &csv(&U),
        "--dt",
        "0.01",
        "--f32",
    ];
    let v = json(&args);
    assert_eq!(v["precision"], "f32");
    let (x_next, f, _g) =
        single::Model::step_and_jacobians(&model(), &narrow(&X), &narrow(&U), 0.01);
    assert_eq!(as_f32(&vector(&v["x_next"])), x_next.to_vec());
    let printed_f = matrix(&v["F"]);
    assert_eq!(
        as_f32(&[printed_f[state::U][state::THETA]])[0],
        f[state::U + state::LEN * state::THETA]
    );
}

#[test]
fn f32_inputs_beyond_its_range_are_refused_by_name() {
    assert_error(
        &[
            "step",
            "quadrotor",
            "--x",
            &csv(&[1e39; state::LEN]),
            "--u",
            &csv(&U),
            "--dt",
            "0.01",
            "--f32",
        ],
        &["--x value 0", "beyond the range of f32"],
    );
    assert_error(
        &[
            "eval",
            "quadrotor",
            "--x",
            &csv(&[1e39; state::LEN]),
            "--u",
            &csv(&U),
            "--f32",
        ],
        &["--x value 0", "beyond the range of f32"],
    );
    assert_error(
        &[
            "eval",
            "quadrotor",
            "--x",
            &csv(&X),
            "--u",
            &csv(&U),
            "--f32",
            "--param",
            "m=1e39",
        ],
        &["rounded to f32", "`m`"],
    );
}
