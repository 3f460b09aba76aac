//! The built `dronegen` binary against the libraries and independent checks.

use drone_dynamics::{
    Quadrotor, QuadrotorParams, QuadrotorQuat, RigidBody, RigidBodyParams, euler_to_quaternion,
    quadrotor_quat, rotor, state, wrench,
};
use dronegen_control::{TrimOptions, climb_trim};

use crate::common;

/// Lengths and indices of the quaternion model's state.
use quadrotor_quat::state as qs;

use common::{assert_error, csv, dronegen, json, matrix, ok, row_bound, vector};

fn tmp(name: &str) -> String {
    format!("{}/{name}", env!("CARGO_TARGET_TMPDIR"))
}

const X: [f64; state::LEN] = [
    1.0, -2.0, -3.0, 0.1, -0.2, 0.3, 1.5, -0.4, 0.3, 0.2, -0.1, 0.05,
];

#[test]
fn eval_quadrotor_matches_the_library_and_finite_differences() {
    let u = [70.0, 72.5, 68.0, 71.0];
    let v = json(&["eval", "quadrotor", "--x", &csv(&X), "--u", &csv(&u)]);
    assert_eq!(v["model"], "quadrotor");
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let (f, a, b) = quad.dynamics_and_jacobians(&X, &u);
    assert_eq!(vector(&v["xdot"]), f.to_vec());
    let (am, bm) = (matrix(&v["A"]), matrix(&v["B"]));
    assert_eq!(
        (am.len(), am[0].len(), bm.len(), bm[0].len()),
        (state::LEN, state::LEN, state::LEN, rotor::COUNT)
    );
    for i in 0..state::LEN {
        for j in 0..state::LEN {
            assert_eq!(am[i][j], a[j * state::LEN + i]);
            // orientation checked independently: A[i][j] = d xdot_i / d x_j
            let h = 1e-6;
            let (mut xp, mut xm) = (X, X);
            xp[j] += h;
            xm[j] -= h;
            let fd = (quad.dynamics(&xp, &u)[i] - quad.dynamics(&xm, &u)[i]) / (2.0 * h);
            assert!(
                (am[i][j] - fd).abs() <= row_bound(&am, i, 1e-6),
                "A[{i}][{j}]: printed {:e} vs central difference {fd:e}",
                am[i][j]
            );
        }
        for j in 0..rotor::COUNT {
            assert_eq!(bm[i][j], b[j * state::LEN + i]);
            let h = 1e-5;
            let (mut up, mut um) = (u, u);
            up[j] += h;
            um[j] -= h;
            let fd = (quad.dynamics(&X, &up)[i] - quad.dynamics(&X, &um)[i]) / (2.0 * h);
            assert!(
                (bm[i][j] - fd).abs() <= row_bound(&bm, i, 1e-6),
                "B[{i}][{j}]: printed {:e} vs central difference {fd:e}",
                bm[i][j]
            );
        }
    }
}

/// `X` with its attitude converted: the same physical state for `quadrotor_quat`.
fn quaternion_state() -> [f64; qs::LEN] {
    let q = euler_to_quaternion(&[X[state::PHI], X[state::THETA], X[state::PSI]]);
    let mut x = [0.0; qs::LEN];
    x[qs::P_N..=qs::P_D].copy_from_slice(&X[state::P_N..=state::P_D]);
    x[qs::Q_W..=qs::Q_Z].copy_from_slice(&q);
    x[qs::U..].copy_from_slice(&X[state::U..]);
    x
}

