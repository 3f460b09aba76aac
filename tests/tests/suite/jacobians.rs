//! The generated Jacobians `A = df/dx`, `B = df/du` of both models against
//! central finite differences of the generated `f` and against the
//! oracle's own derivatives (forward-mode AD); the combined function against
//! the separate ones; the column-major layout of the flat arrays. Every
//! comparison is entry by entry, relative to the size of the terms the
//! entry is summed from (`dronegen_tests::scale`).

use drone_dynamics::{
    Quadrotor, QuadrotorParams, RigidBody, RigidBodyParams, quadrotor, rigid_body, state, wrench,
};
use dronegen_tests::compare::{Reference, assert_entries_agree, assert_output_agrees, entry_label};
use dronegen_tests::finite_difference::{central_difference, five_point_difference, step};
use dronegen_tests::oracle::{self, Airframe, MassProperties};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};
use nalgebra::{SMatrix, SVector};

/// Random points per model.
const SAMPLES: usize = 300;

/// A finite-difference scheme and how closely it must agree.
struct Scheme {
    name: &'static str,
    /// Step relative to `max(1, |x_j|)`.
    rel_step: f64,
    /// Largest error allowed beyond the scheme's own round-off, relative to
    /// the term scale of the analytic entry (`dronegen_tests::scale`).
    tolerance: f64,
}

/// Central differences, step `1e-6`: truncation about `h^2 |f'''| / 6`.
const CENTRAL: Scheme = Scheme {
    name: "central",
    rel_step: 1e-6,
    tolerance: 1e-6,
};

/// The five-point stencil, step `1e-3`: truncation and round-off near
/// `1e-12` of the function's scale, so it checks tighter.
const FIVE_POINT: Scheme = Scheme {
    name: "five-point",
    rel_step: 1e-3,
    tolerance: 1e-7,
};

/// The round-off of a difference quotient of `f_i` with step `h` is about
/// `eps * S_i / h`, `S_i` the term scale of `f_i` (its terms round, not its
/// result); this many times that is allowed on top of the truncation.
const ROUNDOFF_MARGIN: f64 = 16.0;

/// The allowance of each entry of an analytic Jacobian (12 rows, `C`
/// columns, flat column-major) against a finite difference: the scheme's
/// tolerance times the entry's term scale, plus the round-off of the
/// difference quotient, `ROUNDOFF_MARGIN * eps * S_f_i / h_j`.
fn difference_allowance<const C: usize>(
    scheme: &Scheme,
    entry_scale: &[f64],
    f_scale: &[f64],
    steps: &[f64; C],
) -> Vec<f64> {
    (0..12 * C)
        .map(|k| {
            let (i, j) = (k % 12, k / 12);
            scheme.tolerance * entry_scale[k]
                + ROUNDOFF_MARGIN * f64::EPSILON * f_scale[i] / steps[j]
        })
        .collect()
}

/// A generated `dynamics(x, u, params)`.
type Dynamics<const NU: usize, const NP: usize> =
    fn(&[f64; 12], &[f64; NU], &[f64; NP]) -> [f64; 12];

/// A generated `jacobians(x, u, params) -> (A, B)`, flat column-major.
type Jacobians<const NU: usize, const NB: usize, const NP: usize> =
    fn(&[f64; 12], &[f64; NU], &[f64; NP]) -> ([f64; 144], [f64; NB]);

