//! `linearize` at any trim (`--velocity`, `--climb`, `--yaw`), its discrete
//! `Ad`, `Bd` (`--dt`), the quaternion model, and `simulate --model
//! quadrotor_quat` with the `flip` scenario, against the libraries and
//! independent checks.

use drone_dynamics::nalgebra::{DMatrix, SMatrix};
use drone_dynamics::{
    Quadrotor, QuadrotorParams, QuadrotorQuat, RigidBody, RigidBodyParams, euler_to_quaternion,
};
use dronegen_control::{SteadyFlight, TrimOptions, climb_trim, discretize_zoh, steady_trim};
use serde_json::Value;

mod common;

use common::{assert_error, dronegen, json, ok, vector};

/// A row-major JSON matrix as a flat column-major vector (the generated
/// functions' storage), checking its shape.
fn column_major(v: &Value, rows: usize, cols: usize) -> Vec<f64> {
    let m: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vector).collect();
    assert_eq!(m.len(), rows);
    assert!(m.iter().all(|r| r.len() == cols));
    (0..cols)
        .flat_map(|j| m.iter().map(move |r| r[j]))
        .collect()
}

fn tmp(name: &str) -> String {
    format!("{}/{name}", env!("CARGO_TARGET_TMPDIR"))
}

/// The largest velocity and rate derivative: zero at a trim.
fn residual(xdot: &[f64], first: usize) -> f64 {
    xdot[first..].iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

fn airframe(args: &[(&str, f64)]) -> QuadrotorParams {
    let mut p = QuadrotorParams::default();
    for (name, value) in args {
        drone_dynamics::ParameterSet::set(&mut p, name, *value).unwrap();
    }
    p
}

#[test]
fn linearize_at_a_climb_is_the_jacobian_at_the_climb_trim() {
    // with an inflow-dependent propeller the climb changes A[w][w]
    let v = json(&[
        "linearize",
        "quadrotor",
        "--climb",
        "1.5",
        "--json",
        "--param",
        "CT1=-0.05",
    ]);
    let quad = Quadrotor::new(airframe(&[("CT1", -0.05)])).unwrap();
    let trim = climb_trim(&quad, -1.5, &TrimOptions::default()).unwrap();
    let (x, u) = (vector(&v["x"]), vector(&v["u"]));
    assert_eq!((x.as_slice(), u.as_slice()), (&trim.x[..], &trim.u[..]));
    let (a, b) = quad.jacobians(&trim.x, &trim.u);
    assert_eq!(column_major(&v["A"], 12, 12), a.to_vec());
    assert_eq!(column_major(&v["B"], 12, 4), b.to_vec());
    // an equilibrium: climbing at 1.5 m/s (w = -1.5), nothing else changes
    let xdot = quad.dynamics(&trim.x, &trim.u);
    assert_eq!(xdot[2], -1.5);
    assert!(residual(&xdot, 3) <= 1e-12, "{xdot:?}");
    let t = &v["trim"];
    assert_eq!(t["condition"], "steady");
    assert_eq!(vector(&t["velocity_ned"]), [0.0, 0.0, -1.5]);
    assert!(t["residual"].as_f64().unwrap() <= TrimOptions::default().tolerance);
    assert!(t["iterations"].as_u64().unwrap() >= 1);
    // docs/model.md, level and w != 0: w_dot = g - sum(T_i)/m - k sum(n^2) Kc w / m
    // with T_i = rho D^4 (CT0 n^2 - CT1 n w / D), so at four equal speeds n
    // A[w][w] = 4 rho D^3 CT1 n / m - 4 k n^2 Kc / m
    let p = quad.params();
    let n = trim.u[0];
    let k = p.rho * p.d.powi(4) * p.ct0;
    let expected = 4.0 * p.rho * p.d.powi(3) * p.ct1 * n / p.m - 4.0 * k * n * n * p.kc / p.m;
    let a_ww = column_major(&v["A"], 12, 12)[8 * 12 + 8];
    assert!(
        (a_ww - expected).abs() < 1e-12 * expected.abs(),
        "{a_ww} vs {expected}"
    );
}

#[test]
fn linearize_at_a_forward_velocity_is_the_jacobian_at_the_steady_trim() {
    let v = json(&[
        "linearize",
        "quadrotor",
        "--velocity",
        "2,1,-0.5",
        "--yaw",
        "0.3",
        "--json",
    ]);
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let flight = SteadyFlight {
        velocity_ned: [2.0, 1.0, -0.5],
        yaw: 0.3,
    };
    let trim = steady_trim(&quad, &flight, &TrimOptions::default()).unwrap();
    assert_eq!(vector(&v["x"]), trim.x.to_vec());
    assert_eq!(vector(&v["u"]), trim.u.to_vec());
    let (a, b) = quad.jacobians(&trim.x, &trim.u);
    assert_eq!(column_major(&v["A"], 12, 12), a.to_vec());
    assert_eq!(column_major(&v["B"], 12, 4), b.to_vec());
    // flying the requested velocity over ground, tilted into it, in equilibrium
    let xdot = quad.dynamics(&trim.x, &trim.u);
    for (got, want) in xdot[..3].iter().zip(flight.velocity_ned) {
        assert!((got - want).abs() < 1e-12, "{xdot:?}");
    }
    assert!(residual(&xdot, 3) <= 1e-12, "{xdot:?}");
    assert!(
        trim.x[4] < -0.1,
        "nose down to fly forward: theta = {}",
        trim.x[4]
    );
    assert_eq!(v["trim"]["yaw"], 0.3);
    assert_eq!(
        v["trim"]["velocity_ned"],
        serde_json::json!([2.0, 1.0, -0.5])
    );

    // the default is hover, closed form, as before
    let v = json(&["linearize", "quadrotor", "--json"]);
    assert_eq!(v["trim"]["condition"], "hover");
    assert_eq!(v["trim"]["iterations"], 0);
    assert_eq!(vector(&v["x"]), vec![0.0; 12]);
}

#[test]
fn linearize_quadrotor_quat_at_a_steady_trim() {
    let v = json(&[
        "linearize",
        "quadrotor_quat",
        "--velocity",
        "1.5,0,-0.5",
        "--json",
    ]);
    assert_eq!(v["model"], "quadrotor_quat");
    let p = QuadrotorParams::default();
    let (quad, quat) = (Quadrotor::new(p).unwrap(), QuadrotorQuat::new(p).unwrap());
    let trim = steady_trim(
        &quad,
        &SteadyFlight {
            velocity_ned: [1.5, 0.0, -0.5],
            yaw: 0.0,
        },
        &TrimOptions::default(),
    )
    .unwrap();
    // the Euler trim, its attitude converted by the generated conversion
    let q = euler_to_quaternion(&[trim.x[3], trim.x[4], trim.x[5]]);
    let mut x = [0.0; 13];
    x[..3].copy_from_slice(&trim.x[..3]);
    x[3..7].copy_from_slice(&q);
    x[7..].copy_from_slice(&trim.x[6..]);
    assert_eq!(vector(&v["x"]), x.to_vec());
    assert_eq!(vector(&v["u"]), trim.u.to_vec());
    let (a, b) = quat.jacobians(&x, &trim.u);
    assert_eq!(column_major(&v["A"], 13, 13), a.to_vec());
    assert_eq!(column_major(&v["B"], 13, 4), b.to_vec());
    // an equilibrium of the quaternion model too
    let xdot = quat.dynamics(&x, &trim.u);
    assert!(residual(&xdot, 3) < 1e-12, "{xdot:?}");
    assert!((xdot[0] - 1.5).abs() < 1e-12 && (xdot[2] + 0.5).abs() < 1e-12);

    // hover: MODEL.md's quaternion hover entries A[7,5] = -2 g, A[8,4] = +2 g
    let v = json(&["linearize", "quadrotor_quat", "--json"]);
    let a = column_major(&v["A"], 13, 13);
    assert_eq!(a[5 * 13 + 7], -2.0 * p.g);
    assert_eq!(a[4 * 13 + 8], 2.0 * p.g);
    assert_eq!(vector(&v["x"])[3..7], [1.0, 0.0, 0.0, 0.0]);

    let text = ok(&["linearize", "quadrotor_quat", "--climb", "1"]);
    assert!(text.starts_with("quadrotor_quat in steady flight at V = [0, 0, -1] m/s"));
    let header = text
        .lines()
        .find(|l| l.trim_start().starts_with("p_n "))
        .unwrap();
    assert_eq!(header.split_whitespace().count(), 13);
    assert!(text.lines().any(|l| l.starts_with("q_w_dot ")));
}

/// `e^(M)` by its Taylor series, `sum M^k / k!` to convergence: independent
/// of the Pade approximant behind `discretize_zoh`, good for `|M| << 1`.
fn taylor_exp(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let mut term = DMatrix::<f64>::identity(n, n);
    let mut sum = term.clone();
    for k in 1..40 {
        term = &term * m / f64::from(k);
        sum += &term;
    }
    sum
}

fn check_discrete<const N: usize, const M: usize>(v: &Value, dt: f64) {
    let a = column_major(&v["A"], N, N);
    let b = column_major(&v["B"], N, M);
    let (ad, bd) = (column_major(&v["Ad"], N, N), column_major(&v["Bd"], N, M));
    assert_eq!(v["dt"].as_f64(), Some(dt));
    // exactly the control crate's zero-order hold of the printed A, B
    let (ad_ref, bd_ref) = discretize_zoh(
        &SMatrix::<f64, N, N>::from_column_slice(&a),
        &SMatrix::<f64, N, M>::from_column_slice(&b),
        dt,
    )
    .unwrap();
    assert_eq!(ad, ad_ref.as_slice());
    assert_eq!(bd, bd_ref.as_slice());
    // and Van Loan's block exponential by a Taylor series
    let mut aug = DMatrix::<f64>::zeros(N + M, N + M);
    aug.view_mut((0, 0), (N, N))
        .copy_from(&(DMatrix::from_column_slice(N, N, &a) * dt));
    aug.view_mut((0, N), (N, M))
        .copy_from(&(DMatrix::from_column_slice(N, M, &b) * dt));
    let e = taylor_exp(&aug);
    for j in 0..N {
        for i in 0..N {
            assert!((ad[j * N + i] - e[(i, j)]).abs() < 1e-12, "Ad[{i}][{j}]");
        }
    }
    for j in 0..M {
        for i in 0..N {
            assert!(
                (bd[j * N + i] - e[(i, N + j)]).abs() < 1e-12,
                "Bd[{i}][{j}]"
            );
        }
    }
}

#[test]
fn linearize_dt_is_the_zero_order_hold_of_a_and_b() {
    let v = json(&[
        "linearize",
        "quadrotor",
        "--velocity",
        "2,0,0",
        "--dt",
        "0.01",
        "--json",
    ]);
    check_discrete::<12, 4>(&v, 0.01);
    let v = json(&[
        "linearize",
        "quadrotor_quat",
        "--climb",
        "-0.5",
        "--dt",
        "0.005",
        "--json",
    ]);
    check_discrete::<13, 4>(&v, 0.005);
    let v = json(&["linearize", "rigid_body", "--dt", "0.02", "--json"]);
    check_discrete::<12, 6>(&v, 0.02);
    let body = RigidBody::new(RigidBodyParams::default()).unwrap();
    let u: [f64; 6] = vector(&v["u"]).try_into().unwrap();
    assert_eq!(
        column_major(&v["A"], 12, 12),
        body.jacobians(&[0.0; 12], &u).0
    );
    assert_eq!(v["trim"]["condition"], "rest");

    // without --dt no discrete matrices
    let v = json(&["linearize", "quadrotor", "--json"]);
    assert!(v.get("Ad").is_none() && v.get("dt").is_none());

    // the tables: A and B, then Ad and Bd, rows labelled with the next state
    let text = ok(&["linearize", "quadrotor", "--dt", "0.01"]);
    let titles = ["A = d(xdot)/dx", "B = d(xdot)/du", "Ad = e^(A dt)", "Bd = "];
    let at: Vec<usize> = titles.iter().map(|t| text.find(t).unwrap()).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "order of {titles:?}");
    assert!(text.contains("dt = 0.01 s"));
    let row = text.lines().find(|l| l.starts_with("theta+ ")).unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells.len(), 13);
    assert_eq!(cells[1 + 4], "1", "Ad[theta][theta] = 1 at hover");
}

