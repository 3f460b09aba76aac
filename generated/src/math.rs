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

/// `N` calls' vectors of `M` entries, as the generated lane-wise functions
/// (`F_lanes`) read their inputs and write their results: lane `k` is call
/// `k`. Two layouts: an array of `N` vectors (`[[Real; M]; N]`, how a batch
/// of states is usually held), and entry-major [`Columns`] (`M` arrays of
/// `N` lanes), which the vectorised loop of `F_lanes` reads and writes with
/// contiguous loads and stores instead of gathering each entry from `N`
/// vectors. Both give every lane the same bits.
pub trait Lanes<const M: usize, const N: usize> {
    /// The vector of lane `lane`.
    fn lane(&self, lane: usize) -> [Real; M];
    /// Sets the vector of lane `lane`.
    fn set_lane(&mut self, lane: usize, values: [Real; M]);
}

impl<const M: usize, const N: usize> Lanes<M, N> for [[Real; M]; N] {
    #[inline(always)]
    fn lane(&self, lane: usize) -> [Real; M] {
        self[lane]
    }
    #[inline(always)]
    fn set_lane(&mut self, lane: usize, values: [Real; M]) {
        self[lane] = values;
    }
}

/// `N` vectors of `M` entries stored entry by entry: `self.0[i][k]` is
/// entry `i` of vector `k` (a structure of arrays of `N` lanes; a batch of
/// them is the chunked layout the `_columns` batch methods take).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Columns<const M: usize, const N: usize>(pub [[Real; N]; M]);

impl<const M: usize, const N: usize> Columns<M, N> {
    /// Every entry zero.
    pub const ZERO: Self = Self([[0.0; N]; M]);

    /// The `N` vectors `vectors` entry by entry.
    #[must_use]
    pub fn from_vectors(vectors: &[[Real; M]; N]) -> Self {
        Self(core::array::from_fn(|i| {
            core::array::from_fn(|k| vectors[k][i])
        }))
    }

    /// The `N` vectors, each as an array.
    #[must_use]
    pub fn to_vectors(&self) -> [[Real; M]; N] {
        core::array::from_fn(|k| self.lane(k))
    }
}

impl<const M: usize, const N: usize> Lanes<M, N> for Columns<M, N> {
    #[inline(always)]
    fn lane(&self, lane: usize) -> [Real; M] {
        core::array::from_fn(|i| self.0[i][lane])
    }
    #[inline(always)]
    fn set_lane(&mut self, lane: usize, values: [Real; M]) {
        for (column, value) in self.0.iter_mut().zip(values) {
            column[lane] = value;
        }
    }
}
