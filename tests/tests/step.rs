//! The discrete step of the model types (`step`, `step_and_jacobians`;
//! docs/model.md "Discrete step"): `x_next` against the simulator's RK4 over
//! the generated `f` (bit for bit); `F = d x_next / dx` and `G = d x_next / du`
//! against forward-mode AD through the oracle's own RK4 step (independent,
//! exact), against central differences of `step`, and against the other way
//! of computing them (the CasADi-derived `quadrotor::step_and_jacobians`);
//! bad step lengths are errors.
//!
//! Matrices are compared column by column: the error of column `j` is
//! `max_i |a_ij - e_ij| / max_i |e_ij|` (`compare::block_relative_error`
//! with the column as the block), so each column, the response to one state
//! or input, is measured on its own scale.

use drone_dynamics::{DiscreteModel, InputError, Quadrotor, QuadrotorParams, RigidBody, state};
use dronegen_tests::compare::{assert_agrees_with_oracle, block_relative_error};
use dronegen_tests::finite_difference::{central_difference, step};
use dronegen_tests::oracle::{self, Airframe, MassProperties};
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

/// Two exact ways to the same step (the chain rule against CasADi's
/// symbolic composition, or against forward AD through the oracle): per
/// column, relative (observed 3e-15 at resolved points; 2e-13 even where
/// the step is unstable).
const EXACT: f64 = 1e-12;

/// The step against the oracle's step, per block of the state (observed
/// 2e-15: the two `f` round differently).
const VALUE: f64 = 1e-13;

/// Central differences with the step `cbrt(eps) * max(1, |v|)`: truncation
/// about `h^2 |x_next'''|`, beyond the round-off allowance below (observed
/// 6e-10).
const CENTRAL: f64 = 1e-7;
/// `cbrt(f64::EPSILON)`, the step that balances truncation and round-off.
const CENTRAL_STEP: f64 = 6.055_454_452_393_343e-6;

/// Round-off of a difference quotient of `x_next_i` with step `h`: about
/// `eps max(1, |x_next_i|) / h`; this many times that is not counted.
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
    let u = sampling::wrench(rng, &params);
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

/// `x_next` of `step_and_jacobians` is `step`'s, to rounding (its stages use
/// the `x_dot` of the fused `dynamics_and_jacobians`).
fn check_fused_value<M: DiscreteModel>(model: &M, x: &M::State, u: &M::Input, dt: f64) {
    let alone = model.step(x, u, dt);
    let (fused, _, _) = model.step_and_jacobians(x, u, dt);
    let error = block_relative_error(fused.as_ref(), alone.as_ref(), 3, 1.0);
    assert!(error <= 1e-15, "fused x_next off by {error:e}");
}

#[test]
fn fused_step_is_the_step() {
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for p in quadrotor_points(dt, 0xf05e_0000 + k as u64) {
            check_fused_value(&p.model, &p.x, &p.u, dt);
        }
        for p in rigid_body_points(dt, 0xf05e_1000 + k as u64) {
            check_fused_value(&p.model, &p.x, &p.u, dt);
        }
    }
}

/// Worst per-column error of `F` and `G` (flat column-major) against `(F_e, G_e)`.
fn jacobian_error<const NU: usize>(
    f: &[f64],
    g: &[f64],
    f_expected: &SMatrix<f64, 12, 12>,
    g_expected: &SMatrix<f64, 12, NU>,
) -> f64 {
    block_relative_error(f, f_expected.as_slice(), 12, 1e-300).max(block_relative_error(
        g,
        g_expected.as_slice(),
        12,
        1e-300,
    ))
}

/// `(x_next, F, G)` of a point against the oracle's step by forward AD;
/// returns the worst errors (value, Jacobians).
fn check_against_oracle<M: core::fmt::Debug, const NU: usize>(
    point: &Point<M, NU>,
    ours: ([f64; 12], &[f64], &[f64]),
    oracle_step: (SVector<f64, 12>, SMatrix<f64, 12, 12>, SMatrix<f64, 12, NU>),
) -> (f64, f64) {
    let (x_next, f, g) = ours;
    let (x_oracle, f_oracle, g_oracle) = oracle_step;
    let value = block_relative_error(&x_next, x_oracle.as_slice(), 3, 1.0);
    let jacobians = jacobian_error(f, g, &f_oracle, &g_oracle);
    let source = oracle::discrete::SOURCE;
    assert_agrees_with_oracle("RK4 step x_next", source, value, VALUE, || describe(point));
    assert_agrees_with_oracle("RK4 step F, G", source, jacobians, EXACT, || {
        describe(point)
    });
    (value, jacobians)
}

