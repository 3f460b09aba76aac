//! What is hand-written about the parameter sets: the physical rules that
//! relate several parameters (the rigid body's, and every multirotor's,
//! [`check_multirotor`], which the generated `validate` of a multirotor's
//! parameters calls), derived constants, and the [`ParameterSet`] trait
//! (implemented for each parameter struct by build.rs). The structs themselves (named fields, `Default`, `to_array`,
//! `from_array`, `get`, `set`, `NAMES`, `UNITS`, `CONSTRAINTS`, `SAMPLES`,
//! and `check_entries`, which enforces each parameter's declared constraint)
//! are generated from the IR.

use super::scalar::{Real, wide};
use super::{QuadrotorParams, RigidBodyParams};
use crate::entries::{Constraint, Sample};
use crate::error::ParamError;
use crate::kind::RotorGeometry;

/// What every model's parameter set offers, for code generic over models
/// (command lines, parameter files, sweeps).
pub trait ParameterSet: Copy + Default + PartialEq + core::fmt::Debug {
    /// The model the parameters belong to (`quadrotor`, `rigid_body`).
    const MODEL: &'static str;
    /// Parameter names, in array order.
    const NAMES: &'static [&'static str];
    /// SI unit of each parameter, in array order.
    const UNITS: &'static [&'static str];
    /// What the value of each parameter must obey, in array order.
    const CONSTRAINTS: &'static [Constraint];
    /// The range tests and sweeps draw each parameter from, in array order.
    const SAMPLES: &'static [Sample];
    /// Value of the parameter called `name`, if there is one.
    fn get(&self, name: &str) -> Option<Real>;
    /// Sets the parameter called `name` ([`ParamError::UnknownName`] if none).
    fn set(&mut self, name: &str, value: Real) -> Result<(), ParamError>;
    /// Checks that the parameters are physical.
    fn validate(&self) -> Result<(), ParamError>;
}

/// The rules of every multirotor's parameters beyond each entry's own
/// (`check_entries`), for the parameter array `values` of the set `p` and
/// its rotor table `rotors`: `J` positive definite, no two rotor discs of
/// one plane overlapping (rotors whose heights differ by less than `D/10`
/// at least `D` apart in the body x-y plane), and a hover rotor speed
/// `sqrt(m g / (N rho D^4 CT0))` that is a positive finite number.
///
/// # Errors
///
/// The first rule broken, naming the parameters.
pub fn check_multirotor<P: ParameterSet>(
    p: &P,
    values: &[Real],
    rotors: &'static [RotorGeometry],
) -> Result<(), ParamError> {
    let get = |name: &str| p.get(name).unwrap_or(Real::NAN);
    inertia_positive_definite(get("Jx"), get("Jz"), get("Jxz"))?;
    let d = get("D");
    check_rotor_discs(values, rotors, d)?;
    let d2 = d * d;
    let k = get("rho") * d2 * d2 * get("CT0");
    #[allow(clippy::cast_precision_loss)] // a rotor count
    let rotors = rotors.len() as Real;
    let rotor_speed = super::math::sqrt(get("m") * get("g") / (rotors * k));
    if !(rotor_speed.is_finite() && rotor_speed > 0.0) {
        return Err(ParamError::HoverOutOfRange {
            rotor_speed: wide(rotor_speed),
        });
    }
    Ok(())
}

/// Checks the rotor table `rotors` at the parameter array `values` for
/// overlapping discs of diameter `d` in one plane (heights within `d/10`):
/// [`ParamError::RotorDiscsOverlap`] names the first pair closer than `d`
/// and the parameters their positions are made of.
///
/// # Errors
///
/// The first pair of rotors that overlap.
#[allow(clippy::unnecessary_cast, clippy::cast_possible_truncation)] // f64 table scales into `Real`
pub fn check_rotor_discs(
    values: &[Real],
    rotors: &'static [RotorGeometry],
    d: Real,
) -> Result<(), ParamError> {
    let position = |rotor: &RotorGeometry| {
        rotor
            .position
            .map(|c| c.scale as Real * values.get(c.parameter).copied().unwrap_or(Real::NAN))
    };
    for (first, a) in rotors.iter().enumerate() {
        for (second, b) in rotors.iter().enumerate().skip(first + 1) {
            let (pa, pb) = (position(a), position(b));
            // Coaxial rotors (an octocopter's pairs) sit a fraction of a
            // metre apart in height: another plane, whatever their x-y.
            if super::math::fabs(pa[2] - pb[2]) >= 0.1 * d {
                continue;
            }
            let (dx, dy) = (pa[0] - pb[0], pa[1] - pb[1]);
            // Scaled, so that tiny or huge positions neither underflow nor overflow.
            let scale = super::math::fabs(dx).max(super::math::fabs(dy));
            let distance = if scale > 0.0 {
                let (sx, sy) = (dx / scale, dy / scale);
                scale * super::math::sqrt(sx * sx + sy * sy)
            } else {
                scale
            };
            if distance < d || distance.is_nan() {
                return Err(ParamError::RotorDiscsOverlap {
                    first: first + 1,
                    second: second + 1,
                    distance: wide(distance),
                    d: wide(d),
                    first_rotor: a,
                    second_rotor: b,
                });
            }
        }
    }
    Ok(())
}

