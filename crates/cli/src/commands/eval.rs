//! `dronegen eval MODEL --x ... --u ...`: `xdot`, `A`, `B` as JSON.

use super::{Precision, ensure_finite, print_json, row_major, single};
use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, for_model, parse_vector};
use crate::params_source::load_model;
use drone_dynamics::{InputError, Model as ModelTrait, Multirotor, RigidBody, state, wrench};
use serde_json::json;
use std::io::Write;

/// A model's checked `(xdot, A, B)` at `(x, u)`, matrices flat, column-major.
type Checked<M, const NX: usize, const NU: usize, const NA: usize, const NB: usize> =
    fn(&M, &[f64; NX], &[f64; NU]) -> Result<([f64; NX], [f64; NA], [f64; NB]), InputError>;

/// `xdot`, `A`, `B` (flat, column-major) and the sizes of one evaluation.
pub struct Evaluation {
    /// `xdot`.
    pub xdot: Vec<f64>,
    /// `A`, flat, column-major.
    pub a: Vec<f64>,
    /// `B`, flat, column-major.
    pub b: Vec<f64>,
    /// Number of states.
    pub states: usize,
    /// Number of inputs.
    pub inputs: usize,
}

/// Parses `x` and `u` against the model's labels, loads the model and
/// evaluates it with its checked API: the same steps for every model.
fn evaluate<M: ModelTrait, const NX: usize, const NU: usize, const NA: usize, const NB: usize>(
    model: Model,
    (x, u): (&str, &str),
    params: &ParamArgs,
    (state_labels, input_labels): (&[&str; NX], &[&str; NU]),
    checked: Checked<M, NX, NU, NA, NB>,
) -> Result<Evaluation, CliError> {
    let x = parse_vector("--x", x, "the state", state_labels)?;
    let u = parse_vector("--u", u, &format!("{} input", model.name()), input_labels)?;
    let loaded = load_model::<M>(params)?;
    let (xdot, a, b) = checked(&loaded, &x, &u).map_err(|source| CliError::Input {
        command: "eval",
        source,
    })?;
    Ok(Evaluation {
        xdot: xdot.to_vec(),
        a: a.to_vec(),
        b: b.to_vec(),
        states: NX,
        inputs: NU,
    })
}

/// `xdot`, `A`, `B` of a rotor-speed model `M` through its checked API.
fn multirotor<M: Multirotor<NX, NU>, const NX: usize, const NU: usize>(
    model: Model,
    vectors: (&str, &str),
    params: &ParamArgs,
) -> Result<Evaluation, CliError> {
    let x = parse_vector("--x", vectors.0, "the state", &M::STATE_LABELS)?;
    let what = format!("{} input", model.name());
    let u = parse_vector("--u", vectors.1, &what, &M::ROTOR_LABELS)?;
    let loaded = load_model::<M>(params)?;
    M::check(&x, &u).map_err(|source| CliError::Input {
        command: "eval",
        source,
    })?;
    let (xdot, a, b) = loaded.linearize(&x, &u);
    Ok(Evaluation {
        xdot: xdot.to_vec(),
        a: a.as_slice().to_vec(),
        b: b.as_slice().to_vec(),
        states: NX,
        inputs: NU,
    })
}

/// Runs the subcommand in `precision`.
pub fn run(
    model: &str,
    (x, u): (&str, &str),
    params: &ParamArgs,
    precision: Precision,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let model = Model::parse(model)?;
    let vectors = (x, u);
    let e = match precision {
        Precision::F64 => wide(model, vectors, params)?,
        Precision::F32 => single::evaluate(model, vectors, params)?,
    };
    ensure_finite("eval", "xdot", &e.xdot)?;
    ensure_finite("eval", "A (column-major)", &e.a)?;
    ensure_finite("eval", "B (column-major)", &e.b)?;
    let mut fields = vec![("model", json!(model.name()))];
    if precision == Precision::F32 {
        fields.push(("precision", json!("f32")));
    }
    fields.extend([
        ("xdot", json!(e.xdot)),
        ("A", json!(row_major(&e.a, e.states, e.states))),
        ("B", json!(row_major(&e.b, e.states, e.inputs))),
    ]);
    print_json(out, &fields)
}

/// The `f64` evaluation of `model`.
fn wide(model: Model, vectors: (&str, &str), params: &ParamArgs) -> Result<Evaluation, CliError> {
    for_model!(
        model,
        |M, _E| multirotor::<M, _, _>(model, vectors, params),
        rigid_body => evaluate(
            model,
            vectors,
            params,
            (&state::LABELS, &wrench::LABELS),
            RigidBody::checked_dynamics_and_jacobians,
        ),
    )
}
