//! Discrete-time LQR: the discrete algebraic Riccati equation (DARE) and its gain.
//!
//! For `x[k+1] = A x[k] + B u[k]` and the cost `sum x'Qx + u'Ru`, the stabilizing
//! solution `X` of
//!
//! ```text
//! X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q
//! ```
//!
//! gives the optimal feedback `u = -K x` with `K = (R + B'XB)^-1 B'XA`.
//!
//! The solver is the structured doubling algorithm (SDA; Chu, Fan, Lin 2005),
//! which converges quadratically where iterating the Riccati difference
//! equation converges only linearly (slowly for the lightly damped position
//! modes of a hovering vehicle sampled fast). Its result is then checked: the
//! relative residual of the DARE must be below a tolerance, and `A - BK` must be
//! Schur stable. The iteration runs on dynamic matrices; the API is static.

use drone_dynamics::Num;
use nalgebra::{DMatrix, SMatrix};

/// Settings of [`dlqr`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DareOptions {
    /// Stop when the relative change of the iterate (Frobenius norm) is below this.
    pub tolerance: f64,
    /// Give up after this many doubling steps (each doubles the horizon, so 60
    /// covers any horizon that double precision can tell apart).
    pub max_iterations: usize,
    /// The largest accepted relative DARE residual, see [`dare_residual`].
    pub residual_tolerance: f64,
}

impl Default for DareOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-14,
            max_iterations: 60,
            residual_tolerance: 1e-9,
        }
    }
}

/// Why the Riccati equation has no acceptable solution.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// A tolerance of the [`DareOptions`] is NaN or negative (a NaN one would
    /// let any iterate and any residual pass).
    #[error("Riccati option {name} must be a non-negative number, got {}", Num(*.value))]
    InvalidOption {
        /// `"tolerance"` or `"residual_tolerance"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A weight matrix has a NaN or infinite entry, or is not symmetric.
    #[error("LQR weight {which} is not finite and symmetric")]
    WeightNotSymmetric {
        /// `"Q"` or `"R"`.
        which: &'static str,
    },
    /// `Q` has a negative eigenvalue.
    #[error("LQR weight Q must be positive semidefinite, smallest eigenvalue {min_eigenvalue:e}")]
    QNotSemidefinite {
        /// The smallest eigenvalue of `Q`.
        min_eigenvalue: f64,
    },
    /// `R` is not positive definite.
    #[error("LQR weight R must be positive definite, smallest eigenvalue {min_eigenvalue:e}")]
    RNotDefinite {
        /// The smallest eigenvalue of `R`.
        min_eigenvalue: f64,
    },
    /// `A` or `B` has a NaN or infinite entry.
    #[error("LQR model matrix {which} has a non-finite entry")]
    ModelNotFinite {
        /// `"A"` or `"B"`.
        which: &'static str,
    },
    /// A matrix that must be invertible was singular (the pair is not
    /// stabilizable, or the weights are degenerate).
    #[error("Riccati iteration {iteration}: singular matrix in {what}")]
    Singular {
        /// The doubling step at which it happened.
        iteration: usize,
        /// Which matrix.
        what: &'static str,
    },
    /// The doubling iteration did not settle.
    #[error(
        "Riccati doubling did not converge in {iterations} iterations (relative change {change:.3e}, DARE residual {residual:.3e})"
    )]
    NotConverged {
        /// Iterations run.
        iterations: usize,
        /// Relative change of the last step.
        change: f64,
        /// Relative DARE residual of the last iterate.
        residual: f64,
    },
    /// The iteration settled but the result does not satisfy the DARE well enough.
    #[error(
        "Riccati solution rejected: relative DARE residual {residual:.3e} exceeds {tolerance:.1e}"
    )]
    ResidualTooLarge {
        /// Relative DARE residual.
        residual: f64,
        /// The accepted maximum.
        tolerance: f64,
    },
    /// The closed loop `A - BK` is not Schur stable: `(A, B)` is not
    /// stabilizable or `(A, Q)` not detectable.
    #[error(
        "LQR closed loop is not stable: spectral radius of A - BK is {}",
        Num(*.spectral_radius)
    )]
    Unstable {
        /// Spectral radius of `A - BK`.
        spectral_radius: f64,
    },
}

/// A discrete LQR design: gain, Riccati solution and how well it was solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<const N: usize, const M: usize> {
    /// Feedback gain `K` of `u = -K x`.
    pub gain: SMatrix<f64, M, N>,
    /// Stabilizing solution `X` of the DARE (the cost-to-go matrix).
    pub cost: SMatrix<f64, N, N>,
    /// Doubling steps taken.
    pub iterations: usize,
    /// Relative DARE residual of `cost`, see [`dare_residual`].
    pub residual: f64,
    /// Spectral radius of the closed loop `A - BK` (below 1).
    pub spectral_radius: f64,
}

