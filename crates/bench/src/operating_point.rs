//! The flight conditions every benchmark and agreement test evaluates at: not
//! hover, so that no term of `f`, `A` or `B` is trivially zero.
//!
//! [`OperatingPoint`] is one named condition; [`Ring`] is [`RING_LEN`] of them,
//! varied, that the benchmarks cycle through so that no anchor is timed on
//! one state over and over (a branch predictor or a cache of the last result
//! would flatter it), each anchor on the same sequence. [`Batch`] is
//! [`BATCH_LEN`] points of the same distribution, the states a batch
//! evaluation (a sampling controller's rollouts) takes at once.
//!
//! [`RingF32`] and [`BatchF32`] are the same points rounded to `f32`, and
//! [`OperatingPoint::model_f32`] the same model in single precision, for the
//! benchmarks of `drone_dynamics::f32`.

use drone_dynamics::{Quadrotor, QuadrotorParams, rotor, state};

/// Banked, pitched nose-down and yawed; moving forward, sideways and
/// sinking; rolling, pitching and yawing: `phi = 0.35` (about 20 deg),
/// `theta = -0.17` (-10 deg), `psi = 2.35` (135 deg) rad,
/// `V^b = [4.0, -1.2, 0.6]` m/s, `omega = [0.8, -0.5, 0.3]` rad/s, 25 m up.
pub const STATE: [f64; state::LEN] = [
    12.0, -4.0, -25.0, 0.35, -0.17, 2.35, 4.0, -1.2, 0.6, 0.8, -0.5, 0.3,
];

/// Unequal rotor speeds around the default airframe's hover speed (about 72.4 rev/s).
pub const ROTOR_SPEEDS: [f64; rotor::COUNT] = [78.0, 70.5, 74.2, 68.9];

/// The default airframe with advance-ratio dependent propeller coefficients
/// and a small product of inertia, so that every parameter term is live.
#[must_use]
pub fn params() -> QuadrotorParams {
    QuadrotorParams {
        jxz: 2.0e-4,
        ct1: -0.04,
        ct2: -0.02,
        cq1: -0.002,
        cq2: -0.001,
        ..QuadrotorParams::default()
    }
}

/// Model, state and inputs of a benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// The validated model of [`params`].
    pub model: Quadrotor,
    /// [`STATE`].
    pub x: [f64; state::LEN],
    /// [`ROTOR_SPEEDS`].
    pub u: [f64; rotor::COUNT],
}

impl OperatingPoint {
    /// The benchmark's operating point.
    ///
    /// # Panics
    /// Never: [`params`] are valid (a unit test checks it).
    #[must_use]
    pub fn new() -> Self {
        let model = Quadrotor::new(params()).expect("the benchmark airframe is valid");
        Self {
            model,
            x: STATE,
            u: ROTOR_SPEEDS,
        }
    }

    /// The parameter array the raw generated functions take.
    #[must_use]
    pub fn param_array(&self) -> [f64; QuadrotorParams::LEN] {
        self.model.params().to_array()
    }

    /// [`Self::model`] in single precision, each parameter rounded once.
    ///
    /// # Panics
    /// Never: [`params`] rounded to `f32` are valid (a unit test checks it).
    #[must_use]
    pub fn model_f32(&self) -> drone_dynamics::f32::Quadrotor {
        let params = drone_dynamics::f32::QuadrotorParams::from_f64(&self.param_array());
        drone_dynamics::f32::Quadrotor::new(params).expect("the benchmark airframe is valid in f32")
    }
}

/// `x` rounded to `f32`, entry by entry.
#[allow(
    clippy::cast_possible_truncation,
    reason = "rounding to f32 is the point"
)]
fn round<const N: usize>(x: &[f64; N]) -> [f32; N] {
    x.map(|v| v as f32)
}

impl Default for OperatingPoint {
    fn default() -> Self {
        Self::new()
    }
}

/// Number of operating points in a [`Ring`]: a power of two, so that cycling is a mask.
pub const RING_LEN: usize = 64;

/// [`RING_LEN`] states and rotor speeds, the same on every construction:
/// [`STATE`] and [`ROTOR_SPEEDS`] first, then pseudo-random points of a
/// fixed seed, each drawn uniformly from
///
/// - position within 50 m of the origin, `phi` and `theta` within ±0.6 rad
///   (about 34 deg, well away from the gimbal lock at ±pi/2), any `psi`;
/// - `u` within ±6, `v` within ±3, `w` within ±2 m/s;
/// - `p`, `q` within ±2, `r` within ±1 rad/s;
/// - each rotor independently 60 to 85 rev/s (hover is about 72.4).
///
/// [`Ring::advance`] hands them out in order, wrapping around.
#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    states: [[f64; state::LEN]; RING_LEN],
    inputs: [[f64; rotor::COUNT]; RING_LEN],
    next: usize,
}

