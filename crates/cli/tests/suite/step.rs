//! `dronegen step`: the built binary against the library's step, the
//! orientation of `F` and `G` against differences of the printed `x_next`,
//! and its bad input (one `error:` line, exit 2).
//!
//! Its own file, beside `cli.rs`, with the few helpers it needs.

use drone_dynamics::{
    Quadrotor, QuadrotorParams, RigidBody, RigidBodyParams, quadrotor_quat, rotor, state, wrench,
};

use crate::common;

use common::{assert_error, csv, dronegen, json, matrix, row_bound, vector};

/// The rounding error of a central difference `(p - m) / step` of values
/// of size `p`, `m`: a few ulp of the values over the step.
fn difference_rounding(p: f64, m: f64, step: f64) -> f64 {
    16.0 * f64::EPSILON * p.abs().max(m.abs()) / step
}

const X: [f64; state::LEN] = [
    1.0, -2.0, -3.0, 0.1, -0.2, 0.3, 1.5, -0.4, 0.3, 0.2, -0.1, 0.05,
];

/// `x_next` printed by `dronegen step quadrotor` at `(x, u, dt)`.
fn printed_step(x: &[f64; state::LEN], u: &[f64; rotor::COUNT], dt: &str) -> Vec<f64> {
    let v = json(&[
        "step",
        "quadrotor",
        "--x",
        &csv(x),
        "--u",
        &csv(u),
        "--dt",
        dt,
    ]);
    vector(&v["x_next"])
}

#[test]
fn step_quadrotor_is_the_library_step_row_major() {
    let u = [70.0, 72.5, 68.0, 71.0];
    let v = json(&[
        "step",
        "quadrotor",
        "--x",
        &csv(&X),
        "--u",
        &csv(&u),
        "--dt",
        "0.01",
    ]);
    // The keys in the contract's order (serde_json's map sorts them, so read the text).
    let out = dronegen(&[
        "step",
        "quadrotor",
        "--x",
        &csv(&X),
        "--u",
        &csv(&u),
        "--dt",
        "0.01",
    ]);
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let at = |key: &str| {
        text.find(&format!("\"{key}\":"))
            .expect("the key is printed")
    };
    assert!(
        at("model") < at("x_next") && at("x_next") < at("F") && at("F") < at("G"),
        "{text}"
    );
    assert_eq!(v["model"], "quadrotor");
    let quad = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let (x_next, f, g) = quad.step_and_jacobians(&X, &u, 0.01);
    assert_eq!(vector(&v["x_next"]), x_next.to_vec());
    let (fm, gm) = (matrix(&v["F"]), matrix(&v["G"]));
    assert_eq!((fm.len(), gm.len()), (state::LEN, state::LEN));
    for i in 0..state::LEN {
        assert_eq!((fm[i].len(), gm[i].len()), (state::LEN, rotor::COUNT));
        for j in 0..state::LEN {
            assert_eq!(fm[i][j], f[i + state::LEN * j], "F[{i}][{j}]");
        }
        for j in 0..rotor::COUNT {
            assert_eq!(gm[i][j], g[i + state::LEN * j], "G[{i}][{j}]");
        }
    }
}

#[test]
fn printed_jacobians_are_the_derivatives_of_the_printed_step() {
    // Orientation checked through the binary alone: F[i][j] = d x_next_i / d x_j
    // and G[i][j] = d x_next_i / d u_j, by central differences of its x_next.
    let u = [70.0, 72.5, 68.0, 71.0];
    let v = json(&[
        "step",
        "quadrotor",
        "--x",
        &csv(&X),
        "--u",
        &csv(&u),
        "--dt",
        "0.02",
    ]);
    let (fm, gm) = (matrix(&v["F"]), matrix(&v["G"]));
    for j in [
        state::P_N,
        state::PHI,
        state::THETA,
        state::U,
        state::W,
        state::Q,
    ] {
        let h = 1e-5;
        let (mut plus, mut minus) = (X, X);
        plus[j] += h;
        minus[j] -= h;
        let (p, m) = (
            printed_step(&plus, &u, "0.02"),
            printed_step(&minus, &u, "0.02"),
        );
        for i in 0..state::LEN {
            let fd = (p[i] - m[i]) / (plus[j] - minus[j]);
            assert!(
                (fm[i][j] - fd).abs()
                    <= row_bound(&fm, i, 1e-7)
                        + difference_rounding(p[i], m[i], plus[j] - minus[j]),
                "F[{i}][{j}]: {} vs {fd}",
                fm[i][j]
            );
        }
    }
    for j in 0..rotor::COUNT {
        let h = 1e-4;
        let (mut plus, mut minus) = (u, u);
        plus[j] += h;
        minus[j] -= h;
        let (p, m) = (
            printed_step(&X, &plus, "0.02"),
            printed_step(&X, &minus, "0.02"),
        );
        for i in 0..state::LEN {
            let fd = (p[i] - m[i]) / (plus[j] - minus[j]);
            assert!(
                (gm[i][j] - fd).abs()
                    <= row_bound(&gm, i, 1e-7)
                        + difference_rounding(p[i], m[i], plus[j] - minus[j]),
                "G[{i}][{j}]: {} vs {fd}",
                gm[i][j]
            );
        }
    }
}