/// `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]` positive definite, given
/// `Jx, Jy, Jz > 0` (checked on their own before).
fn inertia_positive_definite(jx: Real, jz: Real, jxz: Real) -> Result<(), ParamError> {
    // With Jx, Jy, Jz > 0, J is positive definite exactly when its x-z block is.
    // When both products overflow, `inf - inf` is NaN, which passes no `<=`
    // test: decide with the scaled form `Jz - Jxz (Jxz / Jx)` (no overflow).
    let det = jx * jz - jxz * jxz;
    let positive_definite = if det.is_nan() {
        jz - jxz * (jxz / jx) > 0.0
    } else {
        det > 0.0
    };
    if !positive_definite {
        return Err(ParamError::InertiaNotPositiveDefinite {
            jx: wide(jx),
            jz: wide(jz),
            jxz: wide(jxz),
        });
    }
    Ok(())
}

impl RigidBodyParams {
    /// Checks that the parameters are physical: each on its own as the
    /// derivation declares it ([`Self::check_entries`]: finite, `m`, `g`,
    /// `Jx`, `Jy`, `Jz` positive), then `J` positive definite
    /// (`Jx Jz > Jxz^2`).
    ///
    /// # Errors
    ///
    /// The first rule broken, naming the parameters.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_entries()?;
        inertia_positive_definite(self.jx, self.jz, self.jxz)
    }
}

impl QuadrotorParams {
    /// Hover rotor speed `n_h = sqrt(m g / (4 rho D^4 CT0))` (rev/s) of docs/model.md.
    #[must_use]
    pub fn hover_rotor_speed(&self) -> Real {
        super::math::sqrt(self.m * self.g / (4.0 * self.thrust_constant()))
    }

    /// The rigid-body part of this airframe: mass, gravity and inertia, the
    /// first entries of the quadrotor's parameter array (the derivation
    /// declares `rigid_body`'s parameters as that prefix, docs/model.md
    /// "Parameters").
    #[must_use]
    pub fn rigid_body(&self) -> RigidBodyParams {
        const { assert!(RigidBodyParams::LEN <= QuadrotorParams::LEN) };
        let all = self.to_array();
        RigidBodyParams::from_array(&core::array::from_fn(|i| all[i]))
    }

    /// Static thrust constant `k = rho D^4 CT0` (N per (rev/s)^2): `T = k n^2` without inflow.
    #[must_use]
    pub fn thrust_constant(&self) -> Real {
        let d2 = self.d * self.d;
        self.rho * d2 * d2 * self.ct0
    }

    /// Static torque constant `rho D^5 CQ0` (N m per (rev/s)^2): `Q = kq n^2` without inflow.
    #[must_use]
    pub fn torque_constant(&self) -> Real {
        let d2 = self.d * self.d;
        self.rho * d2 * d2 * self.d * self.cq0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rigid_body_part_is_the_same_parameters_by_name() {
        let p = QuadrotorParams::from_array(&core::array::from_fn(|i| 1.0 + i as Real));
        let body = p.rigid_body();
        for name in RigidBodyParams::NAMES {
            assert_eq!(body.get(name), p.get(name), "{name}");
        }
    }

    #[test]
    fn inertia_check_survives_overflowing_products() {
        // Jx Jz and Jxz^2 both overflow to inf (inf - inf = NaN): singular J
        let big = Real::MAX / 4.0;
        let mut p = RigidBodyParams::default();
        (p.jx, p.jz, p.jxz) = (big, big, big);
        assert!(matches!(
            p.validate(),
            Err(ParamError::InertiaNotPositiveDefinite { .. })
        ));
        let mut q = QuadrotorParams::default();
        (q.jx, q.jz, q.jxz) = (big, big, big);
        assert!(matches!(
            q.validate(),
            Err(ParamError::InertiaNotPositiveDefinite { .. })
        ));
        // the same overflow with a positive definite J is accepted
        (p.jx, p.jz, p.jxz) = (big, big, 0.5 * big);
        assert_eq!(p.validate(), Ok(()));
        // the boundary Jx Jz = Jxz^2 stays rejected
        (p.jx, p.jz, p.jxz) = (0.01, 0.01, 0.01);
        assert!(p.validate().is_err());
    }
}
