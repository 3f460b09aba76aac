//! The discrete step of the model types (`step`, `step_and_jacobians`;
//! docs/model.md "Discrete step"): `x_next` against the simulator's RK4 over
//! the generated `f` (bit for bit); `F = d x_next / dx` and `G = d x_next / du`
//! against forward-mode AD through the oracle's own RK4 step (independent,
//! exact), against central differences of `step`, and against a dense chain
//! rule written out here; bad step lengths are errors. (CasADi's C of the
//! same step is checked against it in `crates/bench/tests/anchors_agree.rs`.)
//!
//! Every comparison is entry by entry, within the size of the terms the
//! entry is summed from: the IR's term scales of `f`, `A`, `B` at the four
//! stages, carried through the step (`step_scales`).

use drone_dynamics::{
    InputError, MODELS, Model, Multirotor, Quadrotor, QuadrotorParams, RigidBody, TypeVisitor,
    rotor, state, visit_model_type, wrench,
};
use dronegen_tests::compare::{Reference, allowance, assert_entries_agree};
use dronegen_tests::finite_difference::{central_difference, step};
use dronegen_tests::oracle::{self, Airframe, MassProperties};
use dronegen_tests::scale::ScaledFunction;
use dronegen_tests::{SplitMix64, sampling};
use nalgebra::{SMatrix, SVector};

/// Step lengths (s): from a fast inner loop to a slow outer one.
const STEP_LENGTHS: [f64; 4] = [1e-4, 1e-3, 1e-2, 0.05];

/// Points per model and step length.
const SAMPLES: usize = 40;

/// Points are kept where `dt * ||A||_inf <= RESOLVED` both at `x` and at
/// `x_next`: the step resolves the dynamics. Far beyond (a random airframe
/// with a tiny inertia spinning at 5 rad/s has `||A||` in the thousands, a
/// large moment on it spins it up by thousands of rad/s within 0.05 s) RK4
/// is unstable or `x_next` is far from linear in `x` and `u`: `F` grows like
/// `(dt ||A||)^4` from terms that cancel, no two ways of rounding agree and
/// no difference quotient converges.
const RESOLVED: f64 = 2.0;

/// Central differences with the step `cbrt(eps) * max(1, |v|)`: truncation
/// about `h^2 |x_next'''|`, allowed this much of the entry's term scale
/// beyond the round-off allowance below.
const CENTRAL: f64 = 1e-7;
/// `cbrt(f64::EPSILON)`, the step that balances truncation and round-off.
const CENTRAL_STEP: f64 = 6.055_454_452_393_343e-6;

/// Round-off of a difference quotient of `x_next_i` with step `h`: about
/// `eps S(x_next_i) / h`, `S` its term scale; this many times that is allowed.
const ROUNDOFF_MARGIN: f64 = 16.0;

/// One point of a model: the model, the state, the input, the step length.
struct Point<M, const NU: usize> {
    model: M,
    x: [f64; 12],
    u: [f64; NU],
    dt: f64,
}

