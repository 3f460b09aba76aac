//! The hand-written API of `drone-dynamics`: parameter names, conversions
//! and validation (each declared constraint enforced, read from the typed
//! layer, plus the rules that relate several parameters); the checked
//! evaluation functions. The parameter table itself is a spec pin
//! (`spec.rs`, module `vectors`).

use drone_dynamics::{
    Constraint, InputError, ParamError, Quadrotor, QuadrotorParams, RigidBody, RigidBodyParams,
    rotor, state, wrench,
};
use dronegen_tests::oracle::rotors;
use dronegen_tests::{SplitMix64, ir};

#[test]
fn names_are_the_irs() {
    // The parameter names and their order are the derivation's: the labels
    // of the `params` input in the IR.
    for (model, names) in [
        ("quadrotor", &QuadrotorParams::NAMES[..]),
        ("rigid_body", &RigidBodyParams::NAMES[..]),
    ] {
        let ir = ir::load(model);
        assert_eq!(
            names,
            ir::input_labels(&ir, "dynamics", "params"),
            "{model}"
        );
    }
    let ir = ir::load("quadrotor");
    assert_eq!(state::LABELS[..], *ir::input_labels(&ir, "dynamics", "x"));
    assert_eq!(rotor::LABELS[..], *ir::input_labels(&ir, "dynamics", "u"));
    let ir = ir::load("rigid_body");
    assert_eq!(wrench::LABELS[..], *ir::input_labels(&ir, "dynamics", "u"));
    assert_eq!(
        RigidBodyParams::NAMES,
        QuadrotorParams::NAMES[..RigidBodyParams::LEN],
        "the quadrotor's parameters start with the rigid body's"
    );
    // The rotor table against the oracle's own: the generated turning
    // direction is PX4's (ccw positive), the seed's spin its opposite; the
    // positions `scale * l` with the corners in units of `l/2`.
    let table = <drone_dynamics::Quadrotor as drone_dynamics::Rotorcraft>::ROTORS;
    for (i, row) in table.iter().enumerate() {
        assert_eq!(
            -f64::from(row.turning),
            rotors::SPIN[i],
            "update {}",
            rotors::SOURCE
        );
        let corner = [2.0 * row.position[0].scale, 2.0 * row.position[1].scale];
        assert_eq!(corner, rotors::LAYOUT[i], "update {}", rotors::SOURCE);
        assert!(row.position.iter().all(|c| c.name == "l"));
    }
}

#[test]
fn named_fields_follow_names() {
    // Each field set through its name lands at its index.
    for (i, name) in QuadrotorParams::NAMES.iter().enumerate() {
        let mut p = QuadrotorParams::default();
        p.set(name, 1000.0 + i as f64).expect("known name");
        assert_eq!(p.to_array()[i], 1000.0 + i as f64, "{name}");
        assert_eq!(p.get(name), Some(1000.0 + i as f64));
        assert_eq!(QuadrotorParams::index_of(name), Some(i));
        let other_case = name.to_lowercase();
        if other_case != *name {
            assert_eq!(
                p.set(&other_case, 1.0),
                Err(ParamError::UnknownName),
                "names are case-sensitive docs/model.md spellings"
            );
        }
    }
    let mut q = QuadrotorParams::default();
    assert_eq!(q.set("mass", 1.0), Err(ParamError::UnknownName));
    assert_eq!(q.get("mass"), None);
}

#[test]
fn defaults_are_valid() {
    assert_eq!(
        RigidBodyParams::default().to_array()[..],
        QuadrotorParams::default().to_array()[..RigidBodyParams::LEN]
    );
    assert_eq!(
        QuadrotorParams::default().rigid_body(),
        RigidBodyParams::default()
    );
    assert_eq!(QuadrotorParams::default().validate(), Ok(()));
    assert_eq!(RigidBodyParams::default().validate(), Ok(()));
    assert!(Quadrotor::new(QuadrotorParams::default()).is_ok());
    assert!(RigidBody::new(RigidBodyParams::default()).is_ok());
    for (name, (constraint, value)) in QuadrotorParams::NAMES.iter().zip(
        QuadrotorParams::CONSTRAINTS
            .iter()
            .zip(QuadrotorParams::default().to_array()),
    ) {
        assert!(constraint.admits(value), "{name} = {value}: {constraint:?}");
    }
}

