//! The term scale of an IR function's outputs: for each entry, the size of
//! the terms it is summed from, the measure every numeric comparison of the
//! tests is relative to ([`crate::compare`]).
//!
//! A computed entry is a sum (of products, quotients, sines, ...) of terms.
//! Its rounding error is bounded by a small multiple of `eps` times the size
//! of those terms, not times the result: where the terms nearly cancel, the
//! result is small and its error is not. The term scale `S` is computed
//! alongside the value by one walk over the IR's instruction list (running
//! error analysis, Higham, "Accuracy and Stability of Numerical Algorithms",
//! section 3.3), each value `v` carrying a magnitude `m >= |v|`:
//!
//! - an input or a constant `c`: `|c|`;
//! - `a + b`, `a - b`: `m_a + m_b`; `-a`, `|a|`: `m_a`; `2 a`: `2 m_a`;
//! - `a * b`: `m_a * m_b`; `a^2`: `m_a^2` (the terms of `a` and `b`
//!   multiplied out);
//! - `a / b`: `m_a / |b| + |a| m_b / b^2`; `1 / b`: `m_b / b^2` (the
//!   sensitivity of the quotient to perturbations of size `m` of its
//!   operands);
//! - a function `g(a)` (`sin`, `cos`, `tan`, `sqrt`, ...): `|g(a)| + |g'(a)| m_a`,
//!   its own rounding plus the propagated one; `atan2` and `hypot` alike
//!   with both partial derivatives.
//!
//! By induction over the instructions, a perturbation of every input and
//! every intermediate result by a relative `delta` moves an entry by at
//! most about `depth * delta * S` (`depth` the longest chain of operations
//! to it): this bounds the rounding error of any evaluation of the same
//! terms, whatever the order of its sums, so it bounds the generated
//! code's and the independent oracle's alike (the oracle writes the terms
//! of `docs/model.md`, as the derivation does). Inputs count with `|x|`,
//! so rounding the inputs of an intermediate quantity (a parameter product
//! formed once, an angle's sine) is covered too.

use dronegen_emit::Ir;
use dronegen_emit::ir::{Function, Instruction, Op, Output};

/// One function of a committed IR file, loaded once, to evaluate with term
/// scales and to label its outputs' entries.
pub struct ScaledFunction {
    ir: Ir,
    index: usize,
}

impl ScaledFunction {
    /// Function `function` of model `model` (`generated/ir/MODEL.json`).
    ///
    /// # Panics
    /// If the file is missing or invalid, or has no such function.
    #[must_use]
    pub fn load(model: &str, function: &str) -> Self {
        let ir = crate::ir::load(model);
        let index = ir
            .functions()
            .iter()
            .position(|f| f.name() == function)
            .unwrap_or_else(|| panic!("{}: no function `{function}`", ir.file()));
        Self { ir, index }
    }

    /// The IR function.
    #[must_use]
    pub fn function(&self) -> &Function {
        &self.ir.functions()[self.index]
    }

    /// `MODEL::FUNCTION`, the generated function's path.
    #[must_use]
    pub fn name(&self) -> String {
        format!("{}::{}", self.ir.model(), self.function().name())
    }

    /// Output number `index`.
    #[must_use]
    pub fn output(&self, index: usize) -> &Output {
        &self.function().outputs()[index]
    }

    /// [`evaluate`] of this function.
    #[must_use]
    pub fn evaluate(&self, inputs: &[&[f64]]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        evaluate(self.function(), inputs)
    }

    /// The term scales of [`evaluate`] only.
    #[must_use]
    pub fn scales(&self, inputs: &[&[f64]]) -> Vec<Vec<f64>> {
        evaluate(self.function(), inputs).1
    }
}

