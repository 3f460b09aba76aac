//! The one evaluation path of `eval` and `step`, in either precision, over
//! the generated run-time interface (`drone_dynamics::AnyModel` and its
//! `f32` twin): the model by name, its labels for parsing, its parameters
//! loaded in `f64` (and for `--f32` rounded once by name and validated
//! again), then the checked call on slices.
//!
//! `f32` results are printed as the `f64` nearest to each `f32`'s shortest
//! decimal, so that the JSON reads back as the exact `f32` values.

use drone_dynamics::f32 as single;
use drone_dynamics::{
    AnyModel, CallError, Model, ModelInfo, ModelVisitor, SliceModel, TypeVisitor,
};

use crate::error::{CliError, Sources};
use crate::input::{ValueError, fixed_length};
use crate::params_source::{ParamArgs, load_model};

/// The precision `eval` and `step` compute in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// The `f64` model (the default).
    F64,
    /// The `f32` model (`--f32`), what a flight controller runs.
    F32,
}

impl Precision {
    /// `F32` when `--f32` was given.
    pub fn from_flag(f32: bool) -> Self {
        if f32 { Precision::F32 } else { Precision::F64 }
    }
}

/// Flat, column-major results and the sizes of one call.
pub struct Results {
    /// The vector (`xdot` or `x_next`).
    pub vector: Vec<f64>,
    /// The state Jacobian (`A` or `F`), flat, column-major.
    pub state_jacobian: Vec<f64>,
    /// The input Jacobian (`B` or `G`), flat, column-major.
    pub input_jacobian: Vec<f64>,
    /// Number of states.
    pub states: usize,
    /// Number of inputs.
    pub inputs: usize,
}

/// The model called `name`'s labels and sizes, or the error naming the known models.
pub fn info(name: &str) -> Result<ModelInfo, CliError> {
    AnyModel::info_of(name).ok_or_else(|| CliError::UnknownModel(name.to_string()))
}

/// A value rounded once to `f32`.
#[allow(clippy::cast_possible_truncation)] // the rounding is the point
fn narrow(value: f64) -> f32 {
    value as f32
}

/// `wide` given to `flag`, each value rounded once to `f32`; an error for a
/// finite value beyond the range of `f32`.
fn narrow_values(wide: &[f64], flag: &'static str) -> Result<Vec<f32>, ValueError> {
    let values: Vec<f32> = wide.iter().copied().map(narrow).collect();
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) if wide[index].is_finite() => Err(ValueError::BeyondF32 {
            flag,
            index,
            value: wide[index],
        }),
        _ => Ok(values),
    }
}

/// The `f32` results as `f64` numbers that print as the `f32`'s shortest
/// decimal (`0.1f32` as `0.1`); a non-finite value stays non-finite (and
/// is reported by the caller).
fn shown(values: &[f32]) -> Vec<f64> {
    values
        .iter()
        .map(|v| {
            if v.is_finite() {
                format!("{v:?}").parse().unwrap_or(f64::NAN)
            } else {
                f64::from(*v)
            }
        })
        .collect()
}

/// The model of the user's parameters, in the precision asked for.
#[allow(
    clippy::large_enum_variant,
    reason = "one value per command, on the stack"
)]
enum Loaded {
    F64(AnyModel),
    F32(single::AnyModel),
}

/// The model type's value from the user's parameters, as an `AnyModel`.
struct Load<'a>(&'a ParamArgs);

impl TypeVisitor for Load<'_> {
    type Output = Result<AnyModel, CliError>;
    fn visit<M: Model>(self) -> Self::Output {
        Ok(load_model::<M>(self.0)?.into_any())
    }
}

/// The `f32` twin of a model, its parameters rounded once by name and
/// validated again.
struct Narrow;

impl ModelVisitor for Narrow {
    type Output = Result<single::AnyModel, CliError>;
    fn visit<M: Model>(self, model: &M) -> Self::Output {
        let model_name = <M::Params as drone_dynamics::ParameterSet>::MODEL;
        let narrowed =
            single::rounded_params(model.params()).map_err(|source| CliError::InvalidParams {
                model: model_name,
                sources: Sources::RoundedToF32,
                source,
            })?;
        let twin = <M::Single as single::Model>::new(narrowed).map_err(|source| {
            CliError::InvalidParams {
                model: model_name,
                sources: Sources::RoundedAndValidated,
                source,
            }
        })?;
        Ok(single::Model::into_any(twin))
    }
}

impl Loaded {
    fn load(name: &str, params: &ParamArgs, precision: Precision) -> Result<Self, CliError> {
        let wide = drone_dynamics::visit_model_type(name, Load(params))
            .ok_or_else(|| CliError::UnknownModel(name.to_string()))??;
        Ok(match precision {
            Precision::F64 => Loaded::F64(wide),
            Precision::F32 => Loaded::F32(wide.visit(Narrow)?),
        })
    }
}

