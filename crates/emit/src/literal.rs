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

/// What a float literal is, whatever its type.
struct Parts {
    /// `f64` or `f32`.
    ty: &'static str,
    /// For a NaN, whether it is the type's `NAN`.
    nan: Option<bool>,
    infinite: bool,
    negative: bool,
    /// The `core::{ty}::consts` name of the magnitude, if it has one.
    name: Option<&'static str>,
    /// The shortest round-trip text of the magnitude (`{:?}`).
    magnitude: String,
    /// The bits as a hex literal.
    hex: String,
}

impl Parts {
    fn expr(self) -> String {
        let ty = self.ty;
        if let Some(default) = self.nan {
            return if default {
                format!("{ty}::NAN")
            } else {
                format!("{ty}::from_bits({})", self.hex)
            };
        }
        if self.infinite {
            return if self.negative {
                format!("{ty}::NEG_INFINITY")
            } else {
                format!("{ty}::INFINITY")
            };
        }
        let sign = if self.negative { "-" } else { "" };
        if let Some(name) = self.name {
            return format!("{sign}::core::{ty}::consts::{name}");
        }
        // `{:?}` is the shortest round-trip form and always has a `.` or an
        // `e`, so the literal is a float literal (of the type the generated
        // code gives it); the sign is a negation, which keeps -0.0 negative.
        format!("{sign}{}", self.magnitude)
    }
}

/// A Rust expression of type `f64` whose value has exactly `bits`:
/// `0.5`, `-1.5`, `-0.0`, `1e-300`, `::core::f64::consts::PI`, `f64::NAN`,
/// `f64::INFINITY`, `f64::NEG_INFINITY`, or `f64::from_bits(0x...)` for a NaN
/// other than `f64::NAN`'s.
#[must_use]
pub(crate) fn rust_expr(bits: u64) -> String {
    let value = f64::from_bits(bits);
    let magnitude = value.abs();
    Parts {
        ty: "f64",
        nan: value.is_nan().then(|| bits == f64::NAN.to_bits()),
        infinite: value.is_infinite(),
        negative: value.is_sign_negative(),
        name: NAMED
            .iter()
            .find(|(_, c)| c.to_bits() == magnitude.to_bits())
            .map(|(name, _)| *name),
        magnitude: format!("{magnitude:?}"),
        hex: hex_u64(bits),
    }
    .expr()
}

/// [`rust_expr`] for `f32`: a Rust expression of type `f32` whose value has
/// exactly `bits` (`0.5`, `::core::f32::consts::PI`, `f32::NAN`,
/// `f32::from_bits(0x...)`, ...). The named constants are those of
/// `core::f64::consts` rounded to `f32` (which `core::f32::consts` are; the
/// literal test of each emitted file checks the bits).
#[must_use]
pub(crate) fn rust_expr_f32(bits: u32) -> String {
    let value = f32::from_bits(bits);
    let magnitude = value.abs();
    #[allow(clippy::cast_possible_truncation)] // the f32 of each constant
    let name = NAMED
        .iter()
        .find(|(_, c)| (*c as f32).to_bits() == magnitude.to_bits())
        .map(|(name, _)| *name);
    Parts {
        ty: "f32",
        nan: value.is_nan().then(|| bits == f32::NAN.to_bits()),
        infinite: value.is_infinite(),
        negative: value.is_sign_negative(),
        name,
        magnitude: format!("{magnitude:?}"),
        hex: hex_u32(bits),
    }
    .expr()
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
            assert_reads_back(&rust_expr(state), state, |v: f64| v.to_bits());
        }
    }

    /// A literal's text (a named constant aside) is a float literal, and
    /// parses, as `T`, to `bits`.
    fn assert_reads_back<T, B>(text: &str, bits: B, to_bits: impl Fn(T) -> B)
    where
        T: core::str::FromStr + core::ops::Neg<Output = T>,
        B: PartialEq + core::fmt::Debug,
    {
        if text.contains("consts") {
            return;
        }
        let (negative, digits) = match text.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, text),
        };
        assert!(digits.contains('.') || digits.contains('e'), "{text}");
        let Ok(parsed) = digits.parse::<T>() else {
            panic!("{text} does not parse")
        };
        let parsed = if negative { -parsed } else { parsed };
        assert_eq!(to_bits(parsed), bits, "{text}");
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
            assert_reads_back(&rust_expr_f32(state), state, |v: f32| v.to_bits());
        }
        use core::f32::consts as c;
        for (value, name) in [
            (c::PI, "PI"),
            (c::TAU, "TAU"),
            (c::E, "E"),
            (c::SQRT_2, "SQRT_2"),
            (c::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
            (c::LN_10, "LN_10"),
            (c::LOG10_2, "LOG10_2"),
        ] {
            assert_eq!(
                rust_expr_f32(value.to_bits()),
                format!("::core::f32::consts::{name}")
            );
        }
        assert_eq!(rust_expr_f32(f32::NAN.to_bits()), "f32::NAN");
        assert_eq!(rust_expr_f32((-0.0f32).to_bits()), "-0.0");
        assert_eq!(hex_u32(0x7fc0_0001), "0x7fc0_0001");
    }
}
