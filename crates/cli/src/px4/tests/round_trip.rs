//! Export, parse and apply: the parameters come back, and so does the text.

use super::fixtures::layout;
use crate::px4::export::to_px4;
use crate::px4::layout::{Positions, Px4Layout};
use crate::px4::params::parse;
use crate::px4::rules::apply;
use drone_dynamics::{HexXParams, OctaCoxParams, ParameterSet, QuadXParams, QuadrotorParams};

/// `to_px4` -> `parse` -> `apply` onto the defaults gives `params` back:
/// every parameter bit for bit but `CQ0`, which KM gives to a few ulps
/// (`CQ0 -> KM` rounds twice); exporting again writes the same text.
/// Applied onto `params` itself, nothing changes at all.
fn round_trip<P: ParameterSet>(params: P, layout: &Px4Layout) {
    let text = to_px4(&params, layout);
    let px4 = parse(&text, "export").expect("the export parses");
    let mut back = P::default();
    apply(&mut back, layout, &px4).expect("the export applies");
    for name in P::NAMES {
        let (got, want) = (back.get(name).unwrap(), params.get(name).unwrap());
        if *name == "CQ0" {
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want,
                "CQ0 {got} {want}"
            );
        } else {
            assert_eq!(got, want, "{}: {name}\n{text}", layout.model);
        }
    }
    back.validate().expect("valid");
    assert_eq!(to_px4(&back, layout), text);
    let mut same = params;
    apply(&mut same, layout, &px4).expect("the export applies");
    assert_eq!(same, params);
}

/// Every position scaled by 1.1, and CQ0 by 1.3.
fn modified<P: ParameterSet>(layout: &Px4Layout) -> P {
    let mut p = P::default();
    let mut scale = |name: &str, factor: f64| {
        let v = p.get(name).unwrap();
        p.set(name, v * factor).unwrap();
    };
    scale("CQ0", 1.3);
    match layout.positions {
        Positions::PerRotor => {
            for k in 1..=layout.rotor_count() {
                for axis in ["x", "y", "z"] {
                    scale(&format!("{axis}{k}"), 1.1);
                }
            }
        }
        Positions::Square { .. } => scale("l", 1.1),
    }
    assert_ne!(p, P::default());
    p.validate().expect("the modified parameters are valid");
    p
}

#[test]
fn round_trip_quad_x() {
    round_trip(QuadXParams::default(), &layout("quad_x"));
    round_trip(
        modified::<QuadXParams>(&layout("quad_x")),
        &layout("quad_x"),
    );
}

#[test]
fn round_trip_hex_x() {
    round_trip(HexXParams::default(), &layout("hex_x"));
    round_trip(modified::<HexXParams>(&layout("hex_x")), &layout("hex_x"));
}

#[test]
fn round_trip_octa_cox() {
    round_trip(OctaCoxParams::default(), &layout("octa_cox"));
    round_trip(
        modified::<OctaCoxParams>(&layout("octa_cox")),
        &layout("octa_cox"),
    );
}

#[test]
fn round_trip_quadrotor() {
    round_trip(QuadrotorParams::default(), &layout("quadrotor"));
    round_trip(
        modified::<QuadrotorParams>(&layout("quadrotor")),
        &layout("quadrotor"),
    );
}
