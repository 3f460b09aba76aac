//! The run-time model interface in either precision: the slice calls of
//! `drone_dynamics::AnyModel` and of its `f32` twin behind one trait, so
//! that every method of the Python class is written once, generic over the
//! precision. Errors are the interface's own one-line messages.

use drone_dynamics::f32 as single;
use drone_dynamics::{AnyModel, ModelVisitor, ParameterSet};

/// `F` and `G` of a step, written when asked.
pub type StepJacobians<'a, R> = Option<(&'a mut [R], &'a mut [R])>;

/// The calls the Python class makes, in the model's precision.
pub trait Interface: Send + Sync {
    /// `f64` or `f32`.
    type Real: numpy::Element + Copy + Default + Send + Sync + Into<f64>;
    /// The numpy dtype of `Real`.
    const DTYPE: &'static str;
    /// `value` in this precision (rounded once to `f32`).
    fn narrow(value: f64) -> Self::Real;
    /// The parameters the model evaluates with, by name, in array order.
    fn params(&self) -> Vec<(&'static str, f64)>;
    /// The model's rules on `x` and `u` (finite, attitude, rotor speeds).
    fn check(&self, x: &[Self::Real], u: &[Self::Real]) -> Result<(), String>;
    /// The model's rules on whole states and inputs at once (an error names the row).
    fn check_batch(&self, x: &[Self::Real], u: &[Self::Real]) -> Result<(), String>;
    /// `out = f(x, u)`, unchecked.
    fn dynamics(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        out: &mut [Self::Real],
    ) -> Result<(), String>;
    /// `A`, `B` (flat column-major), and `f` when asked, unchecked.
    fn jacobians(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        f: Option<&mut [Self::Real]>,
        a: &mut [Self::Real],
        b: &mut [Self::Real],
    ) -> Result<(), String>;
    /// One RK4 step (and `F`, `G` flat column-major when asked), checked.
    fn step(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        dt: Self::Real,
        x_next: &mut [Self::Real],
        jacobians: StepJacobians<'_, Self::Real>,
    ) -> Result<(), String>;
    /// `f` of whole states at once (state after state), unchecked.
    fn dynamics_batch(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        out: &mut [Self::Real],
    ) -> Result<(), String>;
}

/// The interface's error as its message (the lengths are checked against
/// `info()` before any call, so a length error names a bug of this crate).
fn message<E: core::fmt::Display>(result: Result<(), E>) -> Result<(), String> {
    result.map_err(|error| error.to_string())
}

/// The parameters of a model value, by name.
struct Params;

impl ModelVisitor for Params {
    type Output = Vec<(&'static str, f64)>;
    fn visit<M: drone_dynamics::Model>(self, model: &M) -> Self::Output {
        named(model.params())
    }
}

impl single::ModelVisitor for Params {
    type Output = Vec<(&'static str, f64)>;
    fn visit<M: single::Model>(self, model: &M) -> Self::Output {
        let params = model.params();
        <M::Params as single::ParameterSet>::NAMES
            .iter()
            .map(|&name| {
                let value = single::ParameterSet::get(params, name).unwrap_or(f32::NAN);
                (name, f64::from(value))
            })
            .collect()
    }
}

/// `params` by name, in array order.
fn named<P: ParameterSet>(params: &P) -> Vec<(&'static str, f64)> {
    P::NAMES
        .iter()
        .map(|&name| (name, params.get(name).unwrap_or(f64::NAN)))
        .collect()
}

impl Interface for AnyModel {
    type Real = f64;
    const DTYPE: &'static str = "float64";
    fn narrow(value: f64) -> f64 {
        value
    }
    fn params(&self) -> Vec<(&'static str, f64)> {
        self.visit(Params)
    }
    fn check(&self, x: &[f64], u: &[f64]) -> Result<(), String> {
        AnyModel::check(self, x, u).map_err(|e| e.to_string())
    }
    fn check_batch(&self, x: &[f64], u: &[f64]) -> Result<(), String> {
        message(AnyModel::check_batch(self, x, u).map(drop))
    }
    #[inline]
    fn dynamics(&self, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), String> {
        message(AnyModel::dynamics(self, x, u, out))
    }
    fn jacobians(
        &self,
        x: &[f64],
        u: &[f64],
        f: Option<&mut [f64]>,
        a: &mut [f64],
        b: &mut [f64],
    ) -> Result<(), String> {
        message(match f {
            Some(f) => AnyModel::dynamics_and_jacobians(self, x, u, f, a, b),
            None => AnyModel::jacobians(self, x, u, a, b),
        })
    }
    fn step(
        &self,
        x: &[f64],
        u: &[f64],
        dt: f64,
        x_next: &mut [f64],
        jacobians: StepJacobians<'_, f64>,
    ) -> Result<(), String> {
        match jacobians {
            Some((f, g)) => AnyModel::step_and_jacobians(self, x, u, dt, x_next, f, g),
            None => AnyModel::step(self, x, u, dt, x_next),
        }
        .map_err(|e| e.to_string())
    }
    fn dynamics_batch(&self, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), String> {
        message(AnyModel::dynamics_batch(self, x, u, out).map(drop))
    }
}

impl Interface for single::AnyModel {
    type Real = f32;
    const DTYPE: &'static str = "float32";
    #[allow(clippy::cast_possible_truncation)] // the rounding is the point
    fn narrow(value: f64) -> f32 {
        value as f32
    }
    fn params(&self) -> Vec<(&'static str, f64)> {
        self.visit(Params)
    }
    fn check(&self, x: &[f32], u: &[f32]) -> Result<(), String> {
        single::AnyModel::check(self, x, u).map_err(|e| e.to_string())
    }
    fn check_batch(&self, x: &[f32], u: &[f32]) -> Result<(), String> {
        message(single::AnyModel::check_batch(self, x, u).map(drop))
    }
    #[inline]
    fn dynamics(&self, x: &[f32], u: &[f32], out: &mut [f32]) -> Result<(), String> {
        message(single::AnyModel::dynamics(self, x, u, out))
    }
    fn jacobians(
        &self,
        x: &[f32],
        u: &[f32],
        f: Option<&mut [f32]>,
        a: &mut [f32],
        b: &mut [f32],
    ) -> Result<(), String> {
        message(match f {
            Some(f) => single::AnyModel::dynamics_and_jacobians(self, x, u, f, a, b),
            None => single::AnyModel::jacobians(self, x, u, a, b),
        })
    }
    fn step(
        &self,
        x: &[f32],
        u: &[f32],
        dt: f32,
        x_next: &mut [f32],
        jacobians: StepJacobians<'_, f32>,
    ) -> Result<(), String> {
        match jacobians {
            Some((f, g)) => single::AnyModel::step_and_jacobians(self, x, u, dt, x_next, f, g),
            None => single::AnyModel::step(self, x, u, dt, x_next),
        }
        .map_err(|e| e.to_string())
    }
    fn dynamics_batch(&self, x: &[f32], u: &[f32], out: &mut [f32]) -> Result<(), String> {
        message(single::AnyModel::dynamics_batch(self, x, u, out).map(drop))
    }
}
