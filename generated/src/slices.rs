//! [`SliceModel`]: the run-time interface in either precision, for code
//! generic over it (the Python package, the C library, the CLI): the slice
//! calls of [`crate::AnyModel`] and of `crate::f32::AnyModel` behind one
//! trait, implemented once in `any.rs` (compiled in both precisions).
//! Lengths are checked once per call; matrices are flat column-major; no
//! call allocates.

use crate::error::{BatchError, CallError, LengthError, ModelError};
use crate::kind::ModelInfo;

/// A model of any compiled type, by name, in one precision.
pub trait SliceModel: Sized + Copy + Send + Sync {
    /// `f64` or `f32`.
    type Real: Copy + Default + PartialEq + core::fmt::Debug + Send + Sync + 'static;
    /// The model called `name` with each of `params` set over its defaults
    /// (in `f32`: validated in `f64`, rounded once, validated again).
    ///
    /// # Errors
    ///
    /// [`ModelError`]: an unknown model or parameter, or the first rule broken.
    fn new<'a>(name: &'a str, params: &[(&'a str, f64)]) -> Result<Self, ModelError<'a>>;
    /// The model's sizes, labels and units.
    fn info(&self) -> ModelInfo;
    /// The value of the parameter called `name`, exactly as `f64`.
    fn param(&self, name: &str) -> Option<f64>;
    /// Checks `x` and `u` with the model's rules.
    ///
    /// # Errors
    ///
    /// [`CallError`]: a slice of the wrong length or an entry the model refuses.
    fn check(&self, x: &[Self::Real], u: &[Self::Real]) -> Result<(), CallError>;
    /// Checks whole states and inputs at once; returns their count.
    ///
    /// # Errors
    ///
    /// [`BatchError`]: lengths that are not whole states, or the first row refused.
    fn check_batch(&self, x: &[Self::Real], u: &[Self::Real]) -> Result<usize, BatchError>;
    /// `out = f(x, u)`, unchecked.
    ///
    /// # Errors
    ///
    /// [`LengthError`] for a slice of the wrong length.
    fn dynamics(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        out: &mut [Self::Real],
    ) -> Result<(), LengthError>;
    /// `A` (`nx * nx`) and `B` (`nx * nu`), unchecked.
    ///
    /// # Errors
    ///
    /// [`LengthError`] for a slice of the wrong length.
    fn jacobians(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        a: &mut [Self::Real],
        b: &mut [Self::Real],
    ) -> Result<(), LengthError>;
    /// `f`, `A` and `B` in one pass, unchecked.
    ///
    /// # Errors
    ///
    /// [`LengthError`] for a slice of the wrong length.
    fn dynamics_and_jacobians(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        f: &mut [Self::Real],
        a: &mut [Self::Real],
        b: &mut [Self::Real],
    ) -> Result<(), LengthError>;
    /// One RK4 step of length `dt`, checked.
    ///
    /// # Errors
    ///
    /// [`CallError`]: a slice of the wrong length or an argument the model refuses.
    fn step(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        dt: Self::Real,
        x_next: &mut [Self::Real],
    ) -> Result<(), CallError>;
    /// One RK4 step and its Jacobians `F` (`nx * nx`), `G` (`nx * nu`), checked.
    ///
    /// # Errors
    ///
    /// [`CallError`]: a slice of the wrong length or an argument the model refuses.
    fn step_and_jacobians(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        dt: Self::Real,
        x_next: &mut [Self::Real],
        f: &mut [Self::Real],
        g: &mut [Self::Real],
    ) -> Result<(), CallError>;
    /// `f` of whole states at once (state after state), unchecked; returns their count.
    ///
    /// # Errors
    ///
    /// [`LengthError`] when the lengths are not whole states of one count.
    fn dynamics_batch(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        out: &mut [Self::Real],
    ) -> Result<usize, LengthError>;
    /// One RK4 step of length `dt` of whole states at once, checked; returns their count.
    ///
    /// # Errors
    ///
    /// [`BatchError`]: lengths, the step length, or the first row refused.
    fn step_batch(
        &self,
        x: &[Self::Real],
        u: &[Self::Real],
        dt: Self::Real,
        x_next: &mut [Self::Real],
    ) -> Result<usize, BatchError>;
}