#[test]
fn eval_quadrotor_quat_matches_the_library_and_the_euler_model() {
    let u = [70.0, 72.5, 68.0, 71.0];
    let xq = quaternion_state();
    let v = json(&[
        "eval",
        "quadrotor_quat",
        "--x",
        &csv(&xq),
        "--u",
        &csv(&u),
        "--param",
        "Kc=0.1",
    ]);
    assert_eq!(v["model"], "quadrotor_quat");
    let params = QuadrotorParams {
        kc: 0.1,
        ..QuadrotorParams::default()
    };
    let quat = QuadrotorQuat::new(params).unwrap();
    let (f, a, b) = quat.dynamics_and_jacobians(&xq, &u);
    assert_eq!(vector(&v["xdot"]), f.to_vec());
    let (am, bm) = (matrix(&v["A"]), matrix(&v["B"]));
    assert_eq!(
        (am.len(), am[0].len(), bm.len(), bm[0].len()),
        (qs::LEN, qs::LEN, qs::LEN, rotor::COUNT)
    );
    for i in 0..qs::LEN {
        for j in 0..qs::LEN {
            // row-major: A[i][j] = d xdot_i / d x_j, checked by a central difference
            assert_eq!(am[i][j], a[j * qs::LEN + i]);
            let h = 1e-6;
            let (mut xp, mut xm) = (xq, xq);
            xp[j] += h;
            xm[j] -= h;
            let fd = (quat.dynamics(&xp, &u)[i] - quat.dynamics(&xm, &u)[i]) / (2.0 * h);
            assert!(
                (am[i][j] - fd).abs() <= row_bound(&am, i, 1e-6),
                "A[{i}][{j}]: printed {:e} vs central difference {fd:e}",
                am[i][j]
            );
        }
        for j in 0..rotor::COUNT {
            assert_eq!(bm[i][j], b[j * qs::LEN + i]);
        }
    }
    // the Euler model's command line at the same physical state: same body-frame
    // derivatives and position rate
    let euler = json(&[
        "eval",
        "quadrotor",
        "--x",
        &csv(&X),
        "--u",
        &csv(&u),
        "--param",
        "Kc=0.1",
    ]);
    let (fe, fq) = (vector(&euler["xdot"]), vector(&v["xdot"]));
    // relative to the largest derivative: the scale of the terms summed
    let scale = fe.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (i, j) in (state::P_N..=state::P_D)
        .zip(qs::P_N..=qs::P_D)
        .chain((state::U..state::LEN).zip(qs::U..qs::LEN))
    {
        assert!(
            (fe[i] - fq[j]).abs() <= 1e-12 * scale,
            "d{}/dt: Euler model {} vs quaternion model {}",
            state::LABELS[i],
            fe[i],
            fq[j]
        );
    }
}

#[test]
fn params_of_quadrotor_quat_are_the_quadrotors() {
    let quat = ok(&["params", "quadrotor_quat", "--param", "m=2"]);
    let quad = ok(&["params", "quadrotor", "--param", "m=2"]);
    assert!(quat.starts_with("# quadrotor_quat parameters"), "{quat}");
    let (tq, te): (toml::Table, toml::Table) = (
        toml::from_str(&quat).unwrap(),
        toml::from_str(&quad).unwrap(),
    );
    assert_eq!(tq, te);
    assert_eq!(tq["m"].as_float(), Some(2.0));
}

#[test]
fn eval_rigid_body_with_a_params_file_and_overrides() {
    let file = tmp("rb.toml");
    std::fs::write(&file, "m = 3\nJxz = 0.001\n").unwrap();
    let u = [1.0, -2.0, -30.0, 0.1, 0.2, -0.3];
    let v = json(&[
        "eval",
        "rigid_body",
        "--x",
        &csv(&X),
        "--u",
        &csv(&u),
        "--params",
        &file,
        "--param",
        "m=4.5",
        "--param",
        "g=9.8",
    ]);
    assert_eq!(v["model"], "rigid_body");
    let p = RigidBodyParams {
        m: 4.5,
        g: 9.8,
        jxz: 0.001,
        ..RigidBodyParams::default()
    };
    let body = RigidBody::new(p).unwrap();
    let (f, a, b) = body.dynamics_and_jacobians(&X, &u);
    assert_eq!(vector(&v["xdot"]), f.to_vec());
    let (am, bm) = (matrix(&v["A"]), matrix(&v["B"]));
    for i in 0..state::LEN {
        for j in 0..state::LEN {
            assert_eq!(am[i][j], a[j * state::LEN + i]);
        }
        for j in 0..wrench::LEN {
            assert_eq!(bm[i][j], b[j * state::LEN + i]);
            // orientation checked independently: B[i][j] = d xdot_i / d u_j
            let h = 1e-3;
            let (mut up, mut um) = (u, u);
            up[j] += h;
            um[j] -= h;
            let fd = (body.dynamics(&X, &up)[i] - body.dynamics(&X, &um)[i]) / (2.0 * h);
            assert!(
                (bm[i][j] - fd).abs() <= row_bound(&bm, i, 1e-9),
                "B[{i}][{j}]: printed {:e} vs central difference {fd:e}",
                bm[i][j]
            );
        }
    }
}

