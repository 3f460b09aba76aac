//! The generated building blocks (`drone_dynamics::blocks`) against the
//! reference, at random points.

use drone_dynamics::blocks;
use dronegen_tests::compare::entry_relative_error;
use dronegen_tests::{SplitMix64, frames, rotors, sampling};
use nalgebra::{Matrix3, Vector3, Vector4};

const SAMPLES: usize = 1000;

/// Relative tolerance, against the largest entry of each output.
const TOLERANCE: f64 = 1e-12;

/// Worst error of `got` against `expected` relative to the largest entry of
/// `expected` (entries of one output share a unit).
fn error(got: &[f64], expected: &[f64]) -> f64 {
    let scale = expected.iter().fold(1e-300_f64, |m, v| m.max(v.abs()));
    entry_relative_error(got, expected, scale)
}

/// Accumulates the worst error per block and fails with the point on excess.
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn check(
        &mut self,
        name: &'static str,
        got: &[f64],
        expected: &[f64],
        point: &dyn Fn() -> String,
    ) {
        let err = error(got, expected);
        assert!(
            err <= TOLERANCE,
            "{name}: error {err:e}\n got      {got:?}\n expected {expected:?}\n at {}",
            point()
        );
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some((_, w)) => *w = w.max(err),
            None => self.0.push((name, err)),
        }
    }
}

fn matrix(m: &Matrix3<f64>) -> Vec<f64> {
    m.as_slice().to_vec() // column-major, like the generated output
}

#[test]
fn blocks_match_reference() {
    let mut rng = SplitMix64::new(0xb10c_0001);
    let mut worst = Worst(Vec::new());
    for _ in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::state(&mut rng);
        let n = sampling::rotor_speeds(&mut rng, &airframe);
        let euler = [x[3], x[4], x[5]];
        let velocity = [x[6], x[7], x[8]];
        let rates = [x[9], x[10], x[11]];
        let (e, v, w, nv) = (
            Vector3::from(euler),
            Vector3::from(velocity),
            Vector3::from(rates),
            Vector4::from(n),
        );
        let mass_gravity = [airframe.body.m, airframe.body.g];
        let point = || format!("x = {x:?}, n = {n:?}, params = {params:?}");

        worst.check(
            "rotation_earth_to_body",
            &blocks::rotation_earth_to_body(&euler),
            &matrix(&frames::rotation_earth_to_body(&e)),
            &point,
        );
        worst.check(
            "euler_rate_matrix",
            &blocks::euler_rate_matrix(&euler),
            &matrix(&frames::euler_rate_matrix(&e)),
            &point,
        );
        worst.check(
            "euler_rate_matrix_inverse",
            &blocks::euler_rate_matrix_inverse(&euler),
            &matrix(&frames::euler_rate_matrix_inverse(&e)),
            &point,
        );
        worst.check(
            "gravity_body",
            &blocks::gravity_body(&euler, &mass_gravity),
            frames::gravity_body(&e, airframe.body.m, airframe.body.g).as_slice(),
            &point,
        );
        worst.check(
            "velocity_ned",
            &blocks::velocity_ned(&euler, &velocity),
            frames::velocity_ned(&e, &v).as_slice(),
            &point,
        );
        worst.check(
            "drag_force",
            &blocks::drag_force(&velocity, &n, &params),
            rotors::drag_force(&v, &nv, &airframe).as_slice(),
            &point,
        );
        let (thrust, torque) = blocks::rotor_thrust_torque(&n, &velocity, &params);
        let (thrust_ref, torque_ref) = rotors::rotor_thrust_torque(&nv, &v, &airframe);
        worst.check(
            "rotor_thrust_torque (T)",
            &thrust,
            thrust_ref.as_slice(),
            &point,
        );
        worst.check(
            "rotor_thrust_torque (Q)",
            &torque,
            torque_ref.as_slice(),
            &point,
        );
        let (force, moment) = blocks::rotor_forces_moments(&n, &velocity, &params);
        let (force_ref, moment_ref) = rotors::rotor_forces_moments(&nv, &v, &airframe);
        worst.check(
            "rotor_forces_moments (F_T)",
            &force,
            force_ref.as_slice(),
            &point,
        );
        worst.check(
            "rotor_forces_moments (L M N)",
            &moment,
            moment_ref.as_slice(),
            &point,
        );
        worst.check(
            "angular_momentum",
            &blocks::angular_momentum(&rates, &n, &params),
            rotors::angular_momentum(&w, &nv, &airframe).as_slice(),
            &point,
        );
    }
    for (name, err) in &worst.0 {
        eprintln!("blocks::{name}: worst relative error {err:.2e}");
    }
}

/// `H * H^-1 = I` between the two generated blocks, away from gimbal lock.
#[test]
fn euler_rate_blocks_are_inverse() {
    let mut rng = SplitMix64::new(0xb10c_0002);
    for _ in 0..200 {
        let x = sampling::state(&mut rng);
        let euler = [x[3], x[4], x[5]];
        let h = Matrix3::from_column_slice(&blocks::euler_rate_matrix(&euler));
        let h_inv = Matrix3::from_column_slice(&blocks::euler_rate_matrix_inverse(&euler));
        let product = h * h_inv;
        let size = h_inv.amax();
        assert!(
            (product - Matrix3::identity()).amax() <= 1e-14 * size,
            "H H^-1 = {product} at {euler:?}"
        );
    }
}
