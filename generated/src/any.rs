//! The slice interface of [`AnyModel`]: every evaluation of the model on
//! `&[Real]` in and `&mut [Real]` out, lengths checked once per call (an
//! error naming the argument and both lengths), no allocation. Matrices
//! are flat column-major, as the typed functions return them.

use super::interface::{Array, Model, ModelVisitor, TypeVisitor};
use super::model::BATCH_LANES;
use super::scalar::Real;
use super::{AnyModel, ParameterSet, visit_model_type};
use crate::error::{BatchError, CallError, LengthError, ModelError};
use crate::kind::ModelInfo;
use crate::slices::SliceModel;

/// `slice`, checked to hold `expected` values, or the error naming `argument`.
fn checked_mut<'s>(
    model: &'static str,
    argument: &'static str,
    slice: &'s mut [Real],
    expected: usize,
) -> Result<&'s mut [Real], LengthError> {
    if slice.len() == expected {
        Ok(slice)
    } else {
        Err(LengthError {
            model,
            argument,
            expected,
            got: slice.len(),
        })
    }
}

/// The [`ModelInfo`] of `M`.
fn info<M: Model>() -> ModelInfo {
    ModelInfo {
        name: M::NAME,
        model_type: M::TYPE,
        attitude: M::ATTITUDE,
        state_labels: M::STATE_LABELS,
        state_units: M::STATE_UNITS,
        input_labels: M::INPUT_LABELS,
        input_units: M::INPUT_UNITS,
        param_names: <M::Params as ParameterSet>::NAMES,
        param_units: <M::Params as ParameterSet>::UNITS,
    }
}

struct Info;
impl ModelVisitor for Info {
    type Output = ModelInfo;
    fn visit<M: Model>(self, _: &M) -> ModelInfo {
        info::<M>()
    }
}

struct InfoOf;
impl TypeVisitor for InfoOf {
    type Output = ModelInfo;
    fn visit<M: Model>(self) -> ModelInfo {
        info::<M>()
    }
}

/// `slice` seen as the array `T` (no copy), or the error naming `argument`.
#[inline]
fn view<'s, T: Array>(
    model: &'static str,
    argument: &'static str,
    slice: &'s [Real],
    expected: usize,
) -> Result<&'s T, LengthError> {
    T::from_slice(slice).ok_or(LengthError {
        model,
        argument,
        expected,
        got: slice.len(),
    })
}

/// `slice` seen as the mutable array `T`, or the error naming `argument`.
#[inline]
fn view_mut<'s, T: Array>(
    model: &'static str,
    argument: &'static str,
    slice: &'s mut [Real],
    expected: usize,
) -> Result<&'s mut T, LengthError> {
    let got = slice.len();
    T::from_slice_mut(slice).ok_or(LengthError {
        model,
        argument,
        expected,
        got,
    })
}

/// `(x, u)` of a call seen as the model's arrays.
#[inline]
fn point<'s, M: Model>(
    x: &'s [Real],
    u: &'s [Real],
) -> Result<(&'s M::State, &'s M::Input), LengthError> {
    Ok((
        view(M::NAME, "x", x, M::STATE_LEN)?,
        view(M::NAME, "u", u, M::INPUT_LEN)?,
    ))
}

struct Dynamics<'a> {
    x: &'a [Real],
    u: &'a [Real],
    out: &'a mut [Real],
}
impl ModelVisitor for Dynamics<'_> {
    type Output = Result<(), LengthError>;
    #[inline]
    fn visit<M: Model>(self, model: &M) -> Self::Output {
        let (x, u) = point::<M>(self.x, self.u)?;
        let out: &mut M::State = view_mut(M::NAME, "out", self.out, M::STATE_LEN)?;
        *out = model.dynamics(x, u);
        Ok(())
    }
}

struct Jacobians<'a> {
    x: &'a [Real],
    u: &'a [Real],
    f: Option<&'a mut [Real]>,
    a: &'a mut [Real],
    b: &'a mut [Real],
}
impl ModelVisitor for Jacobians<'_> {
    type Output = Result<(), LengthError>;
    #[inline]
    fn visit<M: Model>(self, model: &M) -> Self::Output {
        let (x, u) = point::<M>(self.x, self.u)?;
        let nx = M::STATE_LEN;
        let a = checked_mut(M::NAME, "A", self.a, nx * nx)?;
        let b = checked_mut(M::NAME, "B", self.b, nx * M::INPUT_LEN)?;
        match self.f {
            Some(f) => {
                let f = checked_mut(M::NAME, "f", f, nx)?;
                let (fx, ax, bx) = model.dynamics_and_jacobians(x, u);
                f.copy_from_slice(fx.as_ref());
                a.copy_from_slice(ax.as_ref());
                b.copy_from_slice(bx.as_ref());
            }
            None => {
                let (ax, bx) = model.jacobians(x, u);
                a.copy_from_slice(ax.as_ref());
                b.copy_from_slice(bx.as_ref());
            }
        }
        Ok(())
    }
}