#[test]
fn trim_is_the_hover_trim_and_newton_climb() {
    let v = json(&["trim", "--param", "m=2"]);
    let hover = Quadrotor::new(QuadrotorParams {
        m: 2.0,
        ..QuadrotorParams::default()
    })
    .unwrap()
    .hover_trim();
    assert_eq!(vector(&v["x"]), hover.x.to_vec());
    // the least-norm squared speeds of the allocation matrix against the
    // closed form of docs/model.md: equal up to rounding
    for (got, want) in vector(&v["u"]).iter().zip(hover.u) {
        assert!(
            (got - want).abs() <= 4.0 * f64::EPSILON * want,
            "{got} vs {want}"
        );
    }
    assert_eq!(v.as_object().unwrap().len(), 2, "exactly x and u");

    let v = json(&["trim", "--w", "-1.5", "--param", "CT1=-0.05"]);
    let quad = Quadrotor::new(QuadrotorParams {
        ct1: -0.05,
        ..QuadrotorParams::default()
    })
    .unwrap();
    let t = climb_trim(&quad, -1.5, &TrimOptions::default()).unwrap();
    assert_eq!(vector(&v["x"]), t.x.to_vec());
    assert_eq!(vector(&v["u"]), t.u.to_vec());
    let x: [f64; state::LEN] = vector(&v["x"]).try_into().unwrap();
    let u: [f64; rotor::COUNT] = vector(&v["u"]).try_into().unwrap();
    let g = quad.params().g;
    for (i, d) in quad.dynamics(&x, &u).iter().enumerate().skip(state::U) {
        assert!(
            d.abs() <= 1e-10 * g,
            "d{}/dt = {d:e} at the printed trim",
            state::LABELS[i]
        );
    }
}

#[test]
fn linearize_json_is_the_jacobian_at_the_equilibrium() {
    let v = json(&["linearize", "quadrotor", "--json"]);
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let trim = quad.hover_trim();
    let (a, b) = quad.jacobians(&trim.x, &trim.u);
    assert_eq!(vector(&v["x"]), trim.x.to_vec());
    assert_eq!(vector(&v["u"]), trim.u.to_vec());
    let (am, bm) = (matrix(&v["A"]), matrix(&v["B"]));
    for i in 0..state::LEN {
        for j in 0..state::LEN {
            assert_eq!(am[i][j], a[j * state::LEN + i]);
        }
        for j in 0..rotor::COUNT {
            assert_eq!(bm[i][j], b[j * state::LEN + i]);
        }
    }

    // rigid_body at rest: the printed input holds it there
    let v = json(&["linearize", "rigid_body", "--json", "--param", "m=3"]);
    let p = RigidBodyParams {
        m: 3.0,
        ..RigidBodyParams::default()
    };
    let body = RigidBody::new(p).unwrap();
    let x: [f64; state::LEN] = vector(&v["x"]).try_into().unwrap();
    assert_eq!(x, [0.0; state::LEN]);
    let u: [f64; wrench::LEN] = vector(&v["u"]).try_into().unwrap();
    for (i, d) in body.dynamics(&x, &u).iter().enumerate() {
        assert!(
            d.abs() <= 1e-12 * p.g,
            "d{}/dt = {d:e} at rigid_body's printed equilibrium {u:?}",
            state::LABELS[i]
        );
    }
    let (a, _) = body.jacobians(&x, &u);
    let am = matrix(&v["A"]);
    for i in 0..state::LEN {
        for j in 0..state::LEN {
            assert_eq!(am[i][j], a[j * state::LEN + i]);
        }
    }
}

