//! Zero-order-hold discretization through the matrix exponential.
//!
//! With the input held constant over a step `dt`, the exact discrete model of
//! `dx/dt = A x + B u` is `x[k+1] = Ad x[k] + Bd u[k]` where
//! `[[Ad, Bd], [0, I]] = expm([[A, B], [0, 0]] * dt)` (Van Loan). The exponential
//! is computed by scaling and squaring with the degree-13 Padé approximant
//! (Higham 2005), on dynamic matrices because the augmented size `N + M` cannot
//! be a const generic expression on stable Rust.

use drone_dynamics::Num;
use nalgebra::{DMatrix, SMatrix};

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
    /// The Padé denominator could not be factorized (does not happen for finite
    /// input after scaling; reported rather than assumed).
    #[error("matrix exponential: singular Padé denominator (1-norm {norm:e})")]
    SingularPade {
        /// 1-norm of the input matrix.
        norm: f64,
    },
}

/// Padé 13 numerator coefficients `b_0 .. b_13` (Higham 2005, table 2.3).
const PADE13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// Largest 1-norm for which the degree-13 Padé approximant is accurate to
/// double precision without scaling (Higham 2005, table 2.3).
const THETA13: f64 = 5.371_920_351_148_152;

/// Matrix 1-norm: the largest absolute column sum.
fn norm1(a: &DMatrix<f64>) -> f64 {
    a.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The matrix exponential `e^A` of a square matrix.
///
/// Scaling and squaring with the degree-13 Padé approximant: `A` is scaled by
/// `2^-s` so that its 1-norm is at most 5.37, the approximant
/// `(V - U)^-1 (V + U)` is formed, and the result squared `s` times.
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>, DiscretizeError> {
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
    let n = rows;
    let norm = norm1(a);
    if !norm.is_finite() {
        return Err(DiscretizeError::Overflow { norm });
    }
    let squarings = if norm > THETA13 {
        // at most ~1100 for finite input, so the cast cannot overflow
        (norm / THETA13).log2().ceil().max(0.0) as u32
    } else {
        0
    };
    let a = a * 0.5_f64.powi(squarings as i32);
    let b = &PADE13;
    let ident = DMatrix::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9])
        + &a6 * b[7]
        + &a4 * b[5]
        + &a2 * b[3]
        + &ident * b[1];
    let u = &a * u_inner;
    let v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8])
        + &a6 * b[6]
        + &a4 * b[4]
        + &a2 * b[2]
        + &ident * b[0];
    let mut e = (&v - &u)
        .lu()
        .solve(&(&v + &u))
        .ok_or(DiscretizeError::SingularPade { norm })?;
    for _ in 0..squarings {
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

    /// A finite matrix whose 1-norm overflows once made the squaring count
    /// `inf as u32` = `u32::MAX`: a scaling by 2 and four billion squarings.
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
}