/// Checks A and B of one point against finite differences of `f` with both
/// schemes; returns the worst fraction of the allowance used by each
/// (central, five-point). `function` is the model's
/// `dynamics_and_jacobians`, for the term scales of `f`, `A` and `B`.
fn check_point<const NU: usize, const NB: usize, const NP: usize>(
    function: &ScaledFunction,
    label: &str,
    f: Dynamics<NU, NP>,
    jac: Jacobians<NU, NB, NP>,
    x: &[f64; 12],
    u: &[f64; NU],
    params: &[f64; NP],
) -> [f64; 2] {
    let (a, b) = jac(x, u, params);
    let scales = function.scales(&[x, u, params]);
    let mut worst = [0.0; 2];
    for (k, scheme) in [CENTRAL, FIVE_POINT].iter().enumerate() {
        let (a_fd, b_fd) = if k == 0 {
            (
                central_difference(|x: &[f64; 12]| f(x, u, params), x, scheme.rel_step),
                central_difference(|u: &[f64; NU]| f(x, u, params), u, scheme.rel_step),
            )
        } else {
            (
                five_point_difference(|x: &[f64; 12]| f(x, u, params), x, scheme.rel_step),
                five_point_difference(|u: &[f64; NU]| f(x, u, params), u, scheme.rel_step),
            )
        };
        let x_steps = x.map(|v| step(v, scheme.rel_step));
        let u_steps = u.map(|v| step(v, scheme.rel_step));
        let against = format!("{} differences of the dynamics", scheme.name);
        let context = || format!("{label}\n x = {x:?}\n u = {u:?}\n params = {params:?}");
        let used_a = assert_entries_agree(
            &function.name(),
            Reference::Other(&against),
            |i| entry_label(function.output(1), i),
            &a,
            a_fd.as_slice(),
            &difference_allowance(scheme, &scales[1], &scales[0], &x_steps),
            context,
        );
        let used_b = assert_entries_agree(
            &function.name(),
            Reference::Other(&against),
            |i| entry_label(function.output(2), i),
            &b,
            b_fd.as_slice(),
            &difference_allowance(scheme, &scales[2], &scales[0], &u_steps),
            context,
        );
        worst[k] = used_a.max(used_b);
    }
    worst
}

#[test]
fn quadrotor_jacobians_match_finite_differences() {
    let function = ScaledFunction::load("quadrotor", "dynamics_and_jacobians");
    let mut rng = SplitMix64::new(0x1ac_0001);
    let mut worst = [0.0_f64; 2];
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let mut x = sampling::state(&mut rng);
        let mut u = sampling::rotor_speeds(&mut rng, &airframe);
        // Now and then a stopped rotor (the thrust polynomial is multiplied
        // out, so n = 0 is smooth) or no inflow.
        if k % 10 == 0 {
            u[(k / 10) % 4] = 0.0;
        }
        if k % 7 == 0 {
            x[state::W] = 0.0;
        }
        let label = format!("quadrotor sample {k}");
        let err = check_point(
            &function,
            &label,
            quadrotor::dynamics,
            quadrotor::jacobians,
            &x,
            &u,
            &airframe.to_array(),
        );
        worst = core::array::from_fn(|i| worst[i].max(err[i]));
    }
    eprintln!(
        "quadrotor jacobians over {SAMPLES} samples: worst {:.2e} (central), {:.2e} (five-point) of the allowance",
        worst[0], worst[1]
    );
}

#[test]
fn rigid_body_jacobians_match_finite_differences() {
    let function = ScaledFunction::load("rigid_body", "dynamics_and_jacobians");
    let mut rng = SplitMix64::new(0x1ac_0002);
    let mut worst = [0.0_f64; 2];
    for k in 0..SAMPLES {
        let body = sampling::mass_properties(&mut rng);
        let x = sampling::state(&mut rng);
        let u = sampling::wrench(&mut rng);
        let label = format!("rigid_body sample {k}");
        let err = check_point(
            &function,
            &label,
            rigid_body::dynamics,
            rigid_body::jacobians,
            &x,
            &u,
            &body.to_array(),
        );
        worst = core::array::from_fn(|i| worst[i].max(err[i]));
    }
    eprintln!(
        "rigid_body jacobians over {SAMPLES} samples: worst {:.2e} (central), {:.2e} (five-point) of the allowance",
        worst[0], worst[1]
    );
}