#[test]
fn linearize_table_is_labelled() {
    let text = ok(&["linearize", "quadrotor"]);
    assert!(text.contains("A = d(xdot)/dx") && text.contains("B = d(xdot)/du"));
    let header = text
        .lines()
        .find(|l| l.trim_start().starts_with("p_n "))
        .unwrap();
    let columns: Vec<&str> = header.split_whitespace().collect();
    assert_eq!(columns, drone_dynamics::state::LABELS);
    // each row is labelled with its derivative and prints the Jacobian at hover
    let quad = Quadrotor::new(QuadrotorParams::default()).unwrap();
    let trim = quad.hover_trim();
    let (a, _) = quad.jacobians(&trim.x, &trim.u);
    let row = text
        .lines()
        .find(|l| l.starts_with(&format!("{}_dot ", state::LABELS[state::U])))
        .unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells.len(), 1 + state::LEN);
    for (j, cell) in cells[1..].iter().enumerate() {
        let printed: f64 = cell.parse().unwrap();
        let want = a[state::U + state::LEN * j];
        assert!(
            (printed - want).abs() <= 1e-5 * want.abs(),
            "A[u][{}]: printed {cell} vs {want}",
            state::LABELS[j]
        );
    }
    let b_header = text
        .lines()
        .find(|l| {
            l.trim_start()
                .starts_with(&format!("{} ", rotor::LABELS[0]))
        })
        .unwrap();
    assert_eq!(
        b_header.split_whitespace().collect::<Vec<_>>(),
        rotor::LABELS
    );
}

#[test]
fn params_print_back_to_the_defaults() {
    let text = ok(&["params"]);
    let table: toml::Table = toml::from_str(&text).unwrap();
    let p = QuadrotorParams::default();
    assert_eq!(table.len(), QuadrotorParams::LEN);
    for name in QuadrotorParams::NAMES {
        assert_eq!(table[name].as_float(), p.get(name), "{name}");
    }
    assert!(text.contains("# kg"), "unit comments");
    assert_eq!(ok(&["params", "quadrotor"]), text);

    let text = ok(&["params", "rigid_body", "--param", "m=37194.57434"]);
    let table: toml::Table = toml::from_str(&text).unwrap();
    assert_eq!(table.len(), RigidBodyParams::LEN);
    assert_eq!(table["m"].as_float(), Some(37194.57434));
    assert_eq!(table["Jz"].as_float(), Some(RigidBodyParams::default().jz));

    // the printed file is a valid --params file
    let file = tmp("round_trip.toml");
    std::fs::write(&file, ok(&["params", "--param", "Kc=0.1"])).unwrap();
    assert_eq!(
        ok(&["params", "--params", &file]),
        ok(&["params", "--param", "Kc=0.1"])
    );
}

#[test]
fn simulate_writes_csv_and_svg() {
    let (csv_path, svg_path) = (tmp("step.csv"), tmp("step.svg"));
    let out = dronegen(&[
        "simulate",
        "--scenario",
        "step",
        "--duration",
        "6",
        "--out",
        &csv_path,
        "--plot",
        &svg_path,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "a short run is quiet");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = std::iter::once("t")
        .chain(state::LABELS)
        .chain(rotor::LABELS)
        .collect();
    assert_eq!(lines.next().unwrap(), header.join(","));
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((last[0] - 6.0).abs() < 1e-9);
    assert!(
        (last[1 + state::P_N] - 1.0).abs() < 0.05 && (last[1 + state::P_D] + 1.0).abs() < 0.05,
        "{last:?}"
    );
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.contains("<svg") && svg.contains("rotor speeds"));
}

#[test]
fn long_runs_show_progress_unless_quiet() {
    let args = [
        "simulate",
        "--scenario",
        "hover-recovery",
        "--duration",
        "10",
        "--dt",
        "0.0005",
    ];
    let out = dronegen(&args);
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 10, "{stderr}");
    assert!(lines[0].contains("10%") && lines[9].contains("100%"));
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(
        summary.starts_with("hover-recovery: t = 10.000 s"),
        "{summary}"
    );

    let mut quiet = args.to_vec();
    quiet.push("--quiet");
    let out = dronegen(&quiet);
    assert!(out.status.success() && out.stderr.is_empty());
}

