//! The single-precision functions (`drone_dynamics::f32`) against the
//! double-precision ones over the flight envelope, each output entry
//! within the bound the rounding analysis of the program the `f32` code
//! runs gives it (`dronegen_emit::opt::Split::rounding_bounds`: the
//! optimized program, the parameters and inputs rounded once, the prepared
//! values computed in `f32`). The errors relative to each entry's term
//! scale are printed as the table of `docs/f32.md`
//! (`cargo test -p dronegen-tests --test suite f32 -- --nocapture`).
//!
//! The envelope: attitudes to +-80 deg in roll and pitch (any heading),
//! body speeds to 20 m/s, body rates to 5 rad/s, positions to 100 m, rotor
//! speeds from idle (0.3 of the hover speed) to full (1.6 of it, 2.6 times
//! the weight in thrust); for the rigid body, forces to 3 times the weight
//! and moments to 1 N m. Default parameters.

use core::marker::PhantomData;
use dronegen_emit::opt::{self, Rounding};
use dronegen_tests::SplitMix64;
use dronegen_tests::compare::entry_label;
use dronegen_tests::scale::ScaledFunction;

use drone_dynamics::f32 as single;
use drone_dynamics::{Multirotor, ParameterSet};

/// Points per model.
const POINTS: usize = 10_000;
/// Half the distance from 1 to the next `f32`.
const U32: f64 = 1.0 / 16_777_216.0;

/// One row of the table: a function of a model at every point.
#[derive(Debug)]
struct Row {
    model: String,
    function: &'static str,
    /// Largest `|f32 - f64| / S` over entries and points, `S` the entry's
    /// term scale.
    worst_relative: f64,
    /// The entry where it was.
    worst_entry: String,
    /// Largest `|f32 - f64| / bound`.
    worst_of_bound: f64,
}

/// A point of the envelope in the layout `labels` name (Euler angles or a
/// quaternion), from the rows of the typed layer's labels.
fn envelope_state(rng: &mut SplitMix64, labels: &[&str]) -> Vec<f64> {
    let deg = core::f64::consts::PI / 180.0;
    let euler = [
        rng.uniform(-80.0 * deg, 80.0 * deg),
        rng.uniform(-80.0 * deg, 80.0 * deg),
        rng.uniform(-180.0 * deg, 180.0 * deg),
    ];
    let q = drone_dynamics::euler_to_quaternion(&euler);
    labels
        .iter()
        .map(|&label| match label {
            "p_n" | "p_e" | "p_d" => rng.uniform(-100.0, 100.0),
            "phi" => euler[0],
            "theta" => euler[1],
            "psi" => euler[2],
            "q_w" => q[0],
            "q_x" => q[1],
            "q_y" => q[2],
            "q_z" => q[3],
            "u" | "v" | "w" => rng.uniform(-20.0, 20.0),
            "p" | "q" | "r" => rng.uniform(-5.0, 5.0),
            other => panic!("state entry `{other}` has no range in the f32 envelope (tests/tests/suite/single_precision.rs)"),
        })
        .collect()
}

/// `x` rounded once to `f32`.
#[allow(clippy::cast_possible_truncation)]
fn narrow<const N: usize>(x: &[f64]) -> [f32; N] {
    core::array::from_fn(|i| x[i] as f32)
}

/// Compares, at every point, the `f32` outputs (flat, column-major, one
/// array per IR output) with the `f64` ones, entry by entry against the
/// rounding bound of the IR function `function` of `model`.
fn compare(
    model: &str,
    function: &'static str,
    points: &[(Vec<f64>, Vec<f64>)],
    params: &[f64],
    wide: impl Fn(&[f64], &[f64]) -> Vec<Vec<f64>>,
    single: impl Fn(&[f64], &[f64]) -> Vec<Vec<f32>>,
) -> Row {
    let scaled = ScaledFunction::load(model, function);
    let split = opt::optimize(
        &opt::from_function(scaled.function()),
        &opt::Options::default(),
    );
    let mut row = Row {
        model: model.to_owned(),
        function,
        worst_relative: 0.0,
        worst_entry: String::new(),
        worst_of_bound: 0.0,
    };
    for (point, (x, u)) in points.iter().enumerate() {
        let inputs: [&[f64]; 3] = [x, u, params];
        let bounds = split.rounding_bounds(&inputs, Rounding::F32);
        let scales = scaled.scales(&inputs);
        let (expected, actual) = (wide(x, u), single(x, u));
        for (o, output) in scaled.function().outputs().iter().enumerate() {
            for (k, nonzero) in output.nonzeros().iter().enumerate() {
                let flat = nonzero.row + nonzero.col * output.rows();
                let (value, bound) = bounds[o][k];
                let (e, a) = (expected[o][flat], f64::from(actual[o][flat]));
                let error = (a - e).abs();
                let label = || format!("{model}::{function} {}", entry_label(output, flat));
                assert!(
                    (value - e).abs() <= 1e-9 * (scales[o][flat] + e.abs()),
                    "{}: the analysed program gives {value}, the f64 function {e} (point {point})",
                    label()
                );
                assert!(
                    error <= bound,
                    "{}: f32 {a} is {error:.3e} from f64 {e}, beyond the rounding bound {bound:.3e} \
                     (point {point}, x = {x:?}, u = {u:?})",
                    label()
                );
                let relative = if scales[o][flat] > 0.0 {
                    error / scales[o][flat]
                } else {
                    0.0
                };
                if relative > row.worst_relative {
                    row.worst_relative = relative;
                    row.worst_entry = entry_label(output, flat);
                }
                if bound > 0.0 {
                    row.worst_of_bound = row.worst_of_bound.max(error / bound);
                }
            }
        }
    }
    row
}