/// Compares the generated `A`, `B` (flat column-major) with the oracle's
/// forward-mode derivatives, entry by entry within the term-scale
/// allowance; returns the worst fraction of it used.
fn check_against_oracle<const C: usize>(
    function: &ScaledFunction,
    source: &str,
    inputs: [&[f64]; 3],
    (a, b): (&[f64], &[f64]),
    (oracle_a, oracle_b): (&SMatrix<f64, 12, 12>, &SMatrix<f64, 12, C>),
    context: impl Fn() -> String,
) -> f64 {
    let scales = function.scales(&inputs);
    let used_a = assert_output_agrees(
        &function.name(),
        Reference::Oracle(source),
        function.output(0),
        a,
        oracle_a.as_slice(),
        &scales[0],
        &context,
    );
    let used_b = assert_output_agrees(
        &function.name(),
        Reference::Oracle(source),
        function.output(1),
        b,
        oracle_b.as_slice(),
        &scales[1],
        &context,
    );
    used_a.max(used_b)
}

#[test]
fn quadrotor_jacobians_match_oracle() {
    let function = ScaledFunction::load("quadrotor", "jacobians");
    let mut rng = SplitMix64::new(0x1ac_0005);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let params = sampling::airframe(&mut rng);
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &params);
        let p = params.to_array();
        let (a, b) = quadrotor::jacobians(&x, &u, &p);
        let (_, oracle_a, oracle_b) =
            oracle::quadrotor::linearization(&x, &u, &Airframe::from(&params));
        let used = check_against_oracle(
            &function,
            oracle::quadrotor::SOURCE,
            [&x, &u, &p],
            (&a, &b),
            (&oracle_a, &oracle_b),
            || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {params:?}"),
        );
        worst = worst.max(used);
    }
    eprintln!("quadrotor jacobians vs oracle AD: worst {worst:.2e} of the term-scale allowance");
}

#[test]
fn rigid_body_jacobians_match_oracle() {
    let function = ScaledFunction::load("rigid_body", "jacobians");
    let mut rng = SplitMix64::new(0x1ac_0006);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let params = sampling::mass_properties(&mut rng);
        let x = sampling::state(&mut rng);
        let u = sampling::wrench(&mut rng);
        let p = params.to_array();
        let (a, b) = rigid_body::jacobians(&x, &u, &p);
        let (_, oracle_a, oracle_b) =
            oracle::rigid_body::linearization(&x, &u, &MassProperties::from(&params));
        let used = check_against_oracle(
            &function,
            oracle::rigid_body::SOURCE,
            [&x, &u, &p],
            (&a, &b),
            (&oracle_a, &oracle_b),
            || format!("sample {k}\n x = {x:?}\n u = {u:?}\n params = {params:?}"),
        );
        worst = worst.max(used);
    }
    eprintln!("rigid_body jacobians vs oracle AD: worst {worst:.2e} of the term-scale allowance");
}

/// `dynamics_and_jacobians` may share terms differently than the separate
/// functions: each entry of it agrees with theirs within the term-scale
/// allowance. Returns the worst fraction of it used, and whether all were
/// identical bit for bit.
fn check_combined(
    function: &ScaledFunction,
    label: &str,
    inputs: [&[f64]; 3],
    combined: [&[f64]; 3],
    separate: [&[f64]; 3],
) -> (f64, bool) {
    let scales = function.scales(&inputs);
    let mut worst = 0.0_f64;
    let mut identical = true;
    for k in 0..3 {
        worst = worst.max(assert_output_agrees(
            &function.name(),
            Reference::Other("the separate dynamics and jacobians"),
            function.output(k),
            combined[k],
            separate[k],
            &scales[k],
            || format!("{label}\n inputs = {inputs:?}"),
        ));
        identical &= combined[k]
            .iter()
            .zip(separate[k])
            .all(|(a, b)| a.to_bits() == b.to_bits());
    }
    (worst, identical)
}

