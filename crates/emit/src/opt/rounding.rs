//! The rounding analysis of a program evaluated in a narrower format: for
//! inputs given in `f64`, a bound on how far each output computed in that
//! format (the `f32` functions) is from the exact value of the same program
//! at the same inputs.
//!
//! A running error analysis (Wilkinson's, a posteriori): walking the
//! program in order, each node gets its value `v` (the `f64` evaluation,
//! whose own error is far below the narrow format's and is covered by
//! [`Rounding::margin`]) and a bound `e` on the distance of the narrow
//! computation from the exact value. With `u` the unit roundoff:
//!
//! - an input or a constant is rounded once: `e = u |v|`;
//! - `a ± b`: `e = e_a + e_b + u (|v| + e_a + e_b)`;
//! - `a * b`: `p = |a| e_b + |b| e_a + e_a e_b`, `e = p + u (|v| + p)`;
//! - `a / b` (and `1 / b`): `p = (e_a + |v| e_b) / (|b| - e_b)`, infinite
//!   when `|b| <= e_b` (the divisor may vanish), `e = p + u (|v| + p)`;
//! - `sqrt`: the propagated part `e_a / (sqrt(a - e_a) + sqrt(a))`, then
//!   one rounding (correctly rounded);
//! - `sin`, `cos` (Lipschitz 1), `tan` (`1 / cos^2` over the argument's
//!   interval), `atan2`, `hypot`, `fabs`, `sign`: their derivative's bound
//!   over the interval, plus the library's error, `library_ulps` ulp of
//!   the result (an ulp is at most `2 u |v|`).
//!
//! An operation without a rule here (`exp`, `pow`, ...) gives an infinite
//! bound, so no test can pass on a bound that was not derived. First order
//! in `u` with the second-order terms kept where they are products of
//! bounds; subnormal results are not modelled (the flight envelope keeps
//! every value normal in `f32`).

use crate::ir::Op;

use super::eval::eval_nodes;
use super::hoist::Split;
use super::ids::NodeMap;
use super::program::{Node, Program};

/// The narrow format and its library.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rounding {
    /// `u`: half the distance from 1 to the next number (`2^-24` for `f32`).
    pub unit_roundoff: f64,
    /// The largest error of the format's `sin`, `cos`, `tan`, `atan2`,
    /// `hypot`, in ulp of the result.
    pub library_ulps: f64,
    /// A factor on every bound, for the reference's own rounding (the
    /// `f64` values the analysis runs on) and the first-order terms.
    pub margin: f64,
}

impl Rounding {
    /// `f32`, with the library functions within 2 ulp (dronegen-sincos's
    /// `f32` pair is within 1; std's and libm's `tanf`, `atan2f`, `hypotf`
    /// within 2) and a margin of 1 %.
    pub const F32: Rounding = Rounding {
        unit_roundoff: 1.0 / 16_777_216.0,
        library_ulps: 2.0,
        margin: 1.01,
    };
}

/// The value of each output entry of `program` at `inputs` and the bound on
/// its narrow-format computation's error, where entry `k` of input `i` is
/// already off by at most `input_errors[i][k]` (for an input rounded from
/// `f64`, `u |x|`: see [`rounded_inputs`]).
///
/// # Panics
///
/// When an input or entry the program reads is not given (naming it).
#[must_use]
pub fn rounding_bounds(
    program: &Program,
    inputs: &[&[f64]],
    input_errors: &[&[f64]],
    rounding: Rounding,
) -> Vec<Vec<(f64, f64)>> {
    let values = eval_nodes(program, inputs);
    let errors = node_errors(program, &values, input_errors, rounding);
    program
        .outputs()
        .iter()
        .map(|entries| {
            entries
                .iter()
                .map(|&id| (values[id], errors[id] * rounding.margin))
                .collect()
        })
        .collect()
}

/// The errors of inputs rounded once from these `f64` values: `u |x|` each.
#[must_use]
pub fn rounded_inputs(inputs: &[&[f64]], rounding: Rounding) -> Vec<Vec<f64>> {
    inputs
        .iter()
        .map(|values| {
            values
                .iter()
                .map(|x| rounding.unit_roundoff * x.abs())
                .collect()
        })
        .collect()
}

