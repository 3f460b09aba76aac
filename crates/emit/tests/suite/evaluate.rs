//! The reference evaluator against numbers written out by hand.

use crate::common;

use common::example_ir;

#[test]
fn readme_example_computes_its_formula() {
    let ir = example_ir();
    let readme = ir.function("readme").unwrap();
    let (a, b) = (0.3_f64, -2.0_f64);
    let outputs = dronegen_emit::evaluate(readme, &[&[a, b]]).unwrap();
    assert_eq!(outputs, vec![vec![a.sin() * b, 2.0 * a, 3.0]]);
}

#[test]
fn every_op_computes_its_meaning() {
    let ir = example_ir();
    let all_ops = ir.function("all_ops").unwrap();
    let (p, q, r) = (0.7_f64, 1.3_f64, -0.4_f64);
    let outputs = dronegen_emit::evaluate(all_ops, &[&[p, q], &[123.0], &[r]]).unwrap();
    assert_eq!(outputs.len(), 2);
    let c = 0.1_f64;
    let expected_m: [f64; 40] = [
        p + q,
        p - q,
        p * c,
        p / q,
        -p,
        p * p,
        2.0 * p,
        1.0 / p,
        p.sqrt(),
        c.exp(),
        p.ln(),
        p.sin(),
        p.cos(),
        c.tan(),
        c.asin(),
        c.acos(),
        p.atan(),
        c.sinh(),
        c.cosh(),
        p.tanh(),
        p,    // fabs(-p)
        -1.0, // sign(-p)
        0.0,  // floor(0.7)
        1.0,  // ceil(0.7)
        p.powf(q),
        p * p, // constpow(p, 2)
        p.atan2(q),
        p,  // fmin(0.7, 1.3)
        q,  // fmax
        -p, // copysign(p, -p)
        p.powf(2.5),
        (p * p + r * r).sqrt(), // hypot
        -0.0,                   // sign(-0.0) keeps the zero's sign
        -1.0,
        1.0 / q, // constpow(q, -1)
        3.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    for (index, (got, want)) in outputs[0].iter().zip(expected_m).enumerate() {
        let close = (got - want).abs() <= 1e-15 * want.abs().max(1.0);
        assert!(close, "M flat index {index}: got {got}, want {want}");
    }
    assert_eq!(outputs[0][32].to_bits(), (-0.0_f64).to_bits());
    assert_eq!(outputs[1], vec![p * p * p, 0.0, q]);
}

#[test]
fn sign_follows_casadi() {
    // Output v[0] := sign(-x[0]) (instruction 26 is `sign(t9)`, t9 = -p).
    let ir =
        common::edited_ir(|v| v["functions"][1]["outputs"][1]["nonzeros"][0]["value"] = 26.into());
    let function = ir.function("all_ops").unwrap();
    for (p, want) in [(2.0, -1.0), (-3.0, 1.0), (0.0, -0.0), (-0.0, 0.0)] {
        let outputs = dronegen_emit::evaluate(function, &[&[p, 1.0], &[0.0], &[0.0]]).unwrap();
        assert_eq!(outputs[1][0].to_bits(), f64::to_bits(want), "sign(-{p})");
    }
    let outputs = dronegen_emit::evaluate(function, &[&[f64::NAN, 1.0], &[0.0], &[0.0]]).unwrap();
    assert!(outputs[1][0].is_nan());
}
