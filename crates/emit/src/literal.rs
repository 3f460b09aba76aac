//! Exact `f64` literals: the text that, compiled as Rust, has exactly the
//! given bits.

use std::f64::consts;

/// The constants of `core::f64::consts`, written by name when a constant has
/// exactly their bits (more readable, and clippy's `approx_constant` stays
/// quiet).
const NAMED: &[(&str, f64)] = &[
    ("PI", consts::PI),
    ("TAU", consts::TAU),
    ("E", consts::E),
    ("FRAC_PI_2", consts::FRAC_PI_2),
    ("FRAC_PI_3", consts::FRAC_PI_3),
    ("FRAC_PI_4", consts::FRAC_PI_4),
    ("FRAC_PI_6", consts::FRAC_PI_6),
    ("FRAC_PI_8", consts::FRAC_PI_8),
    ("FRAC_1_PI", consts::FRAC_1_PI),
    ("FRAC_2_PI", consts::FRAC_2_PI),
    ("FRAC_2_SQRT_PI", consts::FRAC_2_SQRT_PI),
    ("SQRT_2", consts::SQRT_2),
    ("FRAC_1_SQRT_2", consts::FRAC_1_SQRT_2),
    ("LN_2", consts::LN_2),
    ("LN_10", consts::LN_10),
    ("LOG2_E", consts::LOG2_E),
    ("LOG10_E", consts::LOG10_E),
    ("LOG2_10", consts::LOG2_10),
    ("LOG10_2", consts::LOG10_2),
];

/// The shortest decimal text that reads back as `value` (Rust's `{:?}`),
/// always with a `.` or an exponent; for human-readable listings. Non-finite
/// values print as `NaN`, `inf`, `-inf`.
#[must_use]
pub(crate) fn shortest(value: f64) -> String {
    format!("{value:?}")
}

/// A Rust expression of type `f64` whose value has exactly `bits`:
/// `0.5`, `-1.5`, `-0.0`, `1e-300`, `::core::f64::consts::PI`, `f64::NAN`,
/// `f64::INFINITY`, `f64::NEG_INFINITY`, or `f64::from_bits(0x...)` for a NaN
/// other than `f64::NAN`'s.
#[must_use]
pub(crate) fn rust_expr(bits: u64) -> String {
    let value = f64::from_bits(bits);
    if value.is_nan() {
        return if bits == f64::NAN.to_bits() {
            "f64::NAN".to_owned()
        } else {
            format!("f64::from_bits({})", hex_u64(bits))
        };
    }
    if value.is_infinite() {
        return if value > 0.0 {
            "f64::INFINITY".to_owned()
        } else {
            "f64::NEG_INFINITY".to_owned()
        };
    }
    let sign = if value.is_sign_negative() { "-" } else { "" };
    let magnitude = value.abs();
    if let Some((name, _)) = NAMED
        .iter()
        .find(|(_, c)| c.to_bits() == magnitude.to_bits())
    {
        return format!("{sign}::core::f64::consts::{name}");
    }
    // `{:?}` is the shortest round-trip form and always has a `.` or an `e`,
    // so the literal is an f64 literal; the sign is a negation, which keeps
    // -0.0 negative.
    format!("{sign}{magnitude:?}")
}

/// The constants of `core::f32::consts` that [`rust_expr_f32`] writes by name.
const NAMED_F32: &[(&str, f32)] = &[
    ("PI", core::f32::consts::PI),
    ("TAU", core::f32::consts::TAU),
    ("E", core::f32::consts::E),
    ("FRAC_PI_2", core::f32::consts::FRAC_PI_2),
    ("FRAC_PI_3", core::f32::consts::FRAC_PI_3),
    ("FRAC_PI_4", core::f32::consts::FRAC_PI_4),
    ("FRAC_PI_6", core::f32::consts::FRAC_PI_6),
    ("FRAC_PI_8", core::f32::consts::FRAC_PI_8),
    ("FRAC_1_PI", core::f32::consts::FRAC_1_PI),
    ("FRAC_2_PI", core::f32::consts::FRAC_2_PI),
    ("FRAC_2_SQRT_PI", core::f32::consts::FRAC_2_SQRT_PI),
    ("SQRT_2", core::f32::consts::SQRT_2),
    ("FRAC_1_SQRT_2", core::f32::consts::FRAC_1_SQRT_2),
    ("LN_2", core::f32::consts::LN_2),
    ("LN_10", core::f32::consts::LN_10),
    ("LOG2_E", core::f32::consts::LOG2_E),
    ("LOG10_E", core::f32::consts::LOG10_E),
    ("LOG2_10", core::f32::consts::LOG2_10),
    ("LOG10_2", core::f32::consts::LOG10_2),
];