/// `dronegen simulate` of the flip on the quaternion model for `duration`
/// seconds, the CSV and the plot to the paths given: its summary line.
fn simulate_flip(duration: &str, csv_path: &str, svg_path: &str) -> String {
    ok(&[
        "simulate",
        "--model",
        "quadrotor_quat",
        "--scenario",
        "flip",
        "--duration",
        duration,
        "--out",
        csv_path,
        "--plot",
        svg_path,
    ])
}

/// `docs/flip.svg` (the README's figure) is what `make figures` draws
/// today: the simulation and the plot are deterministic, so a change to
/// either shows here, not as a stale picture.
#[test]
fn the_readme_flip_figure_is_fresh() {
    let (csv_path, svg_path) = (tmp("readme_flip.csv"), tmp("readme_flip.svg"));
    simulate_flip("4", &csv_path, &svg_path);
    let drawn = std::fs::read_to_string(&svg_path).expect("the plot was written");
    let committed = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/flip.svg");
    let committed = std::fs::read_to_string(committed).expect("docs/flip.svg exists");
    assert!(
        drawn == committed,
        "docs/flip.svg is stale: run `make figures` and commit it"
    );
}

#[test]
fn simulate_flies_the_flip_with_the_quaternion_model() {
    let (csv_path, svg_path) = (tmp("flip.csv"), tmp("flip.svg"));
    let summary = simulate_flip("5", &csv_path, &svg_path);
    assert!(summary.starts_with("flip: t = 5.000 s"), "{summary}");
    assert!(summary.contains("max pitch 36"), "{summary}");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,p_n,p_e,p_d,q_w,q_x,q_y,q_z,u,v,w,p,q,r,n1,n2,n3,n4"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1001);
    // the pitch through the flip from the quaternion's R_b^E (docs/model.md):
    // atan2(-R31, R33), R31 = 2 (q_x q_z - q_w q_y), R33 = 1 - 2 (q_x^2 + q_y^2)
    let mut pitch = Vec::new();
    for r in &rows {
        assert!(r.iter().all(|v| v.is_finite()), "{r:?}");
        let [w, x, y, z] = [r[4], r[5], r[6], r[7]];
        let norm = (w * w + x * x + y * y + z * z).sqrt();
        assert!((norm - 1.0).abs() <= 4.0 * f64::EPSILON, "|q| = {norm}");
        let p = (-2.0 * (x * z - w * y)).atan2(1.0 - 2.0 * (x * x + y * y));
        let unwrapped = match pitch.last() {
            Some(&last) => {
                let mut step: f64 = p - last;
                step -= (step / (2.0 * std::f64::consts::PI)).round() * 2.0 * std::f64::consts::PI;
                last + step
            }
            None => p,
        };
        pitch.push(unwrapped);
    }
    let max = pitch
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        .to_degrees();
    assert!(
        max > 90.0 && (max - 360.0).abs() < 5.0,
        "max pitch {max} deg"
    );
    // upside down on the way
    assert!(
        rows.iter()
            .any(|r| 1.0 - 2.0 * (r[5] * r[5] + r[6] * r[6]) < -0.99)
    );
    // and back in hover at the origin
    let last = rows.last().unwrap();
    assert!(last[1..4].iter().all(|p| p.abs() < 0.05), "{last:?}");
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.contains("<svg") && svg.contains("pitch (unwrapped)"));

    // the other scenarios fly on the quaternion model too
    let summary = ok(&[
        "simulate",
        "--model",
        "quadrotor_quat",
        "--scenario",
        "step",
        "--duration",
        "6",
    ]);
    assert!(summary.starts_with("step: t = 6.000 s"), "{summary}");
    assert!(
        summary.contains("within 5 cm and 0.5 deg from "),
        "{summary}"
    );
    assert!(!summary.contains("not yet"), "{summary}");
}

