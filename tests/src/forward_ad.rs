//! Jacobians by forward-mode automatic differentiation: one evaluation of a
//! state-space function `x_dot = f(x, u)` on [`Dual`] numbers seeded with
//! every state and every input.

use nalgebra::{SMatrix, SVector};

use crate::dual::Dual;

/// `(x_dot, A, B)` of `f` at `(x, u)`: `A = d(x_dot)/dx` (`NX x NX`) and
/// `B = d(x_dot)/du` (`NX x NU`), exact up to rounding. `N`, the width of
/// the dual numbers, is `NX + NU` (checked when this is compiled): variable
/// `j < NX` is `x_j`, variable `NX + k` is `u_k`.
pub fn linearize<const N: usize, const NX: usize, const NU: usize>(
    f: impl Fn(&[Dual<N>; NX], &[Dual<N>; NU]) -> [Dual<N>; NX],
    x: &[f64; NX],
    u: &[f64; NU],
) -> (SVector<f64, NX>, SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>) {
    const { assert!(N == NX + NU, "one dual variable per state and input") };
    let xd: [Dual<N>; NX] = core::array::from_fn(|j| Dual::variable(x[j], j));
    let ud: [Dual<N>; NU] = core::array::from_fn(|k| Dual::variable(u[k], NX + k));
    let xdot = f(&xd, &ud);
    let a = SMatrix::from_fn(|row, col| xdot[row].grad[col]);
    let b = SMatrix::from_fn(|row, col| xdot[row].grad[NX + col]);
    (SVector::from(xdot.map(|entry| entry.value)), a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Scalar;

    #[test]
    fn linear_and_nonlinear_terms() {
        // x_dot = [x1 * u0, sin(x0) + 2 u0]
        let f = |x: &[Dual<3>; 2], u: &[Dual<3>; 1]| [x[1] * u[0], x[0].sin() + u[0] * 2.0];
        let (xdot, a, b) = linearize(f, &[0.4, -1.5], &[3.0]);
        assert_eq!(xdot, SVector::from([-4.5, 0.4_f64.sin() + 6.0]));
        assert_eq!(a, SMatrix::<f64, 2, 2>::new(0.0, 3.0, 0.4_f64.cos(), 0.0));
        assert_eq!(b, SMatrix::<f64, 2, 1>::new(-1.5, 2.0));
    }
}