#[test]
fn bad_input_is_one_error_line_and_exit_2() {
    let x0 = csv(&[0.0; state::LEN]);
    // the expected lengths and those given, as the messages print them
    let (n_x, n_u) = (state::LEN.to_string(), rotor::COUNT.to_string());
    let (n_quat, n_wrench) = (qs::LEN.to_string(), wrench::LEN.to_string());
    let (got_x, got_quat) = (format!("got {}", state::LEN), format!("got {}", qs::LEN));
    let hover = "72,72,72,72";
    let bad_toml = tmp("bad.toml");
    std::fs::write(&bad_toml, "m = 1.5\nJx = = 2\n").unwrap();
    let string_toml = tmp("string.toml");
    std::fs::write(&string_toml, "m = \"heavy\"\n").unwrap();
    let unknown_toml = tmp("unknown.toml");
    std::fs::write(&unknown_toml, "m = 1.5\nmass = 2\n").unwrap();
    let missing = tmp("does-not-exist.toml");
    let mut level = [0.0; qs::LEN];
    level[qs::Q_W] = 1.0;
    let mut off_unit = level;
    (off_unit[qs::Q_W], off_unit[qs::Q_Y]) = (0.9239, 0.3827);
    let mut not_finite_q = level;
    not_finite_q[qs::Q_X] = f64::NAN;
    let (level, off_unit) = (csv(&level), csv(&off_unit));
    let not_finite_q = csv(&not_finite_q);
    let not_finite_q = not_finite_q.as_str();
    let mut gimbal = [0.0; state::LEN];
    gimbal[state::THETA] = std::f64::consts::FRAC_PI_2;
    let gimbal = csv(&gimbal);
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        // unknown model
        (
            vec!["eval", "hexacopter", "--x", &x0, "--u", hover],
            vec!["unknown model `hexacopter`", "quadrotor_quat"],
        ),
        (vec!["linearize", "plane"], vec!["unknown model `plane`"]),
        (vec!["params", "plane"], vec!["unknown model `plane`"]),
        // unknown parameter, on the command line and in a file
        (
            vec!["trim", "--param", "mass=2"],
            vec!["--param mass=2", "unknown quadrotor parameter `mass`"],
        ),
        (
            vec!["linearize", "rigid_body", "--param", "CT0=0.1"],
            vec!["unknown rigid_body parameter `CT0`"],
        ),
        (
            vec!["trim", "--params", &unknown_toml],
            vec![&unknown_toml, "`mass`"],
        ),
        // wrong vector length
        (
            vec!["eval", "quadrotor", "--x", "0,0,0", "--u", hover],
            vec!["--x", &n_x, "got 3"],
        ),
        (
            vec!["eval", "quadrotor", "--x", &x0, "--u", "1,2,3,4,5,6"],
            vec!["--u", &n_u, "got 6"],
        ),
        (
            vec!["eval", "rigid_body", "--x", &x0, "--u", hover],
            vec!["--u", &n_wrench, "got 4"],
        ),
        (
            vec!["eval", "quadrotor_quat", "--x", &x0, "--u", hover],
            vec!["--x", &n_quat, "q_w", &got_x],
        ),
        (
            vec!["eval", "quadrotor_quat", "--x", &level, "--u", "72,72,72"],
            vec!["--u", "quadrotor_quat input", &n_u, "got 3"],
        ),
        (
            vec!["eval", "quadrotor", "--x", &level, "--u", hover],
            vec!["--x", &n_x, &got_quat],
        ),
        // a quaternion far from unit norm, or not finite
        (
            vec!["eval", "quadrotor_quat", "--x", &off_unit, "--u", hover],
            vec![
                "eval:",
                "quaternion",
                "norm 1.0000",
                "1e-6",
                "divide it by its norm",
            ],
        ),
        (
            vec!["eval", "quadrotor_quat", "--x", not_finite_q, "--u", hover],
            vec!["q_x", "not finite"],
        ),
        (
            vec![
                "eval",
                "quadrotor_quat",
                "--x",
                &level,
                "--u",
                "72,72,-1,72",
            ],
            vec!["n3", "negative"],
        ),
        (
            vec!["simulate", "--scenario", "step", "--model", "rigid_body"],
            vec!["simulate does not support model `rigid_body`"],
        ),
        // not a number
        (
            vec![
                "eval",
                "quadrotor",
                "--x",
                "0,0,0,0,0,0,0,0,0,0,zero,0",
                "--u",
                hover,
            ],
            vec!["--x value 10 (q)", "`zero` is not a number"],
        ),
        (
            vec!["trim", "--param", "m=heavy"],
            vec!["--param m=heavy", "not a number"],
        ),
        (
            vec!["trim", "--param", "m"],
            vec!["--param m", "NAME=VALUE"],
        ),
        (vec!["trim", "--w", "fast"], vec!["--w", "`fast`"]),
        (
            vec!["simulate", "--scenario", "step", "--duration", "long"],
            vec!["--duration"],
        ),
        (
            vec!["trim", "--params", &string_toml],
            vec![&string_toml, "`m` must be a number"],
        ),
        // non-physical parameters
        (
            vec!["trim", "--param", "m=-1"],
            vec!["--param m=-1", "`m` must be positive"],
        ),
        (
            vec!["linearize", "quadrotor", "--param", "l=0.2"],
            vec!["overlap"],
        ),
        (
            vec!["params", "--param", "Jxz=0.5"],
            vec!["positive definite"],
        ),
        (
            vec![
                "eval",
                "rigid_body",
                "--x",
                &x0,
                "--u",
                "0,0,0,0,0,0",
                "--param",
                "g=nan",
            ],
            vec!["`g`"],
        ),
        // infeasible trim
        (
            vec!["trim", "--w", "-5"],
            vec!["no steady flight", "[0, 0, -5]"],
        ),
        (
            vec!["trim", "--w", "-6", "--param", "CT1=-0.5"],
            vec!["infeasible", "rotor n1"],
        ),
        // unreadable or malformed params file
        (
            vec!["trim", "--params", &missing],
            vec![&missing, "cannot read"],
        ),
        (
            vec!["trim", "--params", &bad_toml],
            vec![&bad_toml, "line 2"],
        ),
        // inputs the checked model rejects
        (
            vec!["eval", "quadrotor", "--x", &x0, "--u", "72,-1,72,72"],
            vec!["n2", "negative"],
        ),
        (
            vec!["eval", "quadrotor", "--x", &gimbal, "--u", hover],
            vec!["gimbal lock"],
        ),
        (
            vec![
                "eval",
                "quadrotor",
                "--x",
                "0,0,0,NaN,0,0,0,0,0,0,0,0",
                "--u",
                hover,
            ],
            vec!["phi", "not finite"],
        ),
        // simulation settings
        (
            vec!["simulate", "--scenario", "loop"],
            vec!["unknown scenario `loop`"],
        ),
        (
            vec!["simulate", "--scenario", "step", "--duration", "-1"],
            vec!["duration"],
        ),
        (
            vec!["simulate", "--scenario", "step", "--dt", "0.003"],
            vec!["multiple"],
        ),
        (
            vec![
                "simulate",
                "--scenario",
                "step",
                "--duration",
                "0.1",
                "--out",
                "/nonexistent-dir/x.csv",
            ],
            vec!["/nonexistent-dir/x.csv"],
        ),
    ];
    for (args, needles) in &cases {
        assert_error(args, needles);
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        vec!["eval", "quadrotor", "--u", "1,2,3,4"],
        vec!["frobnicate"],
        vec!["simulate"],
    ] {
        assert_eq!(dronegen(&args).status.code(), Some(2), "{args:?}");
    }
    assert!(dronegen(&["--help"]).status.success());
}