/// A call's error as the CLI's: the model's refusal names the command.
fn call_error(command: &'static str) -> impl Fn(CallError) -> CliError {
    move |error| match error {
        CallError::Input(source) => CliError::Input { command, source },
        CallError::Length(source) => CliError::Length { source },
    }
}

/// `x` and `u` as typed, checked to be the model `info`'s lengths, and to
/// fit an `f32` for `--f32`.
fn point(
    info: &ModelInfo,
    (x, u): (&[f64], &[f64]),
    precision: Precision,
) -> Result<(Vec<f64>, Vec<f64>), CliError> {
    let x = fixed_length::<Vec<f64>>("--x", x, "the state", info.state_labels)?;
    if precision == Precision::F32 {
        narrow_values(&x, "--x")?;
    }
    let what = format!("{} input", info.name);
    let u = fixed_length::<Vec<f64>>("--u", u, &what, info.input_labels)?;
    if precision == Precision::F32 {
        narrow_values(&u, "--u")?;
    }
    Ok((x, u))
}

/// The values of either precision as the CLI reads and prints them: one
/// evaluation path over both run-time interfaces (`SliceModel`).
trait Printed: Copy + Default {
    /// The typed values in this precision (rounded once to `f32`).
    fn values(wide: &[f64], flag: &'static str) -> Result<Vec<Self>, ValueError>;
    /// The results as printed.
    fn shown(values: &[Self]) -> Vec<f64>;
}

impl Printed for f64 {
    fn values(wide: &[f64], _: &'static str) -> Result<Vec<f64>, ValueError> {
        Ok(wide.to_vec())
    }
    fn shown(values: &[f64]) -> Vec<f64> {
        values.to_vec()
    }
}

impl Printed for f32 {
    fn values(wide: &[f64], flag: &'static str) -> Result<Vec<f32>, ValueError> {
        narrow_values(wide, flag)
    }
    fn shown(values: &[f32]) -> Vec<f64> {
        shown(values)
    }
}

/// Which call: `eval`'s `(f, A, B)` or `step`'s `(x_next, F, G)` of length `dt`.
#[derive(Clone, Copy)]
enum Call {
    Eval,
    Step(f64),
}

/// `call` of `model` at `(x, u)`, checked.
fn run_on<M: SliceModel<Real: Printed>>(
    model: &M,
    call: Call,
    (x, u): (&[f64], &[f64]),
    (nx, nu): (usize, usize),
) -> Result<Results, CliError> {
    let (x, u) = (M::Real::values(x, "--x")?, M::Real::values(u, "--u")?);
    let zeros = |n: usize| vec![M::Real::default(); n];
    let (mut v, mut sj, mut ij) = (zeros(nx), zeros(nx * nx), zeros(nx * nu));
    match call {
        Call::Eval => {
            let fail = call_error("eval");
            model.check(&x, &u).map_err(&fail)?;
            model
                .dynamics_and_jacobians(&x, &u, &mut v, &mut sj, &mut ij)
                .map_err(|source| CliError::Length { source })?;
        }
        Call::Step(dt) => {
            let dt = M::Real::values(&[dt], "--dt")?[0];
            model
                .step_and_jacobians(&x, &u, dt, &mut v, &mut sj, &mut ij)
                .map_err(call_error("step"))?;
        }
    }
    Ok(Results {
        vector: M::Real::shown(&v),
        state_jacobian: M::Real::shown(&sj),
        input_jacobian: M::Real::shown(&ij),
        states: nx,
        inputs: nu,
    })
}

fn run(
    name: &str,
    call: Call,
    (x, u): (Vec<f64>, Vec<f64>),
    info: &ModelInfo,
    params: &ParamArgs,
    precision: Precision,
) -> Result<Results, CliError> {
    let sizes = (info.state_len(), info.input_len());
    match Loaded::load(name, params, precision)? {
        Loaded::F64(model) => run_on(&model, call, (&x, &u), sizes),
        Loaded::F32(model) => run_on(&model, call, (&x, &u), sizes),
    }
}

/// `dronegen eval`: `xdot`, `A`, `B` of the model called `name` at the
/// typed `(x, u)`, checked.
pub fn evaluate(
    name: &str,
    vectors: (&[f64], &[f64]),
    params: &ParamArgs,
    precision: Precision,
) -> Result<Results, CliError> {
    let info = info(name)?;
    let point = point(&info, vectors, precision)?;
    run(name, Call::Eval, point, &info, params, precision)
}

/// `dronegen step`: `x_next`, `F`, `G` of one RK4 step of length `dt`.
pub fn step(
    name: &str,
    (x, u, dt): (&[f64], &[f64], f64),
    params: &ParamArgs,
    precision: Precision,
) -> Result<Results, CliError> {
    let info = info(name)?;
    let point = point(&info, (x, u), precision)?;
    let refused = |source| CliError::StepLength { source };
    match precision {
        Precision::F64 => drone_dynamics::check_step_length(dt).map_err(refused)?,
        Precision::F32 => single::check_step_length(narrow(dt)).map_err(refused)?,
    }
    run(name, Call::Step(dt), point, &info, params, precision)
}
