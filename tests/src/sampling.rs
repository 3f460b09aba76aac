//! Random valid points for the cross-checks: states away from gimbal lock,
//! quaternion states at any attitude, rotor speeds, wrenches and physically valid parameter sets, drawn as the
//! generated crate's named parameter structs.

use crate::oracle::Airframe;
use crate::rng::SplitMix64;
use core::f64::consts::{FRAC_PI_2, PI};
use drone_dynamics::{QuadrotorParams, RigidBodyParams};

/// Margin kept from gimbal lock: `|theta| <= pi/2 - THETA_MARGIN`, so
/// `|cos(theta)| >= sin(THETA_MARGIN)`, about 0.2.
pub const THETA_MARGIN: f64 = 0.2;

/// A random state: position within 100 m, any roll and yaw, pitch at least
/// `THETA_MARGIN` from `±pi/2`, speeds up to 10 m/s, rates up to 5 rad/s.
pub fn state(rng: &mut SplitMix64) -> [f64; 12] {
    [
        rng.symmetric(100.0),
        rng.symmetric(100.0),
        rng.symmetric(100.0),
        rng.symmetric(PI),
        rng.symmetric(FRAC_PI_2 - THETA_MARGIN),
        rng.symmetric(PI),
        rng.symmetric(10.0),
        rng.symmetric(10.0),
        rng.symmetric(10.0),
        rng.symmetric(5.0),
        rng.symmetric(5.0),
        rng.symmetric(5.0),
    ]
}

/// A random unit quaternion `[q_w, q_x, q_y, q_z]`, any attitude (gimbal lock
/// of the Euler angles included): four entries in `[-1, 1]`, drawn again
/// until their norm is in `[0.1, 1]` (so the direction is uniform), then
/// normalised.
pub fn unit_quaternion(rng: &mut SplitMix64) -> [f64; 4] {
    loop {
        let q: [f64; 4] = core::array::from_fn(|_| rng.symmetric(1.0));
        let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if (0.1..=1.0).contains(&norm) {
            return q.map(|v| v / norm);
        }
    }
}

/// A random state of the quaternion model
/// `[p_n, p_e, p_d, q_w, q_x, q_y, q_z, u, v, w, p, q, r]`: position,
/// velocity and rates as in [`state`], any attitude ([`unit_quaternion`]).
pub fn quaternion_state(rng: &mut SplitMix64) -> [f64; 13] {
    let x = state(rng);
    let q = unit_quaternion(rng);
    core::array::from_fn(|i| match i {
        0..3 => x[i],
        3..7 => q[i - 3],
        _ => x[i - 1],
    })
}

/// Random rotor speeds in `[0, 2*n_h)` for the airframe `p` (rev/s), with
/// the oracle's hover speed `n_h`.
pub fn rotor_speeds(rng: &mut SplitMix64, p: &QuadrotorParams) -> [f64; 4] {
    let top = 2.0 * Airframe::from(p).hover_rotor_speed();
    core::array::from_fn(|_| rng.uniform(0.0, top))
}

/// A random wrench `[X, Y, Z, L, M, N]`: forces up to twice the weight,
/// moments up to `weight * 0.5 m`.
pub fn wrench(rng: &mut SplitMix64, body: &RigidBodyParams) -> [f64; 6] {
    let weight = body.m * body.g;
    core::array::from_fn(|i| {
        if i < 3 {
            rng.symmetric(2.0 * weight)
        } else {
            rng.symmetric(0.5 * weight)
        }
    })
}

/// Random mass properties: `m` in 0.1..100 kg, `g` in 1..25 m/s^2,
/// principal inertias 1e-3..1 kg m^2 and `Jxz` up to 90 % of
/// `sqrt(Jx*Jz)` of either sign, so `J` is positive definite.
pub fn mass_properties(rng: &mut SplitMix64) -> RigidBodyParams {
    let jx = rng.log_uniform(1e-3, 1.0);
    let jy = rng.log_uniform(1e-3, 1.0);
    let jz = rng.log_uniform(1e-3, 1.0);
    RigidBodyParams {
        m: rng.log_uniform(0.1, 100.0),
        g: rng.uniform(1.0, 25.0),
        jx,
        jy,
        jz,
        jxz: 0.9 * rng.symmetric(1.0) * (jx * jz).sqrt(),
    }
}

/// A random valid airframe: the mass properties above, `D` in 0.05..0.6 m,
/// `l` in `(1.05..3)*D`, `rho` in 0.3..1.5, `CT0` in 0.05..0.2 with
/// nonzero `CT1`, `CT2`, `CQ1`, `CQ2` of either sign, `Jp` and `Kc` from 0.
pub fn airframe(rng: &mut SplitMix64) -> QuadrotorParams {
    let RigidBodyParams {
        m,
        g,
        jx,
        jy,
        jz,
        jxz,
    } = mass_properties(rng);
    let d = rng.uniform(0.05, 0.6);
    // Drawn in this order (the sequence the tests' sample points come from).
    let jp = rng.uniform(0.0, 1e-3);
    let l = d * rng.uniform(1.05, 3.0);
    let rho = rng.uniform(0.3, 1.5);
    let ct = [
        rng.uniform(0.05, 0.2),
        rng.uniform(-0.2, 0.05),
        rng.symmetric(0.2),
    ];
    let cq = [
        rng.uniform(0.001, 0.02),
        rng.symmetric(0.02),
        rng.symmetric(0.02),
    ];
    let kc = rng.uniform(0.0, 0.5);
    QuadrotorParams {
        m,
        g,
        jx,
        jy,
        jz,
        jxz,
        jp,
        l,
        d,
        rho,
        ct0: ct[0],
        ct1: ct[1],
        ct2: ct[2],
        cq0: cq[0],
        cq1: cq[1],
        cq2: cq[2],
        kc,
    }
}