#[test]
fn jacobians_agree_with_forward_ad_through_the_oracle_step() {
    let mut worst = (0.0_f64, 0.0_f64);
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for p in quadrotor_points(dt, 0xad00_0000 + k as u64) {
            let (x_next, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let airframe = Airframe::from(p.model.params());
            let expected = oracle::quadrotor::step_linearization(&p.x, &p.u, &airframe, dt);
            let e = check_against_oracle(&p, (x_next, &f, &g), expected);
            worst = (worst.0.max(e.0), worst.1.max(e.1));
        }
        for p in rigid_body_points(dt, 0xad00_1000 + k as u64) {
            let (x_next, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let body = MassProperties::from(p.model.params());
            let expected = oracle::rigid_body::step_linearization(&p.x, &p.u, &body, dt);
            let e = check_against_oracle(&p, (x_next, &f, &g), expected);
            worst = (worst.0.max(e.0), worst.1.max(e.1));
        }
    }
    eprintln!(
        "step against forward AD through the oracle's RK4: x_next {:.1e}, F and G {:.1e} (per column)",
        worst.0, worst.1
    );
}

/// Worst per-column error of the analytic Jacobian (flat column-major)
/// against a central difference, beyond the round-off allowance.
fn difference_error<const C: usize>(
    analytic: &[f64],
    numeric: &SMatrix<f64, 12, C>,
    x_next: &[f64; 12],
    steps: &[f64; C],
) -> f64 {
    let mut worst = 0.0_f64;
    for j in 0..C {
        let column = &analytic[12 * j..12 * (j + 1)];
        let scale = column.iter().fold(1e-300, |s: f64, v| s.max(v.abs()));
        for (i, &a) in column.iter().enumerate() {
            let roundoff = ROUNDOFF_MARGIN * f64::EPSILON * x_next[i].abs().max(1.0) / steps[j];
            let diff = (a - numeric[(i, j)]).abs();
            let err = (diff - roundoff).max(0.0) / scale;
            if err.is_nan() || err > worst {
                worst = err;
            }
        }
    }
    worst
}

/// `F`, `G` of one point against central differences of `step`.
fn check_against_differences<M: core::fmt::Debug, const NU: usize>(
    point: &Point<M, NU>,
    step_fn: impl Fn(&[f64; 12], &[f64; NU]) -> [f64; 12],
    ours: ([f64; 12], &[f64], &[f64]),
) -> f64 {
    let (x_next, f, g) = ours;
    let (x, u) = (&point.x, &point.u);
    let f_fd = central_difference(|z: &[f64; 12]| step_fn(z, u), x, CENTRAL_STEP);
    let g_fd = central_difference(|z: &[f64; NU]| step_fn(x, z), u, CENTRAL_STEP);
    let x_steps = x.map(|v| step(v, CENTRAL_STEP));
    let u_steps = u.map(|v| step(v, CENTRAL_STEP));
    let error = difference_error(f, &f_fd, &x_next, &x_steps)
        .max(difference_error(g, &g_fd, &x_next, &u_steps));
    assert!(
        error <= CENTRAL,
        "F, G against central differences of step: error {error:e} > {CENTRAL:e}\n{}",
        describe(point)
    );
    error
}

#[test]
fn jacobians_agree_with_central_differences_of_the_step() {
    let mut worst = 0.0_f64;
    for (k, &dt) in STEP_LENGTHS.iter().enumerate() {
        for p in quadrotor_points(dt, 0xfd00_0000 + k as u64) {
            let (x_next, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let step_fn = |x: &[f64; 12], u: &[f64; 4]| p.model.step(x, u, dt);
            worst = worst.max(check_against_differences(&p, step_fn, (x_next, &f, &g)));
        }
        for p in rigid_body_points(dt, 0xfd00_1000 + k as u64) {
            let (x_next, f, g) = p.model.step_and_jacobians(&p.x, &p.u, dt);
            let step_fn = |x: &[f64; 12], u: &[f64; 6]| p.model.step(x, u, dt);
            worst = worst.max(check_against_differences(&p, step_fn, (x_next, &f, &g)));
        }
    }
    eprintln!(
        "step Jacobians against central differences: {worst:.1e} beyond round-off (per column)"
    );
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
fn assert_rejects<M: DiscreteModel>(
    model: &M,
    x: &M::State,
    u: &M::Input,
    dt: f64,
    expected: &str,
) {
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