#[test]
fn array_round_trip() {
    let mut rng = SplitMix64::new(0xa91_0001);
    for _ in 0..100 {
        let a: [f64; QuadrotorParams::LEN] = core::array::from_fn(|_| rng.symmetric(10.0));
        assert_eq!(QuadrotorParams::from_array(&a).to_array(), a);
        let b: [f64; RigidBodyParams::LEN] = core::array::from_fn(|_| rng.symmetric(10.0));
        assert_eq!(RigidBodyParams::from_array(&b).to_array(), b);
    }
    let p = QuadrotorParams::from_array(&core::array::from_fn(|i| i as f64));
    let first: [f64; RigidBodyParams::LEN] = core::array::from_fn(|i| i as f64);
    assert_eq!(p.rigid_body().to_array(), first);
    let model = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    assert_eq!(model.params(), &QuadrotorParams::default());
}

/// The default airframe with one parameter changed.
fn with(name: &str, value: f64) -> QuadrotorParams {
    let mut p = QuadrotorParams::default();
    p.set(name, value).expect("known name");
    p
}

/// Whether `error` is one of the rules relating several parameters, which
/// may report a single bad value first (a negative `Jx` makes `J`
/// indefinite, `l <= 0` makes the rotors overlap).
fn is_joint_rule(error: &ParamError) -> bool {
    matches!(
        error,
        ParamError::InertiaNotPositiveDefinite { .. }
            | ParamError::RotorDiscsOverlap { .. }
            | ParamError::HoverOutOfRange { .. }
    )
}

#[test]
fn each_declared_constraint_is_enforced() {
    for (name, constraint) in QuadrotorParams::NAMES
        .into_iter()
        .zip(QuadrotorParams::CONSTRAINTS)
    {
        let (bad, good): (&[f64], &[f64]) = match constraint {
            Constraint::Positive => (&[0.0, -1.0], &[]),
            Constraint::NonNegative => (&[-1e-9, -1.0], &[0.0]),
            Constraint::Free => (&[], &[-1e-4, 1e-4]),
            Constraint::Range { min, max } => (&[], &[min, max]),
        };
        for &value in bad {
            match with(name, value).validate() {
                Err(ParamError::NotPositive {
                    name: reported,
                    value: v,
                }) if constraint == Constraint::Positive => {
                    assert_eq!((reported, v), (name, value));
                }
                Err(ParamError::Negative {
                    name: reported,
                    value: v,
                }) if constraint == Constraint::NonNegative => {
                    assert_eq!((reported, v), (name, value));
                }
                Err(e) if is_joint_rule(&e) => {}
                other => panic!("{name} = {value} ({constraint:?}): got {other:?}"),
            }
            assert!(
                Quadrotor::new(with(name, value)).is_err(),
                "{name} = {value}"
            );
        }
        for &value in good {
            assert_eq!(
                with(name, value).validate(),
                Ok(()),
                "{name} = {value} obeys {constraint:?}"
            );
        }
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            match with(name, value).validate() {
                Err(ParamError::NotFinite {
                    name: reported,
                    value: v,
                }) => {
                    assert_eq!(reported, name);
                    assert!(v.is_nan() == value.is_nan() && (v.is_nan() || v == value));
                }
                other => panic!("{name} = {value}: expected NotFinite, got {other:?}"),
            }
        }
    }
}

