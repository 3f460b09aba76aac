//! The generated building blocks (`drone_dynamics::blocks`) against the
//! independent oracle, at random points, entry by entry within a few `eps`
//! of the size of the terms each entry is summed from
//! (`dronegen_tests::scale`, from the block's own IR function).

use drone_dynamics::blocks;
use dronegen_tests::compare::{Reference, allowance, assert_entries_agree, assert_output_agrees};
use dronegen_tests::oracle::frames::Attitude;
use dronegen_tests::oracle::vector::column_major;
use dronegen_tests::oracle::{Airframe, frames, rotors};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{Dual, SplitMix64, sampling};
use nalgebra::Matrix3;

const SAMPLES: usize = 1000;

/// The blocks' IR functions, loaded once, and the worst fraction of the
/// allowance used per block output.
struct Blocks {
    functions: Vec<ScaledFunction>,
    worst: Vec<(String, f64)>,
}

impl Blocks {
    fn new() -> Self {
        let ir = dronegen_tests::ir::load("blocks");
        let functions = ir
            .functions()
            .iter()
            .map(|f| ScaledFunction::load("blocks", f.name()))
            .collect();
        Self {
            functions,
            worst: Vec::new(),
        }
    }

    /// Compares every output of block `name` at `inputs` (`got`, in the
    /// IR's output order) with the oracle's `expected`; `source` is the
    /// oracle file that computed them.
    fn check(
        &mut self,
        name: &str,
        source: &str,
        inputs: &[&[f64]],
        got: &[&[f64]],
        expected: &[&[f64]],
        point: &dyn Fn() -> String,
    ) {
        let function = self
            .functions
            .iter()
            .find(|f| f.function().name() == name)
            .unwrap_or_else(|| panic!("generated/ir/blocks.json has no `{name}`"));
        let scales = function.scales(inputs);
        for (k, scale) in scales.iter().enumerate() {
            let used = assert_output_agrees(
                &function.name(),
                Reference::Oracle(source),
                function.output(k),
                got[k],
                expected[k],
                scale,
                || {
                    format!(
                        " got      {:?}\n expected {:?}\n at {}",
                        got[k],
                        expected[k],
                        point()
                    )
                },
            );
            let key = format!("{}::{}", function.name(), function.output(k).name());
            match self.worst.iter_mut().find(|(n, _)| *n == key) {
                Some((_, w)) => *w = w.max(used),
                None => self.worst.push((key, used)),
            }
        }
    }

    /// The IR function of block `name`.
    fn function(&self, name: &str) -> &ScaledFunction {
        self.functions
            .iter()
            .find(|f| f.function().name() == name)
            .unwrap_or_else(|| panic!("generated/ir/blocks.json has no `{name}`"))
    }
}