struct Step<'a> {
    x: &'a [Real],
    u: &'a [Real],
    dt: Real,
    x_next: &'a mut [Real],
    jacobians: Option<(&'a mut [Real], &'a mut [Real])>,
}
impl ModelVisitor for Step<'_> {
    type Output = Result<(), CallError>;
    fn visit<M: Model>(self, model: &M) -> Self::Output {
        let (x, u) = point::<M>(self.x, self.u)?;
        let nx = M::STATE_LEN;
        let x_next = checked_mut(M::NAME, "x_next", self.x_next, nx)?;
        M::check_step(x, u, self.dt)?;
        match self.jacobians {
            Some((f, g)) => {
                let f = checked_mut(M::NAME, "F", f, nx * nx)?;
                let g = checked_mut(M::NAME, "G", g, nx * M::INPUT_LEN)?;
                let (xn, fx, gx) = model.step_and_jacobians(x, u, self.dt);
                x_next.copy_from_slice(xn.as_ref());
                f.copy_from_slice(fx.as_ref());
                g.copy_from_slice(gx.as_ref());
            }
            None => x_next.copy_from_slice(model.step(x, u, self.dt).as_ref()),
        }
        Ok(())
    }
}

struct Check<'a> {
    x: &'a [Real],
    u: &'a [Real],
}
impl ModelVisitor for Check<'_> {
    type Output = Result<(), CallError>;
    fn visit<M: Model>(self, _: &M) -> Self::Output {
        let (x, u) = point::<M>(self.x, self.u)?;
        Ok(M::check(x, u)?)
    }
}

/// The number of states in `x` when `x`, `u` (and `out`, of `outputs`
/// values) hold whole states of one count, or the error naming the first
/// argument that does not.
fn whole_states<M: Model>(
    x: &[Real],
    u: &[Real],
    out: Option<usize>,
) -> Result<usize, LengthError> {
    let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
    let states = x.len() / nx;
    let whole = |argument, len: usize, width: usize| {
        if len == states * width {
            Ok(())
        } else {
            Err(LengthError {
                model: M::NAME,
                argument,
                expected: states * width,
                got: len,
            })
        }
    };
    whole("x", x.len(), nx)?;
    whole("u", u.len(), nu)?;
    if let Some(outputs) = out {
        whole("out", outputs, nx)?;
    }
    Ok(states)
}

struct CheckBatch<'a> {
    x: &'a [Real],
    u: &'a [Real],
}
impl ModelVisitor for CheckBatch<'_> {
    type Output = Result<usize, BatchError>;
    fn visit<M: Model>(self, _: &M) -> Self::Output {
        let states = whole_states::<M>(self.x, self.u, None)?;
        let rows = self
            .x
            .chunks_exact(M::STATE_LEN)
            .zip(self.u.chunks_exact(M::INPUT_LEN));
        for (row, (x, u)) in rows.enumerate() {
            let (x, u) = point::<M>(x, u)?;
            M::check(x, u).map_err(|source| BatchError::Input { row, source })?;
        }
        Ok(states)
    }
}