#[test]
fn combined_function_equals_separate_ones() {
    let quad = ScaledFunction::load("quadrotor", "dynamics_and_jacobians");
    let rigid = ScaledFunction::load("rigid_body", "dynamics_and_jacobians");
    let mut rng = SplitMix64::new(0x1ac_0003);
    let (mut worst, mut all_identical) = (0.0_f64, true);
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let (f, a, b) = quadrotor::dynamics_and_jacobians(&x, &u, &params);
        let f1 = quadrotor::dynamics(&x, &u, &params);
        let (a1, b1) = quadrotor::jacobians(&x, &u, &params);
        let (used, identical) = check_combined(
            &quad,
            &format!("quadrotor sample {k}"),
            [&x, &u, &params],
            [&f, &a, &b],
            [&f1, &a1, &b1],
        );
        worst = worst.max(used);
        all_identical &= identical;

        let body = sampling::mass_properties(&mut rng);
        let params = body.to_array();
        let w = sampling::wrench(&mut rng);
        let (f, a, b) = rigid_body::dynamics_and_jacobians(&x, &w, &params);
        let f1 = rigid_body::dynamics(&x, &w, &params);
        let (a1, b1) = rigid_body::jacobians(&x, &w, &params);
        let (used, identical) = check_combined(
            &rigid,
            &format!("rigid_body sample {k}"),
            [&x, &w, &params],
            [&f, &a, &b],
            [&f1, &a1, &b1],
        );
        worst = worst.max(used);
        all_identical &= identical;
    }
    eprintln!(
        "dynamics_and_jacobians vs separate: worst {worst:.2e} of the term-scale allowance, bit-identical: {all_identical}"
    );
}

/// The generated flat arrays of `dynamics_and_jacobians` against the IR's
/// own evaluator, whose dense outputs are laid out column-major from the
/// IR's `(row, col)` of each non-zero.
fn against_the_ir(function: &ScaledFunction, inputs: [&[f64]; 3], generated: [&[f64]; 3]) {
    let (values, scales) = function.evaluate(&inputs);
    for k in 0..3 {
        assert_output_agrees(
            &function.name(),
            Reference::Other("the IR's evaluator (dense, column-major)"),
            function.output(k),
            generated[k],
            &values[k],
            &scales[k],
            || format!("inputs = {inputs:?}"),
        );
    }
}

/// The flat arrays are column-major, `A[row + rows*col]`, as the IR lays
/// out its outputs (checked against the IR's evaluator), and the nalgebra
/// wrappers hold the same numbers.
#[test]
fn flat_jacobians_are_column_major() {
    let quad_ir = ScaledFunction::load("quadrotor", "dynamics_and_jacobians");
    let rigid_ir = ScaledFunction::load("rigid_body", "dynamics_and_jacobians");
    let mut rng = SplitMix64::new(0x1ac_0004);
    let mut airframes = vec![QuadrotorParams::default()];
    airframes.extend((0..20).map(|_| sampling::airframe(&mut rng)));
    for params in airframes {
        let model = Quadrotor::new(params).expect("sampled airframes are valid");
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &params);
        let (f, a, b) = model.dynamics_and_jacobians(&x, &u);
        against_the_ir(&quad_ir, [&x, &u, &params.to_array()], [&f, &a, &b]);
        let (am, bm) = model.jacobian_matrices(&SVector::from(x), &SVector::from(u));
        let (a, b) = model.jacobians(&x, &u);
        assert_eq!(am.as_slice(), &a[..], "quadrotor A");
        assert_eq!(bm.as_slice(), &b[..], "quadrotor B");
        assert_eq!(am[(state::W, state::Q)], a[state::W + 12 * state::Q]);
        assert_eq!(
            model.dynamics_vector(&SVector::from(x), &SVector::from(u)),
            SVector::from(model.dynamics(&x, &u))
        );
    }
    let mut bodies = vec![RigidBodyParams::default()];
    bodies.extend((0..20).map(|_| sampling::mass_properties(&mut rng)));
    for body in bodies {
        let rigid = RigidBody::new(body).expect("sampled mass properties are valid");
        let x = sampling::state(&mut rng);
        let w = sampling::wrench(&mut rng);
        let (f, a, b) = rigid.dynamics_and_jacobians(&x, &w);
        against_the_ir(&rigid_ir, [&x, &w, &body.to_array()], [&f, &a, &b]);
        let (am, bm) = rigid.jacobian_matrices(&SVector::from(x), &SVector::from(w));
        let (a, b) = rigid.jacobians(&x, &w);
        assert_eq!(am.as_slice(), &a[..], "rigid_body A");
        assert_eq!(bm.as_slice(), &b[..], "rigid_body B");
        assert_eq!(bm[(state::P, wrench::L)], b[state::P + 12 * wrench::L]);
        assert_eq!(
            rigid.dynamics_vector(&SVector::from(x), &SVector::from(w)),
            SVector::from(rigid.dynamics(&x, &w))
        );
    }
}

