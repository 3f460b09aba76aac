//! What the oracle needs of a number, so that one hand-written model runs on
//! `f64` (values) and on [`Dual`](crate::dual::Dual) numbers (derivatives).
//!
//! Parameters stay `f64`: arithmetic with a plain `f64` is part of the
//! trait, so a constant never pays for a zero gradient.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real number type: field arithmetic (also with `f64`), `sin`, `cos`,
/// `tan`, `sqrt` and constants from `f64`.
pub trait Scalar:
    Copy
    + core::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The constant `value`.
    #[must_use]
    fn from_f64(value: f64) -> Self;
    /// Sine.
    #[must_use]
    fn sin(self) -> Self;
    /// Cosine.
    #[must_use]
    fn cos(self) -> Self;
    /// Tangent.
    #[must_use]
    fn tan(self) -> Self;
    /// Square root.
    #[must_use]
    fn sqrt(self) -> Self;
}

impl Scalar for f64 {
    #[inline]
    fn from_f64(value: f64) -> Self {
        value
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}