/// `dynamics_batch`, or `step_batch` of length `dt` when there is one.
struct Batch<'a> {
    x: &'a [Real],
    u: &'a [Real],
    dt: Option<Real>,
    out: &'a mut [Real],
}
impl ModelVisitor for Batch<'_> {
    type Output = Result<usize, LengthError>;
    fn visit<M: Model>(self, model: &M) -> Self::Output {
        let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
        let states = whole_states::<M>(self.x, self.u, Some(self.out.len()))?;
        // Through the model's lane-wise batch, BATCH_LANES states at a
        // time copied into arrays of the model's types (bit for bit the
        // per-call results, as the typed batch is).
        let mut xs = [M::State::ZERO; BATCH_LANES];
        let mut us = [M::Input::ZERO; BATCH_LANES];
        let mut outs = [M::State::ZERO; BATCH_LANES];
        let chunks = self
            .x
            .chunks(nx * BATCH_LANES)
            .zip(self.u.chunks(nu * BATCH_LANES))
            .zip(self.out.chunks_mut(nx * BATCH_LANES));
        for ((x, u), out) in chunks {
            let count = x.len() / nx;
            for (k, (x, u)) in x.chunks_exact(nx).zip(u.chunks_exact(nu)).enumerate() {
                xs[k].as_mut().copy_from_slice(x);
                us[k].as_mut().copy_from_slice(u);
            }
            let (xs, us, results) = (&xs[..count], &us[..count], &mut outs[..count]);
            match self.dt {
                None => model.dynamics_batch(xs, us, results),
                Some(dt) => model.step_batch(xs, us, dt, results),
            }
            .map_err(|_| LengthError {
                model: M::NAME,
                argument: "out",
                expected: count,
                got: count,
            })?;
            for (out, result) in out.chunks_exact_mut(nx).zip(&outs) {
                out.copy_from_slice(result.as_ref());
            }
        }
        Ok(states)
    }
}

impl AnyModel {
    /// The model's sizes, labels and units.
    #[must_use]
    pub fn info(&self) -> ModelInfo {
        self.visit(Info)
    }

    /// The sizes, labels and units of the model called `name` (no value
    /// built); `None` for a name that is not one of `MODELS`.
    #[must_use]
    pub fn info_of(name: &str) -> Option<ModelInfo> {
        visit_model_type(name, InfoOf)
    }

    /// `out = f(x, u)`, unchecked (see [`AnyModel::check`]).
    ///
    /// # Errors
    ///
    /// [`LengthError`] for a slice of the wrong length; `out` is then untouched.
    #[inline]
    pub fn dynamics(&self, x: &[Real], u: &[Real], out: &mut [Real]) -> Result<(), LengthError> {
        self.visit(Dynamics { x, u, out })
    }

    /// `A = df/dx` (`nx * nx`) and `B = df/du` (`nx * nu`), flat column-major.
    ///
    /// # Errors
    ///
    /// [`LengthError`] for a slice of the wrong length.
    pub fn jacobians(
        &self,
        x: &[Real],
        u: &[Real],
        a: &mut [Real],
        b: &mut [Real],
    ) -> Result<(), LengthError> {
        self.visit(Jacobians {
            x,
            u,
            f: None,
            a,
            b,
        })
    }

    /// `f`, `A` and `B` in one pass.
    ///
    /// # Errors
    ///
    /// [`LengthError`] for a slice of the wrong length.
    pub fn dynamics_and_jacobians(
        &self,
        x: &[Real],
        u: &[Real],
        f: &mut [Real],
        a: &mut [Real],
        b: &mut [Real],
    ) -> Result<(), LengthError> {
        self.visit(Jacobians {
            x,
            u,
            f: Some(f),
            a,
            b,
        })
    }

    /// One RK4 step of length `dt`, checked (`dt`, `x`, `u`).
    ///
    /// # Errors
    ///
    /// [`CallError`]: a slice of the wrong length or an argument the model refuses.
    pub fn step(
        &self,
        x: &[Real],
        u: &[Real],
        dt: Real,
        x_next: &mut [Real],
    ) -> Result<(), CallError> {
        self.visit(Step {
            x,
            u,
            dt,
            x_next,
            jacobians: None,
        })
    }

    /// One RK4 step and its Jacobians `F` (`nx * nx`), `G` (`nx * nu`), checked.
    ///
    /// # Errors
    ///
    /// [`CallError`]: a slice of the wrong length or an argument the model refuses.
    pub fn step_and_jacobians(
        &self,
        x: &[Real],
        u: &[Real],
        dt: Real,
        x_next: &mut [Real],
        f: &mut [Real],
        g: &mut [Real],
    ) -> Result<(), CallError> {
        self.visit(Step {
            x,
            u,
            dt,
            x_next,
            jacobians: Some((f, g)),
        })
    }

    /// Checks `x` and `u` with the model's rules.
    ///
    /// # Errors
    ///
    /// [`CallError`]: a slice of the wrong length or an entry the model refuses.
    pub fn check(&self, x: &[Real], u: &[Real]) -> Result<(), CallError> {
        self.visit(Check { x, u })
    }