#[test]
fn blocks_match_reference() {
    let mut rng = SplitMix64::new(0xb10c_0001);
    let mut blocks_ir = Blocks::new();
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
        let b = &mut blocks_ir;

        b.check(
            "rotation_earth_to_body",
            frames::SOURCE,
            &[&euler],
            &[&blocks::rotation_earth_to_body(&euler)],
            &[&column_major(&frames::rotation_earth_to_body(&euler))],
            &point,
        );
        b.check(
            "euler_rate_matrix",
            frames::SOURCE,
            &[&euler],
            &[&blocks::euler_rate_matrix(&euler)],
            &[&column_major(&frames::euler_rate_matrix(&euler))],
            &point,
        );
        b.check(
            "euler_rate_matrix_inverse",
            frames::SOURCE,
            &[&euler],
            &[&blocks::euler_rate_matrix_inverse(&euler)],
            &[&column_major(&frames::euler_rate_matrix_inverse(&euler))],
            &point,
        );
        b.check(
            "gravity_body",
            frames::SOURCE,
            &[&euler, &[m, g]],
            &[&blocks::gravity_body(&euler, &[m, g])],
            &[&frames::gravity_body(&Attitude::new(&euler), m, g)],
            &point,
        );
        b.check(
            "velocity_ned",
            frames::SOURCE,
            &[&euler, &velocity],
            &[&blocks::velocity_ned(&euler, &velocity)],
            &[&frames::velocity_ned(&Attitude::new(&euler), &velocity)],
            &point,
        );
        // The NED velocity of this sample read as V^E: V^b = R_E^b V^E, and its
        // derivatives by roll and pitch by forward AD through the oracle.
        let (v_b, dv_b) = blocks::velocity_body(&euler, &velocity);
        let tilted = [
            Dual::<2>::variable(euler[0], 0),
            Dual::<2>::variable(euler[1], 1),
            Dual::<2>::constant(euler[2]),
        ];
        let v_dual = Attitude::new(&tilted).earth_to_body(&velocity.map(Dual::<2>::constant));
        let dv_ref: Vec<f64> = (0..2)
            .flat_map(|angle| v_dual.iter().map(move |v| v.grad[angle]))
            .collect();
        b.check(
            "velocity_body",
            frames::SOURCE,
            &[&euler, &velocity],
            &[&v_b, &dv_b],
            &[&Attitude::new(&euler).earth_to_body(&velocity), &dv_ref],
            &point,
        );
        b.check(
            "drag_force",
            rotors::SOURCE,
            &[&velocity, &n, &params],
            &[&blocks::drag_force(&velocity, &n, &params)],
            &[&rotors::drag_force(&velocity, &n, &airframe)],
            &point,
        );
        let (thrust, torque) = blocks::rotor_thrust_torque(&n, &velocity, &params);
        let (thrust_ref, torque_ref) = rotors::rotor_thrust_torque(&n, &velocity, &airframe);
        b.check(
            "rotor_thrust_torque",
            rotors::SOURCE,
            &[&n, &velocity, &params],
            &[&thrust, &torque],
            &[&thrust_ref, &torque_ref],
            &point,
        );
        let (force, moment) = blocks::rotor_forces_moments(&n, &velocity, &params);
        let (force_ref, moment_ref) = rotors::rotor_forces_moments(&n, &velocity, &airframe);
        b.check(
            "rotor_forces_moments",
            rotors::SOURCE,
            &[&n, &velocity, &params],
            &[&force, &moment],
            &[&force_ref, &moment_ref],
            &point,
        );
        b.check(
            "angular_momentum",
            rotors::SOURCE,
            &[&rates, &n, &params],
            &[&blocks::angular_momentum(&rates, &n, &params)],
            &[&rotors::angular_momentum(&rates, &n, &airframe)],
            &point,
        );
        // At rest the oracle's wrench is G [n1^2 .. n4^2]: T = -F_T[z], then
        // L, M, N; the terms of row i are G_ij n_j^2, of scale S(G_ij) n_j^2.
        let g_matrix = blocks::allocation_matrix(&params);
        let g_scale = b.function("allocation_matrix").scales(&[&params]).remove(0);
        let (force_rest, moment_rest) = rotors::rotor_forces_moments(&n, &[0.0; 3], &airframe);
        let wrench_rest = [
            -force_rest[2],
            moment_rest[0],
            moment_rest[1],
            moment_rest[2],
        ];
        let row =
            |of: &[f64], i: usize| -> f64 { (0..4).map(|j| of[i + 4 * j] * n[j] * n[j]).sum() };
        let wrench: [f64; 4] = core::array::from_fn(|i| row(&g_matrix, i));
        let scale: [f64; 4] =
            core::array::from_fn(|i| (0..4).map(|j| g_scale[i + 4 * j] * n[j] * n[j]).sum());
        assert_entries_agree(
            "blocks::allocation_matrix",
            Reference::Oracle(rotors::SOURCE),
            |i| format!("(G n^2)[{}]", ["T", "L", "M", "N"][i]),
            &wrench,
            &wrench_rest,
            &allowance(&scale),
            || {
                format!(
                    " got      {wrench:?}\n expected {wrench_rest:?}\n at {}",
                    point()
                )
            },
        );
    }
    for (name, used) in &blocks_ir.worst {
        eprintln!("{name}: worst {used:.2e} of the term-scale allowance");
    }
}

/// `H * H^-1 = I` between the two generated blocks, away from gimbal lock:
/// each entry of the product within the allowance of its terms
/// `sum_k |H_ik| |H^-1_kj|`.
#[test]
fn euler_rate_blocks_are_inverse() {
    let mut rng = SplitMix64::new(0xb10c_0002);
    for _ in 0..200 {
        let euler = sampling::euler(&mut rng);
        let h = Matrix3::from_column_slice(&blocks::euler_rate_matrix(&euler));
        let h_inv = Matrix3::from_column_slice(&blocks::euler_rate_matrix_inverse(&euler));
        let product = h * h_inv;
        let terms = h.abs() * h_inv.abs();
        assert_entries_agree(
            "blocks::euler_rate_matrix * blocks::euler_rate_matrix_inverse",
            Reference::Other("the identity"),
            |i| format!("(H H^-1)[{}, {}]", i % 3, i / 3),
            product.as_slice(),
            Matrix3::<f64>::identity().as_slice(),
            &allowance(terms.as_slice()),
            || format!("at {euler:?}"),
        );
    }
}
