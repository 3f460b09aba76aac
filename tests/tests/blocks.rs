//! The generated building blocks (`drone_dynamics::blocks`) against the
//! reference, at random points.

use drone_dynamics::blocks;
use dronegen_tests::compare::entry_relative_error;
use dronegen_tests::{SplitMix64, frames, rotors, sampling};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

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

/// `dR_x/dphi = [[0, 0, 0], [0, -s, c], [0, -c, -s]]`, by hand.
#[rustfmt::skip]
fn rot_x_derivative(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(
        0.0, 0.0, 0.0,
        0.0, -s, c,
        0.0, -c, -s,
    )
}

/// `dR_y/dtheta = [[-s, 0, -c], [0, 0, 0], [c, 0, -s]]`, by hand.
#[rustfmt::skip]
fn rot_y_derivative(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(
        -s, 0.0, -c,
        0.0, 0.0, 0.0,
        c, 0.0, -s,
    )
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
        // the NED velocity of this sample read as V^E: V^b = R_E^b V^E and its
        // derivatives by roll and pitch, product rule on R_x R_y R_z
        let (v_b, dv_b) = blocks::velocity_body(&euler, &velocity);
        let (r_x, r_y, r_z) = (
            frames::rot_x(euler[0]),
            frames::rot_y(euler[1]),
            frames::rot_z(euler[2]),
        );
        worst.check(
            "velocity_body (V_b)",
            &v_b,
            (frames::rotation_earth_to_body(&e) * v).as_slice(),
            &point,
        );
        let dv_phi = rot_x_derivative(euler[0]) * r_y * r_z * v;
        let dv_theta = r_x * rot_y_derivative(euler[1]) * r_z * v;
        worst.check(
            "velocity_body (dV_b)",
            &dv_b,
            &[dv_phi.as_slice(), dv_theta.as_slice()].concat(),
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
        // at rest the reference wrench is G [n1^2 .. n4^2]: T = -F_T[z], then L, M, N
        let g = Matrix4::from_column_slice(&blocks::allocation_matrix(&params));
        let (force_rest, moment_rest) =
            rotors::rotor_forces_moments(&nv, &Vector3::zeros(), &airframe);
        let wrench_rest = Vector4::new(
            -force_rest[2],
            moment_rest[0],
            moment_rest[1],
            moment_rest[2],
        );
        worst.check(
            "allocation_matrix (T)",
            &[(g * nv.component_mul(&nv))[0]],
            &[wrench_rest[0]],
            &point,
        );
        worst.check(
            "allocation_matrix (L M N)",
            &(g * nv.component_mul(&nv)).as_slice()[1..],
            &wrench_rest.as_slice()[1..],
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
