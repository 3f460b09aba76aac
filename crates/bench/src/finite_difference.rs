//! `A` and `B` by central differences of the generated `f`: 2 * (12 + 4)
//! evaluations, the baseline a Jacobian generator has to beat.

use drone_dynamics::Quadrotor;

/// `cbrt(f64::EPSILON)`: the step that balances truncation (`h^2`) and
/// rounding (`eps / h`) errors of a central difference.
pub const RELATIVE_STEP: f64 = 6.055_454_452_393_343e-6;

/// Step for a variable at `value`: relative, but at least [`RELATIVE_STEP`].
#[inline]
fn step(value: f64) -> f64 {
    RELATIVE_STEP * value.abs().max(1.0)
}

/// Central difference of `f` along the variable `variable` of `point`, as a column.
#[inline]
fn central_column<const N: usize>(
    point: &[f64; N],
    variable: usize,
    f: impl Fn(&[f64; N]) -> [f64; 12],
) -> [f64; 12] {
    let h = step(point[variable]);
    let (mut plus, mut minus) = (*point, *point);
    plus[variable] += h;
    minus[variable] -= h;
    // The steps actually taken, after rounding of `point +- h`.
    let width = plus[variable] - minus[variable];
    let (f_plus, f_minus) = (f(&plus), f(&minus));
    std::array::from_fn(|row| (f_plus[row] - f_minus[row]) / width)
}

/// `(A, B)` of `model.dynamics` at `(x, u)`, dense column-major (`A[row + 12 * col]`).
#[must_use]
pub fn jacobians(model: &Quadrotor, x: &[f64; 12], u: &[f64; 4]) -> ([f64; 144], [f64; 48]) {
    let mut a = [0.0; 144];
    let mut b = [0.0; 48];
    for (col, column) in a.chunks_exact_mut(12).enumerate() {
        column.copy_from_slice(&central_column(x, col, |x| model.dynamics(x, u)));
    }
    for (col, column) in b.chunks_exact_mut(12).enumerate() {
        column.copy_from_slice(&central_column(u, col, |u| model.dynamics(x, u)));
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    #[test]
    fn relative_step_is_the_cube_root_of_epsilon() {
        assert!((super::RELATIVE_STEP - f64::EPSILON.cbrt()).abs() < 1e-20);
    }
}