/// Half-widths of the state's box around 0 (see [`Ring`]).
const STATE_SPREAD: [f64; state::LEN] = [
    50.0,
    50.0,
    50.0,
    0.6,
    0.6,
    core::f64::consts::PI,
    6.0,
    3.0,
    2.0,
    2.0,
    2.0,
    1.0,
];

/// Rotor speeds of the ring, rev/s.
const ROTOR_SPEED_RANGE: (f64, f64) = (60.0, 85.0);

/// splitmix64: a fixed, well-mixed sequence without a dependency.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`, from the top 53 bits.
    fn unit(&mut self) -> f64 {
        #[allow(
            clippy::cast_precision_loss,
            reason = "a 53-bit integer is exact in an f64"
        )]
        let top = (self.next_u64() >> 11) as f64;
        top / (1u64 << 53) as f64
    }

    /// Uniform in `[low, high)`.
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }
}

/// A state and rotor speeds drawn from the box of [`Ring`].
fn random_point(random: &mut SplitMix64) -> ([f64; state::LEN], [f64; rotor::COUNT]) {
    let x = STATE_SPREAD.map(|spread| random.uniform(-spread, spread));
    let u = [(); rotor::COUNT].map(|()| random.uniform(ROTOR_SPEED_RANGE.0, ROTOR_SPEED_RANGE.1));
    (x, u)
}

impl Ring {
    /// The ring (the same points on every call).
    #[must_use]
    pub fn new() -> Self {
        let mut random = SplitMix64(0x5eed_d20e_9e11_0001);
        let mut states = [[0.0; state::LEN]; RING_LEN];
        let mut inputs = [[0.0; rotor::COUNT]; RING_LEN];
        states[0] = STATE;
        inputs[0] = ROTOR_SPEEDS;
        for (x, u) in states.iter_mut().zip(&mut inputs).skip(1) {
            (*x, *u) = random_point(&mut random);
        }
        Self {
            states,
            inputs,
            next: 0,
        }
    }

    /// Every point, in ring order.
    pub fn points(&self) -> impl Iterator<Item = (&[f64; state::LEN], &[f64; rotor::COUNT])> {
        self.states.iter().zip(&self.inputs)
    }

    /// The next point, then the one after it on the next call, wrapping around.
    #[inline(always)]
    pub fn advance(&mut self) -> (&[f64; state::LEN], &[f64; rotor::COUNT]) {
        let k = self.next;
        self.next = (k + 1) % RING_LEN;
        (&self.states[k], &self.inputs[k])
    }
}

impl Default for Ring {
    fn default() -> Self {
        Self::new()
    }
}

/// [`Ring`]'s points rounded to `f32`, in the same order.
#[derive(Clone, Debug, PartialEq)]
pub struct RingF32 {
    states: [[f32; state::LEN]; RING_LEN],
    inputs: [[f32; rotor::COUNT]; RING_LEN],
    next: usize,
}

impl RingF32 {
    /// The ring (the same points on every call).
    #[must_use]
    pub fn new() -> Self {
        let ring = Ring::new();
        Self {
            states: ring.states.map(|x| round(&x)),
            inputs: ring.inputs.map(|u| round(&u)),
            next: 0,
        }
    }

    /// Every point, in ring order.
    pub fn points(&self) -> impl Iterator<Item = (&[f32; state::LEN], &[f32; rotor::COUNT])> {
        self.states.iter().zip(&self.inputs)
    }

    /// The next point, then the one after it on the next call, wrapping around.
    #[inline(always)]
    pub fn advance(&mut self) -> (&[f32; state::LEN], &[f32; rotor::COUNT]) {
        let k = self.next;
        self.next = (k + 1) % RING_LEN;
        (&self.states[k], &self.inputs[k])
    }
}

impl Default for RingF32 {
    fn default() -> Self {
        Self::new()
    }
}

/// [`Ring`]'s states with the speeds of `NU` rotors, for comparing
/// airframes at the same flight conditions: each rotor independently within
/// the ring's range scaled by the airframe's hover speed `n_h` (the ring's
/// range is about `0.83 n_h` to `1.17 n_h` of the default quadrotor).
#[derive(Clone, Debug, PartialEq)]
pub struct RotorRing<const NU: usize> {
    states: [[f64; state::LEN]; RING_LEN],
    inputs: [[f64; NU]; RING_LEN],
    next: usize,
}

impl<const NU: usize> RotorRing<NU> {
    /// The ring of an airframe hovering at `hover_speed` rev/s (the same
    /// points on every call for one hover speed).
    #[must_use]
    pub fn new(hover_speed: f64) -> Self {
        let ring = Ring::new();
        let reference = QuadrotorParams::default().hover_rotor_speed();
        let scale = hover_speed / reference;
        let mut random = SplitMix64(0x5eed_d20e_9e11_0003);
        let mut inputs = [[0.0; NU]; RING_LEN];
        for u in &mut inputs {
            *u =
                [(); NU].map(|()| scale * random.uniform(ROTOR_SPEED_RANGE.0, ROTOR_SPEED_RANGE.1));
        }
        Self {
            states: ring.states,
            inputs,
            next: 0,
        }
    }

