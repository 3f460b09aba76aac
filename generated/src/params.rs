//! Named parameter sets of the two models, their defaults and validation.

use crate::error::ParamError;

/// What every model's parameter set offers, for code generic over models
/// (command lines, parameter files, sweeps).
pub trait ParameterSet: Copy + Default + PartialEq + core::fmt::Debug {
    /// The model the parameters belong to (`quadrotor`, `rigid_body`).
    const MODEL: &'static str;
    /// Parameter names as in MODEL.md, in array order.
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

/// Defines a parameter struct with named fields, `Default` (MODEL.md's default
/// airframe), and conversion to and from the IR's parameter array.
macro_rules! parameter_set {
    (
        $(#[$doc:meta])*
        $name:ident [$len:literal] model $model:literal {
            $( $(#[$field_doc:meta])* $field:ident : $label:literal [$unit:literal] = $default:expr ),* $(,)?
        }
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name {
            $( $(#[$field_doc])* pub $field: f64, )*
        }

        impl Default for $name {
            /// MODEL.md's default airframe.
            fn default() -> Self {
                Self { $( $field: $default, )* }
            }
        }

        impl $name {
            /// Length of the parameter array the generated functions take.
            pub const LEN: usize = $len;
            /// Parameter names as in MODEL.md, in array order.
            pub const NAMES: [&'static str; $len] = [$( $label ),*];
            /// SI unit of each parameter, in array order (`-` for dimensionless).
            pub const UNITS: [&'static str; $len] = [$( $unit ),*];

            /// The parameter array, in MODEL.md order, as the generated functions take it.
            #[inline]
            #[must_use]
            pub const fn to_array(&self) -> [f64; $len] {
                [$( self.$field ),*]
            }

            /// Named parameters from an array in MODEL.md order (not validated).
            #[inline]
            #[must_use]
            pub const fn from_array(values: &[f64; $len]) -> Self {
                let [$( $field ),*] = *values;
                Self { $( $field ),* }
            }

            /// Position of the parameter called `name` (MODEL.md spelling) in the array.
            #[must_use]
            pub fn index_of(name: &str) -> Option<usize> {
                Self::NAMES.iter().position(|candidate| *candidate == name)
            }

            /// Value of the parameter called `name`, if there is one.
            #[must_use]
            pub fn get(&self, name: &str) -> Option<f64> {
                Self::index_of(name).map(|index| self.to_array()[index])
            }

            /// Sets the parameter called `name`; [`ParamError::UnknownName`] if
            /// there is none. The value is not validated here: call `validate`.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
                let index = Self::index_of(name).ok_or(ParamError::UnknownName)?;
                let mut values = self.to_array();
                values[index] = value;
                *self = Self::from_array(&values);
                Ok(())
            }

            /// Checks that every value is finite, before the physical checks.
            fn check_finite(&self) -> Result<(), ParamError> {
                for (name, value) in Self::NAMES.iter().zip(self.to_array()) {
                    if !value.is_finite() {
                        return Err(ParamError::NotFinite { name, value });
                    }
                }
                Ok(())
            }
        }

        impl ParameterSet for $name {
            const MODEL: &'static str = $model;
            const NAMES: &'static [&'static str] = &Self::NAMES;
            const UNITS: &'static [&'static str] = &Self::UNITS;

            fn get(&self, name: &str) -> Option<f64> {
                Self::get(self, name)
            }

            fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
                Self::set(self, name, value)
            }

            fn validate(&self) -> Result<(), ParamError> {
                Self::validate(self)
            }
        }
    };
}

parameter_set! {
    /// Parameters of the `rigid_body` model: `params = [m, g, Jx, Jy, Jz, Jxz]`.
    ///
    /// The defaults are those of MODEL.md's default quadrotor airframe.
    RigidBodyParams [6] model "rigid_body" {
        /// Mass `m` (kg).
        m: "m" ["kg"] = 1.2,
        /// Gravity `g` (m/s^2), acting along +z of NED.
        g: "g" ["m/s^2"] = 9.81,
        /// Moment of inertia about body x, `Jx` (kg m^2).
        jx: "Jx" ["kg m^2"] = 0.0123,
        /// Moment of inertia about body y, `Jy` (kg m^2).
        jy: "Jy" ["kg m^2"] = 0.0123,
        /// Moment of inertia about body z, `Jz` (kg m^2).
        jz: "Jz" ["kg m^2"] = 0.0224,
        /// Product of inertia `Jxz` (kg m^2); `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`.
        jxz: "Jxz" ["kg m^2"] = 0.0,
    }
}

parameter_set! {
    /// Parameters of the `quadrotor` model, in MODEL.md order:
    /// `params = [m, g, Jx, Jy, Jz, Jxz, Jp, l, D, rho, CT0, CT1, CT2, CQ0, CQ1, CQ2, Kc]`.
    ///
    /// `Default` is MODEL.md's default airframe (1.2 kg, 10-inch propellers).
    QuadrotorParams [17] model "quadrotor" {
        /// Mass `m` (kg).
        m: "m" ["kg"] = 1.2,
        /// Gravity `g` (m/s^2), acting along +z of NED.
        g: "g" ["m/s^2"] = 9.81,
        /// Moment of inertia about body x, `Jx` (kg m^2), rotors included as mass.
        jx: "Jx" ["kg m^2"] = 0.0123,
        /// Moment of inertia about body y, `Jy` (kg m^2).
        jy: "Jy" ["kg m^2"] = 0.0123,
        /// Moment of inertia about body z, `Jz` (kg m^2).
        jz: "Jz" ["kg m^2"] = 0.0224,
        /// Product of inertia `Jxz` (kg m^2).
        jxz: "Jxz" ["kg m^2"] = 0.0,
        /// Spin inertia of one rotor (propeller and motor bell), `Jp` (kg m^2).
        jp: "Jp" ["kg m^2"] = 6.0e-5,
        /// Side of the rotor square, `l` (m); rotors sit at `(±l/2, ±l/2, 0)`.
        l: "l" ["m"] = 0.32,
        /// Propeller diameter `D` (m).
        d: "D" ["m"] = 0.254,
        /// Air density `rho` (kg/m^3).
        rho: "rho" ["kg/m^3"] = 1.225,
        /// Static thrust coefficient `CT0` of `C_T(J) = CT0 + CT1 J + CT2 J^2`.
        ct0: "CT0" ["-"] = 0.11,
        /// Linear thrust coefficient `CT1` (usually negative: thrust drops with inflow).
        ct1: "CT1" ["-"] = 0.0,
        /// Quadratic thrust coefficient `CT2`.
        ct2: "CT2" ["-"] = 0.0,
        /// Static torque coefficient `CQ0` of `C_Q(J) = CQ0 + CQ1 J + CQ2 J^2`.
        cq0: "CQ0" ["-"] = 0.0072,
        /// Linear torque coefficient `CQ1`.
        cq1: "CQ1" ["-"] = 0.0,
        /// Quadratic torque coefficient `CQ2`.
        cq2: "CQ2" ["-"] = 0.0,
        /// Lumped drag constant `Kc` (s/m) of `F_A = -rho CT0 D^4 sum(n_i^2) Kc V^b`.
        kc: "Kc" ["s/m"] = 0.22,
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
        self.check_finite()?;
        validate_rigid_body(self.m, self.g, self.jx, self.jy, self.jz, self.jxz)
    }
}

impl QuadrotorParams {
    /// Checks that the parameters are physical: all finite; `m`, `g`, `l`, `D`,
    /// `rho`, `CT0` positive; `J` positive definite; `Jp`, `CQ0`, `Kc` not
    /// negative; `l > D` (otherwise neighbouring rotor discs overlap); and a
    /// hover rotor speed that is a positive finite `f64`.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_finite()?;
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

    /// Hover rotor speed `n_h = sqrt(m g / (4 rho D^4 CT0))` (rev/s) of MODEL.md.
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
