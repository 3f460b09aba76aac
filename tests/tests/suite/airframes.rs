//! The multirotors of `codegen/airframes/` (`quad_x`, `hex_x`, `octa_cox`,
//! and `hex_tilt` with thrust axes off `z_b`, each with Euler angles and
//! with a quaternion) against the independent
//! multirotor oracle (`dronegen_tests::oracle::multirotor`, written from
//! docs/model.md "Multirotors from a rotor table", its rotor table read from
//! the same airframe file): `f`, `A`, `B` at random states, rotor speeds and
//! parameter sets, entry by entry within the term-scale allowance
//! (`dronegen_tests::scale`); the model types against the raw functions;
//! the generated allocation matrix against the oracle's (PX4's
//! effectiveness matrix with `k n^2` thrust); motor 1's signs.

use drone_dynamics::{
    HexTilt, HexTiltParams, HexTiltQuat, HexX, HexXParams, HexXQuat, OctaCox, OctaCoxParams,
    OctaCoxQuat, ParameterSet, QuadX, QuadXParams, QuadXQuat, hex_tilt, hex_tilt_quat, hex_x,
    hex_x_quat, octa_cox, octa_cox_quat, quad_x, quad_x_quat, state,
};
use dronegen_emit::ir::Output;
use dronegen_tests::compare::{
    Reference, allowance, assert_entries_agree, entry_label, worst_entry,
};
use dronegen_tests::forward_ad::linearize;
use dronegen_tests::oracle::multirotor::{Multirotor, RotorTable, SOURCE};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};

/// Random points per model and function.
const SAMPLES: usize = 10_000;

/// The agreement asked of every entry, relative to its term scale `S`
/// (issue 18's acceptance): `1e-9 S`. The tests also report the worst
/// entry in units of the house allowance `TERM_ROUNDING eps S`
/// (`dronegen_tests::compare`), which the Euler models keep and the
/// quaternion models' rotation entries exceed by a small factor over 10^4
/// points (the oracle's quaternion products through Dual numbers round
/// differently from the IR's rotation).
const RELATIVE_TO_SCALE: f64 = 1e-9;

/// Checks one output within `RELATIVE_TO_SCALE * S`; returns the worst
/// entry in units of the house allowance.
#[track_caller]
fn agree(
    what: &str,
    output: &Output,
    got: &[f64],
    expected: &[f64],
    scale: &[f64],
    point: impl FnOnce() -> String,
) -> f64 {
    let allowed: Vec<f64> = scale.iter().map(|s| RELATIVE_TO_SCALE * s).collect();
    assert_entries_agree(
        what,
        Reference::Oracle(SOURCE),
        |i| entry_label(output, i),
        got,
        expected,
        &allowed,
        point,
    );
    worst_entry(got, expected, &allowance(scale)).1
}

/// Random rotor speeds in `[0, 2 n_h)`, `n_h` the oracle's hover speed.
fn rotor_speeds<const N: usize>(rng: &mut SplitMix64, p: &Multirotor<N>) -> [f64; N] {
    let top = 2.0 * p.hover_rotor_speed();
    core::array::from_fn(|_| rng.uniform(0.0, top))
}

/// A random parameter set from the declared sampling ranges, checked valid.
fn parameters<P: ParameterSet>(rng: &mut SplitMix64, from_array: impl Fn(&[f64]) -> P) -> P {
    let values: Vec<f64> = P::SAMPLES
        .iter()
        .map(|&range| sampling::draw(rng, range))
        .collect();
    let p = from_array(&values);
    p.validate()
        .unwrap_or_else(|e| panic!("{}: sampled parameters rejected: {e}", P::MODEL));
    p
}