#[test]
fn rules_relating_several_parameters_are_enforced() {
    // J positive definite: Jx Jz > Jxz^2, with either sign of Jxz.
    let p = QuadrotorParams::default();
    let limit = (p.jx * p.jz).sqrt();
    for jxz in [limit * 1.0001, -limit * 1.0001, 1.0] {
        assert!(
            matches!(
                with("Jxz", jxz).validate(),
                Err(ParamError::InertiaNotPositiveDefinite { .. })
            ),
            "Jxz = {jxz}"
        );
    }
    assert_eq!(with("Jxz", 0.999 * limit).validate(), Ok(()));
    assert_eq!(with("Jxz", -0.999 * limit).validate(), Ok(()));
    // Rotor discs must not overlap: neighbouring rotors of the square sit
    // `l` apart, so `l < D` is refused, naming `l`.
    let overlap = with("l", 0.99 * p.d).validate();
    assert!(
        matches!(overlap, Err(ParamError::RotorDiscsOverlap { first_rotor, .. }) if first_rotor.position[0].name == "l"),
        "{overlap:?}"
    );
    assert!(matches!(
        with("D", 1.03 * p.l).validate(),
        Err(ParamError::RotorDiscsOverlap { .. })
    ));
    // Each value is in range, but the hover speed sqrt(m g / (4 rho D^4 CT0))
    // overflows (tiny CT0, huge m) or underflows to 0 (m g below the smallest
    // subnormal): rejected, never a trim with infinite or zero rotor speeds.
    let tiny_weight = QuadrotorParams {
        m: 5e-324,
        g: 0.1,
        ..QuadrotorParams::default()
    };
    for params in [with("CT0", 1e-310), with("m", 1e308), tiny_weight] {
        assert!(
            matches!(params.validate(), Err(ParamError::HoverOutOfRange { .. })),
            "{params:?}: {:?}",
            params.validate()
        );
        assert!(Quadrotor::new(params).is_err());
    }
    assert_eq!(with("CT0", 1e-300).validate(), Ok(()));

    // The rigid body: same rules for m, g and J.
    let r = RigidBodyParams {
        m: 0.0,
        ..Default::default()
    };
    assert_eq!(
        r.validate(),
        Err(ParamError::NotPositive {
            name: "m",
            value: 0.0
        })
    );
    let r = RigidBodyParams {
        jxz: 1.0,
        ..Default::default()
    };
    assert!(matches!(
        r.validate(),
        Err(ParamError::InertiaNotPositiveDefinite { .. })
    ));
    let r = RigidBodyParams {
        g: f64::NAN,
        ..Default::default()
    };
    assert!(matches!(
        r.validate(),
        Err(ParamError::NotFinite { name: "g", .. })
    ));
    assert!(RigidBody::new(r).is_err());
}

