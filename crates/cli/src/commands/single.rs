//! `--f32` of `dronegen eval` and `dronegen step`: the same evaluation on
//! the single-precision model (`drone_dynamics::f32`, what a flight
//! controller runs). The parameters are loaded and validated in `f64` as
//! always, then rounded once to `f32` by name and validated again in `f32`;
//! `x`, `u` and `dt` are rounded once. The results are printed as the `f64`
//! nearest to each `f32`'s shortest decimal, so the JSON reads back as the
//! exact `f32` values.

use drone_dynamics::f32 as single;
use drone_dynamics::{Model as ModelTrait, Multirotor, ParameterSet};

use super::eval::Evaluation;
use super::step::Stepped;
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, parse_array, parse_number, parse_vector};
use crate::params_source::load_model;

/// A value rounded once to `f32`.
#[allow(clippy::cast_possible_truncation)] // the rounding is the point
fn narrow(value: f64) -> f32 {
    value as f32
}

/// `wide` given to `flag`, each value rounded once to `f32`; an error for a
/// finite value beyond the range of `f32`.
fn narrow_values(wide: &[f64], flag: &str) -> Result<Vec<f32>, CliError> {
    let values: Vec<f32> = wide.iter().copied().map(narrow).collect();
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) if wide[i].is_finite() => Err(CliError::BadValue {
            origin: format!("{flag} value {i}"),
            message: format!("{} is beyond the range of f32", wide[i]),
        }),
        _ => Ok(values),
    }
}

/// [`narrow_values`] of an array.
fn narrow_array<const N: usize>(wide: &[f64; N], flag: &str) -> Result<[f32; N], CliError> {
    let values = narrow_values(wide, flag)?;
    Ok(core::array::from_fn(|i| values[i]))
}

/// The `f32` results as `f64` numbers that print as the `f32`'s shortest
/// decimal (`0.1f32` as `0.1`, not `0.10000000149011612`); a non-finite
/// value stays non-finite (and is reported by the caller).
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

/// The model `S` of the parameters the user gave `W` (checked in `f64`),
/// rounded to `f32` and checked again.
fn load_single<W: ModelTrait, S: single::Model>(params: &ParamArgs) -> Result<S, CliError> {
    let wide: W = load_model(params)?;
    let narrowed =
        single::rounded_params::<W::Params, S::Params>(wide.params()).map_err(|source| {
            CliError::InvalidParams {
                model: <W::Params as ParameterSet>::MODEL,
                origin: "rounded to f32".to_string(),
                source,
            }
        })?;
    S::new(narrowed).map_err(|source| CliError::InvalidParams {
        model: <W::Params as ParameterSet>::MODEL,
        origin: "rounded to f32 and validated".to_string(),
        source,
    })
}

/// `--f32` of `dronegen eval`: `xdot`, `A`, `B` of the `f32` model.
pub fn evaluate(
    model: Model,
    vectors: (&str, &str),
    params: &ParamArgs,
) -> Result<Evaluation, CliError> {
    if model.is_rigid_body() {
        return rigid_body(model, vectors, params);
    }
    drone_dynamics::for_multirotor_f32!(
        model.name(),
        euler: |S, W| multirotor::<S, W, _, _>(model, vectors, params),
        quaternion: |S, W| multirotor::<S, W, _, _>(model, vectors, params),
        other => Err(CliError::UnknownModel(model.name().to_string())),
    )
}

fn multirotor<S, W, const NX: usize, const NU: usize>(
    model: Model,
    (x, u): (&str, &str),
    params: &ParamArgs,
) -> Result<Evaluation, CliError>
where
    S: single::Multirotor<NX, NU>,
    W: Multirotor<NX, NU>,
{
    let x = narrow_array(
        &parse_vector("--x", x, "the state", &W::STATE_LABELS)?,
        "--x",
    )?;
    let what = format!("{} input", model.name());
    let u = narrow_array(&parse_vector("--u", u, &what, &W::ROTOR_LABELS)?, "--u")?;
    let loaded: S = load_single::<W, S>(params)?;
    S::check(&x, &u).map_err(|source| CliError::Input {
        command: "eval",
        source,
    })?;
    let (xdot, a, b) = loaded.linearize(&x, &u);
    Ok(Evaluation {
        xdot: shown(&xdot),
        a: shown(a.as_slice()),
        b: shown(b.as_slice()),
        states: NX,
        inputs: NU,
    })
}

fn rigid_body(
    model: Model,
    (x, u): (&str, &str),
    params: &ParamArgs,
) -> Result<Evaluation, CliError> {
    use drone_dynamics::{RigidBody, state, wrench};
    let x = narrow_array(&parse_vector("--x", x, "the state", &state::LABELS)?, "--x")?;
    let what = format!("{} input", model.name());
    let u = narrow_array(&parse_vector("--u", u, &what, &wrench::LABELS)?, "--u")?;
    let loaded: single::RigidBody = load_single::<RigidBody, _>(params)?;
    let (xdot, a, b) = loaded
        .checked_dynamics_and_jacobians(&x, &u)
        .map_err(|source| CliError::Input {
            command: "eval",
            source,
        })?;
    Ok(Evaluation {
        xdot: shown(&xdot),
        a: shown(&a),
        b: shown(&b),
        states: state::LEN,
        inputs: wrench::LEN,
    })
}

/// `--f32` of `dronegen step`: the RK4 step and its Jacobians of the `f32`
/// model.
pub fn step(
    model: Model,
    (x, u, dt): (&str, &str, &str),
    params: &ParamArgs,
) -> Result<Stepped, CliError> {
    if model.is_rigid_body() {
        return discrete::<single::RigidBody, drone_dynamics::RigidBody>(model, (x, u, dt), params);
    }
    drone_dynamics::for_multirotor_f32!(
        model.name(),
        euler: |S, W| discrete::<S, W>(model, (x, u, dt), params),
        quaternion: |S, W| discrete::<S, W>(model, (x, u, dt), params),
        other => Err(CliError::UnknownModel(model.name().to_string())),
    )
}

fn discrete<S: single::Model, W: ModelTrait>(
    model: Model,
    (x, u, dt): (&str, &str, &str),
    params: &ParamArgs,
) -> Result<Stepped, CliError> {
    let x: W::State = parse_array("--x", x, "the state", W::STATE_LABELS)?;
    let what = format!("{} input", model.name());
    let u: W::Input = parse_array("--u", u, &what, W::INPUT_LABELS)?;
    let x = narrow_values(x.as_ref(), "--x")?;
    let u = narrow_values(u.as_ref(), "--u")?;
    let dt = narrow(parse_number("--dt", dt)?);
    single::check_step_length(dt).map_err(|e| CliError::BadValue {
        origin: "--dt".to_string(),
        message: e.to_string(),
    })?;
    // The lengths are the f64 model's, which are the f32 model's.
    let length = |flag: &str| CliError::BadValue {
        origin: flag.to_string(),
        message: "the f32 model has another length".to_string(),
    };
    let x = S::State::try_from(x.as_slice()).map_err(|_| length("--x"))?;
    let u = S::Input::try_from(u.as_slice()).map_err(|_| length("--u"))?;
    let loaded: S = load_single::<W, S>(params)?;
    let (x_next, f, g) = loaded
        .checked_step_and_jacobians(&x, &u, dt)
        .map_err(|source| CliError::Input {
            command: "step",
            source,
        })?;
    Ok(Stepped {
        x_next: shown(x_next.as_ref()),
        f: shown(f.as_ref()),
        g: shown(g.as_ref()),
        states: S::STATE_LABELS.len(),
        inputs: S::INPUT_LABELS.len(),
    })
}