/// Huge and tiny numbers in error messages print with an exponent, not as
/// hundreds of digits (Rust's `Display` for `f64` never uses one).
#[test]
fn errors_print_huge_and_tiny_numbers_readably() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["simulate", "--scenario", "step", "--duration", "1e300"],
            "duration 1e300 s with step 0.001 s gives 1e303 steps",
        ),
        (
            &["simulate", "--scenario", "step", "--dt", "1e-300"],
            "step 1e-300 s",
        ),
        (
            &["simulate", "--scenario", "step", "--dt", "-1e300"],
            "got -1e300 s",
        ),
        (&["trim", "--w", "1e100"], "V = [0, 0, 1e100] m/s"),
        (&["trim", "--param", "g=-1e300"], "got -1e300"),
        (&["trim", "--param", "l=1e-300"], "1e-300 m apart"),
        (&["trim", "--param", "Jxz=1e200"], "Jxz^2 = inf"),
    ];
    for (args, needle) in cases {
        assert_error(args, &[needle]);
        let out = dronegen(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.len() < 300, "dronegen {args:?}: {stderr}");
    }
}

/// Jx Jz and Jxz^2 both overflow: `inf - inf` is NaN, which once passed the
/// `<= 0` positive-definiteness test and let a singular inertia through.
#[test]
fn overflowing_singular_inertia_is_rejected() {
    assert_error(
        &[
            "trim",
            "--param",
            "Jx=1e200",
            "--param",
            "Jz=1e200",
            "--param",
            "Jxz=1e200",
        ],
        &["inertia is not positive definite"],
    );
}

