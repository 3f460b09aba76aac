//! Scenario names, run settings, progress, CSV and SVG output.

use crate::common;

use common::header;
use drone_dynamics::{Quadrotor, QuadrotorParams, rotor, state};
use dronegen_sim::{Scenario, SimConfig, SimError, csv_header, plot_svg, run_scenario, write_csv};

fn quad() -> Quadrotor {
    Quadrotor::new(QuadrotorParams::default()).unwrap()
}

fn short() -> SimConfig {
    SimConfig {
        duration: 0.5,
        ..SimConfig::default()
    }
}

#[test]
fn scenario_names_round_trip() {
    for (s, name) in Scenario::ALL.iter().zip(Scenario::NAMES) {
        assert_eq!(s.name(), name);
        assert_eq!(name.parse::<Scenario>().unwrap(), *s);
    }
    let err = "loop".parse::<Scenario>().unwrap_err();
    assert!(err.to_string().contains("loop"));
    let x0 = Scenario::HoverRecovery.initial_state();
    assert!((x0[3].to_degrees() - 20.0).abs() < 1e-12);
    let r = Scenario::Step.reference();
    assert_eq!(r.position, [1.0, 0.0, -1.0]);
}

#[test]
fn progress_is_reported_at_each_tenth() {
    let mut seen = Vec::new();
    run_scenario(&quad(), Scenario::Step, &short(), &mut |p| {
        seen.push((p.fraction, p.t))
    })
    .unwrap();
    assert_eq!(seen.len(), 10);
    for (k, (fraction, t)) in seen.iter().enumerate() {
        assert!((fraction - (k + 1) as f64 / 10.0).abs() < 1e-12);
        assert!(*t >= fraction * 0.5 - 1e-12 && *t <= 0.5 + 1e-12);
    }
}

#[test]
fn bad_settings_are_errors() {
    let q = quad();
    let mut none = |_| {};
    for config in [
        SimConfig { dt: 0.0, ..short() },
        SimConfig {
            duration: -1.0,
            ..short()
        },
        SimConfig {
            dt: 3e-3,
            controller_rate: 200.0,
            ..short()
        },
    ] {
        let err = run_scenario(&q, Scenario::Step, &config, &mut none).unwrap_err();
        assert!(matches!(err, SimError::InvalidConfig(_)), "{err}");
    }
    let err = run_scenario(
        &q,
        Scenario::Step,
        &SimConfig {
            controller_rate: -1.0,
            ..short()
        },
        &mut none,
    )
    .unwrap_err();
    assert!(matches!(err, SimError::Controller(_)), "{err}");
}

#[test]
fn csv_has_the_header_and_one_row_per_controller_update() {
    let t = run_scenario(&quad(), Scenario::HoverRecovery, &short(), &mut |_| {}).unwrap();
    let mut out = Vec::new();
    write_csv(&t, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), header(&state::LABELS));
    let columns = 1 + state::LEN + rotor::COUNT;
    assert_eq!(
        csv_header::<{ state::LEN }>(&rotor::LABELS)
            .split(',')
            .count(),
        columns
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // 0.5 s at 200 Hz: t = 0, 0.005, ..., 0.5
    assert_eq!(rows.len(), 101);
    assert!(rows.iter().all(|r| r.len() == columns));
    assert_eq!(rows[0][1 + state::PHI], 20f64.to_radians());
    for (row, s) in rows.iter().zip(&t.samples) {
        assert_eq!(row[0], s.t);
        assert_eq!(row[1..=state::LEN], s.x);
        assert_eq!(row[1 + state::LEN..], s.u);
    }
}

#[test]
fn svg_plot_has_three_panels() {
    let t = run_scenario(&quad(), Scenario::Step, &short(), &mut |_| {}).unwrap();
    let path = format!("{}/step.svg", env!("CARGO_TARGET_TMPDIR"));
    plot_svg(&t, &path).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"));
    for title in [
        "position (NED)",
        "attitude",
        "rotor speeds",
        "n4",
        "theta",
        "p_d",
    ] {
        assert!(svg.contains(title), "{title} missing");
    }
    let err = plot_svg(&t, "/nonexistent-dir/x.svg").unwrap_err();
    assert!(err.to_string().contains("/nonexistent-dir/x.svg"), "{err}");
}

/// Plot ranges of extreme (finite) data: `hi - lo` overflows to infinity.
#[test]
fn plot_of_extreme_or_constant_data_is_drawn() {
    use dronegen_control::HoverReference;
    use dronegen_sim::{Sample, Trajectory};
    let dir = env!("CARGO_TARGET_TMPDIR");
    let cases: [(&str, Vec<Sample>); 4] = [
        (
            "extreme",
            vec![
                Sample {
                    t: 0.0,
                    x: [-f64::MAX; state::LEN],
                    u: [f64::MAX; rotor::COUNT],
                },
                Sample {
                    t: 1.0,
                    x: [f64::MAX; state::LEN],
                    u: [0.0; rotor::COUNT],
                },
            ],
        ),
        (
            "constant",
            vec![
                Sample {
                    t: 0.0,
                    x: [3.0; state::LEN],
                    u: [1e-300; rotor::COUNT]
                };
                3
            ],
        ),
        (
            "single",
            vec![Sample {
                t: 0.0,
                x: [0.0; state::LEN],
                u: [0.0; rotor::COUNT],
            }],
        ),
        ("empty", vec![]),
    ];
    for (name, samples) in cases {
        let trajectory = Trajectory {
            reference: HoverReference::default(),
            rotor_labels: rotor::LABELS,
            samples,
        };
        let path = format!("{dir}/plot-{name}.svg");
        let drawn = std::panic::catch_unwind(|| plot_svg(&trajectory, &path));
        assert!(drawn.is_ok(), "{name}: plot_svg panicked");
        drawn.unwrap().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(std::fs::read_to_string(&path).unwrap().contains("<svg"));
    }
}
