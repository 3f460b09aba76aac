//! The accuracy budget of the optimizer: what each rounding-changing pass
//! may change, and by how much. This is the one statement of it; the passes
//! and the bound that checks them (`enclose`, compiled with the `verify`
//! feature and in the crate's tests) link here.
//!
//! # Exact passes
//!
//! With [`super::Options::exact`] (no reciprocals, no `tan` rewrite, no
//! reassociation, no common factors) the optimized split computes exactly
//! the unoptimized program's bits: clean-up, negations, hoisting and the
//! schedule only rewrite exactly. A NaN may come out as another NaN: the
//! sign and payload of a NaN are unspecified in Rust, so `copysign(a, NaN)`
//! is `±|a|`.
//!
//! # Rounding-changing sites
//!
//! With the default options four kinds of sites change rounding, locally,
//! relative to the exact value of the site (`u = 2^-53`, [`UNIT_ROUNDOFF`];
//! one ulp of `x` is between `u|x|` and `2u|x|`), or for sums relative to
//! the magnitudes of their operands:
//!
//! - **a division** `a / d` computed as `a * (1 / d)`
//!   ([`super::reciprocals`]): the reference `fl(a / d)` is within `u` of
//!   the exact quotient and `fl(a * fl(1 / d))` within `2u + u^2`, so under
//!   3 ulp apart; the budget is [`DIVISION_BUDGET`] `= 4u` around the
//!   reference. Only while `1 / d` is a normal number: for `|d|` outside
//!   `[2^-1021, 2^1021]` the bound says nothing downstream ("anything, NaN
//!   included"), as `1e-310 / 1e-310 = 1` but `1e-310 * (1 / 1e-310) = inf`;
//!   a constant divisor of that kind stays a division. Division by an exact
//!   zero or infinity is exact (`a * (1 / ±0)` is `a / ±0`, bit for bit).
//! - **a tangent** `tan(a)` computed as `sin(a) / cos(a)` or
//!   `sin(a) * (1 / cos(a))` ([`super::tan_to_sin_cos`]): with `sin`, `cos`
//!   and `tan` within 1 ulp (`2u` relative) of the exact values, as glibc's,
//!   musl's and `libm`'s are, the quotient is within
//!   `(1 + 2u)(1 + u)^2 / (1 - 2u) - 1 ~ 6u` of the exact tangent, which is
//!   within `2u` of the reference: the budget is [`TANGENT_BUDGET`] `= 10u`
//!   (with margin for the `u^2` terms).
//! - **a product** regrouped ([`super::reassociate_products`], and the
//!   divisions and tangents that became products): each multiplication of a
//!   product tree of `n` factors is one of its `n - 1` roundings whatever
//!   the order, so a regrouped tree is within `(n - 1) u` of the exact
//!   product like the reference, within `2 (n - 1) u` of the reference;
//!   [`PRODUCT_BUDGET`] `= 3u` per multiplication of the reference (and per
//!   division and tangent, on top of their own budgets) covers that and the
//!   inward rounding of interval corners. Only while no partial product can
//!   overflow or underflow, whatever the order: every partial product of
//!   the factors below a multiplication is between the products of
//!   `min(1, |f|)` and of `max(1, |f|)` over its factors `f`, and those must
//!   be normal numbers (an exact zero counts as 1: it makes any product an
//!   exact zero); otherwise "anything".
//! - **a sum** whose terms are regrouped around a common factor
//!   ([`super::common_factors`], up to [`super::MAX_TERMS`] terms of up to
//!   8 factors): a sum of `T` terms is within `(T - 1) u` of the sum of its
//!   terms' magnitudes in any order, a product of `K` factors within
//!   `(K - 1) u` of itself, so the two evaluations differ by at most
//!   `2 (8 + 8) u` times the sum of the terms' magnitudes: [`SUM_BUDGET`]
//!   `= 32u` times the sum of the operands' magnitudes per addition and
//!   subtraction of the reference, absolutely (each term is an operand of
//!   one of them, so the budgets of a sum's additions add up to at least
//!   that; where the terms cancel, no relative bound holds). Only while
//!   those sums stay below `2^1000`; otherwise "anything".
//!
//! Each site also gets an absolute slack of a few `2^-1074` for results in
//! the subnormal range, where relative error bounds do not hold.
//!
//! # Downstream of a site
//!
//! Values computed from a site deviate by at most what interval arithmetic
//! on the unoptimized program propagates from it. A relative bound per
//! output cannot exist: `a / d - c` with `c` close to `a / d` turns a 1-ulp
//! change into any relative error. Where the reference value is NaN, or
//! where an interval rule cannot exclude it (a divisor interval holding
//! zero, `0 * inf`, ...), the optimized value may be NaN; elsewhere it must
//! not be. Infinite values are interval ends like any other. The bound
//! (`enclose`) computes this per output at given inputs, and its module doc
//! has the interval rules; the property tests (`opt::equivalence`), the
//! stress tests and the quadrotor test check the optimized values against
//! it.

/// `u`, the unit round-off of `f64`: `2^-53`.
pub const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// The relative budget of a division site, in units of [`UNIT_ROUNDOFF`].
pub const DIVISION_BUDGET: f64 = 4.0;

/// The relative budget of a tangent site, in units of [`UNIT_ROUNDOFF`].
pub const TANGENT_BUDGET: f64 = 10.0;

/// The relative budget of a multiplication (and, on top of their own, of
/// a division and a tangent) when products may be reassociated, in units of
/// [`UNIT_ROUNDOFF`].
pub const PRODUCT_BUDGET: f64 = 3.0;

/// The relative budget of a sum whose terms may be regrouped, in units of
/// [`UNIT_ROUNDOFF`] times the sum of its operands' magnitudes:
/// `2 (MAX_TERMS + MAX_FACTORS)` (see [`super::common_factors`]).
pub const SUM_BUDGET: f64 = 32.0;

/// Which sites may change rounding, and by how much.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Relative budget of each division, in units of `u`; zero: divisions
    /// are computed as the reference computes them.
    pub division: f64,
    /// Relative budget of each `tan`, in units of `u`; zero: as the
    /// reference.
    pub tangent: f64,
    /// Relative budget of each multiplication (and of each division and
    /// tangent on top of theirs), in units of `u`, with the factor range
    /// checked; zero: products are computed in the reference's order.
    pub product: f64,
    /// Budget of each addition and subtraction, in units of `u` times the
    /// sum of its operands' magnitudes; zero: sums are computed in the
    /// reference's order.
    pub sum: f64,
}

impl Budget {
    /// No site changes rounding: everything exact.
    pub const EXACT: Budget = Budget {
        division: 0.0,
        tangent: 0.0,
        product: 0.0,
        sum: 0.0,
    };

    /// The budgets [`super::optimize`] with these options needs.
    #[must_use]
    pub fn of(options: &super::Options) -> Budget {
        Budget {
            division: if options.reciprocals {
                DIVISION_BUDGET
            } else {
                0.0
            },
            tangent: if options.tan_to_sin_cos {
                TANGENT_BUDGET
            } else {
                0.0
            },
            // Taking a factor out of a sum regroups products too.
            product: if options.reassociate || options.common_factors {
                PRODUCT_BUDGET
            } else {
                0.0
            },
            sum: if options.common_factors {
                SUM_BUDGET
            } else {
                0.0
            },
        }
    }
}