/// The parameters of `P64` rounded to `P32`, by name.
fn narrow_params<P64: ParameterSet, P32: single::ParameterSet>(wide: &P64) -> P32 {
    single::rounded_params(wide).unwrap_or_else(|e| panic!("{}: {e}", P64::MODEL))
}

/// The rows of one rotor-speed model: `dynamics`, `jacobians`,
/// `dynamics_and_jacobians`.
fn multirotor_rows<const NX: usize, const NU: usize, M, S>(
    _types: core::marker::PhantomData<(M, S)>,
    rng: &mut SplitMix64,
) -> Vec<Row>
where
    M: Multirotor<NX, NU>,
    S: single::Multirotor<NX, NU>,
{
    let p64 = M::Params::default();
    let wide = M::new(p64).expect("default parameters are valid");
    let narrow = S::new(narrow_params(&p64)).expect("default parameters are valid in f32");
    let params: Vec<f64> = M::Params::NAMES
        .iter()
        .map(|name| p64.get(name).expect("a parameter of its own NAMES"))
        .collect();
    // Hover: the weight over the thrust of all rotors at 1 rev/s.
    // the force along -z_b (row Z of the wrench allocation) per squared speed
    let thrust_per_speed_squared: f64 = wide.allocation().row(2).iter().sum::<f64>().abs();
    let hover = (wide.weight() / thrust_per_speed_squared).sqrt();
    let points: Vec<(Vec<f64>, Vec<f64>)> = (0..POINTS)
        .map(|_| {
            let x = envelope_state(rng, M::STATE_LABELS);
            let u = (0..NU)
                .map(|_| rng.uniform(0.3 * hover, 1.6 * hover))
                .collect();
            (x, u)
        })
        .collect();
    let array = |v: &[f64]| -> [f64; NX] { core::array::from_fn(|i| v[i]) };
    let input = |v: &[f64]| -> [f64; NU] { core::array::from_fn(|i| v[i]) };
    let flat64 = |m: &[f64]| m.to_vec();
    let flat32 = |m: &[f32]| m.to_vec();
    vec![
        compare(
            M::NAME,
            "dynamics",
            &points,
            &params,
            |x, u| vec![wide.dynamics(&array(x), &input(u)).to_vec()],
            |x, u| vec![narrow.dynamics(&narrow_arr(x), &narrow_arr(u)).to_vec()],
        ),
        compare(
            M::NAME,
            "jacobians",
            &points,
            &params,
            |x, u| {
                let (a, b) = wide.jacobians(&array(x), &input(u));
                vec![flat64(a.as_ref()), flat64(b.as_ref())]
            },
            |x, u| {
                let (a, b) = narrow.jacobians(&narrow_arr(x), &narrow_arr(u));
                vec![flat32(a.as_ref()), flat32(b.as_ref())]
            },
        ),
        compare(
            M::NAME,
            "dynamics_and_jacobians",
            &points,
            &params,
            |x, u| {
                let (f, a, b) = wide.linearize(&array(x), &input(u));
                vec![f.to_vec(), flat64(a.as_slice()), flat64(b.as_slice())]
            },
            |x, u| {
                let (f, a, b) = narrow.linearize(&narrow_arr(x), &narrow_arr(u));
                vec![f.to_vec(), flat32(a.as_slice()), flat32(b.as_slice())]
            },
        ),
    ]
}

/// [`narrow`] with the length inferred.
fn narrow_arr<const N: usize>(x: &[f64]) -> [f32; N] {
    narrow(x)
}

