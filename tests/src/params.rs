//! Parameter sets of the two models, with named fields and the flat
//! `params` vectors in `MODEL.md` order.

use nalgebra::Matrix3;

/// Parameters of the `rigid_body` model: `params = [m, g, Jx, Jy, Jz, Jxz]`.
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
    /// Names in `MODEL.md` order.
    pub const NAMES: [&'static str; 6] = ["m", "g", "Jx", "Jy", "Jz", "Jxz"];

    /// The inertia matrix `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`.
    #[rustfmt::skip]
    pub fn inertia(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.jx, 0.0, -self.jxz,
            0.0, self.jy, 0.0,
            -self.jxz, 0.0, self.jz,
        )
    }

    /// The flat `params` vector `[m, g, Jx, Jy, Jz, Jxz]`.
    pub fn to_array(&self) -> [f64; 6] {
        [self.m, self.g, self.jx, self.jy, self.jz, self.jxz]
    }

    /// From the flat `params` vector `[m, g, Jx, Jy, Jz, Jxz]`.
    pub fn from_array(a: &[f64; 6]) -> Self {
        Self {
            m: a[0],
            g: a[1],
            jx: a[2],
            jy: a[3],
            jz: a[4],
            jxz: a[5],
        }
    }
}

/// Parameters of the `quadrotor` model, `MODEL.md` order:
/// `[m, g, Jx, Jy, Jz, Jxz, Jp, l, D, rho, CT0, CT1, CT2, CQ0, CQ1, CQ2, Kc]`.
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
    /// Names in `MODEL.md` order.
    pub const NAMES: [&'static str; 17] = [
        "m", "g", "Jx", "Jy", "Jz", "Jxz", "Jp", "l", "D", "rho", "CT0", "CT1", "CT2", "CQ0",
        "CQ1", "CQ2", "Kc",
    ];

    /// The default airframe of the `MODEL.md` parameter table.
    pub fn model_md_default() -> Self {
        Self::from_array(&[
            1.2, 9.81, 0.0123, 0.0123, 0.0224, 0.0, 6.0e-5, 0.32, 0.254, 1.225, 0.11, 0.0, 0.0,
            0.0072, 0.0, 0.0, 0.22,
        ])
    }

    /// The flat `params` vector in `MODEL.md` order.
    pub fn to_array(&self) -> [f64; 17] {
        let b = &self.body;
        [
            b.m, b.g, b.jx, b.jy, b.jz, b.jxz, self.jp, self.l, self.d, self.rho, self.ct[0],
            self.ct[1], self.ct[2], self.cq[0], self.cq[1], self.cq[2], self.kc,
        ]
    }

    /// From the flat `params` vector in `MODEL.md` order.
    pub fn from_array(a: &[f64; 17]) -> Self {
        Self {
            body: MassProperties::from_array(&[a[0], a[1], a[2], a[3], a[4], a[5]]),
            jp: a[6],
            l: a[7],
            d: a[8],
            rho: a[9],
            ct: [a[10], a[11], a[12]],
            cq: [a[13], a[14], a[15]],
            kc: a[16],
        }
    }

    /// The hover rotor speed `n_h = sqrt(m*g / (4*rho*D^4*CT0))` (rev/s).
    pub fn hover_rotor_speed(&self) -> f64 {
        (self.body.m * self.body.g / (4.0 * self.rho * self.d.powi(4) * self.ct[0])).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_round_trip() {
        let a: [f64; 17] = core::array::from_fn(|i| i as f64 + 0.5);
        assert_eq!(Airframe::from_array(&a).to_array(), a);
        let b = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert_eq!(MassProperties::from_array(&b).to_array(), b);
    }

    #[test]
    fn default_hover_speed() {
        // 1.2*9.81 / (4*1.225*0.254^4*0.11), by hand: about 72.4 rev/s.
        let n = Airframe::model_md_default().hover_rotor_speed();
        assert!((n - 72.4).abs() < 0.1, "{n}");
    }
}
