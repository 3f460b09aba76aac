//! The DARE solution checked against its equation, written out here.

use drone_dynamics::Quadrotor;
use dronegen_control::{DareOptions, discretize_zoh, dlqr};
use nalgebra::{SMatrix, SVector};

/// `|A'XA - X - A'XB (R + B'XB)^-1 B'XA + Q|_F / |X|_F`
fn relative_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    x: &SMatrix<f64, N, N>,
) -> f64 {
    let s = (r + b.transpose() * x * b).try_inverse().unwrap();
    let res = a.transpose() * x * a - x - a.transpose() * x * b * s * b.transpose() * x * a + q;
    res.norm() / x.norm()
}

#[test]
fn hover_lqr_satisfies_the_dare() {
    let quad = Quadrotor::new(Default::default()).unwrap();
    let trim = quad.hover_trim();
    let (a, b) = quad.jacobians(&trim.x, &trim.u);
    let a = SMatrix::<f64, 12, 12>::from_column_slice(&a);
    let b = SMatrix::<f64, 12, 4>::from_column_slice(&b);
    for rate in [50.0, 200.0, 1000.0] {
        let (ad, bd) = discretize_zoh(&a, &b, 1.0 / rate).unwrap();
        let q = SMatrix::<f64, 12, 12>::from_diagonal(&SVector::from([
            100.0, 100.0, 100.0, 100.0, 100.0, 25.0, 4.0, 4.0, 4.0, 1.0, 1.0, 0.25,
        ]));
        let r = SMatrix::<f64, 4, 4>::identity() * 0.01;
        let lqr = dlqr(&ad, &bd, &q, &r, &DareOptions::default()).unwrap();
        let res = relative_residual(&ad, &bd, &q, &r, &lqr.cost);
        assert!(res < 1e-9, "rate {rate}: residual {res:e}");
        assert!(lqr.residual < 1e-9);
        // X symmetric positive definite
        assert!((lqr.cost - lqr.cost.transpose()).amax() < 1e-9 * lqr.cost.amax());
        assert!(lqr.cost.symmetric_eigenvalues().min() > 0.0);
        // gain formula K = (R + B'XB)^-1 B'XA
        let k = (r + bd.transpose() * lqr.cost * bd).try_inverse().unwrap()
            * bd.transpose()
            * lqr.cost
            * ad;
        assert!((k - lqr.gain).amax() < 1e-8 * k.amax());
        // stable closed loop: the powers of A - BK decay
        let cl = ad - bd * lqr.gain;
        assert!(lqr.spectral_radius < 1.0);
        assert!(cl.pow(20 * rate as u32).norm() < 1e-2);
    }
}

#[test]
fn coupled_three_state_system() {
    let a = SMatrix::<f64, 3, 3>::new(1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.02);
    let b = SMatrix::<f64, 3, 2>::new(0.0, 0.1, 1.0, 0.0, 0.2, 0.5);
    let q = SMatrix::<f64, 3, 3>::new(2.0, 0.5, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0);
    let r = SMatrix::<f64, 2, 2>::new(1.0, 0.2, 0.2, 0.5);
    let lqr = dlqr(&a, &b, &q, &r, &DareOptions::default()).unwrap();
    assert!(relative_residual(&a, &b, &q, &r, &lqr.cost) < 1e-12);
}

/// NaN tolerances once passed every `<=`/`>` test: the residual check was
/// skipped and any iterate accepted.
#[test]
fn nan_or_negative_tolerances_are_rejected() {
    use dronegen_control::RiccatiError;
    let a = SMatrix::<f64, 2, 2>::new(1.0, 0.1, 0.0, 1.0);
    let b = SMatrix::<f64, 2, 1>::new(0.005, 0.1);
    let q = SMatrix::<f64, 2, 2>::identity();
    let r = SMatrix::<f64, 1, 1>::identity();
    for (tolerance, residual_tolerance) in [(f64::NAN, 1e-9), (1e-14, f64::NAN), (-1.0, 1e-9)] {
        let options = DareOptions {
            tolerance,
            residual_tolerance,
            ..DareOptions::default()
        };
        assert!(matches!(
            dlqr(&a, &b, &q, &r, &options),
            Err(RiccatiError::InvalidOption { .. })
        ));
    }
    assert!(dlqr(&a, &b, &q, &r, &DareOptions::default()).is_ok());
}