    /// Checks `N` states and inputs at once (`x` holds `N * nx` values,
    /// state after state, `u` `N * nu`) with the model's rules; returns `N`.
    ///
    /// # Errors
    ///
    /// [`BatchError`]: lengths that are not whole states of one `N`, or the
    /// first row the model refuses.
    pub fn check_batch(&self, x: &[Real], u: &[Real]) -> Result<usize, BatchError> {
        self.visit(CheckBatch { x, u })
    }

    /// `f` of `N` states at once: `x` holds `N * nx` values (state after
    /// state), `u` `N * nu`, `out` `N * nx`; returns `N`.
    ///
    /// # Errors
    ///
    /// [`LengthError`] when the lengths are not whole states of one `N`.
    pub fn dynamics_batch(
        &self,
        x: &[Real],
        u: &[Real],
        out: &mut [Real],
    ) -> Result<usize, LengthError> {
        self.visit(Batch {
            x,
            u,
            dt: None,
            out,
        })
    }

    /// One RK4 step of length `dt` of `N` states at once, each with its
    /// input held: `x` holds `N * nx` values (state after state), `u`
    /// `N * nu`, `x_next` `N * nx`; bit for bit [`AnyModel::step`] of each.
    /// Checked: `dt`, then every row ([`AnyModel::check_batch`]); returns `N`.
    ///
    /// # Errors
    ///
    /// [`BatchError`]: lengths that are not whole states of one `N`, the
    /// step length, or the first row the model refuses.
    pub fn step_batch(
        &self,
        x: &[Real],
        u: &[Real],
        dt: Real,
        x_next: &mut [Real],
    ) -> Result<usize, BatchError> {
        super::step::check_step_length(dt).map_err(BatchError::StepLength)?;
        self.check_batch(x, u)?;
        Ok(self.visit(Batch {
            x,
            u,
            dt: Some(dt),
            out: x_next,
        })?)
    }
}

impl SliceModel for AnyModel {
    type Real = Real;
    fn new<'a>(name: &'a str, params: &[(&'a str, f64)]) -> Result<Self, ModelError<'a>> {
        AnyModel::new(name, params)
    }
    fn info(&self) -> ModelInfo {
        AnyModel::info(self)
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.visit(Param(name))
    }
    fn check(&self, x: &[Real], u: &[Real]) -> Result<(), CallError> {
        AnyModel::check(self, x, u)
    }
    fn check_batch(&self, x: &[Real], u: &[Real]) -> Result<usize, BatchError> {
        AnyModel::check_batch(self, x, u)
    }
    #[inline]
    fn dynamics(&self, x: &[Real], u: &[Real], out: &mut [Real]) -> Result<(), LengthError> {
        AnyModel::dynamics(self, x, u, out)
    }
    fn jacobians(
        &self,
        x: &[Real],
        u: &[Real],
        a: &mut [Real],
        b: &mut [Real],
    ) -> Result<(), LengthError> {
        AnyModel::jacobians(self, x, u, a, b)
    }
    fn dynamics_and_jacobians(
        &self,
        x: &[Real],
        u: &[Real],
        f: &mut [Real],
        a: &mut [Real],
        b: &mut [Real],
    ) -> Result<(), LengthError> {
        AnyModel::dynamics_and_jacobians(self, x, u, f, a, b)
    }
    fn step(&self, x: &[Real], u: &[Real], dt: Real, x_next: &mut [Real]) -> Result<(), CallError> {
        AnyModel::step(self, x, u, dt, x_next)
    }
    fn step_and_jacobians(
        &self,
        x: &[Real],
        u: &[Real],
        dt: Real,
        x_next: &mut [Real],
        f: &mut [Real],
        g: &mut [Real],
    ) -> Result<(), CallError> {
        AnyModel::step_and_jacobians(self, x, u, dt, x_next, f, g)
    }
    fn dynamics_batch(
        &self,
        x: &[Real],
        u: &[Real],
        out: &mut [Real],
    ) -> Result<usize, LengthError> {
        AnyModel::dynamics_batch(self, x, u, out)
    }
    fn step_batch(
        &self,
        x: &[Real],
        u: &[Real],
        dt: Real,
        x_next: &mut [Real],
    ) -> Result<usize, BatchError> {
        AnyModel::step_batch(self, x, u, dt, x_next)
    }
}

/// The value of the parameter called `.0`, widened to `f64` exactly.
struct Param<'a>(&'a str);
impl ModelVisitor for Param<'_> {
    type Output = Option<f64>;
    fn visit<M: Model>(self, model: &M) -> Option<f64> {
        model.params().get(self.0).map(super::scalar::wide)
    }
}
