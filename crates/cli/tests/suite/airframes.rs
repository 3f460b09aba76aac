//! The commands on the airframes of `codegen/airframes/`: the hover trim
//! against the closed form of a symmetric layout, `eval` at it, `linearize`
//! against finite differences of the library's `f`, `step` against the
//! library, the scenarios settling, and PX4 parameters in and out.

use drone_dynamics::{HexX, HexXParams, HexXQuat, QuadXParams, hex_x, hex_x_quat, state};

use crate::common;

use common::{assert_error, csv, dronegen, json, matrix, ok, vector};

fn tmp(name: &str) -> String {
    format!("{}/airframes-{name}", env!("CARGO_TARGET_TMPDIR"))
}

/// docs/model.md: at rest every rotor of a layout symmetric about the c.g.
/// carries `m g / N`, `T = rho n^2 D^4 CT0`.
fn symmetric_hover(p: &HexXParams) -> f64 {
    (p.m * p.g / (hex_x::rotor::LEN as f64 * p.rho * p.d.powi(4) * p.ct0)).sqrt()
}

#[test]
fn hex_x_trim_eval_and_linearize_at_hover() {
    let p = HexXParams::default();
    let trim = json(&["trim", "hex_x"]);
    let u = vector(&trim["u"]);
    let x = vector(&trim["x"]);
    assert_eq!(u.len(), hex_x::rotor::LEN);
    assert_eq!(x, vec![0.0; state::LEN]);
    let n_h = symmetric_hover(&p);
    for n in &u {
        assert!((n - n_h).abs() <= 1e-14 * n_h, "{n} vs {n_h}");
    }

    let e = json(&["eval", "hex_x", "--x", &csv(&x), "--u", &csv(&u)]);
    for (i, v) in vector(&e["xdot"]).iter().enumerate() {
        assert!(v.abs() <= 1e-12 * p.g, "xdot[{i}] = {v:e} at hover");
    }

    let lin = json(&["linearize", "hex_x", "--json"]);
    let b = matrix(&lin["B"]);
    let model = HexX::new(p).unwrap();
    let u: [f64; hex_x::rotor::LEN] = u.try_into().unwrap();
    let x: [f64; state::LEN] = x.try_into().unwrap();
    for k in 0..hex_x::rotor::LEN {
        let h = 1e-4 * n_h;
        let (mut up, mut down) = (u, u);
        up[k] += h;
        down[k] -= h;
        let (fp, fm) = (model.dynamics(&x, &up), model.dynamics(&x, &down));
        for i in 0..state::LEN {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (b[i][k] - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                "B[{i}][{k}] = {} vs finite difference {fd}",
                b[i][k]
            );
        }
    }
}

#[test]
fn step_of_a_quaternion_airframe_is_the_librarys() {
    let p = HexXParams::default();
    let mut x = [0.0; hex_x_quat::state::LEN];
    x[hex_x_quat::state::Q_W] = 1.0;
    x[hex_x_quat::state::P] = 0.4;
    let u: [f64; hex_x_quat::rotor::LEN] = core::array::from_fn(|i| 80.0 + i as f64);
    let v = json(&[
        "step",
        "hex_x_quat",
        "--x",
        &csv(&x),
        "--u",
        &csv(&u),
        "--dt",
        "0.01",
    ]);
    let want = HexXQuat::new(p).unwrap().step(&x, &u, 0.01);
    assert_eq!(vector(&v["x_next"]), want.to_vec());
    assert_eq!(matrix(&v["G"]).len(), hex_x_quat::state::LEN);
    assert_eq!(matrix(&v["G"])[0].len(), hex_x_quat::rotor::LEN);
}

/// The summary line's settling time, s.
fn settling_time(summary: &str) -> f64 {
    let (_, after) = summary
        .split_once("within 5 cm and 0.5 deg from ")
        .unwrap_or_else(|| panic!("no settling in: {summary}"));
    after
        .split_once(" s")
        .and_then(|(t, _)| t.parse().ok())
        .unwrap_or_else(|| panic!("not settled: {summary}"))
}

