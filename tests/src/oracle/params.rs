//! The oracle's parameters: named physical quantities, grouped as the physics
//! uses them. They are filled from the generated crate's parameter structs
//! by field name, so the parameter table (names, order, defaults) is stated
//! once, by the derivation; the oracle restates only the physics.

use drone_dynamics::{QuadrotorParams, RigidBodyParams};

use super::vector::Mat3;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// Mass, gravity and inertia of a rigid body (`rigid_body` model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass `m` (kg).
    pub m: f64,
    /// Gravity `g` (m/s^2).
    pub g: f64,
    /// Moment of inertia about body x, `Jx` (kg m^2).
    pub jx: f64,
    /// Moment of inertia about body y, `Jy` (kg m^2).
    pub jy: f64,
    /// Moment of inertia about body z, `Jz` (kg m^2).
    pub jz: f64,
    /// Product of inertia `Jxz` (kg m^2).
    pub jxz: f64,
}

impl MassProperties {
    /// The inertia matrix `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`.
    #[must_use]
    pub fn inertia(&self) -> Mat3<f64> {
        [
            [self.jx, 0.0, -self.jxz],
            [0.0, self.jy, 0.0],
            [-self.jxz, 0.0, self.jz],
        ]
    }
}

/// A quadrotor airframe (`quadrotor` model): the rigid body and its rotors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Airframe {
    /// Mass, gravity and inertia of the whole vehicle.
    pub body: MassProperties,
    /// Spin inertia of one rotor `Jp` (kg m^2).
    pub jp: f64,
    /// Side of the rotor square `l` (m).
    pub l: f64,
    /// Propeller diameter `D` (m).
    pub d: f64,
    /// Air density `rho` (kg/m^3).
    pub rho: f64,
    /// Thrust coefficient polynomial `[CT0, CT1, CT2]` in the advance ratio.
    pub ct: [f64; 3],
    /// Torque coefficient polynomial `[CQ0, CQ1, CQ2]` in the advance ratio.
    pub cq: [f64; 3],
    /// Lumped drag constant `Kc` (s/m).
    pub kc: f64,
}

impl Airframe {
    /// The hover rotor speed `n_h = sqrt(m*g / (4*rho*D^4*CT0))` (rev/s).
    #[must_use]
    pub fn hover_rotor_speed(&self) -> f64 {
        (self.body.m * self.body.g / (4.0 * self.rho * self.d.powi(4) * self.ct[0])).sqrt()
    }
}

impl From<&RigidBodyParams> for MassProperties {
    fn from(p: &RigidBodyParams) -> Self {
        Self {
            m: p.m,
            g: p.g,
            jx: p.jx,
            jy: p.jy,
            jz: p.jz,
            jxz: p.jxz,
        }
    }
}

impl From<&QuadrotorParams> for Airframe {
    fn from(p: &QuadrotorParams) -> Self {
        Self {
            body: MassProperties {
                m: p.m,
                g: p.g,
                jx: p.jx,
                jy: p.jy,
                jz: p.jz,
                jxz: p.jxz,
            },
            jp: p.jp,
            l: p.l,
            d: p.d,
            rho: p.rho,
            ct: [p.ct0, p.ct1, p.ct2],
            cq: [p.cq0, p.cq1, p.cq2],
            kc: p.kc,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_hover_speed() {
        // 1.2*9.81 / (4*1.225*0.254^4*0.11), by hand: about 72.4 rev/s.
        let n = Airframe::from(&QuadrotorParams::default()).hover_rotor_speed();
        assert!((n - 72.4).abs() < 0.1, "{n}");
    }
}