#[test]
fn checked_apis_reject_bad_inputs() {
    let model = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let trim = model.hover_trim();
    assert_eq!(
        model.checked_dynamics(&trim.x, &trim.u),
        Ok(model.dynamics(&trim.x, &trim.u))
    );
    assert_eq!(
        model.checked_jacobians(&trim.x, &trim.u),
        Ok(model.jacobians(&trim.x, &trim.u))
    );
    assert_eq!(
        model.checked_dynamics_and_jacobians(&trim.x, &trim.u),
        Ok(model.dynamics_and_jacobians(&trim.x, &trim.u))
    );

    let mut x = trim.x;
    x[state::V] = f64::NAN;
    match model.checked_dynamics(&x, &trim.u) {
        Err(InputError::StateNotFinite {
            index,
            label,
            value,
        }) => {
            assert_eq!((index, label), (state::V, state::LABELS[state::V]));
            assert!(value.is_nan());
        }
        other => panic!("NaN state: {other:?}"),
    }
    assert!(matches!(
        model.checked_jacobians(&x, &trim.u),
        Err(InputError::StateNotFinite { index: 7, .. })
    ));
    x[state::V] = f64::INFINITY;
    assert!(matches!(
        Quadrotor::check(&x, &trim.u),
        Err(InputError::StateNotFinite {
            index: 7,
            label: "v",
            ..
        })
    ));

    let mut u = trim.u;
    u[2] = -1.0;
    assert_eq!(
        model.checked_dynamics(&trim.x, &u),
        Err(InputError::NegativeRotorSpeed {
            index: 2,
            label: "n3",
            value: -1.0
        })
    );
    assert_eq!(
        model.checked_jacobians(&trim.x, &u),
        Err(InputError::NegativeRotorSpeed {
            index: 2,
            label: "n3",
            value: -1.0
        })
    );
    u[2] = 0.0;
    assert!(
        model.checked_dynamics(&trim.x, &u).is_ok(),
        "a stopped rotor is valid"
    );
    u[3] = f64::NAN;
    assert!(matches!(
        model.checked_dynamics(&trim.x, &u),
        Err(InputError::InputNotFinite {
            index: 3,
            label: "n4",
            ..
        })
    ));

    for theta in [
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_2,
        3.0 * std::f64::consts::FRAC_PI_2,
    ] {
        let mut x = trim.x;
        x[state::THETA] = theta;
        assert_eq!(
            model.checked_dynamics(&x, &trim.u),
            Err(InputError::SingularAttitude { theta }),
            "theta = {theta}"
        );
        assert_eq!(
            model.checked_jacobians(&x, &trim.u),
            Err(InputError::SingularAttitude { theta })
        );
    }
    let mut x = trim.x;
    x[state::THETA] = 1.5; // steep but defined
    assert!(model.checked_dynamics(&x, &trim.u).is_ok());

    let rigid = RigidBody::new(RigidBodyParams::default()).expect("valid");
    let w = [-10.0, 5.0, -30.0, -1.0, 0.5, -0.2];
    assert_eq!(
        rigid.checked_dynamics(&[0.0; 12], &w),
        Ok(rigid.dynamics(&[0.0; 12], &w)),
        "negative forces are valid"
    );
    let mut x = [0.0; 12];
    x[state::THETA] = std::f64::consts::FRAC_PI_2;
    assert_eq!(
        rigid.checked_dynamics(&x, &w),
        Err(InputError::SingularAttitude {
            theta: std::f64::consts::FRAC_PI_2
        })
    );
    let mut w_bad = w;
    w_bad[wrench::N] = f64::NEG_INFINITY;
    assert!(matches!(
        rigid.checked_jacobians(&[0.0; 12], &w_bad),
        Err(InputError::InputNotFinite {
            index: 5,
            label: "N",
            ..
        })
    ));
    x[state::THETA] = 0.0;
    x[state::P_N] = f64::NAN;
    assert!(matches!(
        RigidBody::check(&x, &w),
        Err(InputError::StateNotFinite {
            index: 0,
            label: "p_n",
            ..
        })
    ));
}

#[test]
fn error_messages_name_the_culprit() {
    let message = with("rho", -1.0)
        .validate()
        .expect_err("rejected")
        .to_string();
    assert!(
        message.contains("rho") && message.contains("-1"),
        "{message}"
    );
    let message = with("Jxz", 1.0)
        .validate()
        .expect_err("rejected")
        .to_string();
    assert!(message.contains("positive definite"), "{message}");
    let model = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let trim = model.hover_trim();
    let mut u = trim.u;
    u[1] = -3.0;
    let message = model
        .checked_dynamics(&trim.x, &u)
        .expect_err("rejected")
        .to_string();
    assert!(
        message.contains("n2") && message.contains("-3"),
        "{message}"
    );
    let mut x = trim.x;
    x[state::THETA] = std::f64::consts::FRAC_PI_2;
    let message = model
        .checked_dynamics(&x, &trim.u)
        .expect_err("rejected")
        .to_string();
    assert!(message.contains("gimbal lock"), "{message}");
}
