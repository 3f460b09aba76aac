//! The one place transcendental functions come from.
//!
//! Generated code calls `crate::math::sin(x)`, never `x.sin()`, so the same
//! code runs on `std` (the default) and on `no_std` targets with the `libm`
//! feature. When both features are on, `std` is used.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("drone-dynamics needs feature `std` (default) or `libm` for its math functions");

use super::scalar::{self, Real};

/// Defines each function twice: on `std` as the inherent method of the
/// scalar type, on `libm` as its function of the same name (`sinf` for `f32`).
macro_rules! math_functions {
    ($( $(#[$doc:meta])* $name:ident ( $($arg:ident),+ ) => $method:ident ;)*) => {
        $(
            $(#[$doc])*
            #[cfg(feature = "std")]
            #[inline]
            #[must_use]
            pub fn $name($($arg: Real),+) -> Real {
                math_functions!(@call $method $($arg),+)
            }

            $(#[$doc])*
            #[cfg(all(not(feature = "std"), feature = "libm"))]
            #[inline]
            #[must_use]
            pub fn $name($($arg: Real),+) -> Real {
                libm::Libm::<Real>::$name($($arg),+)
            }
        )*
    };
    (@call $method:ident $first:ident $(, $rest:ident)*) => {
        $first.$method($($rest),*)
    };
}

math_functions! {
    /// Square root.
    sqrt(x) => sqrt;
    /// Natural exponential.
    exp(x) => exp;
    /// Natural logarithm.
    log(x) => ln;
    /// Sine (radians).
    sin(x) => sin;
    /// Cosine (radians).
    cos(x) => cos;
    /// Tangent (radians).
    tan(x) => tan;
    /// Arcsine.
    asin(x) => asin;
    /// Arccosine.
    acos(x) => acos;
    /// Arctangent.
    atan(x) => atan;
    /// Hyperbolic sine.
    sinh(x) => sinh;
    /// Hyperbolic cosine.
    cosh(x) => cosh;
    /// Hyperbolic tangent.
    tanh(x) => tanh;
    /// Absolute value.
    fabs(x) => abs;
    /// Largest integer not above `x`.
    floor(x) => floor;
    /// Smallest integer not below `x`.
    ceil(x) => ceil;
    /// `x` raised to the real power `y`.
    pow(x, y) => powf;
    /// Four-quadrant arctangent of `y / x`.
    atan2(y, x) => atan2;
    /// Minimum of two numbers (the number if the other is NaN).
    fmin(x, y) => min;
    /// Maximum of two numbers (the number if the other is NaN).
    fmax(x, y) => max;
    /// Magnitude of `x` with the sign of `y`.
    copysign(x, y) => copysign;
    /// `sqrt(x^2 + y^2)` without undue overflow.
    hypot(x, y) => hypot;
}

/// Sine and cosine of `x` (radians), computed together: `dronegen-sincos`
/// (range reduction and minimax polynomials, within 1 ulp of std's, `libm`
/// beyond `|x| > 2^17`), the same bits on `std` and `no_std` builds.
#[inline]
#[must_use]
pub fn sin_cos(x: Real) -> (Real, Real) {
    scalar::sin_cos(x)
}

/// [`sin_cos`] of each lane of `x`, branch-free over the lanes (vectorised),
/// bit for bit [`sin_cos`] of each: what the generated code calls for the
/// attitude angles.
#[inline]
#[must_use]
pub fn sin_cos_lanes<const N: usize>(x: &[Real; N]) -> ([Real; N], [Real; N]) {
    scalar::sin_cos_lanes(x)
}

/// [`sin_cos_lanes`], always inlined into the caller (the same bits): what
/// the generated Jacobian functions and the lane-wise (batch) functions
/// call, where the call's boundary costs more than the inlined code
/// (`docs/performance.md`).
#[inline(always)]
#[must_use]
pub fn sin_cos_lanes_inlined<const N: usize>(x: &[Real; N]) -> ([Real; N], [Real; N]) {
    scalar::sin_cos_lanes_inlined(x)
}

/// Sign of `x`: `-1`, `0` or `1`; NaN for NaN.
#[inline]
#[must_use]
pub fn sign(x: Real) -> Real {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        // Zero keeps its sign of zero; NaN stays NaN.
        x
    }
}