/// What the `_into` methods must leave where the IR has no structural
/// non-zero: the arrays are filled with it before the call.
const UNTOUCHED: f64 = -7.5;

/// `jacobians_into` and `dynamics_and_jacobians_into` of both model types
/// write exactly the structural non-zeros of the IR (the positions come from
/// the IR, not from the generated code), with the bits of the array-returning
/// methods, and leave every other entry as the caller left it.
#[test]
fn into_methods_write_the_structural_nonzeros_only() {
    fn check<const NB: usize>(
        model: &str,
        returned: ([f64; 12], [f64; 144], [f64; NB]),
        separate: ([f64; 144], [f64; NB]),
        into: impl Fn(&mut [f64; 12], &mut [f64; 144], &mut [f64; NB]),
        into_separate: impl Fn(&mut [f64; 144], &mut [f64; NB]),
    ) {
        let ir = dronegen_tests::ir::load(model);
        let expect = |name: &str, output: &str, rows: usize, dense: &[f64]| -> Vec<f64> {
            let mut want = vec![UNTOUCHED; dense.len()];
            for (row, col) in dronegen_tests::ir::nonzero_positions(&ir, name, output) {
                want[row + rows * col] = dense[row + rows * col];
            }
            want
        };
        let bits = |values: &[f64]| -> Vec<u64> { values.iter().map(|v| v.to_bits()).collect() };
        let (mut f, mut a, mut b) = ([UNTOUCHED; 12], [UNTOUCHED; 144], [UNTOUCHED; NB]);
        into(&mut f, &mut a, &mut b);
        let name = "dynamics_and_jacobians";
        assert_eq!(bits(&f), bits(&returned.0), "{model}::{name}_into f");
        assert_eq!(
            bits(&a),
            bits(&expect(name, "A", 12, &returned.1)),
            "{model}::{name}_into A"
        );
        assert_eq!(
            bits(&b),
            bits(&expect(name, "B", 12, &returned.2)),
            "{model}::{name}_into B"
        );
        let (mut a, mut b) = ([UNTOUCHED; 144], [UNTOUCHED; NB]);
        into_separate(&mut a, &mut b);
        let name = "jacobians";
        assert_eq!(
            bits(&a),
            bits(&expect(name, "A", 12, &separate.0)),
            "{model}::{name}_into A"
        );
        assert_eq!(
            bits(&b),
            bits(&expect(name, "B", 12, &separate.1)),
            "{model}::{name}_into B"
        );
    }
    let mut rng = SplitMix64::new(0x1a70_0000_0000_0001);
    for _ in 0..20 {
        let params = sampling::airframe(&mut rng);
        let model = Quadrotor::new(params).expect("sampled airframes are valid");
        let (x, u) = (
            sampling::state(&mut rng),
            sampling::rotor_speeds(&mut rng, &params),
        );
        check(
            "quadrotor",
            model.dynamics_and_jacobians(&x, &u),
            model.jacobians(&x, &u),
            |f, a, b| model.dynamics_and_jacobians_into(&x, &u, f, a, b),
            |a, b| model.jacobians_into(&x, &u, a, b),
        );
        let body = sampling::mass_properties(&mut rng);
        let rigid = RigidBody::new(body).expect("sampled mass properties are valid");
        let (x, w) = (sampling::state(&mut rng), sampling::wrench(&mut rng));
        check(
            "rigid_body",
            rigid.dynamics_and_jacobians(&x, &w),
            rigid.jacobians(&x, &w),
            |f, a, b| rigid.dynamics_and_jacobians_into(&x, &w, f, a, b),
            |a, b| rigid.jacobians_into(&x, &w, a, b),
        );
    }
}
