//! Zero-order-hold discretization through the matrix exponential.
//!
//! With the input held constant over a step `dt`, the exact discrete model of
//! `dx/dt = A x + B u` is `x[k+1] = Ad x[k] + Bd u[k]` where
//! `[[Ad, Bd], [0, I]] = expm([[A, B], [0, 0]] * dt)` (Van Loan). The exponential
//! is nalgebra's [`Matrix::exp`](nalgebra::Matrix::exp) (scaling and squaring
//! with a Padé approximant of degree 3 to 13 chosen from the norms of powers of
//! the matrix, Al-Mohy and Higham 2009), with the input and overflow checks of
//! [`expm`] around it. The augmented matrix is dynamic because its size
//! `N + M` cannot be a const generic expression on stable Rust.

use drone_dynamics::Num;
use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, DimMin, DimMinimum, OMatrix, SMatrix};

/// Why a matrix exponential or a discretization could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DiscretizeError {
    /// The sample time is zero, negative or not finite.
    #[error("sample time must be positive and finite, got {} s", Num(*.dt))]
    InvalidSampleTime {
        /// The rejected sample time, s.
        dt: f64,
    },
    /// The matrix given to [`expm`] is not square.
    #[error("matrix exponential of a non-square {rows}x{cols} matrix")]
    NotSquare {
        /// Rows of the matrix.
        rows: usize,
        /// Columns of the matrix.
        cols: usize,
    },
    /// An entry of the matrix is NaN or infinite.
    #[error("matrix exponential: entry ({row}, {col}) is not finite ({})", Num(*.value))]
    NotFinite {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The entry.
        value: f64,
    },
    /// The exponential overflows: the 1-norm of the matrix, or an entry of
    /// the result, is not finite.
    #[error("matrix exponential overflows (1-norm of the matrix {})", Num(*.norm))]
    Overflow {
        /// 1-norm of the input matrix.
        norm: f64,
    },
}

/// Largest 1-norm handed to nalgebra's `exp` unscaled. nalgebra picks its
/// Padé degree and squaring count from norms of powers of the matrix (up to
/// the 19th power before it scales); above about `2^53` those overflow, and
/// its result turns NaN (`e^(-1e100 I)` comes out NaN, not 0). Below `2^32`
/// every such power stays finite, and no realistic `A dt` comes near it.
const UNSCALED_NORM_LIMIT: f64 = 4_294_967_296.0; // 2^32