/// The checks of one airframe model: `$module` its generated module,
/// `$model` its model type, `$params` the parameter struct (the rotor count
/// and the state length are the module's), `$oracle` the oracle's dynamics
/// (`dynamics_euler` or `dynamics_quaternion`), `$state` the state sampler.
macro_rules! airframe_test {
    (
        $test:ident, $file:literal, $module:ident, $model:ident, $params:ident,
        $oracle:ident, $state:expr, $seed:literal
    ) => {
        #[test]
        fn $test() {
            const ROTORS: usize = $module::rotor::LEN;
            const STATES: usize = $module::state::LEN;
            let model_name = stringify!($module);
            let table = RotorTable::<ROTORS>::load($file);
            let f_function = ScaledFunction::load(model_name, "dynamics");
            let ab_function = ScaledFunction::load(model_name, "jacobians");
            let mut rng = SplitMix64::new($seed);
            let (mut worst_f, mut worst_a, mut worst_b) = (0.0_f64, 0.0_f64, 0.0_f64);
            for k in 0..SAMPLES {
                let p = parameters(&mut rng, |v| {
                    $params::from_array(&v.try_into().expect("parameter count"))
                });
                let params = p.to_array();
                let oracle = table.airframe(&p);
                let state: fn(&mut SplitMix64) -> [f64; STATES] = $state;
                let x = state(&mut rng);
                let u = rotor_speeds(&mut rng, &oracle);
                let point = || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {p:?}");
                let inputs: [&[f64]; 3] = [&x, &u, &params];

                let got = $module::dynamics(&x, &u, &params);
                let expected = oracle.$oracle(&x, &u);
                let scale = f_function.scales(&inputs);
                worst_f = worst_f.max(agree(
                    &f_function.name(),
                    f_function.output(0),
                    &got,
                    &expected,
                    &scale[0],
                    point,
                ));

                let (a, b) = $module::jacobians(&x, &u, &params);
                let (_, a_oracle, b_oracle) = linearize::<{ STATES + ROTORS }, STATES, ROTORS>(
                    |x, u| oracle.$oracle(x, u),
                    &x,
                    &u,
                );
                let scale = ab_function.scales(&inputs);
                worst_a = worst_a.max(agree(
                    &ab_function.name(),
                    ab_function.output(0),
                    &a,
                    a_oracle.as_slice(),
                    &scale[0],
                    point,
                ));
                worst_b = worst_b.max(agree(
                    &ab_function.name(),
                    ab_function.output(1),
                    &b,
                    b_oracle.as_slice(),
                    &scale[1],
                    point,
                ));

                if k % 100 == 0 {
                    let model = $model::new(p).unwrap_or_else(|e| panic!("sample {k}: {e}"));
                    assert_eq!(model.dynamics(&x, &u), got, "sample {k}: {model_name}::dynamics");
                    assert_eq!(model.jacobians(&x, &u), (a, b), "sample {k}: jacobians");
                }
            }
            eprintln!(
                "{model_name}: worst f {worst_f:.2e}, A {worst_a:.2e}, B {worst_b:.2e} of TERM_ROUNDING eps S over {SAMPLES} samples (checked within {RELATIVE_TO_SCALE:e} S)"
            );
        }
    };
}

airframe_test!(
    quad_x_matches_the_oracle,
    "quad_x",
    quad_x,
    QuadX,
    QuadXParams,
    dynamics_euler,
    sampling::state,
    0xa1_0001
);
airframe_test!(
    quad_x_quat_matches_the_oracle,
    "quad_x",
    quad_x_quat,
    QuadXQuat,
    QuadXParams,
    dynamics_quaternion,
    sampling::quaternion_state,
    0xa1_0002
);
airframe_test!(
    hex_x_matches_the_oracle,
    "hex_x",
    hex_x,
    HexX,
    HexXParams,
    dynamics_euler,
    sampling::state,
    0xa1_0003
);
airframe_test!(
    hex_x_quat_matches_the_oracle,
    "hex_x",
    hex_x_quat,
    HexXQuat,
    HexXParams,
    dynamics_quaternion,
    sampling::quaternion_state,
    0xa1_0004
);
airframe_test!(
    hex_tilt_matches_the_oracle,
    "hex_tilt",
    hex_tilt,
    HexTilt,
    HexTiltParams,
    dynamics_euler,
    sampling::state,
    0xa1_0007
);
airframe_test!(
    hex_tilt_quat_matches_the_oracle,
    "hex_tilt",
    hex_tilt_quat,
    HexTiltQuat,
    HexTiltParams,
    dynamics_quaternion,
    sampling::quaternion_state,
    0xa1_0008
);
airframe_test!(
    octa_cox_matches_the_oracle,
    "octa_cox",
    octa_cox,
    OctaCox,
    OctaCoxParams,
    dynamics_euler,
    sampling::state,
    0xa1_0005
);
airframe_test!(
    octa_cox_quat_matches_the_oracle,
    "octa_cox",
    octa_cox_quat,
    OctaCoxQuat,
    OctaCoxParams,
    dynamics_quaternion,
    sampling::quaternion_state,
    0xa1_0006
);

