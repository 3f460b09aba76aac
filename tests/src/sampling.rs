//! Random valid points for the cross-checks, drawn from the ranges the
//! derivation declares per vector entry (the generated `SAMPLES` tables,
//! `codegen/params.py`): states (pitch away from gimbal lock), quaternion
//! states at any attitude, wrenches and physically valid parameter sets, as
//! the generated crate's named parameter structs. Rotor speeds are drawn
//! relative to the airframe's own hover speed.

use crate::oracle::Airframe;
use crate::rng::SplitMix64;
use drone_dynamics::{
    Array, Model, Multirotor, QuadrotorParams, RigidBodyParams, Sample, quadrotor_quat, state,
    wrench,
};

/// One value of `range` at a uniform random fraction of it.
pub fn draw(rng: &mut SplitMix64, range: Sample) -> f64 {
    range.at(rng.next_f64())
}

/// One value per entry of `ranges`, in order.
pub fn draw_all<const N: usize>(rng: &mut SplitMix64, ranges: &[Sample; N]) -> [f64; N] {
    let mut values = [0.0; N];
    for (value, range) in values.iter_mut().zip(ranges) {
        *value = draw(rng, *range);
    }
    values
}

/// A random state of the Euler-angle models, each entry from its declared
/// range (the pitch range keeps `|cos(theta)|` away from zero).
pub fn state(rng: &mut SplitMix64) -> [f64; state::LEN] {
    draw_all(rng, &state::SAMPLES)
}

/// Random Euler angles `[phi, theta, psi]` from the state's declared ranges.
pub fn euler(rng: &mut SplitMix64) -> [f64; 3] {
    let attitude = [state::PHI, state::THETA, state::PSI];
    attitude.map(|i| draw(rng, state::SAMPLES[i]))
}

/// The declared pitch range's bound: `|theta| <= max_pitch()` for every
/// sampled state, short of `pi/2`.
pub fn max_pitch() -> f64 {
    let (low, high) = state::SAMPLES[state::THETA].bounds();
    low.abs().max(high.abs())
}

/// A random unit quaternion `[q_w, q_x, q_y, q_z]`, any attitude (gimbal lock
/// of the Euler angles included): the four entries from their declared
/// ranges (`[-1, 1]`), drawn again until their norm is in `[0.1, 1]` (so the
/// direction is uniform), then normalised.
pub fn unit_quaternion(rng: &mut SplitMix64) -> [f64; 4] {
    use quadrotor_quat::state::{Q_W, SAMPLES};
    loop {
        let q: [f64; 4] = core::array::from_fn(|i| draw(rng, SAMPLES[Q_W + i]));
        let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if (0.1..=1.0).contains(&norm) {
            return q.map(|v| v / norm);
        }
    }
}

/// A random state of the quaternion model: every entry but the attitude
/// from its declared range, the attitude a [`unit_quaternion`].
pub fn quaternion_state(rng: &mut SplitMix64) -> [f64; quadrotor_quat::state::LEN] {
    use quadrotor_quat::state::{Q_W, Q_Z, SAMPLES};
    let mut x = draw_all(rng, &SAMPLES);
    x[Q_W..=Q_Z].copy_from_slice(&unit_quaternion(rng));
    x
}

/// Random rotor speeds in `[0, 2*n_h)` for the airframe `p` (rev/s), with
/// the oracle's hover speed `n_h`: about hover for any airframe the
/// parameter ranges allow.
pub fn rotor_speeds(rng: &mut SplitMix64, p: &QuadrotorParams) -> [f64; 4] {
    let top = 2.0 * Airframe::from(p).hover_rotor_speed();
    core::array::from_fn(|_| rng.uniform(0.0, top))
}

/// An input of any model type: each entry uniform in `[-5, 5]` (for the
/// checks that hold at any input, such as a sparsity pattern).
pub fn any_input<M: Model>(rng: &mut SplitMix64) -> M::Input {
    let mut u = M::Input::ZERO;
    u.as_mut().iter_mut().for_each(|v| *v = rng.symmetric(5.0));
    u
}

/// Random rotor speeds in `[0, 2*n_h)` for any multirotor `model`, with
/// `n_h` the common speed at which its rotors carry its weight along the
/// allocation's `Z` row.
pub fn multirotor_speeds<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
    model: &M,
    rng: &mut SplitMix64,
) -> [f64; NU] {
    let allocation = model.allocation();
    let up: f64 = (0..NU).map(|j| -allocation[(2, j)]).sum();
    let hover = (model.weight() / up).sqrt();
    core::array::from_fn(|_| rng.uniform(0.0, 2.0 * hover))
}

/// A random wrench `[X, Y, Z, L, M, N]`, each entry from its declared range.
pub fn wrench(rng: &mut SplitMix64) -> [f64; wrench::LEN] {
    draw_all(rng, &wrench::SAMPLES)
}

/// Random mass properties, each parameter from its declared range (the
/// ranges are chosen so that every point is valid).
pub fn mass_properties(rng: &mut SplitMix64) -> RigidBodyParams {
    RigidBodyParams::from_array(&draw_all(rng, &RigidBodyParams::SAMPLES))
}

/// A random airframe, each parameter from its declared range (the ranges
/// are chosen so that every point is valid).
pub fn airframe(rng: &mut SplitMix64) -> QuadrotorParams {
    QuadrotorParams::from_array(&draw_all(rng, &QuadrotorParams::SAMPLES))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_parameter_sets_are_valid() {
        let mut rng = SplitMix64::new(0x5a3_0001);
        for _ in 0..2000 {
            let p = airframe(&mut rng);
            assert_eq!(p.validate(), Ok(()), "{p:?}");
            assert_eq!(p.rigid_body().validate(), Ok(()), "{p:?}");
            let body = mass_properties(&mut rng);
            assert_eq!(body.validate(), Ok(()), "{body:?}");
        }
    }

    #[test]
    fn draws_stay_in_the_declared_ranges() {
        let mut rng = SplitMix64::new(0x5a3_0002);
        for _ in 0..1000 {
            let x = state(&mut rng);
            for (value, range) in x.iter().zip(state::SAMPLES) {
                let (low, high) = range.bounds();
                assert!((low..=high).contains(value), "{value} outside {range:?}");
            }
            assert!(x[state::THETA].abs() <= max_pitch());
            let q = unit_quaternion(&mut rng);
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() <= 4.0 * f64::EPSILON, "{q:?}");
        }
        assert!(max_pitch() < core::f64::consts::FRAC_PI_2);
    }
}
