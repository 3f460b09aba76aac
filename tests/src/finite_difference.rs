//! Finite differences of a function of a fixed-size array: the central
//! difference (second order) and the five-point stencil (fourth order).

use nalgebra::SMatrix;

/// The step for entry `x_j`: `rel_step * max(1, |x_j|)`.
pub fn step(x_j: f64, rel_step: f64) -> f64 {
    rel_step * x_j.abs().max(1.0)
}

/// The Jacobian `d f / d x` (`M x N`) by central differences,
/// `(f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j)`, with the step
/// `h_j = rel_step * max(1, |x_j|)` ([`step`]). The quotient divides by the
/// distance between the two rounded points, not by `2 h_j`.
/// Truncation error about `h^2 |f'''| / 6`, round-off about `eps |f| / h`.
pub fn central_difference<const N: usize, const M: usize>(
    f: impl Fn(&[f64; N]) -> [f64; M],
    x: &[f64; N],
    rel_step: f64,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let h = step(x[j], rel_step);
        let mut plus = *x;
        let mut minus = *x;
        plus[j] = x[j] + h;
        minus[j] = x[j] - h;
        let actual_2h = plus[j] - minus[j];
        let fp = f(&plus);
        let fm = f(&minus);
        for i in 0..M {
            jac[(i, j)] = (fp[i] - fm[i]) / actual_2h;
        }
    }
    jac
}

/// The Jacobian `d f / d x` (`M x N`) by the five-point stencil
/// `(8 (f(x + h e_j) - f(x - h e_j)) - (f(x + 2 h e_j) - f(x - 2 h e_j))) / (12 h)`
/// with `h = h_j = rel_step * max(1, |x_j|)` ([`step`]). Truncation error
/// about `h^4 |f^(5)| / 30`, round-off about `1.5 eps |f| / h`: with
/// `rel_step` near `1e-3` both are around `1e-12` of the function's scale.
pub fn five_point_difference<const N: usize, const M: usize>(
    f: impl Fn(&[f64; N]) -> [f64; M],
    x: &[f64; N],
    rel_step: f64,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let h = step(x[j], rel_step);
        let at = |multiple: f64| {
            let mut shifted = *x;
            shifted[j] = x[j] + multiple * h;
            f(&shifted)
        };
        let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
        for i in 0..M {
            jac[(i, j)] = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h);
        }
    }
    jac
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_known_function() {
        let f = |x: &[f64; 2]| [x[0].sin() * x[1], x[1] * x[1] * 3.0];
        let x = [0.7, -1.3];
        let exact = SMatrix::<f64, 2, 2>::new(0.7_f64.cos() * -1.3, 0.7_f64.sin(), 0.0, -7.8);
        let jac = central_difference(f, &x, 1e-6);
        assert!((jac - exact).abs().max() < 1e-8);
        let jac = five_point_difference(f, &x, 1e-3);
        assert!((jac - exact).abs().max() < 1e-11);
    }
}