/// [`rust_expr`] for `f32`: a Rust expression of type `f32` whose value has
/// exactly `bits` (`0.5`, `::core::f32::consts::PI`, `f32::NAN`,
/// `f32::from_bits(0x...)`, ...). The literal has no suffix: the generated
/// code's types make it `f32`.
#[must_use]
pub(crate) fn rust_expr_f32(bits: u32) -> String {
    let value = f32::from_bits(bits);
    if value.is_nan() {
        return if bits == f32::NAN.to_bits() {
            "f32::NAN".to_owned()
        } else {
            format!("f32::from_bits({})", hex_u32(bits))
        };
    }
    if value.is_infinite() {
        return if value > 0.0 {
            "f32::INFINITY".to_owned()
        } else {
            "f32::NEG_INFINITY".to_owned()
        };
    }
    let sign = if value.is_sign_negative() { "-" } else { "" };
    let magnitude = value.abs();
    if let Some((name, _)) = NAMED_F32
        .iter()
        .find(|(_, c)| c.to_bits() == magnitude.to_bits())
    {
        return format!("{sign}::core::f32::consts::{name}");
    }
    // The shortest text that reads back as this f32 (parsed as f32).
    format!("{sign}{magnitude:?}")
}

/// `0x` and the 8 hex digits of `bits` in groups of four.
#[must_use]
pub(crate) fn hex_u32(bits: u32) -> String {
    let digits = format!("{bits:08x}");
    format!("0x{}_{}", &digits[..4], &digits[4..])
}

/// `0x` and the 16 hex digits of `bits` in groups of four.
#[must_use]
pub(crate) fn hex_u64(bits: u64) -> String {
    let digits = format!("{bits:016x}");
    let groups: Vec<&str> = (0..4)
        .filter_map(|i| digits.get(4 * i..4 * i + 4))
        .collect();
    format!("0x{}", groups.join("_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the Rust compiler makes of the expressions, written out.
    #[test]
    fn literals_are_the_compilers_values() {
        let cases: &[(f64, &str)] = &[
            (0.5, "0.5"),
            (-1.5, "-1.5"),
            (-0.0, "-0.0"),
            (0.0, "0.0"),
            (3.0, "3.0"),
            (1e-300, "1e-300"),
            (1e300, "1e300"),
            (0.1, "0.1"),
            (1.0 / 3.0, "0.3333333333333333"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
            (consts::PI, "::core::f64::consts::PI"),
            (-consts::TAU, "-::core::f64::consts::TAU"),
            (f64::NAN, "f64::NAN"),
            (f64::INFINITY, "f64::INFINITY"),
            (f64::NEG_INFINITY, "f64::NEG_INFINITY"),
        ];
        for &(value, text) in cases {
            assert_eq!(rust_expr(value.to_bits()), text);
        }
        assert_eq!(
            rust_expr(0x7ff8_0000_0000_0001),
            "f64::from_bits(0x7ff8_0000_0000_0001)"
        );
    }

    /// Every finite literal text parses back (as Rust's own float parser
    /// does) to the same bits.
    #[test]
    fn finite_literals_round_trip() {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let value = f64::from_bits(state);
            if !value.is_finite() {
                continue;
            }
            let text = rust_expr(state);
            if text.contains("consts") {
                continue;
            }
            let (negative, digits) = match text.strip_prefix('-') {
                Some(rest) => (true, rest),
                None => (false, text.as_str()),
            };
            assert!(digits.contains('.') || digits.contains('e'), "{text}");
            let parsed: f64 = digits.parse().unwrap_or(f64::NAN);
            let parsed = if negative { -parsed } else { parsed };
            assert_eq!(parsed.to_bits(), state, "{text}");
        }
    }

    /// Every finite `f32` literal text parses back, as `f32`, to the same bits.
    #[test]
    fn finite_f32_literals_round_trip() {
        let mut state: u32 = 0x9e37_79b9;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            let value = f32::from_bits(state);
            if !value.is_finite() {
                continue;
            }
            let text = rust_expr_f32(state);
            if text.contains("consts") {
                continue;
            }
            let (negative, digits) = match text.strip_prefix('-') {
                Some(rest) => (true, rest),
                None => (false, text.as_str()),
            };
            assert!(digits.contains('.') || digits.contains('e'), "{text}");
            let parsed: f32 = digits.parse().unwrap_or(f32::NAN);
            let parsed = if negative { -parsed } else { parsed };
            assert_eq!(parsed.to_bits(), state, "{text}");
        }
        assert_eq!(
            rust_expr_f32(core::f32::consts::PI.to_bits()),
            "::core::f32::consts::PI"
        );
        assert_eq!(rust_expr_f32(f32::NAN.to_bits()), "f32::NAN");
        assert_eq!(rust_expr_f32((-0.0f32).to_bits()), "-0.0");
        assert_eq!(hex_u32(0x7fc0_0001), "0x7fc0_0001");
    }
}