/// `dronegen models` lists each multirotor's rotor table as the generated
/// crate declares it: one row per rotor, its turning direction and PX4
/// motor from the generated tables, its position the default parameters.
#[test]
fn models_lists_the_rotor_tables() {
    use drone_dynamics::{HexXParams, OctaCoxParams, QuadXParams};
    // each table's header starts a line
    let text = format!("\n{}", ok(&["models"]));
    let section = |model: &str| -> Vec<Vec<String>> {
        let start = text
            .find(&format!("\n{model}, {model}_quat:"))
            .unwrap_or_else(|| panic!("no {model} in:\n{text}"));
        text[start + 1..]
            .lines()
            .skip(2)
            .take_while(|line| line.starts_with("  n"))
            .map(|line| line.split_whitespace().map(str::to_owned).collect())
            .collect()
    };
    /// Per rotor of `M`'s table (the generated registry's): `+1` ccw, `-1` cw.
    fn turnings<M: drone_dynamics::Rotorcraft>() -> Vec<f64> {
        M::ROTORS.iter().map(|r| f64::from(r.turning)).collect()
    }
    /// Per rotor of `M`'s table: its PX4 motor number.
    fn motors<M: drone_dynamics::Rotorcraft>() -> Vec<f64> {
        M::ROTORS.iter().map(|r| f64::from(r.px4_motor)).collect()
    }
    fn check(rows: &[Vec<String>], turning: &[f64], motors: &[f64], get: impl Fn(&str) -> f64) {
        assert_eq!(rows.len(), turning.len());
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row[0], format!("n{}", i + 1));
            for (column, axis) in ["x", "y", "z"].iter().enumerate() {
                let shown: f64 = row[1 + column].parse().unwrap();
                let want = get(&format!("{axis}{}", i + 1));
                assert!(
                    (shown - want).abs() <= 1e-6,
                    "rotor {}: {axis} {shown} vs {want}",
                    i + 1
                );
            }
            assert_eq!(row[4], if turning[i] > 0.0 { "ccw" } else { "cw" });
            assert_eq!(row[5], format!("{}", motors[i]));
        }
    }
    let q = QuadXParams::default();
    check(
        &section("quad_x"),
        &turnings::<drone_dynamics::QuadX>(),
        &motors::<drone_dynamics::QuadX>(),
        |n| q.get(n).unwrap(),
    );
    let h = HexXParams::default();
    check(
        &section("hex_x"),
        &turnings::<drone_dynamics::HexX>(),
        &motors::<drone_dynamics::HexX>(),
        |n| h.get(n).unwrap(),
    );
    let o = OctaCoxParams::default();
    check(
        &section("octa_cox"),
        &turnings::<drone_dynamics::OctaCox>(),
        &motors::<drone_dynamics::OctaCox>(),
        |n| o.get(n).unwrap(),
    );
    assert_eq!(section("quadrotor").len(), 4);
}

/// A value of `--x` or `--u` that is not a number is named by the label of
/// the model given on the same line, wherever the model is.
#[test]
fn a_value_that_is_not_a_number_is_named_by_the_models_label() {
    assert_error(
        &[
            "eval",
            "--x",
            "0,0,0,one,0,0,0,0,0,0,0,0,0",
            "--u",
            "72,72,72,72",
            "quadrotor_quat",
        ],
        &["--x value 3 (q_w): `one` is not a number"],
    );
    assert_error(
        &[
            "step",
            "rigid_body",
            "--x",
            &csv(&[0.0; state::LEN]),
            "--u",
            "0,0,,0,0,0",
            "--dt",
            "0.01",
        ],
        &["--u value 2 (Z): expected a number, got nothing"],
    );
    // a model that is not one leaves the value unlabelled
    assert_error(
        &["eval", "plane", "--x", "x", "--u", "0"],
        &["--x value 0: `x` is not a number"],
    );
}