fn to_dyn<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn symmetrize(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

fn is_finite(m: &DMatrix<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}

fn check_weight(m: &DMatrix<f64>, which: &'static str) -> Result<f64, RiccatiError> {
    let scale = m.amax().max(f64::MIN_POSITIVE);
    if !is_finite(m) || (m - m.transpose()).amax() > 1e-12 * scale {
        return Err(RiccatiError::WeightNotSymmetric { which });
    }
    Ok(m.clone().symmetric_eigenvalues().min())
}

/// Residual of the DARE at `x`, dynamic matrices.
fn residual_dyn(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let at = a.transpose();
    let bt = b.transpose();
    let s = r + &bt * x * b;
    let Some(lu_solved) = s.lu().solve(&(&bt * x * a)) else {
        return f64::INFINITY;
    };
    let res = &at * x * a - x - &at * x * b * lu_solved + q;
    res.norm() / x.norm().max(f64::MIN_POSITIVE)
}

/// Relative residual of the DARE at `x`:
/// `|A'XA - X - A'XB (R + B'XB)^-1 B'XA + Q|_F / |X|_F`.
pub fn dare_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    x: &SMatrix<f64, N, N>,
) -> f64 {
    residual_dyn(&to_dyn(a), &to_dyn(b), &to_dyn(q), &to_dyn(r), &to_dyn(x))
}

/// Spectral radius of a square matrix: from the real Schur form, or, should
/// that not converge, [`spectral_radius_by_squaring`].
fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    // NaN would vanish in the `f64::max` folds below and read as stable
    if !is_finite(m) {
        return f64::NAN;
    }
    match nalgebra::Schur::try_new(m.clone(), 1e-15, 100_000) {
        Some(schur) => schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max),
        None => spectral_radius_by_squaring(m),
    }
}

/// `|M^(2^20)|_F^(2^-20)` by repeated squaring (rescaled each time to stay in
/// range): an upper bound of the spectral radius that Gelfand's formula makes
/// tight up to a factor `c^(2^-20)`.
fn spectral_radius_by_squaring(m: &DMatrix<f64>) -> f64 {
    let mut p = m.clone();
    let mut log_radius = 0.0_f64; // log of the factors taken out, per power
    let mut power = 1.0_f64;
    for _ in 0..20 {
        let norm = p.norm();
        if norm == 0.0 {
            return 0.0;
        }
        if !norm.is_finite() {
            return f64::INFINITY;
        }
        p /= norm;
        log_radius += norm.ln() / power;
        p = &p * &p;
        power *= 2.0;
    }
    let norm = p.norm();
    if norm == 0.0 {
        return 0.0;
    }
    (log_radius + norm.ln() / power).exp()
}

