//! The generated building blocks (`drone_dynamics::blocks`) against the
//! independent oracle, at random points.

use drone_dynamics::blocks;
use dronegen_tests::compare::{assert_agrees_with_oracle, entry_relative_error};
use dronegen_tests::oracle::frames::Attitude;
use dronegen_tests::oracle::vector::column_major;
use dronegen_tests::oracle::{Airframe, frames, rotors};
use dronegen_tests::{Dual, SplitMix64, sampling};
use nalgebra::Matrix3;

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
    /// `source`: the oracle file that computed `expected`.
    fn check(
        &mut self,
        name: &'static str,
        source: &str,
        got: &[f64],
        expected: &[f64],
        point: &dyn Fn() -> String,
    ) {
        let err = error(got, expected);
        assert_agrees_with_oracle(&format!("blocks::{name}"), source, err, TOLERANCE, || {
            format!(" got      {got:?}\n expected {expected:?}\n at {}", point())
        });
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some((_, w)) => *w = w.max(err),
            None => self.0.push((name, err)),
        }
    }
}

#[test]
fn blocks_match_reference() {
    let mut rng = SplitMix64::new(0xb10c_0001);
    let mut worst = Worst(Vec::new());
    for _ in 0..SAMPLES {
        let generated_params = sampling::airframe(&mut rng);
        let params = generated_params.to_array();
        let airframe = Airframe::from(&generated_params);
        let x = sampling::state(&mut rng);
        let n = sampling::rotor_speeds(&mut rng, &generated_params);
        let euler = [x[3], x[4], x[5]];
        let velocity = [x[6], x[7], x[8]];
        let rates = [x[9], x[10], x[11]];
        let (m, g) = (airframe.body.m, airframe.body.g);
        let point = || format!("x = {x:?}, n = {n:?}, params = {params:?}");

        worst.check(
            "rotation_earth_to_body",
            frames::SOURCE,
            &blocks::rotation_earth_to_body(&euler),
            &column_major(&frames::rotation_earth_to_body(&euler)),
            &point,
        );
        worst.check(
            "euler_rate_matrix",
            frames::SOURCE,
            &blocks::euler_rate_matrix(&euler),
            &column_major(&frames::euler_rate_matrix(&euler)),
            &point,
        );
        worst.check(
            "euler_rate_matrix_inverse",
            frames::SOURCE,
            &blocks::euler_rate_matrix_inverse(&euler),
            &column_major(&frames::euler_rate_matrix_inverse(&euler)),
            &point,
        );
        worst.check(
            "gravity_body",
            frames::SOURCE,
            &blocks::gravity_body(&euler, &[m, g]),
            &frames::gravity_body(&Attitude::new(&euler), m, g),
            &point,
        );
        worst.check(
            "velocity_ned",
            frames::SOURCE,
            &blocks::velocity_ned(&euler, &velocity),
            &frames::velocity_ned(&Attitude::new(&euler), &velocity),
            &point,
        );
        // The NED velocity of this sample read as V^E: V^b = R_E^b V^E, and its
        // derivatives by roll and pitch by forward AD through the oracle.
        let (v_b, dv_b) = blocks::velocity_body(&euler, &velocity);
        worst.check(
            "velocity_body (V_b)",
            frames::SOURCE,
            &v_b,
            &Attitude::new(&euler).earth_to_body(&velocity),
            &point,
        );
        let tilted = [
            Dual::<2>::variable(euler[0], 0),
            Dual::<2>::variable(euler[1], 1),
            Dual::<2>::constant(euler[2]),
        ];
        let v_dual = Attitude::new(&tilted).earth_to_body(&velocity.map(Dual::<2>::constant));
        let dv_ref: Vec<f64> = (0..2)
            .flat_map(|angle| v_dual.iter().map(move |v| v.grad[angle]))
            .collect();
        worst.check(
            "velocity_body (dV_b)",
            frames::SOURCE,
            &dv_b,
            &dv_ref,
            &point,
        );
        worst.check(
            "drag_force",
            rotors::SOURCE,
            &blocks::drag_force(&velocity, &n, &params),
            &rotors::drag_force(&velocity, &n, &airframe),
            &point,
        );
        let (thrust, torque) = blocks::rotor_thrust_torque(&n, &velocity, &params);
        let (thrust_ref, torque_ref) = rotors::rotor_thrust_torque(&n, &velocity, &airframe);
        worst.check(
            "rotor_thrust_torque (T)",
            rotors::SOURCE,
            &thrust,
            &thrust_ref,
            &point,
        );
        worst.check(
            "rotor_thrust_torque (Q)",
            rotors::SOURCE,
            &torque,
            &torque_ref,
            &point,
        );
        let (force, moment) = blocks::rotor_forces_moments(&n, &velocity, &params);
        let (force_ref, moment_ref) = rotors::rotor_forces_moments(&n, &velocity, &airframe);
        worst.check(
            "rotor_forces_moments (F_T)",
            rotors::SOURCE,
            &force,
            &force_ref,
            &point,
        );
        worst.check(
            "rotor_forces_moments (L M N)",
            rotors::SOURCE,
            &moment,
            &moment_ref,
            &point,
        );
        // At rest the oracle's wrench is G [n1^2 .. n4^2]: T = -F_T[z], then L, M, N.
        let g = blocks::allocation_matrix(&params);
        let (force_rest, moment_rest) = rotors::rotor_forces_moments(&n, &[0.0; 3], &airframe);
        let wrench_rest = [
            -force_rest[2],
            moment_rest[0],
            moment_rest[1],
            moment_rest[2],
        ];
        let wrench: Vec<f64> = (0..4)
            .map(|row| (0..4).map(|col| g[row + 4 * col] * n[col] * n[col]).sum())
            .collect();
        worst.check(
            "allocation_matrix (T)",
            rotors::SOURCE,
            &wrench[..1],
            &wrench_rest[..1],
            &point,
        );
        worst.check(
            "allocation_matrix (L M N)",
            rotors::SOURCE,
            &wrench[1..],
            &wrench_rest[1..],
            &point,
        );
        worst.check(
            "angular_momentum",
            rotors::SOURCE,
            &blocks::angular_momentum(&rates, &n, &params),
            &rotors::angular_momentum(&rates, &n, &airframe),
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