#[test]
fn the_airframes_settle_in_the_scenarios() {
    for (model, scenario) in [
        ("hex_x", "hover-recovery"),
        ("octa_cox", "step"),
        ("quad_x_quat", "flip"),
    ] {
        let text = ok(&["simulate", "--model", model, "--scenario", scenario]);
        let t = settling_time(&text);
        assert!(t < 9.0, "{model} {scenario}: {text}");
    }
}

#[test]
fn px4_parameters_in_and_out() {
    // PX4's x500 (ROMFS/px4fmu_common/init.d-posix/airframes/4001_gz_x500),
    // its rotor lines with other positions, so that the import shows
    let path = tmp("x500.params");
    std::fs::write(
        &path,
        "param set-default CA_ROTOR_COUNT 4\n\
         param set-default CA_ROTOR0_PX 0.15\nparam set-default CA_ROTOR0_PY 0.24\nparam set-default CA_ROTOR0_KM 0.05\n\
         param set-default CA_ROTOR1_PX -0.15\nparam set-default CA_ROTOR1_PY -0.22\nparam set-default CA_ROTOR1_KM 0.05\n\
         param set-default CA_ROTOR2_PX 0.15\nparam set-default CA_ROTOR2_PY -0.24\nparam set-default CA_ROTOR2_KM -0.05\n\
         param set-default CA_ROTOR3_PX -0.15\nparam set-default CA_ROTOR3_PY 0.22\nparam set-default CA_ROTOR3_KM -0.05\n",
    )
    .unwrap();
    let toml_path = tmp("x500.toml");
    std::fs::write(&toml_path, ok(&["params", "quad_x", "--px4", &path])).unwrap();
    let table: toml::Table = toml::from_str(&std::fs::read_to_string(&toml_path).unwrap()).unwrap();
    let get = |name: &str| table[name].as_float().unwrap();
    // PX4 motor m is our rotor with that PX4 number
    for (i, rotor) in <drone_dynamics::QuadX as drone_dynamics::Rotorcraft>::ROTORS
        .iter()
        .enumerate()
    {
        let (px, py) = [(0.15, 0.24), (-0.15, -0.22), (0.15, -0.24), (-0.15, 0.22)]
            [rotor.px4_motor as usize - 1];
        assert_eq!(get(&format!("x{}", i + 1)), px);
        assert_eq!(get(&format!("y{}", i + 1)), py);
    }
    let d = QuadXParams::default();
    assert!(
        (get("CQ0") - 0.05 * d.ct0 / d.d).abs() <= 1e-15,
        "CQ0 = |KM| CT0 / D"
    );

    // out and in again: the same parameters
    let out_path = tmp("x500-out.params");
    std::fs::write(
        &out_path,
        ok(&["params", "quad_x", "--params", &toml_path, "--to-px4"]),
    )
    .unwrap();
    let again = ok(&["params", "quad_x", "--px4", &out_path]);
    let table2: toml::Table = toml::from_str(&again).unwrap();
    for name in QuadXParams::NAMES {
        let (a, b) = (get(name), table2[name].as_float().unwrap());
        assert!(
            (a - b).abs() <= 4.0 * f64::EPSILON * a.abs(),
            "{name}: {a} vs {b}"
        );
    }

    assert_error(
        &["params", "hex_x", "--px4", &path],
        &["hex_x", "6 rotors", "CA_ROTOR_COUNT = 4"],
    );
    assert_error(
        &["params", "quadrotor", "--px4", &path],
        &["motor 1", "quadrotor", "clockwise"],
    );
    assert_error(&["params", "rigid_body", "--to-px4"], &["rigid_body"]);
    assert_error(&["trim", "rigid_body"], &["trim", "rigid_body"]);
}

#[test]
fn models_are_named_in_the_unknown_model_error() {
    let out = dronegen(&["eval", "hexa", "--x", "0", "--u", "0"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    for name in ["quad_x", "hex_x_quat", "octa_cox"] {
        assert!(stderr.contains(name), "{stderr}");
    }
}
