//! Any multirotor of `docs/model.md`, "Multirotors from a rotor table": the
//! rotor table read from its airframe file (`codegen/airframes/NAME.toml`,
//! the file the derivation reads), the rotor positions, mass, inertia and
//! propeller from the model's parameters, the physics written from that
//! section:
//!
//! ```text
//! V_a,i = a_i . V^b
//! T_i = rho D^4 (CT0 n_i^2 + CT1 n_i V_a,i/D + CT2 (V_a,i/D)^2), Q_i likewise with D^5, CQ
//! F_T = sum_i T_i a_i,   [L, M, N] = sum_i (r_i x T_i a_i - k_i Q_i a_i)
//! F_A = -rho CT0 D^4 (sum_i n_i^2) Kc V^b,   h_r = sum_i Jp 2 pi n_i k_i a_i
//! ```
//!
//! on the rigid-body equations (Euler angles) or the quaternion attitude.

use core::f64::consts::PI;
use std::path::Path;

use drone_dynamics::ParameterSet;

use super::params::MassProperties;
use super::quaternion::{body_to_earth, earth_to_body, rates};
use super::rigid_body::{equations_of_motion, momentum_balance};
use super::vector::{Vec3, add, cross, scale};
use crate::scalar::Scalar;

/// This file, for failure messages.
pub const SOURCE: &str = file!();

/// Where the airframe files are, from the tests crate.
pub const AIRFRAMES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../codegen/airframes");

/// One rotor: where it pushes, along which axis, which way it turns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotor {
    /// `r_i`, body axes (m).
    pub position: Vec3<f64>,
    /// `a_i`, the unit thrust axis.
    pub axis: Vec3<f64>,
    /// `k_i`: `+1` counter-clockwise seen from where the thrust points, `-1` clockwise.
    pub turning: f64,
}

/// A multirotor of `N` rotors with the seed's propeller on each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Multirotor<const N: usize> {
    /// Mass, gravity and inertia.
    pub body: MassProperties,
    /// Spin inertia of one rotor `Jp` (kg m^2).
    pub jp: f64,
    /// Propeller diameter `D` (m).
    pub d: f64,
    /// Air density `rho` (kg/m^3).
    pub rho: f64,
    /// `[CT0, CT1, CT2]`.
    pub ct: [f64; 3],
    /// `[CQ0, CQ1, CQ2]`.
    pub cq: [f64; 3],
    /// Lumped drag constant `Kc` (s/m).
    pub kc: f64,
    /// The rotor table.
    pub rotors: [Rotor; N],
}

/// How an airframe file gives its positions.
#[derive(Clone, Debug, PartialEq)]
enum PositionUnit {
    /// Metres, each coordinate the parameter `x{i}`, `y{i}`, `z{i}`.
    Metres,
    /// Multiples of the parameter `name` divided by `divisor`.
    Parameter { name: String, divisor: f64 },
}

/// The rotor table of an airframe file, positions in the file's unit.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorTable<const N: usize> {
    unit: PositionUnit,
    /// Per rotor: position (in `unit`), axis, turning direction, PX4 motor.
    rows: [(Vec3<f64>, Vec3<f64>, f64, usize); N],
}

fn three(value: &toml::Value, what: &str) -> Vec3<f64> {
    let list = value
        .as_array()
        .unwrap_or_else(|| panic!("{what}: not an array"));
    assert_eq!(list.len(), 3, "{what}: not three numbers");
    core::array::from_fn(|k| {
        list[k]
            .as_float()
            .or_else(|| list[k].as_integer().map(|i| i as f64))
            .unwrap_or_else(|| panic!("{what}[{k}]: not a number"))
    })
}

