//! Readable numbers in messages.
//!
//! Rust's `Display` for `f64` never uses an exponent: `1e300` prints as 301
//! digits and `1e-300` as 302. Error messages wrap their numbers in [`Num`],
//! which prints those in scientific notation and the rest as `Display` does
//! (so `10`, `0.001` and `-0` read as before).

use core::fmt;

/// An `f64` that displays in scientific notation when its magnitude is below
/// `1e-4` or at least `1e16` (the range where `{:?}` switches too), otherwise
/// as `Display`. A precision (`{:.3}`) applies to either form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        if x.is_finite() && x != 0.0 && !(1e-4..1e16).contains(&magnitude) {
            match f.precision() {
                Some(p) => write!(f, "{x:.p$e}"),
                None => write!(f, "{x:e}"),
            }
        } else {
            fmt::Display::fmt(&x, f)
        }
    }
}

/// `[a, b, c]` of [`Num`]s, for vectors in messages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumList<'a>(pub &'a [f64]);

impl fmt::Display for NumList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("[")?;
        for (i, v) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            fmt::Display::fmt(&Num(*v), f)?;
        }
        f.write_str("]")
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::format;

    #[test]
    fn huge_and_tiny_numbers_use_an_exponent() {
        assert_eq!(format!("{}", Num(1e300)), "1e300");
        assert_eq!(format!("{}", Num(-1e100)), "-1e100");
        assert_eq!(format!("{}", Num(1e-300)), "1e-300");
        assert_eq!(format!("{}", Num(5e-324)), "5e-324");
        assert_eq!(format!("{:.3}", Num(1.23456e20)), "1.235e20");
        assert_eq!(
            format!("{}", NumList(&[0.0, 1e100, 2.5])),
            "[0, 1e100, 2.5]"
        );
    }

    #[test]
    fn ordinary_numbers_read_as_display() {
        for x in [
            0.0,
            -0.0,
            10.0,
            0.001,
            1e-4,
            123.25,
            1e15,
            f64::NAN,
            f64::INFINITY,
        ] {
            assert_eq!(format!("{}", Num(x)), format!("{x}"));
        }
        assert_eq!(format!("{:.3}", Num(0.5)), "0.500");
    }
}