/// The rows of the rigid body, whose input is the wrench.
fn rigid_body_rows(rng: &mut SplitMix64) -> Vec<Row> {
    use drone_dynamics::{RigidBody, RigidBodyParams, state, wrench};
    let p64 = RigidBodyParams::default();
    let wide = RigidBody::new(p64).expect("default parameters are valid");
    let narrow = single::RigidBody::new(narrow_params(&p64)).expect("valid in f32");
    let params = p64.to_array().to_vec();
    let weight = p64.m * p64.g;
    let points: Vec<(Vec<f64>, Vec<f64>)> = (0..POINTS)
        .map(|_| {
            let x = envelope_state(rng, &state::LABELS);
            let u = (0..wrench::LEN)
                .map(|i| {
                    let force = i < 3;
                    let limit = if force { 3.0 * weight } else { 1.0 };
                    rng.uniform(-limit, limit)
                })
                .collect();
            (x, u)
        })
        .collect();
    let array = |v: &[f64]| -> [f64; state::LEN] { core::array::from_fn(|i| v[i]) };
    let input = |v: &[f64]| -> [f64; wrench::LEN] { core::array::from_fn(|i| v[i]) };
    vec![
        compare(
            "rigid_body",
            "dynamics",
            &points,
            &params,
            |x, u| vec![wide.dynamics(&array(x), &input(u)).to_vec()],
            |x, u| vec![narrow.dynamics(&narrow_arr(x), &narrow_arr(u)).to_vec()],
        ),
        compare(
            "rigid_body",
            "dynamics_and_jacobians",
            &points,
            &params,
            |x, u| {
                let (f, a, b) = wide.dynamics_and_jacobians(&array(x), &input(u));
                vec![f.to_vec(), a.to_vec(), b.to_vec()]
            },
            |x, u| {
                let (f, a, b) = narrow.dynamics_and_jacobians(&narrow_arr(x), &narrow_arr(u));
                vec![f.to_vec(), a.to_vec(), b.to_vec()]
            },
        ),
    ]
}

fn print(rows: &[Row]) {
    println!(
        "| model | function | largest error / term scale | in u32 | worst entry | largest error / bound |"
    );
    println!("|---|---|---:|---:|---|---:|");
    for row in rows {
        println!(
            "| {} | {} | {:.2e} | {:.1} | {} | {:.3} |",
            row.model,
            row.function,
            row.worst_relative,
            row.worst_relative / U32,
            row.worst_entry,
            row.worst_of_bound
        );
    }
}

/// The rows of a rotor-speed model and its `f32` twin; none for the rigid
/// body (its rows have their own envelope, [`rigid_body_rows`]).
struct Rows<'a>(&'a mut SplitMix64);

impl drone_dynamics::TypeVisitor for Rows<'_> {
    type Output = Vec<Row>;
    fn visit<M: drone_dynamics::Model>(self) -> Vec<Row> {
        Vec::new()
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) -> Vec<Row> {
        multirotor_rows(PhantomData::<(M, M::Single)>, self.0)
    }
}

/// Every rotor-speed model and the rigid body, every function, each entry
/// within its bound at every point of the envelope.
#[test]
fn f32_is_within_the_rounding_bound_over_the_envelope() {
    let mut rng = SplitMix64::new(0x00f3_2f32);
    let mut rows = Vec::new();
    for name in drone_dynamics::MODELS {
        rows.extend(
            drone_dynamics::visit_model_type(name, Rows(&mut rng)).expect("a registered model"),
        );
    }
    rows.extend(rigid_body_rows(&mut rng));
    print(&rows);
    for row in &rows {
        // The bound is a bound, and not a vacuous one: the worst error
        // reaches a visible part of it.
        assert!(
            row.worst_of_bound > 1e-4,
            "{row:?}: the bound is far from the error"
        );
    }
}

/// `dynamics_batch` in `f32` is `dynamics` of each state bit for bit, over
/// a batch that is not a whole number of chunks.
#[test]
fn f32_batch_is_the_per_call_function_bit_for_bit() {
    let mut rng = SplitMix64::new(0xba7c_f320);
    let model = single::Quadrotor::new(narrow_params(&drone_dynamics::QuadrotorParams::default()))
        .expect("valid in f32");
    let hover = model.hover_trim().u[0];
    let states = 3 * single::BATCH_LANES + 5;
    let x: Vec<[f32; 12]> = (0..states)
        .map(|_| narrow(&envelope_state(&mut rng, &drone_dynamics::state::LABELS)))
        .collect();
    #[allow(clippy::cast_possible_truncation)]
    let u: Vec<[f32; 4]> = (0..states)
        .map(|_| core::array::from_fn(|_| rng.uniform(0.3, 1.6) as f32 * hover))
        .collect();
    let mut out = vec![[0.0_f32; 12]; states];
    model
        .dynamics_batch(&x, &u, &mut out)
        .expect("equal lengths");
    for k in 0..states {
        let single = model.dynamics(&x[k], &u[k]);
        assert_eq!(
            out[k].map(f32::to_bits),
            single.map(f32::to_bits),
            "state {k} of {states}"
        );
    }
}

