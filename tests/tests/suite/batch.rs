//! `dynamics_batch`, `dynamics_batch_columns` and `step_batch` of the model
//! types: bit for bit
//! `dynamics` (`step`) of every
//! state, whatever the length (empty, below, at and above one chunk of
//! `BATCH_LANES`, many chunks and a remainder), on varied states and
//! airframes, including angles beyond the fast path of the sine/cosine and
//! non-finite states; slices of different lengths are an error.

use drone_dynamics::math::Columns;
use drone_dynamics::{
    BATCH_LANES, BatchLengthError, Quadrotor, QuadrotorParams, RigidBody, RigidBodyParams,
};
use dronegen_tests::{SplitMix64, sampling};

/// Every length the chunking treats differently, and a long one.
const LENGTHS: [usize; 8] = [
    0,
    1,
    BATCH_LANES - 1,
    BATCH_LANES,
    BATCH_LANES + 1,
    2 * BATCH_LANES + 3,
    1000,
    1024,
];

/// The same bits, or NaN for NaN (which NaN an operation returns is not
/// specified: the vectorised code may order an operation's operands
/// differently).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// `count` states of [`sampling::state`], every 37th with an angle beyond
/// the sine/cosine's fast path (`2^17`) and every 101st with a non-finite
/// entry, to cover the lanes that take the fallback.
fn states(rng: &mut SplitMix64, count: usize) -> Vec<[f64; 12]> {
    (0..count)
        .map(|k| {
            let mut x = sampling::state(rng);
            if k % 37 == 5 {
                x[3 + k % 3] = 3.0e5 + rng.symmetric(1.0e5);
            }
            if k % 101 == 7 {
                x[k % 12] = if k % 2 == 0 { f64::NAN } else { f64::INFINITY };
            }
            x
        })
        .collect()
}

/// `dynamics_batch` against `dynamics`, state by state, at every length of
/// [`LENGTHS`]; `out` starts as garbage, so every entry must be written.
fn check<const NU: usize>(
    model: &str,
    rng: &mut SplitMix64,
    mut input: impl FnMut(&mut SplitMix64) -> [f64; NU],
    dynamics: impl Fn(&[f64; 12], &[f64; NU]) -> [f64; 12],
    batch: impl Fn(&[[f64; 12]], &[[f64; NU]], &mut [[f64; 12]]) -> Result<(), BatchLengthError>,
) {
    for len in LENGTHS {
        let x = states(rng, len);
        let u: Vec<[f64; NU]> = (0..len).map(|_| input(rng)).collect();
        let mut out = vec![[f64::from_bits(0x7ff4_dead_beef_0000); 12]; len];
        batch(&x, &u, &mut out).unwrap_or_else(|e| panic!("{model}, {len} states: {e}"));
        for (k, ((x, u), got)) in x.iter().zip(&u).zip(&out).enumerate() {
            let want = dynamics(x, u);
            for (i, (&got, &want)) in got.iter().zip(&want).enumerate() {
                assert!(
                    same(got, want),
                    "{model}, {len} states, state {k}, x_dot[{i}]: batch {got:e} ({:#018x}), dynamics {want:e} ({:#018x}); x = {x:?}, u = {u:?}",
                    got.to_bits(),
                    want.to_bits()
                );
            }
        }
    }
}

#[test]
fn quadrotor_batch_is_dynamics_bit_for_bit() {
    let mut rng = SplitMix64::new(0xba7c_0001);
    let airframes = [QuadrotorParams::default(), sampling::airframe(&mut rng)];
    for params in airframes {
        let model = Quadrotor::new(params).expect("a valid airframe");
        check(
            "quadrotor",
            &mut rng,
            |rng| sampling::rotor_speeds(rng, &params),
            |x, u| model.dynamics(x, u),
            |x, u, out| model.dynamics_batch(x, u, out),
        );
    }
}

/// The step length of the `step_batch` checks.
const DT: f64 = 0.01;

#[test]
fn quadrotor_step_batch_is_step_bit_for_bit() {
    let mut rng = SplitMix64::new(0xba7c_0003);
    let params = sampling::airframe(&mut rng);
    let model = Quadrotor::new(params).expect("a valid airframe");
    check(
        "quadrotor step",
        &mut rng,
        |rng| sampling::rotor_speeds(rng, &params),
        |x, u| model.step(x, u, DT),
        |x, u, out| model.step_batch(x, u, DT, out),
    );
}

#[test]
fn rigid_body_step_batch_is_step_bit_for_bit() {
    let mut rng = SplitMix64::new(0xba7c_0004);
    let model = RigidBody::new(RigidBodyParams::default()).expect("valid mass properties");
    check(
        "rigid_body step",
        &mut rng,
        sampling::wrench,
        |x, u| model.step(x, u, DT),
        |x, u, out| model.step_batch(x, u, DT, out),
    );
}

#[test]
fn rigid_body_batch_is_dynamics_bit_for_bit() {
    let mut rng = SplitMix64::new(0xba7c_0002);
    let bodies = [
        RigidBodyParams::default(),
        sampling::mass_properties(&mut rng),
    ];
    for params in bodies {
        let model = RigidBody::new(params).expect("valid mass properties");
        check(
            "rigid_body",
            &mut rng,
            sampling::wrench,
            |x, u| model.dynamics(x, u),
            |x, u, out| model.dynamics_batch(x, u, out),
        );
    }
}