#[test]
fn bad_flight_input_is_one_error_line_and_exit_2() {
    let dt_rule = "the sample time must be positive and finite";
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["linearize", "quadrotor", "--dt", "0"],
            vec!["--dt", dt_rule, "got 0 s"],
        ),
        (
            vec!["linearize", "quadrotor", "--dt", "-0.01"],
            vec![dt_rule, "-0.01"],
        ),
        (
            vec!["linearize", "quadrotor_quat", "--dt", "inf"],
            vec![dt_rule, "inf"],
        ),
        (
            vec!["linearize", "quadrotor", "--dt", "NaN"],
            vec![dt_rule, "NaN"],
        ),
        (
            vec!["linearize", "quadrotor", "--dt", "fast"],
            vec!["--dt", "`fast` is not a number"],
        ),
        // beyond the airframe: the drag caps the speed near 1/Kc
        (
            vec!["linearize", "quadrotor", "--velocity", "10,0,0"],
            vec![
                "no steady flight at V = [10, 0, 0] m/s",
                "beyond the airframe",
            ],
        ),
        (
            vec!["linearize", "quadrotor_quat", "--climb", "1e100"],
            vec!["trim:", "[0, 0, -1e100]"],
        ),
        (
            vec!["linearize", "quadrotor", "--velocity", "1,2"],
            vec![
                "--velocity",
                "expects 3 comma-separated values (v_n, v_e, v_d), got 2",
            ],
        ),
        (
            vec!["linearize", "quadrotor", "--climb", "up"],
            vec!["--climb", "not a number"],
        ),
        (
            vec!["linearize", "quadrotor", "--yaw", "north"],
            vec!["--yaw", "not a number"],
        ),
        (
            vec!["linearize", "quadrotor", "--velocity", "NaN,0,0"],
            vec!["v_n", "not finite"],
        ),
        (
            vec!["linearize", "rigid_body", "--climb", "1"],
            vec!["--climb", "rigid_body has no trim solver"],
        ),
        (
            vec!["linearize", "plane", "--dt", "0.01"],
            vec!["unknown model `plane`"],
        ),
        // the flip needs the quaternion model
        (
            vec!["simulate", "--scenario", "flip"],
            vec![
                "flip scenario",
                "theta = 90 deg",
                "gimbal lock",
                "quadrotor_quat",
            ],
        ),
        (
            vec!["simulate", "--scenario", "flip", "--model", "quadrotor"],
            vec!["gimbal lock"],
        ),
        (
            vec![
                "simulate",
                "--scenario",
                "loop",
                "--model",
                "quadrotor_quat",
            ],
            vec!["unknown scenario `loop`", "flip"],
        ),
        (
            vec!["simulate", "--scenario", "flip", "--model", "plane"],
            vec!["unknown model `plane`"],
        ),
        (
            vec![
                "simulate",
                "--scenario",
                "flip",
                "--model",
                "quadrotor_quat",
                "--rate",
                "0",
            ],
            vec!["controller rate must be positive"],
        ),
        (
            vec![
                "simulate",
                "--scenario",
                "flip",
                "--model",
                "quadrotor_quat",
                "--param",
                "m=-1",
            ],
            vec!["invalid quadrotor parameters", "`m` must be positive"],
        ),
    ];
    for (args, needles) in &cases {
        assert_error(args, needles);
    }
    // --velocity and --climb together: a usage error, exit 2
    let out = dronegen(&[
        "linearize",
        "quadrotor",
        "--velocity",
        "1,0,0",
        "--climb",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be used with"));
}

/// `linearize --dt` gives, beside the zero-order hold, the RK4 step's `F`
/// and `G` at the trim point: the numbers `dronegen step` prints there.
#[test]
fn linearize_dt_has_the_rk4_step_jacobians_of_the_trim_point() {
    for model in ["quadrotor", "quadrotor_quat"] {
        let lin = json(&[
            "linearize",
            model,
            "--velocity",
            "1.5,0,0",
            "--dt",
            "0.02",
            "--json",
        ]);
        let x = vector(&lin["x"])
            .iter()
            .map(|v| format!("{v:?}"))
            .collect::<Vec<_>>()
            .join(",");
        let u = vector(&lin["u"])
            .iter()
            .map(|v| format!("{v:?}"))
            .collect::<Vec<_>>()
            .join(",");
        let step = json(&["step", model, "--x", &x, "--u", &u, "--dt", "0.02"]);
        assert_eq!(lin["F"], step["F"], "{model}");
        assert_eq!(lin["G"], step["G"], "{model}");
        assert!(lin["Ad"].is_array() && lin["Bd"].is_array(), "{model}");
    }
}