impl Split {
    /// [`rounding_bounds`] of the split as the generated code runs it: the
    /// prepare part on the parameters (rounded from `f64`), its values kept
    /// in the narrow format, then the per-call part on the per-call inputs
    /// (rounded from `f64`) and those prepared values with their errors.
    /// `inputs` are the unsplit program's.
    ///
    /// # Panics
    ///
    /// As [`rounding_bounds`].
    #[must_use]
    pub fn rounding_bounds(&self, inputs: &[&[f64]], rounding: Rounding) -> Vec<Vec<(f64, f64)>> {
        let errors = rounded_inputs(inputs, rounding);
        let pick = |i: usize| -> (&[f64], &[f64]) {
            match (inputs.get(i), errors.get(i)) {
                (Some(values), Some(errors)) => (values, errors),
                _ => panic!(
                    "Split::rounding_bounds: parameter input {i} is not given ({} inputs)",
                    inputs.len()
                ),
            }
        };
        let (parameters, parameter_errors): (Vec<&[f64]>, Vec<&[f64]>) =
            self.parameter_inputs.iter().map(|&i| pick(i)).unzip();
        let prepared = rounding_bounds(&self.prepare, &parameters, &parameter_errors, rounding)
            .into_iter()
            .next()
            .unwrap_or_default();
        let (prepared_values, prepared_errors): (Vec<f64>, Vec<f64>) = prepared.into_iter().unzip();
        let mut all: Vec<&[f64]> = inputs.to_vec();
        let mut all_errors: Vec<&[f64]> = errors.iter().map(Vec::as_slice).collect();
        all.resize(self.prepared_input(), &[]);
        all_errors.resize(self.prepared_input(), &[]);
        all.push(&prepared_values);
        all_errors.push(&prepared_errors);
        rounding_bounds(&self.per_call, &all, &all_errors, rounding)
    }
}

/// The error bound of every node (before the margin).
fn node_errors(
    program: &Program,
    values: &NodeMap<f64>,
    input_errors: &[&[f64]],
    rounding: Rounding,
) -> NodeMap<f64> {
    let u = rounding.unit_roundoff;
    let library = |v: f64, propagated: f64| {
        propagated + rounding.library_ulps * 2.0 * u * (v.abs() + propagated)
    };
    let rounded = |v: f64, propagated: f64| propagated + u * (v.abs() + propagated);
    let mut errors: NodeMap<f64> = program.map(|_| 0.0);
    for (id, node) in program.nodes().iter_enumerated() {
        let v = values[id];
        let e = |other| errors[other];
        let x = |other| values[other];
        let error = match *node {
            Node::Input { input, index } => input_errors
                .get(input)
                .and_then(|errors| errors.get(index))
                .copied()
                .unwrap_or_else(|| {
                    panic!("rounding: node {id} reads entry {index} of input {input}, which has no error given")
                }),
            Node::Const(bits) => u * f64::from_bits(bits).abs(),
            Node::Add(a, b) | Node::Sub(a, b) => rounded(v, e(a) + e(b)),
            Node::Mul(a, b) => {
                rounded(v, x(a).abs() * e(b) + x(b).abs() * e(a) + e(a) * e(b))
            }
            Node::Div(a, b) => rounded(v, quotient(v, e(a), x(b), e(b))),
            Node::Recip(b) => rounded(v, quotient(v, 0.0, x(b), e(b))),
            Node::Neg(a) => e(a),
            Node::Sign(a) => {
                if x(a).abs() > e(a) {
                    0.0
                } else {
                    2.0
                }
            }
            Node::Sin(a) | Node::Cos(a) => library(v, e(a)),
            Node::Call1(op, a) => unary(op, v, x(a), e(a), u, &library),
            Node::Call2(op, a, b) => binary(op, v, (x(a), e(a)), (x(b), e(b)), &library),
        };
        errors[id] = if error.is_nan() { f64::INFINITY } else { error };
    }
    errors
}