/// The matrix exponential `e^A` of a square matrix: nalgebra's
/// [`Matrix::exp`](nalgebra::Matrix::exp), for static and dynamic sizes.
///
/// Around it: non-square and non-finite input are errors, as is a non-finite
/// 1-norm or result ([`DiscretizeError::Overflow`]). A matrix whose 1-norm
/// exceeds `2^32` is first halved `s` times and the exponential squared `s`
/// times (`e^A = (e^(A/2^s))^(2^s)`), so that nalgebra's norm estimates stay
/// finite. (nalgebra solves its Padé quotient with `unwrap`; the denominator
/// is non-singular for the matrix it scales, which is why the former
/// `SingularPade` error is gone.)
pub fn expm<D>(a: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, DiscretizeError>
where
    D: DimMin<D, Output = D>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimMinimum<D, D>>,
{
    let (rows, cols) = a.shape();
    if rows != cols {
        return Err(DiscretizeError::NotSquare { rows, cols });
    }
    for (col, column) in a.column_iter().enumerate() {
        for (row, value) in column.iter().enumerate() {
            if !value.is_finite() {
                return Err(DiscretizeError::NotFinite {
                    row,
                    col,
                    value: *value,
                });
            }
        }
    }
    let norm = a.one_norm(); // largest absolute column sum
    if !norm.is_finite() {
        return Err(DiscretizeError::Overflow { norm });
    }
    // at most ~990 for a finite norm, so the cast and the power are exact
    let halvings = if norm > UNSCALED_NORM_LIMIT {
        (norm / UNSCALED_NORM_LIMIT).log2().ceil() as i32
    } else {
        0
    };
    let mut e = (a * 0.5_f64.powi(halvings)).exp();
    for _ in 0..halvings {
        e = &e * &e;
    }
    if !e.iter().all(|v| v.is_finite()) {
        return Err(DiscretizeError::Overflow { norm });
    }
    Ok(e)
}

/// Zero-order-hold discretization of `dx/dt = A x + B u` at sample time `dt`.
///
/// Returns `(Ad, Bd)` with `x[k+1] = Ad x[k] + Bd u[k]`, exact for an input held
/// constant over each sample (no approximation beyond the exponential's
/// rounding).
pub fn discretize_zoh<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
) -> Result<(SMatrix<f64, N, N>, SMatrix<f64, N, M>), DiscretizeError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(DiscretizeError::InvalidSampleTime { dt });
    }
    let mut aug = DMatrix::<f64>::zeros(N + M, N + M);
    aug.view_mut((0, 0), (N, N)).copy_from(&(a * dt));
    aug.view_mut((0, N), (N, M)).copy_from(&(b * dt));
    let e = expm(&aug)?;
    let ad = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, j)]);
    let bd = SMatrix::<f64, N, M>::from_fn(|i, j| e[(i, N + j)]);
    Ok((ad, bd))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm_of_zero_is_identity() {
        let e = expm(&DMatrix::zeros(3, 3)).unwrap();
        assert_eq!(e, DMatrix::identity(3, 3));
    }

    #[test]
    fn expm_rejects_bad_input() {
        assert!(matches!(
            expm(&DMatrix::zeros(2, 3)),
            Err(DiscretizeError::NotSquare { rows: 2, cols: 3 })
        ));
        let mut a = DMatrix::zeros(2, 2);
        a[(1, 0)] = f64::NAN;
        assert!(matches!(
            expm(&a),
            Err(DiscretizeError::NotFinite { row: 1, col: 0, .. })
        ));
    }

    /// A finite matrix whose 1-norm overflows is rejected before any scaling
    /// (it once made the squaring count `inf as u32` = `u32::MAX`: a hang).
    #[test]
    fn expm_of_an_overflowing_norm_is_an_error_not_a_hang() {
        let a = DMatrix::from_row_slice(2, 2, &[1e308, 0.0, 1e308, 0.0]);
        assert!(matches!(expm(&a), Err(DiscretizeError::Overflow { .. })));
        // finite norm, but e^A overflows
        let a = DMatrix::from_row_slice(1, 1, &[1000.0]);
        assert!(matches!(expm(&a), Err(DiscretizeError::Overflow { .. })));
        let e = expm(&DMatrix::from_row_slice(1, 1, &[-1000.0])).unwrap();
        assert_eq!(e[(0, 0)], 0.0);
    }

    /// Below the scaling limit `expm` is nalgebra's `exp`, bit for bit, on
    /// static and dynamic matrices alike.
    #[test]
    fn expm_is_nalgebras_exp() {
        let a = nalgebra::Matrix3::new(0.1, -2.0, 0.3, 1.5, -0.4, 0.0, 0.2, 0.7, -3.0);
        assert_eq!(expm(&a).unwrap(), a.exp());
        let d = DMatrix::from_column_slice(3, 3, a.as_slice());
        assert_eq!(expm(&d).unwrap(), d.exp());
    }

    /// nalgebra alone returns NaN for `e^(-1e100 I)` (its norms of powers of
    /// the matrix overflow); halving first gives the true 0, and a huge
    /// nilpotent part the true overflow.
    #[test]
    fn expm_of_a_finite_matrix_beyond_the_scaling_limit() {
        let a = DMatrix::<f64>::from_diagonal_element(2, 2, -1e100);
        assert!(
            a.exp().iter().any(|v| v.is_nan()),
            "nalgebra was fixed: drop the halving"
        );
        assert_eq!(expm(&a).unwrap(), DMatrix::zeros(2, 2));
        // e^A = I + A + A^2/2 with A^2 = 1e400: an overflow, reported
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1e200, 0.0, 0.0, 0.0, 1e200, 0.0, 0.0, 0.0]);
        assert!(matches!(expm(&a), Err(DiscretizeError::Overflow { .. })));
        // just above the limit the halving must not cost accuracy: a rotation
        let w = 2.0 * UNSCALED_NORM_LIMIT;
        let (s, c) = w.sin_cos();
        let e = expm(&DMatrix::from_row_slice(2, 2, &[0.0, -w, w, 0.0])).unwrap();
        let expected = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
        // squaring amplifies the rounding of w itself (|w| ulp ~ 1e-6)
        assert!((e - expected).amax() < 1e-5);
    }
}