    /// The next point, then the one after it on the next call, wrapping around.
    #[inline(always)]
    pub fn advance(&mut self) -> (&[f64; state::LEN], &[f64; NU]) {
        let k = self.next;
        self.next = (k + 1) % RING_LEN;
        (&self.states[k], &self.inputs[k])
    }
}

/// Number of points of a [`Batch`]: the states of one batch evaluation.
pub const BATCH_LEN: usize = 1024;

/// [`BATCH_LEN`] states and rotor speeds of [`Ring`]'s distribution (another
/// seed), the same on every construction, as the slices a batch evaluation
/// takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// The states.
    pub states: Vec<[f64; state::LEN]>,
    /// The rotor speeds, one per state.
    pub inputs: Vec<[f64; rotor::COUNT]>,
}

impl Batch {
    /// The batch (the same points on every call).
    #[must_use]
    pub fn new() -> Self {
        let mut random = SplitMix64(0x5eed_d20e_ba7c_0001);
        let (states, inputs) = (0..BATCH_LEN).map(|_| random_point(&mut random)).unzip();
        Self { states, inputs }
    }
}

impl Default for Batch {
    fn default() -> Self {
        Self::new()
    }
}

/// [`Batch`]'s points rounded to `f32`, in the same order.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchF32 {
    /// The states.
    pub states: Vec<[f32; state::LEN]>,
    /// The rotor speeds, one per state.
    pub inputs: Vec<[f32; rotor::COUNT]>,
}

impl BatchF32 {
    /// The batch (the same points on every call).
    #[must_use]
    pub fn new() -> Self {
        let batch = Batch::new();
        Self {
            states: batch.states.iter().map(round).collect(),
            inputs: batch.inputs.iter().map(round).collect(),
        }
    }
}

impl Default for BatchF32 {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_points_are_valid_distinct_and_cycle() {
        let point = OperatingPoint::new();
        let mut ring = Ring::new();
        assert_eq!(ring, Ring::new(), "deterministic");
        let points: Vec<_> = ring.points().map(|(x, u)| (*x, *u)).collect();
        assert_eq!(points.len(), RING_LEN);
        assert_eq!(points[0], (STATE, ROTOR_SPEEDS));
        for (k, (x, u)) in points.iter().enumerate() {
            assert!(Quadrotor::check(x, u).is_ok(), "point {k}: {x:?} {u:?}");
            assert!(x[4].cos() > 0.8, "point {k} is near gimbal lock");
            let xdot = point.model.dynamics(x, u);
            assert!(xdot.iter().all(|v| v.is_finite()), "point {k}: {xdot:?}");
            assert!(
                points[..k]
                    .iter()
                    .all(|other| other.0 != *x && other.1 != *u)
            );
        }
        for lap in 0..2 {
            for (k, expected) in points.iter().enumerate() {
                let (x, u) = ring.advance();
                assert_eq!((x, u), (&expected.0, &expected.1), "lap {lap}, point {k}");
            }
        }
    }

    #[test]
    fn batch_points_are_valid_and_distinct() {
        let point = OperatingPoint::new();
        let batch = Batch::new();
        assert_eq!(batch, Batch::new(), "deterministic");
        assert_eq!(
            (batch.states.len(), batch.inputs.len()),
            (BATCH_LEN, BATCH_LEN)
        );
        for (k, (x, u)) in batch.states.iter().zip(&batch.inputs).enumerate() {
            assert!(Quadrotor::check(x, u).is_ok(), "point {k}: {x:?} {u:?}");
            let xdot = point.model.dynamics(x, u);
            assert!(xdot.iter().all(|v| v.is_finite()), "point {k}: {xdot:?}");
        }
        let mut sorted: Vec<u64> = batch.states.iter().map(|x| x[5].to_bits()).collect();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), BATCH_LEN, "every yaw angle differs");
    }

    #[test]
    fn the_f32_points_are_the_f64_ones_rounded_and_valid() {
        let point = OperatingPoint::new();
        let model = point.model_f32();
        let ring = RingF32::new();
        assert_eq!(ring.points().count(), RING_LEN);
        for ((x, u), (x64, u64)) in ring.points().zip(Ring::new().points()) {
            assert_eq!((x, u), (&round(x64), &round(u64)));
            let xdot = model.dynamics(x, u);
            assert!(xdot.iter().all(|v| v.is_finite()), "{xdot:?}");
        }
        let batch = BatchF32::new();
        assert_eq!(
            (batch.states.len(), batch.inputs.len()),
            (BATCH_LEN, BATCH_LEN)
        );
        assert_eq!(batch.states[7], round(&Batch::new().states[7]));
    }

    #[test]
    fn is_valid_and_far_from_hover() {
        let point = OperatingPoint::new();
        assert!(Quadrotor::check(&point.x, &point.u).is_ok());
        let xdot = point.model.dynamics(&point.x, &point.u);
        assert!(
            xdot.iter().all(|v| v.is_finite() && v.abs() > 1e-3),
            "{xdot:?}"
        );
    }
}