impl<const N: usize> RotorTable<N> {
    /// The table of `codegen/airframes/{name}.toml`.
    ///
    /// # Panics
    /// If the file is missing, malformed, or has other than `N` rotors (the
    /// derivation's loader validates the files; this reads what it needs).
    #[must_use]
    pub fn load(name: &str) -> Self {
        let path = Path::new(AIRFRAMES).join(format!("{name}.toml"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let file: toml::Table = text
            .parse()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let geometry = file["geometry"].as_table().expect("[geometry]");
        let unit = match geometry["position_unit"].as_str().expect("position_unit") {
            "m" => PositionUnit::Metres,
            other => {
                let (name, divisor) = match other.split_once('/') {
                    Some((name, k)) => (name, k.parse::<f64>().expect("position unit divisor")),
                    None => (other, 1.0),
                };
                PositionUnit::Parameter {
                    name: name.to_owned(),
                    divisor,
                }
            }
        };
        let rotors = file["rotor"].as_array().expect("[[rotor]]");
        assert_eq!(rotors.len(), N, "{}: rotor count", path.display());
        let rows = core::array::from_fn(|i| {
            let rotor = rotors[i].as_table().expect("[[rotor]] table");
            let what = |key: &str| format!("{} rotor {}: {key}", path.display(), i + 1);
            let turning = match rotor["direction"].as_str() {
                Some("ccw") => 1.0,
                Some("cw") => -1.0,
                other => panic!("{}: {other:?}", what("direction")),
            };
            let motor = rotor["px4_motor"].as_integer().expect("px4_motor");
            (
                three(&rotor["position"], &what("position")),
                three(&rotor["axis"], &what("axis")),
                turning,
                usize::try_from(motor).expect("px4_motor >= 1"),
            )
        });
        Self { unit, rows }
    }

    /// The PX4 motor number of each rotor.
    #[must_use]
    pub fn px4_motors(&self) -> [usize; N] {
        self.rows.map(|row| row.3)
    }

    /// The airframe of these rotors with the parameters `p` (by name: `m`,
    /// `g`, `Jx`, ..., `D`, `rho`, `CT0` .. `CQ2`, `Kc`, and the rotor
    /// positions `x1, y1, z1, ...` or the table's length unit).
    ///
    /// # Panics
    /// If `p` lacks one of those names.
    #[must_use]
    pub fn airframe<P: ParameterSet>(&self, p: &P) -> Multirotor<N> {
        let get = |name: &str| {
            p.get(name)
                .unwrap_or_else(|| panic!("{}: no parameter `{name}`", P::MODEL))
        };
        let rotors = core::array::from_fn(|i| {
            let (file_position, axis, turning, _) = self.rows[i];
            let position = match &self.unit {
                PositionUnit::Metres => ["x", "y", "z"].map(|c| get(&format!("{c}{}", i + 1))),
                PositionUnit::Parameter { name, divisor } => {
                    let unit = get(name) / divisor;
                    file_position.map(|c| c * unit)
                }
            };
            Rotor {
                position,
                axis,
                turning,
            }
        });
        Multirotor {
            body: MassProperties {
                m: get("m"),
                g: get("g"),
                jx: get("Jx"),
                jy: get("Jy"),
                jz: get("Jz"),
                jxz: get("Jxz"),
            },
            jp: get("Jp"),
            d: get("D"),
            rho: get("rho"),
            ct: [get("CT0"), get("CT1"), get("CT2")],
            cq: [get("CQ0"), get("CQ1"), get("CQ2")],
            kc: get("Kc"),
            rotors,
        }
    }
}

fn dot<S: Scalar>(a: &Vec3<f64>, v: &Vec3<S>) -> S {
    v[0] * a[0] + v[1] * a[1] + v[2] * a[2]
}

impl<const N: usize> Multirotor<N> {
    /// The hover rotor speed if every rotor lifted alike:
    /// `sqrt(m g / (N rho D^4 CT0))` (rev/s).
    #[must_use]
    pub fn hover_rotor_speed(&self) -> f64 {
        (self.body.m * self.body.g / (N as f64 * self.rho * self.d.powi(4) * self.ct[0])).sqrt()
    }

    /// Thrust `T_i` and torque `Q_i` of each rotor, inflow along its own axis.
    pub fn thrust_torque<S: Scalar>(&self, n: &[S; N], velocity: &Vec3<S>) -> ([S; N], [S; N]) {
        let mut thrust = [S::from_f64(0.0); N];
        let mut torque = [S::from_f64(0.0); N];
        for i in 0..N {
            let a = dot(&self.rotors[i].axis, velocity) / self.d;
            let poly = |c: &[f64; 3]| n[i] * n[i] * c[0] + n[i] * a * c[1] + a * a * c[2];
            thrust[i] = poly(&self.ct) * (self.rho * self.d.powi(4));
            torque[i] = poly(&self.cq) * (self.rho * self.d.powi(5));
        }
        (thrust, torque)
    }

    /// `F_T = sum T_i a_i` and `[L, M, N] = sum (r_i x T_i a_i - k_i Q_i a_i)`.
    pub fn wrench<S: Scalar>(&self, n: &[S; N], velocity: &Vec3<S>) -> (Vec3<S>, Vec3<S>) {
        let (thrust, torque) = self.thrust_torque(n, velocity);
        let zero = S::from_f64(0.0);
        let (mut force, mut moment) = ([zero; 3], [zero; 3]);
        for (i, rotor) in self.rotors.iter().enumerate() {
            let f = rotor.axis.map(|c| thrust[i] * c);
            let r = rotor.position.map(S::from_f64);
            force = add(&force, &f);
            moment = add(&moment, &cross(&r, &f));
            moment = add(
                &moment,
                &rotor.axis.map(|c| torque[i] * (-rotor.turning * c)),
            );
        }
        (force, moment)
    }

    /// `F_A = -rho CT0 D^4 (sum n_i^2) Kc V^b`.
    pub fn drag<S: Scalar>(&self, n: &[S; N], velocity: &Vec3<S>) -> Vec3<S> {
        let squares = n.iter().fold(S::from_f64(0.0), |sum, &ni| sum + ni * ni);
        scale(
            velocity,
            squares * (-self.rho * self.ct[0] * self.d.powi(4) * self.kc),
        )
    }

    /// `h_r = sum Jp 2 pi n_i k_i a_i`.
    pub fn rotor_momentum<S: Scalar>(&self, n: &[S; N]) -> Vec3<S> {
        let zero = S::from_f64(0.0);
        self.rotors
            .iter()
            .zip(n)
            .fold([zero; 3], |h, (rotor, &ni)| {
                let k = self.jp * 2.0 * PI * rotor.turning;
                add(&h, &rotor.axis.map(|c| ni * (k * c)))
            })
    }

    /// `x_dot` with Z-Y-X Euler angles (12 states).
    pub fn dynamics_euler<S: Scalar>(&self, x: &[S; 12], n: &[S; N]) -> [S; 12] {
        let velocity = [x[6], x[7], x[8]];
        let (force, moment) = self.wrench(n, &velocity);
        let force = add(&force, &self.drag(n, &velocity));
        equations_of_motion(x, &force, &moment, &self.rotor_momentum(n), &self.body)
    }

    /// `x_dot` with a unit-quaternion attitude (13 states).
    pub fn dynamics_quaternion<S: Scalar>(&self, x: &[S; 13], n: &[S; N]) -> [S; 13] {
        let q = [x[3], x[4], x[5], x[6]];
        let velocity = [x[7], x[8], x[9]];
        let omega = [x[10], x[11], x[12]];
        let zero = S::from_f64(0.0);
        let (thrust, moment) = self.wrench(n, &velocity);
        let weight = S::from_f64(self.body.m * self.body.g);
        let gravity = earth_to_body(&q, &[zero, zero, weight]);
        let force = add(&add(&thrust, &self.drag(n, &velocity)), &gravity);
        let (velocity_dot, rates_dot) = momentum_balance(
            &velocity,
            &omega,
            &force,
            &moment,
            &self.rotor_momentum(n),
            &self.body,
        );
        let mut xdot = [zero; 13];
        xdot[0..3].copy_from_slice(&body_to_earth(&q, &velocity));
        xdot[3..7].copy_from_slice(&rates(&q, &omega));
        xdot[7..10].copy_from_slice(&velocity_dot);
        xdot[10..13].copy_from_slice(&rates_dot);
        xdot
    }

    /// The static allocation matrix: the wrench `[X, Y, Z, L, M, N]` (body
    /// axes FRD) per squared rotor speed at rest, row-major `[row][rotor]`:
    /// PX4's effectiveness matrix (`ActuatorEffectivenessRotors`, force
    /// `ct a_i`, moment `ct (r_i x a_i) - ct km_i a_i`) with thrust `k n^2`
    /// and torque `kq n^2` (`ct = k`, `km_i = k_i kq / k`), force rows first.
    #[must_use]
    pub fn allocation(&self) -> [[f64; N]; 6] {
        let k = self.rho * self.d.powi(4) * self.ct[0];
        let kq = self.rho * self.d.powi(5) * self.cq[0];
        let mut g = [[0.0; N]; 6];
        for (i, rotor) in self.rotors.iter().enumerate() {
            let f = rotor.axis.map(|c| k * c);
            let m = add(
                &cross(&rotor.position, &f),
                &rotor.axis.map(|c| -rotor.turning * kq * c),
            );
            for j in 0..3 {
                g[j][i] = f[j];
                g[j + 3][i] = m[j];
            }
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::{Airframe, rotors};
    use drone_dynamics::QuadrotorParams;

    /// The quadrotor's file and parameters give the quadrotor oracle's
    /// wrench, drag and rotor momentum.
    #[test]
    fn the_quadrotor_file_is_the_quadrotor() {
        let p = QuadrotorParams {
            ct1: -0.05,
            ct2: 0.02,
            cq1: 0.001,
            cq2: -0.003,
            ..QuadrotorParams::default()
        };
        let table = RotorTable::<4>::load("quadrotor");
        let multi = table.airframe(&p);
        let quad = Airframe::from(&p);
        let (n, v) = ([60.0, 70.0, 80.0, 90.0], [1.0, -2.0, 3.0]);
        let (f, m) = multi.wrench(&n, &v);
        let (f0, m0) = rotors::rotor_forces_moments(&n, &v, &quad);
        let (d, d0) = (multi.drag(&n, &v), rotors::drag_force(&v, &n, &quad));
        let (h, h0) = (
            multi.rotor_momentum(&n),
            rotors::rotor_angular_momentum(&n, &quad),
        );
        for j in 0..3 {
            for (a, b) in [(f[j], f0[j]), (m[j], m0[j]), (d[j], d0[j]), (h[j], h0[j])] {
                assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
            }
        }
    }
}
