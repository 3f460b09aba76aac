//! Forward-mode dual numbers with a fixed-width gradient: the [`Scalar`] on
//! which the [`oracle`](crate::oracle) computes its own derivatives.
//!
//! `Dual<N>` carries a value and its derivatives with respect to `N` seeded
//! variables, so one evaluation of `f` gives all of its `N` directional
//! derivatives (vector forward mode). Operations with a plain `f64`
//! (parameters, constants) skip the gradient of the constant.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::scalar::Scalar;

/// A value and its gradient with respect to `N` variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub value: f64,
    /// `d value / d v_i` for the seeded variables `v_0..v_N`.
    pub grad: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant: zero gradient.
    #[must_use]
    pub const fn constant(value: f64) -> Self {
        Self {
            value,
            grad: [0.0; N],
        }
    }

    /// The seeded variable `v_index` at `value`: gradient `e_index`.
    ///
    /// # Panics
    /// When `index >= N`.
    #[must_use]
    pub fn variable(value: f64, index: usize) -> Self {
        let mut grad = [0.0; N];
        grad[index] = 1.0;
        Self { value, grad }
    }

    /// `self` with value `value` and gradient `slope * self.grad` (chain rule).
    #[inline]
    fn chain(self, value: f64, slope: f64) -> Self {
        Self {
            value,
            grad: self.grad.map(|g| slope * g),
        }
    }

    /// `value` with gradient `a * self.grad + b * other.grad`.
    #[inline]
    fn combine(self, a: f64, other: Self, b: f64, value: f64) -> Self {
        let mut grad = [0.0; N];
        for ((out, x), y) in grad.iter_mut().zip(self.grad).zip(other.grad) {
            *out = a * x + b * y;
        }
        Self { value, grad }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        let mut grad = self.grad;
        for (out, y) in grad.iter_mut().zip(rhs.grad) {
            *out += y;
        }
        Self {
            value: self.value + rhs.value,
            grad,
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        let mut grad = self.grad;
        for (out, y) in grad.iter_mut().zip(rhs.grad) {
            *out -= y;
        }
        Self {
            value: self.value - rhs.value,
            grad,
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.combine(rhs.value, rhs, self.value, self.value * rhs.value)
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, rhs: Self) -> Self {
        // (a/b)' = (a' - (a/b) b') / b
        let inv = 1.0 / rhs.value;
        let quotient = self.value * inv;
        self.combine(inv, rhs, -quotient * inv, quotient)
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            value: -self.value,
            grad: self.grad.map(|g| -g),
        }
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: f64) -> Self {
        Self {
            value: self.value + rhs,
            ..self
        }
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: f64) -> Self {
        Self {
            value: self.value - rhs,
            ..self
        }
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, rhs: f64) -> Self {
        self.chain(self.value * rhs, rhs)
    }
}

impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, rhs: f64) -> Self {
        self.chain(self.value / rhs, 1.0 / rhs)
    }
}

impl<const N: usize> Scalar for Dual<N> {
    #[inline]
    fn from_f64(value: f64) -> Self {
        Self::constant(value)
    }
    #[inline]
    fn sin(self) -> Self {
        self.chain(self.value.sin(), self.value.cos())
    }
    #[inline]
    fn cos(self) -> Self {
        self.chain(self.value.cos(), -self.value.sin())
    }
    #[inline]
    fn tan(self) -> Self {
        let tan = self.value.tan();
        self.chain(tan, 1.0 + tan * tan)
    }
    #[inline]
    fn sqrt(self) -> Self {
        let root = self.value.sqrt();
        self.chain(root, 0.5 / root)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-14 * b.abs().max(1.0)
    }

    #[test]
    fn derivatives_of_each_operation() {
        let (x, y) = (0.7, -1.3);
        let dx = Dual::<2>::variable(x, 0);
        let dy = Dual::<2>::variable(y, 1);
        let check = |d: Dual<2>, value: f64, grad: [f64; 2]| {
            assert!(close(d.value, value), "{} vs {value}", d.value);
            assert!(
                close(d.grad[0], grad[0]) && close(d.grad[1], grad[1]),
                "{:?} vs {grad:?}",
                d.grad
            );
        };
        check(dx + dy, x + y, [1.0, 1.0]);
        check(dx - dy, x - y, [1.0, -1.0]);
        check(dx * dy, x * y, [y, x]);
        check(dx / dy, x / y, [1.0 / y, -x / (y * y)]);
        check(-dx, -x, [-1.0, 0.0]);
        check(dx + 2.0, x + 2.0, [1.0, 0.0]);
        check(dx - 2.0, x - 2.0, [1.0, 0.0]);
        check(dy * 3.0, y * 3.0, [0.0, 3.0]);
        check(dy / 4.0, y / 4.0, [0.0, 0.25]);
        check(dx.sin(), x.sin(), [x.cos(), 0.0]);
        check(dx.cos(), x.cos(), [-x.sin(), 0.0]);
        check(dx.tan(), x.tan(), [1.0 / (x.cos() * x.cos()), 0.0]);
        check(dx.sqrt(), x.sqrt(), [0.5 / x.sqrt(), 0.0]);
        check(Dual::constant(5.0), 5.0, [0.0, 0.0]);
        check(Dual::from_f64(5.0), 5.0, [0.0, 0.0]);
    }
}