#[test]
fn slices_of_different_lengths_are_an_error_and_write_nothing() {
    let model = Quadrotor::new(QuadrotorParams::default()).expect("the default airframe");
    let x = [[0.0; 12]; 3];
    let u = [[70.0; 4]; 3];
    let mut out = [[1.5; 12]; 3];
    for (states, inputs, outputs) in [(3, 2, 3), (2, 3, 3), (3, 3, 2), (0, 3, 3)] {
        let error = model
            .dynamics_batch(&x[..states], &u[..inputs], &mut out[..outputs])
            .expect_err("lengths differ");
        assert_eq!(
            error,
            BatchLengthError {
                states,
                inputs,
                outputs
            }
        );
        assert_eq!(out, [[1.5; 12]; 3], "nothing written");
    }
    let message = BatchLengthError {
        states: 3,
        inputs: 2,
        outputs: 3,
    }
    .to_string();
    assert_eq!(
        message,
        "batch lengths differ: 3 states, 2 inputs, 3 outputs (one input and one output per state)"
    );
    let body = RigidBody::new(RigidBodyParams::default()).expect("the default body");
    let mut out = [[0.0; 12]; 1];
    assert!(
        body.dynamics_batch(&x[..1], &[[0.0; 6]; 2], &mut out)
            .is_err()
    );
}

/// `dynamics_batch_columns` as a batch over slices of states: the states
/// put into entry-major chunks of `BATCH_LANES` (the last chunk filled up
/// with copies of the first state), the chunks' results read back.
fn by_columns<const NU: usize>(
    x: &[[f64; 12]],
    u: &[[f64; NU]],
    out: &mut [[f64; 12]],
    columns: impl Fn(
        &[Columns<12, BATCH_LANES>],
        &[Columns<NU, BATCH_LANES>],
        &mut [Columns<12, BATCH_LANES>],
    ) -> Result<(), BatchLengthError>,
) -> Result<(), BatchLengthError> {
    let chunk = |vectors: &[[f64; 12]]| -> [[f64; 12]; BATCH_LANES] {
        core::array::from_fn(|k| *vectors.get(k).unwrap_or(&vectors[0]))
    };
    let chunk_u = |vectors: &[[f64; NU]]| -> [[f64; NU]; BATCH_LANES] {
        core::array::from_fn(|k| *vectors.get(k).unwrap_or(&vectors[0]))
    };
    let xc: Vec<_> = x
        .chunks(BATCH_LANES)
        .map(|c| Columns::from_vectors(&chunk(c)))
        .collect();
    let uc: Vec<_> = u
        .chunks(BATCH_LANES)
        .map(|c| Columns::from_vectors(&chunk_u(c)))
        .collect();
    let mut oc = vec![Columns::ZERO; xc.len()];
    columns(&xc, &uc, &mut oc)?;
    for (out, chunk) in out.chunks_mut(BATCH_LANES).zip(&oc) {
        out.copy_from_slice(&chunk.to_vectors()[..out.len()]);
    }
    Ok(())
}

#[test]
fn quadrotor_columns_batch_is_dynamics_bit_for_bit() {
    let mut rng = SplitMix64::new(0xba7c_0005);
    let params = sampling::airframe(&mut rng);
    let model = Quadrotor::new(params).expect("a valid airframe");
    check(
        "quadrotor columns",
        &mut rng,
        |rng| sampling::rotor_speeds(rng, &params),
        |x, u| model.dynamics(x, u),
        |x, u, out| {
            by_columns(x, u, out, |x, u, out| {
                model.dynamics_batch_columns(x, u, out)
            })
        },
    );
    let mut out = vec![Columns::ZERO; 2];
    assert_eq!(
        model.dynamics_batch_columns(&[Columns::ZERO; 2], &[Columns::ZERO; 1], &mut out),
        Err(BatchLengthError {
            states: 2 * BATCH_LANES,
            inputs: BATCH_LANES,
            outputs: 2 * BATCH_LANES
        })
    );
}

#[test]
fn single_precision_columns_batch_is_dynamics_bit_for_bit() {
    use drone_dynamics::f32;
    let mut rng = SplitMix64::new(0xba7c_0006);
    let params = sampling::airframe(&mut rng);
    let model = f32::Quadrotor::new(f32::QuadrotorParams::from_f64(&params.to_array()))
        .expect("a valid airframe in f32");
    for _ in 0..40 {
        let vectors: [[f32; 12]; f32::BATCH_LANES] =
            core::array::from_fn(|_| sampling::state(&mut rng).map(|v| v as f32));
        let inputs: [[f32; 4]; f32::BATCH_LANES] =
            core::array::from_fn(|_| sampling::rotor_speeds(&mut rng, &params).map(|v| v as f32));
        let mut out = [f32::math::Columns::ZERO];
        model
            .dynamics_batch_columns(
                &[f32::math::Columns::from_vectors(&vectors)],
                &[f32::math::Columns::from_vectors(&inputs)],
                &mut out,
            )
            .expect("one chunk each");
        for (k, got) in out[0].to_vectors().iter().enumerate() {
            let want = model.dynamics(&vectors[k], &inputs[k]);
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "state {k}: {:?}",
                vectors[k]
            );
        }
    }
}