#[test]
fn step_rigid_body_with_a_params_file_and_overrides() {
    let file = format!("{}/step-rb.toml", env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(&file, "m = 3\nJxz = 0.001\n").expect("writable target dir");
    let u = [1.0, -2.0, -30.0, 0.1, 0.2, -0.3];
    let v = json(&[
        "step",
        "rigid_body",
        "--x",
        &csv(&X),
        "--u",
        &csv(&u),
        "--dt",
        "1e-3",
        "--params",
        &file,
        "--param",
        "m=4.5",
    ]);
    assert_eq!(v["model"], "rigid_body");
    let params = RigidBodyParams {
        m: 4.5,
        jxz: 0.001,
        ..RigidBodyParams::default()
    };
    let body = RigidBody::new(params).expect("valid");
    let (x_next, f, g) = body.step_and_jacobians(&X, &u, 1e-3);
    assert_eq!(vector(&v["x_next"]), x_next.to_vec());
    let (fm, gm) = (matrix(&v["F"]), matrix(&v["G"]));
    assert_eq!((gm.len(), gm[0].len()), (state::LEN, wrench::LEN));
    for i in 0..state::LEN {
        for j in 0..state::LEN {
            assert_eq!(fm[i][j], f[i + state::LEN * j]);
        }
        for j in 0..wrench::LEN {
            assert_eq!(gm[i][j], g[i + state::LEN * j]);
        }
    }
    // the Taylor series of the step: G = dt B + dt^2/2 A B + O(dt^3) of the
    // continuous model's generated A, B (A of the rigid body does not depend
    // on u), the rest bounded by dt^3 |A|^2 |B|
    let dt: f64 = 1e-3;
    let (a, b) = body.jacobians(&X, &u);
    let amax = |m: &[f64]| m.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    let bound = dt.powi(3) * amax(&a).powi(2) * amax(&b);
    for i in 0..state::LEN {
        for j in 0..wrench::LEN {
            let ab: f64 = (0..state::LEN)
                .map(|k| a[i + state::LEN * k] * b[k + state::LEN * j])
                .sum();
            let want = dt * b[i + state::LEN * j] + dt * dt / 2.0 * ab;
            assert!(
                (gm[i][j] - want).abs() <= bound,
                "G[{i}][{j}]: printed {:e} vs dt B + dt^2/2 A B = {want:e} (bound {bound:e})",
                gm[i][j]
            );
        }
    }
}

#[test]
fn bad_step_input_is_one_error_line_and_exit_2() {
    let x0 = csv(&[0.0; state::LEN]);
    let n_x = state::LEN.to_string();
    let got_quat = format!("got {}", quadrotor_quat::state::LEN);
    let hover = "72,72,72,72";
    let step = |model: &'static str, x: &str, u: &str, dt: &str| -> Vec<String> {
        ["step", model, "--x", x, "--u", u, "--dt", dt]
            .map(str::to_string)
            .to_vec()
    };
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        // step lengths: not finite, not positive, not a number
        (
            step("quadrotor", &x0, hover, "0"),
            vec!["--dt", "dt = 0 s must be positive"],
        ),
        (
            step("quadrotor", &x0, hover, "-0.01"),
            vec!["--dt", "dt = -0.01 s must be positive"],
        ),
        (
            step("rigid_body", &x0, "0,0,0,0,0,0", "-0"),
            vec!["--dt", "must be positive"],
        ),
        (
            step("quadrotor", &x0, hover, "nan"),
            vec!["--dt", "dt = NaN s is not finite"],
        ),
        (
            step("quadrotor", &x0, hover, "inf"),
            vec!["--dt", "is not finite"],
        ),
        (
            step("quadrotor", &x0, hover, "-inf"),
            vec!["--dt", "is not finite"],
        ),
        (
            step("quadrotor", &x0, hover, "fast"),
            vec!["--dt", "`fast` is not a number"],
        ),
        (
            step("quadrotor", &x0, hover, ""),
            vec!["--dt", "expected a number"],
        ),
        // wrong vector lengths
        (
            step("quadrotor", "0,0,0", hover, "0.01"),
            vec!["--x", &n_x, "got 3"],
        ),
        (
            step(
                "quadrotor",
                &csv(&[0.0; quadrotor_quat::state::LEN]),
                hover,
                "0.01",
            ),
            vec!["--x", &n_x, &got_quat],
        ),
        (
            step("quadrotor", &x0, "72,72,72", "0.01"),
            vec!["--u", "quadrotor input", "4", "got 3"],
        ),
        (
            step("rigid_body", &x0, hover, "0.01"),
            vec!["--u", "rigid_body input", "6", "got 4"],
        ),
        // what the checked model rejects
        (
            step("quadrotor", &x0, "72,-1,72,72", "0.01"),
            vec!["step:", "n2", "negative"],
        ),
        (
            step(
                "quadrotor",
                "0,0,0,0,1.5707963267948966,0,0,0,0,0,0,0",
                hover,
                "0.01",
            ),
            vec!["gimbal lock"],
        ),
        (
            step("quadrotor", "0,0,0,0,0,0,0,NaN,0,0,0,0", hover, "0.01"),
            vec!["x[7] (v)", "not finite"],
        ),
        (
            step("hexacopter", &x0, hover, "0.01"),
            vec!["unknown model `hexacopter`"],
        ),
        // a step far out of range overflows
        (
            step("quadrotor", "0,0,0,0,0,0,0,0,0,0,0,1e200", hover, "10"),
            vec!["not finite", "out of the model's range"],
        ),
    ];
    for (args, needles) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_error(&args, needles);
    }
    // Without --dt it is a usage error: exit 2 as well.
    let out = dronegen(&["step", "quadrotor", "--x", &x0, "--u", hover]);
    assert_eq!(out.status.code(), Some(2));
}