/// The propagated error of `q = a / b` (`e_a`, `b`, `e_b`).
fn quotient(q: f64, e_a: f64, b: f64, e_b: f64) -> f64 {
    let room = b.abs() - e_b;
    if room > 0.0 {
        (e_a + q.abs() * e_b) / room
    } else {
        f64::INFINITY
    }
}

fn unary(op: Op, v: f64, a: f64, e_a: f64, u: f64, library: &impl Fn(f64, f64) -> f64) -> f64 {
    match op {
        Op::Sqrt => {
            let low = (a - e_a).max(0.0).sqrt();
            let propagated = if low + a.sqrt() > 0.0 {
                e_a / (low + a.max(0.0).sqrt())
            } else {
                e_a.sqrt()
            };
            propagated + u * (v.abs() + propagated)
        }
        Op::Fabs => e_a,
        Op::Tan => {
            // |d tan| = 1 / cos^2, largest at the interval's end nearest a
            // pole; a pole inside gives no bound.
            let (lo, hi) = (a - e_a, a + e_a);
            let half_pi = core::f64::consts::FRAC_PI_2;
            let pole = ((lo - half_pi) / core::f64::consts::PI).ceil();
            if pole * core::f64::consts::PI + half_pi <= hi {
                return f64::INFINITY;
            }
            let slope = 1.0 / lo.cos().powi(2).min(hi.cos().powi(2));
            library(v, slope * e_a)
        }
        _ => f64::INFINITY,
    }
}

fn binary(
    op: Op,
    v: f64,
    (a, e_a): (f64, f64),
    (b, e_b): (f64, f64),
    library: &impl Fn(f64, f64) -> f64,
) -> f64 {
    match op {
        // |grad hypot| = 1.
        Op::Hypot => library(v, e_a + e_b),
        Op::Atan2 => {
            // atan2(y, x): |d| <= (|x| e_y + |y| e_x) / r^2, with r the
            // smallest radius the perturbed point can have.
            let r = a.hypot(b) - e_a.hypot(e_b);
            if r > 0.0 {
                library(0.0, (b.abs() * e_a + a.abs() * e_b + e_a * e_b) / (r * r))
                    + library(v, 0.0)
            } else {
                f64::INFINITY
            }
        }
        Op::Copysign => e_a,
        Op::Fmin | Op::Fmax => e_a.max(e_b),
        _ => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    /// A sum of nearly opposite terms: the bound is relative to the terms,
    /// not to the small result, and the `f32` evaluation is within it.
    #[test]
    fn cancellation_is_bounded_by_the_terms() {
        let program = Notation::new("(a b)").program("(- (* a b) 1.0)");
        let inputs: [&[f64]; 1] = [&[1.000_000_1, 0.999_999_95]];
        let bounds = rounding_bounds(
            &program,
            &inputs,
            &[&rounded_inputs(&inputs, Rounding::F32)[0]],
            Rounding::F32,
        );
        let (value, bound) = bounds[0][0];
        #[allow(clippy::cast_possible_truncation)]
        let narrow = f64::from((1.000_000_1_f64 as f32) * (0.999_999_95_f64 as f32) - 1.0);
        assert!((narrow - value).abs() <= bound, "{narrow} {value} {bound}");
        // About 3 u of the product's magnitude, not of the result's.
        assert!(bound > 1e-7 && bound < 3e-7, "{bound}");
    }

    #[test]
    fn a_divisor_that_may_vanish_has_no_bound() {
        let program = Notation::new("(a)").program("(/ 1.0 a)");
        let bounds = rounding_bounds(&program, &[&[1e-300]], &[&[1.0]], Rounding::F32);
        assert_eq!(bounds[0][0].1, f64::INFINITY);
    }

    #[test]
    fn an_operation_without_a_rule_has_no_bound() {
        let program = Notation::new("(a)").program("(exp a)");
        let bounds = rounding_bounds(&program, &[&[1.0]], &[&[0.0]], Rounding::F32);
        assert_eq!(bounds[0][0].1, f64::INFINITY);
    }
}
