//! What is hand-written about the parameter sets: the physical rules that
//! validate them, derived constants, and the [`ParameterSet`] trait. The
//! structs themselves (named fields, `Default`, `to_array`, `from_array`,
//! `get`, `set`, `NAMES`, `UNITS`) are generated from the IR.

use crate::error::ParamError;
use crate::{QuadrotorParams, RigidBodyParams};

/// What every model's parameter set offers, for code generic over models
/// (command lines, parameter files, sweeps).
pub trait ParameterSet: Copy + Default + PartialEq + core::fmt::Debug {
    /// The model the parameters belong to (`quadrotor`, `rigid_body`).
    const MODEL: &'static str;
    /// Parameter names, in array order.
    const NAMES: &'static [&'static str];
    /// SI unit of each parameter, in array order.
    const UNITS: &'static [&'static str];
    /// Value of the parameter called `name`, if there is one.
    fn get(&self, name: &str) -> Option<f64>;
    /// Sets the parameter called `name` ([`ParamError::UnknownName`] if none).
    fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError>;
    /// Checks that the parameters are physical.
    fn validate(&self) -> Result<(), ParamError>;
}

/// Implements [`ParameterSet`] for a generated parameter struct that has an
/// inherent `validate`.
macro_rules! parameter_set {
    ($name:ty, $model:literal) => {
        impl ParameterSet for $name {
            const MODEL: &'static str = $model;
            const NAMES: &'static [&'static str] = &<$name>::NAMES;
            const UNITS: &'static [&'static str] = &<$name>::UNITS;

            fn get(&self, name: &str) -> Option<f64> {
                <$name>::get(self, name)
            }

            fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
                <$name>::set(self, name, value)
            }

            fn validate(&self) -> Result<(), ParamError> {
                <$name>::validate(self)
            }
        }
    };
}

parameter_set!(RigidBodyParams, "rigid_body");
parameter_set!(QuadrotorParams, "quadrotor");

/// `Err(NotFinite)` for the first parameter that is NaN or infinite.
fn check_finite(first_non_finite: Option<(&'static str, f64)>) -> Result<(), ParamError> {
    match first_non_finite {
        Some((name, value)) => Err(ParamError::NotFinite { name, value }),
        None => Ok(()),
    }
}

/// `Err(NotPositive)` unless `value > 0`.
fn positive(name: &'static str, value: f64) -> Result<(), ParamError> {
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::NotPositive { name, value })
    }
}

/// `Err(Negative)` unless `value >= 0`.
fn non_negative(name: &'static str, value: f64) -> Result<(), ParamError> {
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::Negative { name, value })
    }
}

/// Mass, gravity and a positive definite inertia matrix: what both models need.
fn validate_rigid_body(
    m: f64,
    g: f64,
    jx: f64,
    jy: f64,
    jz: f64,
    jxz: f64,
) -> Result<(), ParamError> {
    positive("m", m)?;
    positive("g", g)?;
    positive("Jx", jx)?;
    positive("Jy", jy)?;
    positive("Jz", jz)?;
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
        return Err(ParamError::InertiaNotPositiveDefinite { jx, jz, jxz });
    }
    Ok(())
}

impl RigidBodyParams {
    /// Checks that the parameters are physical: all finite, `m`, `g` positive,
    /// `J` positive definite (`Jx, Jy, Jz > 0`, `Jx Jz > Jxz^2`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_finite(self.first_non_finite())?;
        validate_rigid_body(self.m, self.g, self.jx, self.jy, self.jz, self.jxz)
    }
}

impl QuadrotorParams {
    /// Checks that the parameters are physical: all finite; `m`, `g`, `l`, `D`,
    /// `rho`, `CT0` positive; `J` positive definite; `Jp`, `CQ0`, `Kc` not
    /// negative; `l > D` (otherwise neighbouring rotor discs overlap); and a
    /// hover rotor speed that is a positive finite `f64`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_finite(self.first_non_finite())?;
        validate_rigid_body(self.m, self.g, self.jx, self.jy, self.jz, self.jxz)?;
        non_negative("Jp", self.jp)?;
        positive("l", self.l)?;
        positive("D", self.d)?;
        positive("rho", self.rho)?;
        positive("CT0", self.ct0)?;
        non_negative("CQ0", self.cq0)?;
        non_negative("Kc", self.kc)?;
        if self.l <= self.d {
            return Err(ParamError::RotorsOverlap {
                l: self.l,
                d: self.d,
            });
        }
        let rotor_speed = self.hover_rotor_speed();
        if !(rotor_speed.is_finite() && rotor_speed > 0.0) {
            return Err(ParamError::HoverOutOfRange { rotor_speed });
        }
        Ok(())
    }

    /// Hover rotor speed `n_h = sqrt(m g / (4 rho D^4 CT0))` (rev/s) of docs/model.md.
    #[must_use]
    pub fn hover_rotor_speed(&self) -> f64 {
        crate::math::sqrt(self.m * self.g / (4.0 * self.thrust_constant()))
    }

    /// The rigid-body part of this airframe: mass, gravity and inertia.
    #[must_use]
    pub const fn rigid_body(&self) -> RigidBodyParams {
        RigidBodyParams {
            m: self.m,
            g: self.g,
            jx: self.jx,
            jy: self.jy,
            jz: self.jz,
            jxz: self.jxz,
        }
    }

    /// Static thrust constant `k = rho D^4 CT0` (N per (rev/s)^2): `T = k n^2` without inflow.
    #[must_use]
    pub fn thrust_constant(&self) -> f64 {
        let d2 = self.d * self.d;
        self.rho * d2 * d2 * self.ct0
    }

    /// Static torque constant `rho D^5 CQ0` (N m per (rev/s)^2): `Q = kq n^2` without inflow.
    #[must_use]
    pub fn torque_constant(&self) -> f64 {
        let d2 = self.d * self.d;
        self.rho * d2 * d2 * self.d * self.cq0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_check_survives_overflowing_products() {
        // Jx Jz and Jxz^2 both overflow to inf (inf - inf = NaN): singular J
        let mut p = RigidBodyParams::default();
        (p.jx, p.jz, p.jxz) = (1e200, 1e200, 1e200);
        assert!(matches!(
            p.validate(),
            Err(ParamError::InertiaNotPositiveDefinite { .. })
        ));
        let mut q = QuadrotorParams::default();
        (q.jx, q.jz, q.jxz) = (1e200, 1e200, 1e200);
        assert!(matches!(
            q.validate(),
            Err(ParamError::InertiaNotPositiveDefinite { .. })
        ));
        // the same overflow with a positive definite J is accepted
        (p.jx, p.jz, p.jxz) = (1e200, 1e200, 0.5e200);
        assert_eq!(p.validate(), Ok(()));
        // the boundary Jx Jz = Jxz^2 stays rejected
        (p.jx, p.jz, p.jxz) = (0.01, 0.01, 0.01);
        assert!(p.validate().is_err());
    }
}
