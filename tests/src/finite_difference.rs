//! Central finite differences of a function of a fixed-size array.

use nalgebra::SMatrix;

/// The Jacobian `d f / d x` (`M x N`) by central differences,
/// `(f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j)`, with the step
/// `h_j = rel_step * max(1, |x_j|)`. The step is rounded so that `x_j + h_j`
/// and `x_j - h_j` are exactly representable distances from `x_j`.
pub fn central_difference<const N: usize, const M: usize>(
    f: impl Fn(&[f64; N]) -> [f64; M],
    x: &[f64; N],
    rel_step: f64,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let h = rel_step * x[j].abs().max(1.0);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_known_function() {
        let f = |x: &[f64; 2]| [x[0].sin() * x[1], x[1] * x[1] * 3.0];
        let x = [0.7, -1.3];
        let jac = central_difference(f, &x, 1e-6);
        let exact = SMatrix::<f64, 2, 2>::new(0.7_f64.cos() * -1.3, 0.7_f64.sin(), 0.0, -7.8);
        assert!((jac - exact).abs().max() < 1e-8);
    }
}
