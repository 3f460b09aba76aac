//! ZOH discretization and the matrix exponential against closed forms.

use dronegen_control::{discretize_zoh, expm};
use nalgebra::{DMatrix, Matrix1, Matrix2, Matrix3, Vector2, Vector3};

#[test]
fn double_integrator() {
    // x = [position, velocity], u = acceleration: Ad = [[1, dt], [0, 1]], Bd = [dt^2/2, dt]
    for dt in [1e-3, 0.01, 0.5, 7.0] {
        let a = Matrix2::new(0.0, 1.0, 0.0, 0.0);
        let b = Vector2::new(0.0, 1.0);
        let (ad, bd) = discretize_zoh(&a, &b, dt).unwrap();
        let ad_ref = Matrix2::new(1.0, dt, 0.0, 1.0);
        let bd_ref = Vector2::new(dt * dt / 2.0, dt);
        assert!((ad - ad_ref).amax() < 1e-14 * dt.max(1.0), "{dt}: {ad}");
        assert!(
            (bd - bd_ref).amax() < 1e-14 * (dt * dt).max(1.0),
            "{dt}: {bd}"
        );
    }
}

#[test]
fn triple_integrator() {
    let dt: f64 = 0.3;
    let a = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let b = Vector3::new(0.0, 0.0, 1.0);
    let (ad, bd) = discretize_zoh(&a, &b, dt).unwrap();
    let ad_ref = Matrix3::new(1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
    let bd_ref = Vector3::new(dt.powi(3) / 6.0, dt * dt / 2.0, dt);
    assert!((ad - ad_ref).amax() < 1e-15);
    assert!((bd - bd_ref).amax() < 1e-15);
}

#[test]
fn first_order_lag() {
    // dx/dt = -a x + b u: Ad = e^(-a dt), Bd = b (1 - e^(-a dt)) / a
    let (a, b, dt) = (2.5_f64, 0.7_f64, 0.04_f64);
    let (ad, bd) = discretize_zoh(&Matrix1::new(-a), &Matrix1::new(b), dt).unwrap();
    let e = (-a * dt).exp();
    assert!((ad[0] - e).abs() < 1e-15);
    assert!((bd[0] - b * (1.0 - e) / a).abs() < 1e-15);
}

#[test]
fn expm_of_a_large_rotation_generator() {
    // exp([[0, -w], [w, 0]] t) is the rotation by w t: needs many squarings
    let angle = 40.0_f64;
    let m = DMatrix::from_row_slice(2, 2, &[0.0, -angle, angle, 0.0]);
    let e = expm(&m).unwrap();
    let (s, c) = angle.sin_cos();
    let expected = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
    assert!((e - expected).amax() < 1e-12);
}

#[test]
fn expm_of_a_diagonalizable_matrix() {
    // A = V diag(l) V^-1  =>  e^A = V diag(e^l) V^-1
    let v = Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, -1.0, 1.0, 0.0, 3.0);
    let l = Vector3::new(-3.0, 0.5, 1.5);
    let v_inv = v.try_inverse().unwrap();
    let a = v * Matrix3::from_diagonal(&l) * v_inv;
    let expected = v * Matrix3::from_diagonal(&l.map(f64::exp)) * v_inv;
    let e = expm(&DMatrix::from_column_slice(3, 3, a.as_slice())).unwrap();
    let e = Matrix3::from_column_slice(e.as_slice());
    assert!((e - expected).amax() < 1e-13 * expected.amax());
}

#[test]
fn bad_sample_times_are_errors() {
    let a = Matrix1::new(1.0);
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(discretize_zoh(&a, &a, dt).is_err());
    }
}