/// The value and term scale of every output of `function` at `inputs` (one
/// slice per input, in order), each output dense and column-major like the
/// generated arrays: `(values, scales)`, zero where the IR has no structural
/// non-zero (a structural zero has no terms).
///
/// # Panics
/// If `inputs` do not fit the function, or the function uses an op this
/// measure does not know (named).
#[must_use]
pub fn evaluate(function: &Function, inputs: &[&[f64]]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    assert_eq!(
        inputs.len(),
        function.inputs().len(),
        "`{}` takes {} inputs",
        function.name(),
        function.inputs().len()
    );
    for (input, values) in function.inputs().iter().zip(inputs) {
        assert_eq!(
            values.len(),
            input.len(),
            "`{}`: input `{}` has {} entries",
            function.name(),
            input.name(),
            input.len()
        );
    }
    let mut value = Vec::with_capacity(function.instructions().len());
    let mut scale = Vec::with_capacity(function.instructions().len());
    for instruction in function.instructions() {
        let (v, m) = match instruction {
            Instruction::Input { input, index } => {
                let v = inputs[*input][*index];
                (v, v.abs())
            }
            Instruction::Const { bits } => {
                let v = f64::from_bits(*bits);
                (v, v.abs())
            }
            Instruction::Apply { op, args } => {
                let a = args.first().map_or((0.0, 0.0), |&i| (value[i], scale[i]));
                let b = args.get(1).map_or((0.0, 0.0), |&i| (value[i], scale[i]));
                apply(*op, a, b, function.name())
            }
        };
        value.push(v);
        scale.push(m);
    }
    let dense = |of: &[f64]| -> Vec<Vec<f64>> {
        function
            .outputs()
            .iter()
            .map(|output| {
                let mut dense = vec![0.0; output.len()];
                for nz in output.nonzeros() {
                    dense[nz.row + nz.col * output.rows()] = of[nz.value];
                }
                dense
            })
            .collect()
    };
    (dense(&value), dense(&scale))
}

/// The value and the magnitude of `op` on `(value, magnitude)` operands.
fn apply(op: Op, (a, ma): (f64, f64), (b, mb): (f64, f64), function: &str) -> (f64, f64) {
    // A function g of one operand: its own rounding plus the propagated one.
    let unary = |v: f64, slope: f64| (v, v.abs() + slope.abs() * ma);
    match op {
        Op::Add => (a + b, ma + mb),
        Op::Sub => (a - b, ma + mb),
        Op::Mul => (a * b, ma * mb),
        Op::Div => (a / b, ma / b.abs() + a.abs() * mb / (b * b)),
        Op::Neg => (-a, ma),
        Op::Fabs => (a.abs(), ma),
        Op::Twice => (2.0 * a, 2.0 * ma),
        Op::Sq => (a * a, ma * ma),
        Op::Inv => (1.0 / a, ma / (a * a)),
        Op::Sin => unary(a.sin(), a.cos()),
        Op::Cos => unary(a.cos(), a.sin()),
        Op::Tan => {
            let t = a.tan();
            unary(t, 1.0 + t * t)
        }
        Op::Sqrt => {
            let r = a.sqrt();
            if r > 0.0 {
                unary(r, 0.5 / r)
            } else {
                // At 0 the slope is infinite; sqrt(m_a) bounds the move.
                (r, ma.sqrt())
            }
        }
        Op::Exp => {
            let e = a.exp();
            unary(e, e)
        }
        Op::Atan2 | Op::Hypot => {
            let r2 = a * a + b * b;
            let v = if op == Op::Atan2 {
                a.atan2(b)
            } else {
                a.hypot(b)
            };
            let propagated = if r2 > 0.0 {
                if op == Op::Atan2 {
                    (b.abs() * ma + a.abs() * mb) / r2
                } else {
                    (a.abs() * ma + b.abs() * mb) / r2.sqrt()
                }
            } else {
                ma + mb
            };
            (v, v.abs() + propagated)
        }
        other => panic!("`{function}`: no term scale for op `{other}`"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir;

    #[test]
    fn values_are_the_evaluators_and_scales_bound_them() {
        let model = ir::load("quadrotor");
        let f = ir::function(&model, "dynamics_and_jacobians");
        let x = [
            1.0, -2.0, 3.0, 0.3, -0.2, 1.0, 2.0, -1.0, 0.5, 0.1, -0.3, 0.2,
        ];
        let u = [70.0, 71.0, 73.0, 72.0];
        let p = drone_dynamics::QuadrotorParams::default().to_array();
        let (values, scales) = evaluate(f, &[&x, &u, &p]);
        let reference = dronegen_emit::evaluate(f, &[&x, &u, &p]).expect("fits");
        for ((v, s), r) in values.iter().zip(&scales).zip(&reference) {
            for ((v, s), r) in v.iter().zip(s).zip(r) {
                assert!((v - r).abs() <= 1e-12 * s, "{v} vs {r}");
                assert!(*s >= v.abs(), "scale {s} below |value| {v}");
            }
        }
    }

    #[test]
    fn a_cancelling_sum_keeps_the_size_of_its_terms() {
        let (v, m) = apply(Op::Sub, (1.0, 1.0), (1.0 - 1e-12, 1.0), "t");
        assert!(v.abs() < 1e-11 && m == 2.0);
        let (q, m) = apply(Op::Div, (1.0, 1.0), (4.0, 4.0), "t");
        assert_eq!((q, m), (0.25, 0.5));
    }
}
