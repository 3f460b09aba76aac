//! Three-vectors and 3x3 matrices as plain arrays: `[S; 3]` and `[[S; 3]; 3]`,
//! a matrix stored row by row, as `docs/model.md` writes its matrices.
//!
//! [`mat_vec`] is generic over the matrix's entry type `A`, so that one
//! function multiplies a matrix of constants (the inertia) or of [`Scalar`]
//! values (a rotation) with a vector of [`Scalar`] values.

use core::ops::Mul;

use crate::scalar::Scalar;

/// A vector of three entries.
pub type Vec3<S> = [S; 3];

/// A 3x3 matrix, `m[row][col]`.
pub type Mat3<S> = [[S; 3]; 3];

/// `[0, 0, 0]`.
#[must_use]
pub fn zero<S: Scalar>() -> Vec3<S> {
    [S::from_f64(0.0); 3]
}

/// `a + b`.
#[must_use]
pub fn add<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a - b`.
#[must_use]
pub fn sub<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `v * k`.
#[must_use]
pub fn scale<S: Scalar>(v: &Vec3<S>, k: S) -> Vec3<S> {
    [v[0] * k, v[1] * k, v[2] * k]
}

/// The cross product `a x b`.
#[must_use]
pub fn cross<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The product `m * v`.
#[must_use]
pub fn mat_vec<A: Copy, S: Scalar + Mul<A, Output = S>>(m: &Mat3<A>, v: &Vec3<S>) -> Vec3<S> {
    m.map(|row| v[0] * row[0] + v[1] * row[1] + v[2] * row[2])
}

/// The product `a * b`.
#[must_use]
pub fn mat_mul<S: Scalar>(a: &Mat3<S>, b: &Mat3<S>) -> Mat3<S> {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// The transpose `m^T`.
#[must_use]
pub fn transpose<S: Copy>(m: &Mat3<S>) -> Mat3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| m[j][i]))
}

/// The cofactor `(-1)^(i+j) * minor(i, j)` of `m`; with cyclic indices the
/// sign is built in.
fn cofactor(m: &Mat3<f64>, i: usize, j: usize) -> f64 {
    let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
    let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
    m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
}

/// The determinant, expanded along the first row.
#[must_use]
pub fn determinant(m: &Mat3<f64>) -> f64 {
    (0..3).map(|j| m[0][j] * cofactor(m, 0, j)).sum()
}

/// The inverse `m^-1` by the adjugate, `adj(m) / det(m)`; `None` when `m`
/// is singular.
#[must_use]
pub fn inverse(m: &Mat3<f64>) -> Option<Mat3<f64>> {
    let det = determinant(m);
    (det != 0.0)
        .then(|| core::array::from_fn(|i| core::array::from_fn(|j| cofactor(m, j, i) / det)))
}

/// The entries of `m` column by column, the layout of the generated
/// functions' matrix outputs.
#[must_use]
pub fn column_major(m: &Mat3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[k % 3][k / 3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_products() {
        let m = [[2.0, 0.0, -0.5], [0.0, 3.0, 0.0], [-0.5, 0.0, 4.0]];
        let inv = inverse(&m).expect("positive definite");
        let product = mat_mul(&m, &inv);
        for (i, row) in product.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let identity = if i == j { 1.0 } else { 0.0 };
                assert!((v - identity).abs() < 1e-15, "{product:?}");
            }
        }
        assert_eq!(determinant(&m), 2.0 * 3.0 * 4.0 - 3.0 * 0.25);
        assert_eq!(
            inverse(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]),
            None
        );
        assert_eq!(cross(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        assert_eq!(mat_vec(&m, &[1.0, 1.0, 1.0]), [1.5, 3.0, 3.5]);
        assert_eq!(transpose(&[[1, 2, 3], [4, 5, 6], [7, 8, 9]])[0], [1, 4, 7]);
        assert_eq!(column_major(&m)[..3], [2.0, 0.0, -0.5]);
    }
}