/// The RK4 step with its Jacobians in `f32` against `f64`, normwise
/// relative per output (`max |f32 - f64| / max |f64|`), at 10^4 envelope
/// points, `h` = 10 ms. Measured, not bounded by a derivation: the step is
/// composed by hand from the generated functions.
#[test]
fn f32_step_error_over_the_envelope() {
    use drone_dynamics::{Quadrotor, QuadrotorParams};
    let mut rng = SplitMix64::new(0x57e9_f320);
    let p64 = QuadrotorParams::default();
    let wide = Quadrotor::new(p64).expect("valid");
    let narrow_model = single::Quadrotor::new(narrow_params(&p64)).expect("valid in f32");
    let hover = wide.hover_trim().u[0];
    let h = 0.01;
    let mut worst = [0.0_f64; 3];
    for _ in 0..POINTS {
        let x: [f64; 12] = core::array::from_fn({
            let x = envelope_state(&mut rng, &drone_dynamics::state::LABELS);
            move |i| x[i]
        });
        let u: [f64; 4] = core::array::from_fn(|_| rng.uniform(0.3 * hover, 1.6 * hover));
        let (x1, f, g) = wide.step_and_jacobians(&x, &u, h);
        #[allow(clippy::cast_possible_truncation)]
        let (y1, f32_f, f32_g) =
            single::Model::step_and_jacobians(&narrow_model, &narrow(&x), &narrow(&u), h as f32);
        for (slot, (wide, single)) in [
            (x1.as_slice(), y1.as_slice()),
            (f.as_ref(), f32_f.as_ref()),
            (g.as_ref(), f32_g.as_ref()),
        ]
        .into_iter()
        .enumerate()
        {
            let size = wide.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let error = wide
                .iter()
                .zip(single)
                .fold(0.0_f64, |m, (w, s)| m.max((w - f64::from(*s)).abs()));
            worst[slot] = worst[slot].max(error / size);
        }
    }
    println!(
        "| quadrotor | step (x_next, F, G), normwise | {:.2e} | {:.2e} | {:.2e} |",
        worst[0], worst[1], worst[2]
    );
    for (what, value) in ["x_next", "F", "G"].into_iter().zip(worst) {
        // A few rounding errors of f32 per stage, far from f64's 1e-16.
        assert!(value < 1e-5 && value > 1e-9, "{what}: {value:e}");
    }
}

/// Where `f32` is not enough: a long integration far from the origin. The
/// position's increment per step (`h |v|`) is a few ulp of a large
/// position, so `x + h k` loses it; the same flight integrated in
/// coordinates relative to a nearby origin keeps it. 10 s at 1 kHz, level
/// flight at 0.5 m/s, 1 km out, every rotor at hover speed.
#[test]
fn long_integrations_far_from_the_origin_lose_f32_precision() {
    use drone_dynamics::{Quadrotor, QuadrotorParams, state};
    let p64 = QuadrotorParams::default();
    let wide = Quadrotor::new(p64).expect("valid");
    let narrow_model = single::Quadrotor::new(narrow_params(&p64)).expect("valid in f32");
    let u = wide.hover_trim().u;
    let fly = |offset: f64| -> f64 {
        let mut x = [0.0; state::LEN];
        x[state::P_N] = offset;
        x[state::U] = 0.5;
        let mut y = narrow::<{ state::LEN }>(&x);
        let u32 = narrow::<4>(&u);
        for _ in 0..10_000 {
            x = wide.step(&x, &u, 1e-3);
            y = narrow_model.step(&y, &u32, 1e-3);
        }
        (f64::from(y[state::P_N]) - x[state::P_N]).abs()
    };
    let (far, near) = (fly(1000.0), fly(0.0));
    println!(
        "f32 position error after 10 s at 1 kHz: {far:.2e} m at 1 km out, {near:.2e} m from the origin"
    );
    assert!(far > 10.0 * near, "far {far:e}, near {near:e}");
    assert!(far > 1e-3, "1 km out the increments are lost: {far:e} m");
}