/// Discrete LQR: solves the DARE for `(A, B, Q, R)` and returns the gain of
/// `u = -K x`, the solution and its checks.
///
/// Requires `Q` symmetric positive semidefinite, `R` symmetric positive definite,
/// `(A, B)` stabilizable and `(A, Q)` detectable; violations are reported as
/// [`RiccatiError`]s, as are non-convergence (with the change and residual
/// reached) and a residual above `options.residual_tolerance`.
pub fn dlqr<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    options: &DareOptions,
) -> Result<Lqr<N, M>, RiccatiError> {
    for (name, value) in [
        ("tolerance", options.tolerance),
        ("residual_tolerance", options.residual_tolerance),
    ] {
        if value.is_nan() || value < 0.0 {
            return Err(RiccatiError::InvalidOption { name, value });
        }
    }
    let (a, b, q, r) = (to_dyn(a), to_dyn(b), to_dyn(q), to_dyn(r));
    if !is_finite(&a) {
        return Err(RiccatiError::ModelNotFinite { which: "A" });
    }
    if !is_finite(&b) {
        return Err(RiccatiError::ModelNotFinite { which: "B" });
    }
    let q_min = check_weight(&q, "Q")?;
    if q_min < -1e-12 * q.amax() {
        return Err(RiccatiError::QNotSemidefinite {
            min_eigenvalue: q_min,
        });
    }
    let r_min = check_weight(&r, "R")?;
    if r_min <= 0.0 {
        return Err(RiccatiError::RNotDefinite {
            min_eigenvalue: r_min,
        });
    }
    let r_inv = r.clone().try_inverse().ok_or(RiccatiError::Singular {
        iteration: 0,
        what: "R",
    })?;
    let ident = DMatrix::<f64>::identity(N, N);

    // SDA: A_k -> 0, G_k -> controllability-like Gramian, H_k -> X.
    let mut ak = a.clone();
    let mut gk = symmetrize(&(&b * &r_inv * b.transpose()));
    let mut hk = q.clone();
    let mut change = f64::INFINITY;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        iterations += 1;
        let w = (&ident + &gk * &hk)
            .lu()
            .try_inverse()
            .ok_or(RiccatiError::Singular {
                iteration: iterations,
                what: "I + G H",
            })?;
        let wa = &w * &ak;
        let a_next = &ak * &wa;
        let g_next = symmetrize(&(&gk + &ak * &w * &gk * ak.transpose()));
        let h_next = symmetrize(&(&hk + ak.transpose() * &hk * &wa));
        if !is_finite(&h_next) {
            return Err(RiccatiError::NotConverged {
                iterations,
                change: f64::INFINITY,
                residual: f64::INFINITY,
            });
        }
        change = (&h_next - &hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        ak = a_next;
        gk = g_next;
        hk = h_next;
        if change <= options.tolerance {
            break;
        }
    }
    let residual = residual_dyn(&a, &b, &q, &r, &hk);
    if change > options.tolerance {
        // quadratic convergence stalls at rounding level; accept it if the
        // equation itself is satisfied
        if residual > options.residual_tolerance {
            return Err(RiccatiError::NotConverged {
                iterations,
                change,
                residual,
            });
        }
    }
    if residual.is_nan() || residual > options.residual_tolerance {
        return Err(RiccatiError::ResidualTooLarge {
            residual,
            tolerance: options.residual_tolerance,
        });
    }
    let bt = b.transpose();
    let gain =
        (&r + &bt * &hk * &b)
            .lu()
            .solve(&(&bt * &hk * &a))
            .ok_or(RiccatiError::Singular {
                iteration: iterations,
                what: "R + B'XB",
            })?;
    let rho = spectral_radius(&(&a - &b * &gain));
    if rho.is_nan() || rho >= 1.0 {
        return Err(RiccatiError::Unstable {
            spectral_radius: rho,
        });
    }
    Ok(Lqr {
        gain: SMatrix::<f64, M, N>::from_column_slice(gain.as_slice()),
        cost: SMatrix::<f64, N, N>::from_column_slice(hk.as_slice()),
        iterations,
        residual,
        spectral_radius: rho,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Vector2};

    #[test]
    fn scalar_dare_matches_quadratic_formula() {
        // x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q  <=>  b^2 x^2 + (r - a^2 r - q b^2) x - q r = 0
        let (a, b, q, r) = (1.2_f64, 0.5_f64, 2.0_f64, 0.3_f64);
        let c1 = r - a * a * r - q * b * b;
        let x = (-c1 + (c1 * c1 + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        let lqr = dlqr(
            &Matrix1::new(a),
            &Matrix1::new(b),
            &Matrix1::new(q),
            &Matrix1::new(r),
            &DareOptions::default(),
        )
        .unwrap();
        assert!((lqr.cost[0] - x).abs() < 1e-12 * x);
        let k = b * x * a / (r + b * b * x);
        assert!((lqr.gain[0] - k).abs() < 1e-12 * k);
        assert!(((a - b * k).abs() - lqr.spectral_radius).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_weights_and_unstabilizable_pairs() {
        let a = Matrix2::new(1.0, 0.1, 0.0, 1.0);
        let b = Vector2::new(0.005, 0.1);
        let q = Matrix2::identity();
        let opts = DareOptions::default();
        assert!(matches!(
            dlqr(&a, &b, &q, &Matrix1::new(0.0), &opts),
            Err(RiccatiError::RNotDefinite { .. })
        ));
        assert!(matches!(
            dlqr(&a, &b, &(-q), &Matrix1::new(1.0), &opts),
            Err(RiccatiError::QNotSemidefinite { .. })
        ));
        // unstable mode 2.0 the input cannot reach
        let a_bad = Matrix2::new(2.0, 0.0, 0.0, 0.5);
        let b_bad = Vector2::new(0.0, 1.0);
        assert!(dlqr(&a_bad, &b_bad, &q, &Matrix1::new(1.0), &opts).is_err());
    }

    #[test]
    fn spectral_radius_both_ways() {
        // triangular: the eigenvalues are the diagonal, 0.5 and -0.8
        let m = DMatrix::from_row_slice(2, 2, &[0.5, 1.0, 0.0, -0.8]);
        assert!((spectral_radius(&m) - 0.8).abs() < 1e-12);
        assert!((spectral_radius_by_squaring(&m) - 0.8).abs() < 1e-5);
        // a rotation scaled by 0.9: complex pair of modulus 0.9
        let (s, c) = 0.7_f64.sin_cos();
        let r = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]) * 0.9;
        assert!((spectral_radius(&r) - 0.9).abs() < 1e-12);
        assert!((spectral_radius_by_squaring(&r) - 0.9).abs() < 1e-5);
        assert_eq!(spectral_radius_by_squaring(&DMatrix::zeros(3, 3)), 0.0);
    }

    /// `f64::max` skips NaN: a non-finite closed loop must not fold to a
    /// spectral radius below 1 (that is "stable").
    #[test]
    fn spectral_radius_of_a_non_finite_matrix_is_not_below_one() {
        for bad in [f64::NAN, f64::INFINITY] {
            let m = DMatrix::from_row_slice(2, 2, &[0.5, bad, 0.0, 0.5]);
            let rho = spectral_radius(&m);
            assert!(rho.is_nan() || rho >= 1.0, "{bad}: {rho}");
        }
    }
}