/// The generated allocation matrix of each airframe at its defaults against
/// the oracle's, PX4's effectiveness matrix of the same rotor table
/// (`src/modules/control_allocator/ActuatorEffectiveness/
/// ActuatorEffectivenessRotors.cpp`: moment `r x (CT a) - KM CT a`, thrust
/// `CT a`) with `CT = k`, `KM CT = k_i kq`.
#[test]
fn allocation_matrices_are_the_effectiveness_matrices() {
    /// Every rotor-speed model's generated allocation against PX4's
    /// formula for the table of its airframe file, at its defaults.
    struct Check;
    impl drone_dynamics::TypeVisitor for Check {
        type Output = ();
        fn visit<M: drone_dynamics::Model>(self) {}
        fn visit_multirotor<
            const NX: usize,
            const NU: usize,
            M: drone_dynamics::Multirotor<NX, NU>,
        >(
            self,
        ) {
            let p = M::Params::default();
            let generated = M::new(p).unwrap().allocation();
            let oracle = RotorTable::<NU>::load(M::AIRFRAME)
                .airframe(&p)
                .allocation();
            for col in 0..NU {
                let scale = (0..6).fold(0.0_f64, |m, row| m.max(oracle[row][col].abs()));
                for row in 0..6 {
                    let (got, want) = (generated[(row, col)], oracle[row][col]);
                    assert!(
                        (got - want).abs() <= 1e-12 * scale,
                        "{}: G[{row}, {col}] generated {got:e}, PX4's formula {want:e}",
                        M::NAME
                    );
                }
            }
        }
    }
    for name in drone_dynamics::MODELS {
        drone_dynamics::visit_model_type(name, Check).unwrap();
    }
}

/// docs/model.md "Multirotors from a rotor table", motor 1's signs, with
/// `Jxz = 0` (roll does not leak into yaw): at rest and level, more speed on
/// motor 1 alone gives, for `quad_x` (front-right, counter-clockwise),
/// negative roll, positive pitch and positive yaw acceleration; for `hex_x`
/// (right, clockwise), negative roll, no pitch and negative yaw.
#[test]
fn motor_one_signs() {
    // the body-rate rows of B's first column (motor 1)
    fn response(b_col: &[f64]) -> [f64; 3] {
        [b_col[state::P], b_col[state::Q], b_col[state::R]]
    }
    let q = QuadXParams {
        jxz: 0.0,
        ..QuadXParams::default()
    };
    let n = [table_hover::<{ quad_x::rotor::LEN }>("quad_x", &q); quad_x::rotor::LEN];
    let (_, b) = quad_x::jacobians(&[0.0; state::LEN], &n, &q.to_array());
    let [p, qd, r] = response(&b[..state::LEN]);
    assert!(
        p < 0.0 && qd > 0.0 && r > 0.0,
        "quad_x motor 1: {p} {qd} {r}"
    );

    let h = HexXParams {
        jxz: 0.0,
        ..HexXParams::default()
    };
    let n = [table_hover::<{ hex_x::rotor::LEN }>("hex_x", &h); hex_x::rotor::LEN];
    let (_, b) = hex_x::jacobians(&[0.0; state::LEN], &n, &h.to_array());
    let [p, qd, r] = response(&b[..state::LEN]);
    assert!(p < 0.0 && r < 0.0, "hex_x motor 1: {p} {qd} {r}");
    assert!(qd.abs() <= 1e-12 * p.abs(), "hex_x motor 1 pitches: {qd}");
}

/// The oracle's hover speed of an airframe file with parameters `p`.
fn table_hover<const N: usize>(file: &str, p: &impl ParameterSet) -> f64 {
    RotorTable::<N>::load(file).airframe(p).hover_rotor_speed()
}

/// `octa_cox`'s coaxial pairs sit at `z = -0.1` and `+0.1`: with vertical
/// axes a vertical force has no arm along its own line, so the heights
/// leave the moments unchanged (docs/model.md).
#[test]
fn coaxial_heights_leave_the_moments_unchanged() {
    let p = OctaCoxParams::default();
    let mut flat = p;
    for rotor in 1..=octa_cox::rotor::LEN {
        flat.set(&format!("z{rotor}"), 0.0).expect("z parameters");
    }
    assert_ne!(p, flat, "the file's heights are not zero");
    let mut rng = SplitMix64::new(0xa1_0007);
    for _ in 0..100 {
        let x = sampling::state(&mut rng);
        let u: [f64; octa_cox::rotor::LEN] = core::array::from_fn(|_| rng.uniform(0.0, 150.0));
        let (a, b) = (
            octa_cox::dynamics(&x, &u, &p.to_array()),
            octa_cox::dynamics(&x, &u, &flat.to_array()),
        );
        for j in 0..state::LEN {
            assert!(
                (a[j] - b[j]).abs() <= 1e-12 * (1.0 + b[j].abs()),
                "xdot[{j}]: {} with the file's heights, {} flat",
                a[j],
                b[j]
            );
        }
    }
}
