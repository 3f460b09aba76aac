//! `linearize` at any trim (`--velocity`, `--climb`, `--yaw`), its discrete
//! `Ad`, `Bd` (`--dt`), the quaternion model, and `simulate --model
//! quadrotor_quat` with the `flip` scenario, against the libraries and
//! independent checks.

use drone_dynamics::nalgebra::{DMatrix, SMatrix};
use drone_dynamics::{
    Quadrotor, QuadrotorParams, QuadrotorQuat, RigidBody, RigidBodyParams, euler_to_quaternion,
    quadrotor_quat, rotor, state, wrench,
};
use dronegen_control::{SteadyFlight, TrimOptions, climb_trim, discretize_zoh, steady_trim};
use serde_json::Value;

use crate::common;

/// Lengths and indices of the quaternion model's state.
use quadrotor_quat::state as qs;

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
    let printed_a = column_major(&v["A"], state::LEN, state::LEN);
    assert_eq!(printed_a, a.to_vec());
    assert_eq!(column_major(&v["B"], state::LEN, rotor::COUNT), b.to_vec());
    // an equilibrium: climbing at 1.5 m/s (w = -1.5), nothing else changes
    let xdot = quad.dynamics(&trim.x, &trim.u);
    assert_eq!(xdot[state::P_D], -1.5);
    assert!(
        residual(&xdot, state::U) <= 1e-12 * quad.params().g,
        "{xdot:?}"
    );
    let t = &v["trim"];
    assert_eq!(t["condition"], "steady");
    assert_eq!(vector(&t["velocity_ned"]), [0.0, 0.0, -1.5]);
    assert!(t["residual"].as_f64().unwrap() <= TrimOptions::default().tolerance);
    assert!(t["iterations"].as_u64().unwrap() >= 1);
    // the climb changes A[w, w] from its hover value, and the printed entry
    // is the slope of the generated w_dot at the trim (a central difference;
    // the closed form is pinned in tests/tests/spec/control.rs)
    let hover = Quadrotor::new(*quad.params()).unwrap();
    let hover = hover
        .jacobians(&hover.hover_trim().x, &hover.hover_trim().u)
        .0;
    let index = state::W + state::LEN * state::W;
    let a_ww = printed_a[index];
    assert!(
        (a_ww - hover[index]).abs() > 1e-3 * a_ww.abs(),
        "A[w, w] at the climb {a_ww} is the hover's {}",
        hover[index]
    );
    let h = 1e-5;
    let (mut up, mut down) = (trim.x, trim.x);
    up[state::W] += h;
    down[state::W] -= h;
    let fd = (quad.dynamics(&up, &trim.u)[state::W] - quad.dynamics(&down, &trim.u)[state::W])
        / (2.0 * h);
    assert!(
        (a_ww - fd).abs() <= 1e-7 * a_ww.abs(),
        "A[w, w] at the climb trim: printed {a_ww} vs central difference of w_dot {fd}"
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
    assert_eq!(column_major(&v["A"], state::LEN, state::LEN), a.to_vec());
    assert_eq!(column_major(&v["B"], state::LEN, rotor::COUNT), b.to_vec());
    // flying the requested velocity over ground, tilted into it, in equilibrium
    let xdot = quad.dynamics(&trim.x, &trim.u);
    for (got, want) in xdot[state::P_N..=state::P_D]
        .iter()
        .zip(flight.velocity_ned)
    {
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{xdot:?}"
        );
    }
    assert!(
        residual(&xdot, state::U) <= 1e-12 * quad.params().g,
        "{xdot:?}"
    );
    assert!(
        trim.x[state::THETA] < 0.0,
        "nose down to fly forward: theta = {}",
        trim.x[state::THETA]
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
    let hover = quad.hover_trim();
    assert_eq!(vector(&v["x"]), hover.x.to_vec());
    assert_eq!(vector(&v["u"]), hover.u.to_vec());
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
    let q = euler_to_quaternion(&[trim.x[state::PHI], trim.x[state::THETA], trim.x[state::PSI]]);
    let mut x = [0.0; qs::LEN];
    x[qs::P_N..=qs::P_D].copy_from_slice(&trim.x[state::P_N..=state::P_D]);
    x[qs::Q_W..=qs::Q_Z].copy_from_slice(&q);
    x[qs::U..].copy_from_slice(&trim.x[state::U..]);
    assert_eq!(vector(&v["x"]), x.to_vec());
    assert_eq!(vector(&v["u"]), trim.u.to_vec());
    let (a, b) = quat.jacobians(&x, &trim.u);
    assert_eq!(column_major(&v["A"], qs::LEN, qs::LEN), a.to_vec());
    assert_eq!(column_major(&v["B"], qs::LEN, rotor::COUNT), b.to_vec());
    // an equilibrium of the quaternion model too
    let xdot = quat.dynamics(&x, &trim.u);
    assert!(residual(&xdot, qs::U) <= 1e-12 * p.g, "{xdot:?}");
    assert!((xdot[qs::P_N] - 1.5).abs() < 1e-12 && (xdot[qs::P_D] + 0.5).abs() < 1e-12);

    // hover: the Jacobian of the generated quaternion model at the level,
    // resting attitude and the hover speeds (its closed-form entries are
    // pinned in tests/tests/spec/control.rs)
    let v = json(&["linearize", "quadrotor_quat", "--json"]);
    let mut hover = [0.0; qs::LEN];
    hover[qs::Q_W..=qs::Q_Z].copy_from_slice(&euler_to_quaternion(&[0.0; 3]));
    assert_eq!(vector(&v["x"]), hover.to_vec());
    let u: [f64; rotor::COUNT] = vector(&v["u"]).try_into().unwrap();
    assert_eq!(u, quad.hover_trim().u);
    let (a, b) = quat.jacobians(&hover, &u);
    assert_eq!(column_major(&v["A"], qs::LEN, qs::LEN), a.to_vec());
    assert_eq!(column_major(&v["B"], qs::LEN, rotor::COUNT), b.to_vec());

    let text = ok(&["linearize", "quadrotor_quat", "--climb", "1"]);
    assert!(text.starts_with("quadrotor_quat in steady flight at V = [0, 0, -1] m/s"));
    let header = text
        .lines()
        .find(|l| l.trim_start().starts_with("p_n "))
        .unwrap();
    assert_eq!(header.split_whitespace().collect::<Vec<_>>(), qs::LABELS);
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
    // relative to the largest entry of the row of the block exponential:
    // the size of the terms the series sums
    for i in 0..N {
        let scale = (0..N + M).fold(0.0_f64, |m, j| m.max(e[(i, j)].abs()));
        for j in 0..N + M {
            let (name, printed) = if j < N {
                ("Ad", ad[j * N + i])
            } else {
                ("Bd", bd[(j - N) * N + i])
            };
            let col = if j < N { j } else { j - N };
            assert!(
                (printed - e[(i, j)]).abs() <= 1e-12 * scale,
                "{name}[{i}][{col}]: printed {printed:e} vs Taylor series {:e} (row scale {scale:e})",
                e[(i, j)]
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
    check_discrete::<{ state::LEN }, { rotor::COUNT }>(&v, 0.01);
    let v = json(&[
        "linearize",
        "quadrotor_quat",
        "--climb",
        "-0.5",
        "--dt",
        "0.005",
        "--json",
    ]);
    check_discrete::<{ qs::LEN }, { rotor::COUNT }>(&v, 0.005);
    let v = json(&["linearize", "rigid_body", "--dt", "0.02", "--json"]);
    check_discrete::<{ state::LEN }, { wrench::LEN }>(&v, 0.02);
    let body = RigidBody::new(RigidBodyParams::default()).unwrap();
    let u: [f64; wrench::LEN] = vector(&v["u"]).try_into().unwrap();
    assert_eq!(
        column_major(&v["A"], state::LEN, state::LEN),
        body.jacobians(&[0.0; state::LEN], &u).0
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
    let row = text
        .lines()
        .find(|l| l.starts_with(&format!("{}+ ", state::LABELS[state::THETA])))
        .unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells.len(), 1 + state::LEN);
    assert_eq!(
        cells[1 + state::THETA],
        "1",
        "Ad[theta][theta] = 1 at hover"
    );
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

/// What the flip's one revolution assumes of the model, with where
/// docs/model.md specifies it (`crates/sim/tests/suite/flip.rs` checks it on
/// the model's angular acceleration along the script).
const ONE_TURN_ASSUMES: &str = "the flip turns one revolution (360 deg, then the recovery's \
    overshoot) only while the script's rotor speeds give the same pitch acceleration at every \
    state: thrust independent of the inflow (CT1 = 0, docs/model.md \"Thrust and torque of one \
    propeller\", default in \"Parameters\"); from the front/rear differential no roll or yaw \
    moment (\"Forces and moments of the rotors\"), no aerodynamic moment (\"Lumped drag\"), no \
    rotor momentum (\"Angular momentum of the rotors\"); so q_dot = M/Jy (\"Momentum balance \
    in body axes\")";

#[test]
fn simulate_flies_the_flip_with_the_quaternion_model() {
    let (csv_path, svg_path) = (tmp("flip.csv"), tmp("flip.svg"));
    let summary = simulate_flip("5", &csv_path, &svg_path);
    assert!(summary.starts_with("flip: t = 5.000 s"), "{summary}");
    // one revolution and the recovery's overshoot of under 10 deg, for the
    // model properties of ONE_TURN_ASSUMES
    assert!(
        summary.contains("max pitch 36"),
        "the max pitch does not read 36x deg (one revolution is 360); {ONE_TURN_ASSUMES}; \
         the summary:\n{summary}"
    );
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = std::iter::once("t")
        .chain(qs::LABELS)
        .chain(rotor::LABELS)
        .collect();
    assert_eq!(lines.next().unwrap(), header.join(","));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1001);
    // the pitch through the flip from the quaternion's R_b^E (docs/model.md):
    // atan2(-R31, R33), R31 = 2 (q_x q_z - q_w q_y), R33 = 1 - 2 (q_x^2 + q_y^2)
    let mut pitch = Vec::new();
    for r in &rows {
        assert!(r.iter().all(|v| v.is_finite()), "{r:?}");
        let [w, x, y, z] = [qs::Q_W, qs::Q_X, qs::Q_Y, qs::Q_Z].map(|i| r[1 + i]);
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
    // one revolution, as above (ONE_TURN_ASSUMES)
    assert!(
        max > 90.0 && (max - 360.0).abs() < 5.0,
        "max pitch {max} deg, not 360 +- 5; {ONE_TURN_ASSUMES}"
    );
    // upside down on the way
    assert!(rows.iter().any(|r| {
        let (x, y) = (r[1 + qs::Q_X], r[1 + qs::Q_Y]);
        1.0 - 2.0 * (x * x + y * y) < -0.99
    }));
    // and back in hover at the origin
    let last = rows.last().unwrap();
    assert!(
        last[1 + qs::P_N..=1 + qs::P_D]
            .iter()
            .all(|p| p.abs() < 0.05),
        "{last:?}"
    );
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