/// `||A||_inf`, the largest row sum of `|A|` of a flat column-major 12x12 `A`.
fn infinity_norm(a: &[f64; 144]) -> f64 {
    (0..12)
        .map(|i| (0..12).map(|j| a[i + 12 * j].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// [`SAMPLES`] resolved points for `dt`, from `draw` (every fourth from the
/// default parameters, with physical proportions); `jacobian_a` gives `A`
/// at a point, `step` the step.
fn resolved_points<M, const NU: usize>(
    dt: f64,
    rng: &mut SplitMix64,
    mut draw: impl FnMut(&mut SplitMix64, bool) -> (M, [f64; 12], [f64; NU]),
    jacobian_a: impl Fn(&M, &[f64; 12], &[f64; NU]) -> [f64; 144],
    step: impl Fn(&M, &[f64; 12], &[f64; NU], f64) -> [f64; 12],
) -> Vec<Point<M, NU>> {
    let mut points = Vec::new();
    for attempt in 0..200 * SAMPLES {
        let (model, x, u) = draw(rng, attempt % 4 == 0);
        let x_next = step(&model, &x, &u, dt);
        let stiffness = infinity_norm(&jacobian_a(&model, &x, &u))
            .max(infinity_norm(&jacobian_a(&model, &x_next, &u)));
        if dt * stiffness <= RESOLVED {
            points.push(Point { model, x, u, dt });
            if points.len() == SAMPLES {
                return points;
            }
        }
    }
    panic!(
        "only {} of {SAMPLES} points resolved at dt = {dt}",
        points.len()
    );
}

/// A quadrotor point: a random airframe (or the default one), state and
/// rotor speeds; now and then a stopped rotor.
fn draw_quadrotor(rng: &mut SplitMix64, default: bool) -> (Quadrotor, [f64; 12], [f64; 4]) {
    let params = if default {
        QuadrotorParams::default()
    } else {
        sampling::airframe(rng)
    };
    let model = Quadrotor::new(params).expect("sampled airframes are valid");
    let x = sampling::state(rng);
    let mut u = sampling::rotor_speeds(rng, &params);
    if rng.next_f64() < 0.1 {
        u[(rng.next_u64() % 4) as usize] = 0.0;
    }
    (model, x, u)
}

/// A rigid-body point: random mass properties (or the default ones), state and wrench.
fn draw_rigid_body(rng: &mut SplitMix64, default: bool) -> (RigidBody, [f64; 12], [f64; 6]) {
    let params = if default {
        Default::default()
    } else {
        sampling::mass_properties(rng)
    };
    let model = RigidBody::new(params).expect("sampled mass properties are valid");
    let x = sampling::state(rng);
    let u = sampling::wrench(rng);
    (model, x, u)
}

fn quadrotor_points(dt: f64, seed: u64) -> Vec<Point<Quadrotor, 4>> {
    let mut rng = SplitMix64::new(seed);
    resolved_points(
        dt,
        &mut rng,
        draw_quadrotor,
        |m, x, u| m.jacobians(x, u).0,
        Quadrotor::step,
    )
}

fn rigid_body_points(dt: f64, seed: u64) -> Vec<Point<RigidBody, 6>> {
    let mut rng = SplitMix64::new(seed);
    resolved_points(
        dt,
        &mut rng,
        draw_rigid_body,
        |m, x, u| m.jacobians(x, u).0,
        RigidBody::step,
    )
}

/// The point, for failure messages.
fn describe<M: core::fmt::Debug, const NU: usize>(point: &Point<M, NU>) -> String {
    format!(
        "dt = {}, x = {:?}, u = {:?}, model = {:?}",
        point.dt, point.x, point.u, point.model
    )
}

#[test]
fn step_is_the_simulators_rk4_bit_for_bit() {
    // The same operations in the same order over the same `f`: equal bits,
    // so `dronegen simulate` and the step API integrate identically.
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for point in quadrotor_points(dt, 0x57e9_0000 + k as u64) {
            let Point { model, x, u, dt } = point;
            let simulated = dronegen_sim::rk4_step(&model, &x, &u, dt).expect("a valid point");
            assert_eq!(model.step(&x, &u, dt), simulated, "dt = {dt}, x = {x:?}");
            assert_eq!(model.checked_step(&x, &u, dt), Ok(simulated));
        }
    }
}

/// The term scales of one RK4 step at a point: of `x_next`, `F` and `G`
/// (flat column-major), from the IR's term scales of `f`, `A`, `B` at the
/// four stages. `x_next = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)` sums `|x|` and
/// the stages' terms; `F` and `G` are sums of products of the stage
/// Jacobians (the chain rule through the stages), whose scales multiply as
/// magnitude matrices.
struct StepScales {
    x_next: [f64; 12],
    f: Vec<f64>,
    g: Vec<f64>,
}

fn step_scales<const NU: usize>(
    function: &ScaledFunction,
    dynamics: impl Fn(&[f64; 12]) -> [f64; 12],
    x: &[f64; 12],
    u: &[f64; NU],
    params: &[f64],
    dt: f64,
) -> StepScales {
    let eye = SMatrix::<f64, 12, 12>::identity();
    let (mut x_next, mut f, mut g) = (x.map(f64::abs), eye, SMatrix::<f64, 12, NU>::zeros());
    // The stage's point and the scales of its dk/dx, dk/du.
    let mut point = *x;
    let (mut dkx, mut dku) = (
        SMatrix::<f64, 12, 12>::zeros(),
        SMatrix::<f64, 12, NU>::zeros(),
    );
    for (stage, (offset, weight)) in [(0.0, 1.0), (0.5, 2.0), (0.5, 2.0), (1.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let scales = function.scales(&[&point, u, params]);
        let sa = SMatrix::<f64, 12, 12>::from_column_slice(&scales[1]);
        let sb = SMatrix::<f64, 12, NU>::from_column_slice(&scales[2]);
        // dk_s/dx = A_s (I + c dt dk_{s-1}/dx), dk_s/du = A_s c dt dk_{s-1}/du + B_s.
        let (new_dkx, new_dku) = (
            sa * (eye + dkx * (offset * dt)),
            sa * (dku * (offset * dt)) + sb,
        );
        dkx = new_dkx;
        dku = new_dku;
        for i in 0..12 {
            x_next[i] += dt / 6.0 * weight * scales[0][i];
        }
        f += dkx * (dt / 6.0 * weight);
        g += dku * (dt / 6.0 * weight);
        // The next stage's point.
        let next_offset = [0.5, 0.5, 1.0, 0.0][stage];
        let k = dynamics(&point);
        point = core::array::from_fn(|i| x[i] + next_offset * dt * k[i]);
    }
    StepScales {
        x_next,
        f: f.as_slice().to_vec(),
        g: g.as_slice().to_vec(),
    }
}

/// The step scales of a quadrotor point.
fn quadrotor_scales(function: &ScaledFunction, p: &Point<Quadrotor, 4>) -> StepScales {
    let params = p.model.params().to_array();
    step_scales(
        function,
        |z| p.model.dynamics(z, &p.u),
        &p.x,
        &p.u,
        &params,
        p.dt,
    )
}

/// The step scales of a rigid-body point.
fn rigid_body_scales(function: &ScaledFunction, p: &Point<RigidBody, 6>) -> StepScales {
    let params = p.model.params().to_array();
    step_scales(
        function,
        |z| p.model.dynamics(z, &p.u),
        &p.x,
        &p.u,
        &params,
        p.dt,
    )
}

/// `x_next` of `step_and_jacobians` is `step`'s, within the allowance of
/// its terms (its stages use the `x_dot` of the fused
/// `dynamics_and_jacobians`).
fn check_fused_value<M: Model + core::fmt::Debug, const NU: usize>(
    point: &Point<M, NU>,
    x: &M::State,
    u: &M::Input,
    scales: &StepScales,
) {
    let alone = point.model.step(x, u, point.dt);
    let (fused, _, _) = point.model.step_and_jacobians(x, u, point.dt);
    assert_entries_agree(
        "step_and_jacobians x_next",
        Reference::Other("step"),
        |i| format!("x_next[{}]", state::LABELS[i]),
        fused.as_ref(),
        alone.as_ref(),
        &allowance(&scales.x_next),
        || describe(point),
    );
}

#[test]
fn fused_step_is_the_step() {
    let quad = ScaledFunction::load("quadrotor", "dynamics_and_jacobians");
    let rigid = ScaledFunction::load("rigid_body", "dynamics_and_jacobians");
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for p in quadrotor_points(dt, 0xf05e_0000 + k as u64) {
            check_fused_value(&p, &p.x, &p.u, &quadrotor_scales(&quad, &p));
        }
        for p in rigid_body_points(dt, 0xf05e_1000 + k as u64) {
            check_fused_value(&p, &p.x, &p.u, &rigid_body_scales(&rigid, &p));
        }
    }
}

/// The label of entry `k` of the step's `F` (`input = None`) or `G`.
fn step_label(k: usize, input: Option<&[&str]>) -> String {
    let (row, col) = (k % 12, k / 12);
    match input {
        None => format!("F[{}, {}]", state::LABELS[row], state::LABELS[col]),
        Some(labels) => format!("G[{}, {}]", state::LABELS[row], labels[col]),
    }
}

/// `(x_next, F, G)` of a point against the oracle's step by forward AD,
/// each entry within the allowance of its terms; returns the worst
/// fractions of it used (value, Jacobians).
fn check_against_oracle<M: core::fmt::Debug, const NU: usize>(
    point: &Point<M, NU>,
    input_labels: &[&str],
    ours: ([f64; 12], &[f64], &[f64]),
    oracle_step: (SVector<f64, 12>, SMatrix<f64, 12, 12>, SMatrix<f64, 12, NU>),
    scales: &StepScales,
) -> (f64, f64) {
    let (x_next, f, g) = ours;
    let (x_oracle, f_oracle, g_oracle) = oracle_step;
    let source = Reference::Oracle(oracle::discrete::SOURCE);
    let value = assert_entries_agree(
        "RK4 step",
        source,
        |i| format!("x_next[{}]", state::LABELS[i]),
        &x_next,
        x_oracle.as_slice(),
        &allowance(&scales.x_next),
        || describe(point),
    );
    let jf = assert_entries_agree(
        "RK4 step",
        source,
        |k| step_label(k, None),
        f,
        f_oracle.as_slice(),
        &allowance(&scales.f),
        || describe(point),
    );
    let jg = assert_entries_agree(
        "RK4 step",
        source,
        |k| step_label(k, Some(input_labels)),
        g,
        g_oracle.as_slice(),
        &allowance(&scales.g),
        || describe(point),
    );
    (value, jf.max(jg))
}

#[test]
fn jacobians_agree_with_forward_ad_through_the_oracle_step() {
    let quad = ScaledFunction::load("quadrotor", "dynamics_and_jacobians");
    let rigid = ScaledFunction::load("rigid_body", "dynamics_and_jacobians");
    let mut worst = (0.0_f64, 0.0_f64);
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for p in quadrotor_points(dt, 0xad00_0000 + k as u64) {
            let (x_next, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let airframe = Airframe::from(p.model.params());
            let expected = oracle::quadrotor::step_linearization(&p.x, &p.u, &airframe, dt);
            let scales = quadrotor_scales(&quad, &p);
            let e = check_against_oracle(&p, &rotor::LABELS, (x_next, &f, &g), expected, &scales);
            worst = (worst.0.max(e.0), worst.1.max(e.1));
        }
        for p in rigid_body_points(dt, 0xad00_1000 + k as u64) {
            let (x_next, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let body = MassProperties::from(p.model.params());
            let expected = oracle::rigid_body::step_linearization(&p.x, &p.u, &body, dt);
            let scales = rigid_body_scales(&rigid, &p);
            let e = check_against_oracle(&p, &wrench::LABELS, (x_next, &f, &g), expected, &scales);
            worst = (worst.0.max(e.0), worst.1.max(e.1));
        }
    }
    eprintln!(
        "step against forward AD through the oracle's RK4: x_next {:.1e}, F and G {:.1e} of the term-scale allowance",
        worst.0, worst.1
    );
}

/// The allowance of each entry of `F` or `G` against a central difference:
/// `CENTRAL` times the entry's term scale, plus the round-off of the
/// quotient, `ROUNDOFF_MARGIN * eps * S(x_next_i) / h_j`.
fn difference_allowance(entry_scale: &[f64], x_next_scale: &[f64; 12], steps: &[f64]) -> Vec<f64> {
    (0..entry_scale.len())
        .map(|k| {
            let (i, j) = (k % 12, k / 12);
            CENTRAL * entry_scale[k] + ROUNDOFF_MARGIN * f64::EPSILON * x_next_scale[i] / steps[j]
        })
        .collect()
}

/// `F`, `G` of one point against central differences of `step`; returns
/// the worst fraction of the allowance used.
fn check_against_differences<M: core::fmt::Debug, const NU: usize>(
    point: &Point<M, NU>,
    input_labels: &[&str],
    step_fn: impl Fn(&[f64; 12], &[f64; NU]) -> [f64; 12],
    ours: (&[f64], &[f64]),
    scales: &StepScales,
) -> f64 {
    let (f, g) = ours;
    let (x, u) = (&point.x, &point.u);
    let f_fd = central_difference(|z: &[f64; 12]| step_fn(z, u), x, CENTRAL_STEP);
    let g_fd = central_difference(|z: &[f64; NU]| step_fn(x, z), u, CENTRAL_STEP);
    let x_steps = x.map(|v| step(v, CENTRAL_STEP));
    let u_steps = u.map(|v| step(v, CENTRAL_STEP));
    let against = Reference::Other("central differences of step");
    let jf = assert_entries_agree(
        "step_and_jacobians",
        against,
        |k| step_label(k, None),
        f,
        f_fd.as_slice(),
        &difference_allowance(&scales.f, &scales.x_next, &x_steps),
        || describe(point),
    );
    let jg = assert_entries_agree(
        "step_and_jacobians",
        against,
        |k| step_label(k, Some(input_labels)),
        g,
        g_fd.as_slice(),
        &difference_allowance(&scales.g, &scales.x_next, &u_steps),
        || describe(point),
    );
    jf.max(jg)
}

#[test]
fn jacobians_agree_with_central_differences_of_the_step() {
    let quad = ScaledFunction::load("quadrotor", "dynamics_and_jacobians");
    let rigid = ScaledFunction::load("rigid_body", "dynamics_and_jacobians");
    let mut worst = 0.0_f64;
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for p in quadrotor_points(dt, 0xfd00_0000 + k as u64) {
            let (_, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let step_fn = |x: &[f64; 12], u: &[f64; 4]| p.model.step(x, u, dt);
            let scales = quadrotor_scales(&quad, &p);
            worst = worst.max(check_against_differences(
                &p,
                &rotor::LABELS,
                step_fn,
                (&f, &g),
                &scales,
            ));
        }
        for p in rigid_body_points(dt, 0xfd00_1000 + k as u64) {
            let (_, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let step_fn = |x: &[f64; 12], u: &[f64; 6]| p.model.step(x, u, dt);
            let scales = rigid_body_scales(&rigid, &p);
            worst = worst.max(check_against_differences(
                &p,
                &wrench::LABELS,
                step_fn,
                (&f, &g),
                &scales,
            ));
        }
    }
    eprintln!("step Jacobians against central differences: worst {worst:.1e} of the allowance");
}

#[test]
fn nalgebra_step_is_the_flat_step() {
    let model = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let x = [
        1.0, -2.0, -3.0, 0.1, -0.2, 0.3, 1.5, -0.5, 0.2, 0.3, -0.1, 0.05,
    ];
    let u = [70.0, 71.0, 72.0, 73.0];
    let (x_next, f, g) = model.step_and_jacobians(&x, &u, 0.01);
    let (xv, fm, gm) = model.step_and_jacobian_matrices(&SVector::from(x), &SVector::from(u), 0.01);
    assert_eq!(xv.as_slice(), &x_next);
    assert_eq!(fm.as_slice(), &f);
    assert_eq!(gm.as_slice(), &g);
    // Column-major: F[(i, j)] is d x_next_i / d x_j; velocity drives position.
    assert_eq!(fm[(state::P_N, state::U)], f[state::P_N + 12 * state::U]);
    assert!(
        fm[(state::P_N, state::U)] > 0.009,
        "{}",
        fm[(state::P_N, state::U)]
    );
}

/// Every bad step length, with its error.
fn bad_step_lengths() -> [(f64, InputError); 6] {
    [
        (f64::NAN, InputError::StepLengthNotFinite { dt: f64::NAN }),
        (
            f64::INFINITY,
            InputError::StepLengthNotFinite { dt: f64::INFINITY },
        ),
        (
            f64::NEG_INFINITY,
            InputError::StepLengthNotFinite {
                dt: f64::NEG_INFINITY,
            },
        ),
        (0.0, InputError::StepLengthNotPositive { dt: 0.0 }),
        (-0.0, InputError::StepLengthNotPositive { dt: -0.0 }),
        (-1e-3, InputError::StepLengthNotPositive { dt: -1e-3 }),
    ]
}

/// The checked step APIs of one model (inherent, through the trait) reject
/// `dt` as `expected` says.
fn assert_rejects<M: Model>(model: &M, x: &M::State, u: &M::Input, dt: f64, expected: &str) {
    let step = model
        .checked_step(x, u, dt)
        .map(|_| ())
        .map_err(|e| e.to_string());
    let both = model
        .checked_step_and_jacobians(x, u, dt)
        .map(|_| ())
        .map_err(|e| e.to_string());
    assert_eq!(step, Err(expected.to_string()), "checked_step at dt = {dt}");
    assert_eq!(
        both,
        Err(expected.to_string()),
        "checked_step_and_jacobians at dt = {dt}"
    );
}

#[test]
fn bad_step_lengths_are_errors() {
    let quad = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let body = RigidBody::new(Default::default()).expect("valid");
    let trim = quad.hover_trim();
    let (x, u) = (trim.x, trim.u);
    let wrench = [0.0, 0.0, -body.params().m * body.params().g, 0.0, 0.0, 0.0];
    for (dt, error) in bad_step_lengths() {
        // NaN != NaN, so compare the variant through the message.
        let message = error.to_string();
        assert!(message.contains("step length dt"), "{message}");
        assert_rejects(&quad, &x, &u, dt, &message);
        assert_rejects(&body, &x, &wrench, dt, &message);
        assert_eq!(
            Quadrotor::check_step(&x, &u, dt).map_err(|e| e.to_string()),
            Err(message)
        );
    }
    assert_eq!(
        InputError::StepLengthNotPositive { dt: -0.25 }.to_string(),
        "step length dt = -0.25 s must be positive"
    );
    assert_eq!(
        InputError::StepLengthNotFinite { dt: f64::NAN }.to_string(),
        "step length dt = NaN s is not finite"
    );
    // The smallest positive step is a step: nothing moves at hover.
    let tiny = f64::from_bits(1);
    assert_eq!(quad.checked_step(&x, &u, tiny), Ok(x));
}

#[test]
fn bad_states_and_inputs_are_errors_with_a_good_step_length() {
    let quad = Quadrotor::new(QuadrotorParams::default()).expect("valid");
    let trim = quad.hover_trim();
    let mut x = trim.x;
    x[state::V] = f64::NAN;
    assert!(matches!(
        quad.checked_step_and_jacobians(&x, &trim.u, 0.01),
        Err(InputError::StateNotFinite { index: 7, .. })
    ));
    let mut u = trim.u;
    u[2] = -1.0;
    assert!(matches!(
        quad.checked_step(&trim.x, &u, 0.01),
        Err(InputError::NegativeRotorSpeed { index: 2, .. })
    ));
    let mut x = trim.x;
    x[state::THETA] = core::f64::consts::FRAC_PI_2;
    assert!(matches!(
        quad.checked_step(&x, &trim.u, 0.01),
        Err(InputError::SingularAttitude { .. })
    ));
    // The step length is checked first.
    let mut x = trim.x;
    x[0] = f64::INFINITY;
    assert!(matches!(
        quad.checked_step(&x, &trim.u, -1.0),
        Err(InputError::StepLengthNotPositive { .. })
    ));
}

/// The README's example, compiled: an EKF's covariance prediction with the
/// step's `F` keeps the covariance symmetric and grows the position
/// uncertainty through the velocity's.
#[test]
fn ekf_covariance_prediction_as_in_the_readme() {
    use drone_dynamics::ParamError;
    use drone_dynamics::nalgebra::SMatrix;

    fn predict_covariance(
        p: &SMatrix<f64, 12, 12>,
        q: &SMatrix<f64, 12, 12>,
    ) -> Result<SMatrix<f64, 12, 12>, ParamError> {
        let model = Quadrotor::new(QuadrotorParams::default())?;
        let trim = model.hover_trim();
        let (_x_next, f, _g) =
            model.step_and_jacobian_matrices(&trim.x.into(), &trim.u.into(), 0.01);
        Ok(f * p * f.transpose() + q)
    }

    let p = SMatrix::<f64, 12, 12>::identity();
    let q = SMatrix::<f64, 12, 12>::identity() * 1e-6;
    let predicted = predict_covariance(&p, &q).expect("valid defaults");
    assert!((predicted - predicted.transpose()).amax() < 1e-15);
    // p_n picks up about dt^2 of u's unit variance (F[p_n, u] is dt less
    // the drag's dt^2 g Kc / 2): 1 + 1e-4 within 10 %, plus Q.
    let var_pn = predicted[(state::P_N, state::P_N)];
    assert!((var_pn - 1.0 - 1e-6 - 1e-4).abs() < 1e-5, "{var_pn}");
}

/// Points per model of [`sparse_chain_rule_is_the_dense_composition`].
const COMPOSITION_SAMPLES: usize = 1000;

/// The chain rule of docs/model.md "Discrete step" with dense products over
/// the model's `dynamics_and_jacobians` (flat column-major `n x n` and
/// `n x nu`), written out here: `(F, G)` of one RK4 step.
fn dense_step_jacobians<M: Model>(
    model: &M,
    x: &M::State,
    u: &M::Input,
    dt: f64,
) -> (Vec<f64>, Vec<f64>) {
    let (n, nu) = (M::STATE_LEN, M::INPUT_LEN);
    let (mut d, mut e) = (vec![0.0; n * n], vec![0.0; n * nu]);
    let (mut f, mut g) = (vec![0.0; n * n], vec![0.0; n * nu]);
    let mut k = vec![0.0; n];
    for (stage, (c, weight)) in [(0.0, 1.0), (dt / 2.0, 2.0), (dt / 2.0, 2.0), (dt, 1.0)]
        .into_iter()
        .enumerate()
    {
        let mut point = *x;
        if stage > 0 {
            for (p, &k) in point.as_mut().iter_mut().zip(&k) {
                *p += c * k;
            }
        }
        let (xdot, a, b) = model.dynamics_and_jacobians(&point, u);
        let a = a.as_ref();
        // dk/dx = A (I + c D), dk/du = B + c A E.
        let mut next_d = a.to_vec();
        let mut next_e = b.as_ref().to_vec();
        for row in 0..n {
            for inner in 0..n {
                let a_ri = a[row + n * inner];
                for col in 0..n {
                    next_d[row + n * col] += a_ri * c * d[inner + n * col];
                }
                for col in 0..nu {
                    next_e[row + n * col] += a_ri * c * e[inner + n * col];
                }
            }
        }
        (d, e) = (next_d, next_e);
        for (f, &d) in f.iter_mut().zip(&d) {
            *f += dt / 6.0 * weight * d;
        }
        for (g, &e) in g.iter_mut().zip(&e) {
            *g += dt / 6.0 * weight * e;
        }
        k = xdot.as_ref().to_vec();
    }
    for diagonal in f.iter_mut().step_by(n + 1) {
        *diagonal += 1.0;
    }
    (f, g)
}

/// `step_and_jacobians` (the chain rule over the structural non-zeros of
/// `A`, `discrete::rk4_step_and_jacobians_sparse`) against the dense chain
/// rule of [`dense_step_jacobians`], for every registered model at
/// [`COMPOSITION_SAMPLES`] random points and step lengths: `x_next` that
/// of `step` to rounding (the stages' `x_dot` are the fused function's), `F`
/// and `G` to rounding (within `64 eps` of each matrix's
/// largest entry: the two sum the same products in other orders).
struct SparseIsDense;

impl SparseIsDense {
    fn check<M: Model>(inputs: impl Fn(&M, &mut SplitMix64) -> M::Input) -> f64 {
        let model = M::new(M::Params::default()).expect("the defaults are valid");
        let mut rng = SplitMix64::new(0x5a05_e027);
        let mut worst = 0.0_f64;
        for _ in 0..COMPOSITION_SAMPLES {
            let x = M::from_euler_state(&sampling::state(&mut rng));
            let u = inputs(&model, &mut rng);
            let dt = STEP_LENGTHS[(rng.next_u64() % STEP_LENGTHS.len() as u64) as usize];
            let (x_next, f, g) = model.step_and_jacobians(&x, &u, dt);
            let alone = model.step(&x, &u, dt);
            for (i, (&fused, &alone)) in x_next.as_ref().iter().zip(alone.as_ref()).enumerate() {
                assert!(
                    (fused - alone).abs() <= 64.0 * f64::EPSILON * alone.abs().max(1.0),
                    "{} x_next[{i}]: {fused:e} against step's {alone:e} at x = {x:?}, u = {u:?}, dt = {dt}",
                    M::NAME
                );
            }
            let (dense_f, dense_g) = dense_step_jacobians(&model, &x, &u, dt);
            for (what, sparse, dense) in [("F", f.as_ref(), &dense_f), ("G", g.as_ref(), &dense_g)]
            {
                let scale = dense.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                for (k, (&s, &d)) in sparse.iter().zip(dense).enumerate() {
                    let error = (s - d).abs() / scale;
                    assert!(
                        error <= 64.0 * f64::EPSILON,
                        "{} {what}[{}, {}]: sparse {s:e}, dense {d:e} (error {error:e} of the largest entry {scale:e}) at x = {x:?}, u = {u:?}, dt = {dt}",
                        M::NAME,
                        k % M::STATE_LEN,
                        k / M::STATE_LEN
                    );
                    worst = worst.max(error);
                }
            }
        }
        worst
    }
}

impl TypeVisitor for SparseIsDense {
    type Output = f64;
    fn visit<M: Model>(self) -> f64 {
        Self::check::<M>(|_, rng| sampling::any_input::<M>(rng))
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) -> f64 {
        Self::check::<M>(sampling::multirotor_speeds)
    }
}

#[test]
fn sparse_chain_rule_is_the_dense_composition() {
    for name in MODELS {
        let worst = visit_model_type(name, SparseIsDense).expect("a model of MODELS");
        println!("{name}: worst |sparse - dense| / max |entry| = {worst:e}");
    }
}
