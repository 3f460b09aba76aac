//! The rules of the IR's `kind` (README "KIND"): what each kind of model
//! must export, its attitude entries, and a multirotor's rotor table.

use std::collections::BTreeSet;

use super::Checker;
use crate::error::{EmitError, ErrorKind};
use crate::ir::{Function, KindType, ModelKind, Rotor, Vector, VectorKind};

/// The functions every model with dynamics exports, each over `(x, u, params)`.
pub(crate) const DYNAMICS_FUNCTIONS: [&str; 3] =
    ["dynamics", "jacobians", "dynamics_and_jacobians"];

/// How far from 1 the norm of a thrust axis may be.
const AXIS_NORM_TOLERANCE: f64 = 1e-12;

fn kind_error(check: &Checker<'_>, item: impl Into<String>, message: String) -> EmitError {
    EmitError::new(
        check.at().item(format!("kind: {}", item.into())),
        ErrorKind::Kind,
        message,
    )
}

/// The `(state, input, parameter)` vectors of `function`, or why not.
fn dynamics_vectors<'f>(
    check: &Checker<'_>,
    function: &'f Function,
) -> Result<[&'f Vector; 3], EmitError> {
    let kinds: Vec<VectorKind> = function.inputs().iter().map(|i| i.vector().kind).collect();
    if kinds
        != [
            VectorKind::PerCall,
            VectorKind::PerCall,
            VectorKind::Parameter,
        ]
    {
        return Err(EmitError::new(
            check.in_function(function.name()),
            ErrorKind::Kind,
            format!(
                "a model's `{}` takes (state, input, parameters): a per-call vector, a per-call vector and a parameter vector, in that order; it takes {}",
                function.name(),
                kinds
                    .iter()
                    .map(|k| k.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    let inputs = function.inputs();
    Ok([inputs[0].vector(), inputs[1].vector(), inputs[2].vector()])
}

/// Checks `kind` against the file's functions; `model` is the file's model name.
pub(super) fn check_kind(
    check: &Checker<'_>,
    kind: &ModelKind,
    model: &str,
    functions: &[Function],
) -> Result<(), EmitError> {
    if let Some(twin) = &kind.twin {
        check.snake_identifier(check.at().item("kind: twin"), twin)?;
        if twin == model {
            return Err(kind_error(
                check,
                "twin",
                format!("`{twin}` is the model itself"),
            ));
        }
    }
    if let Some(airframe) = &kind.airframe {
        check.snake_identifier(check.at().item("kind: airframe"), airframe)?;
    }
    let present = |field: &str, here: bool| {
        if here {
            Err(kind_error(
                check,
                field,
                format!("a model of type `{}` has no {field}", kind.kind.name()),
            ))
        } else {
            Ok(())
        }
    };
    if !kind.kind.has_dynamics() {
        present("attitude", kind.attitude.is_some())?;
        present("airframe", kind.airframe.is_some())?;
        present("twin", kind.twin.is_some())?;
        return present("rotors", !kind.rotors.is_empty());
    }
    let mut vectors: Option<[&Vector; 3]> = None;
    for name in DYNAMICS_FUNCTIONS {
        let function = functions.iter().find(|f| f.name() == name).ok_or_else(|| {
            kind_error(
                check,
                "type",
                format!(
                    "a model of type `{}` exports `{name}`; the file has no such function",
                    kind.kind.name()
                ),
            )
        })?;
        let these = dynamics_vectors(check, function)?;
        if let Some(first) = vectors {
            if first.iter().zip(&these).any(|(a, b)| a.name() != b.name()) {
                return Err(EmitError::new(
                    check.in_function(name),
                    ErrorKind::Kind,
                    format!("`{name}` takes other vectors than `dynamics`"),
                ));
            }
        }
        vectors = Some(these);
    }
    let [state, input, params] = vectors.expect("the dynamics functions were found");
    let attitude = kind.attitude.as_ref().ok_or_else(|| {
        kind_error(
            check,
            "attitude",
            format!("a model of type `{}` states its attitude", kind.kind.name()),
        )
    })?;
    let mut seen = BTreeSet::new();
    if attitude.state_entries.len() != attitude.representation.len() {
        return Err(kind_error(
            check,
            "attitude",
            format!(
                "{} attitude takes {} state entries, got {}",
                attitude.representation.name(),
                attitude.representation.len(),
                attitude.state_entries.len()
            ),
        ));
    }
    for &entry in &attitude.state_entries {
        if entry >= state.len() || !seen.insert(entry) {
            return Err(kind_error(
                check,
                "attitude",
                format!(
                    "state entry {entry} is {} (the state `{}` has {} entries)",
                    if entry >= state.len() {
                        "out of range"
                    } else {
                        "listed twice"
                    },
                    state.name(),
                    state.len()
                ),
            ));
        }
    }
    match kind.kind {
        KindType::Multirotor => check_multirotor(check, kind, input, params, functions),
        _ => {
            present("airframe", kind.airframe.is_some())?;
            present("rotors", !kind.rotors.is_empty())
        }
    }
}

fn check_multirotor(
    check: &Checker<'_>,
    kind: &ModelKind,
    input: &Vector,
    params: &Vector,
    functions: &[Function],
) -> Result<(), EmitError> {
    if kind.airframe.is_none() {
        return Err(kind_error(
            check,
            "airframe",
            "a multirotor names its airframe".to_owned(),
        ));
    }
    let count = kind.rotors.len();
    if count != input.len() {
        return Err(kind_error(
            check,
            "rotors",
            format!(
                "{count} rotors for the {} rotor speeds of the input `{}`",
                input.len(),
                input.name()
            ),
        ));
    }
    let mut motors = BTreeSet::new();
    for (index, rotor) in kind.rotors.iter().enumerate() {
        check_rotor(check, index, rotor, params, count, &mut motors)?;
    }
    let allocation = functions
        .iter()
        .find(|f| f.name() == "allocation_matrix")
        .ok_or_else(|| {
            kind_error(
                check,
                "type",
                "a multirotor exports `allocation_matrix`; the file has none".to_owned(),
            )
        })?;
    let at = || check.in_function("allocation_matrix");
    let takes_params =
        allocation.inputs().len() == 1 && allocation.inputs()[0].vector().name() == params.name();
    let shape = allocation.outputs().first().map(|g| (g.rows(), g.cols()));
    if !takes_params
        || allocation.outputs().len() != 1
        || shape.is_none_or(|(_, cols)| cols != count)
    {
        return Err(EmitError::new(
            at(),
            ErrorKind::Kind,
            format!(
                "a multirotor's `allocation_matrix` takes the parameters `{}` and returns one matrix of {count} columns, one per rotor",
                params.name()
            ),
        ));
    }
    Ok(())
}

fn check_rotor(
    check: &Checker<'_>,
    index: usize,
    rotor: &Rotor,
    params: &Vector,
    count: usize,
    motors: &mut BTreeSet<u32>,
) -> Result<(), EmitError> {
    let item = format!("rotor {}", index + 1);
    let error = |message: String| kind_error(check, item.clone(), message);
    for (axis, coordinate) in ["x", "y", "z"].iter().zip(&rotor.position) {
        if !params.labels().contains(&coordinate.parameter) {
            return Err(error(format!(
                "position {axis}: `{}` is not a parameter of `{}`",
                coordinate.parameter,
                params.name()
            )));
        }
        if !coordinate.scale.is_finite() {
            return Err(error(format!(
                "position {axis}: scale {} is not finite",
                coordinate.scale
            )));
        }
    }
    let norm = rotor.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > AXIS_NORM_TOLERANCE || norm.is_nan() {
        return Err(error(format!(
            "axis {:?} is not a unit vector (norm {norm})",
            rotor.axis
        )));
    }
    if rotor.turning != 1 && rotor.turning != -1 {
        return Err(error(format!(
            "turning {} is neither +1 (counter-clockwise) nor -1 (clockwise)",
            rotor.turning
        )));
    }
    let motor = rotor.px4_motor;
    if motor == 0 || motor as usize > count || !motors.insert(motor) {
        return Err(error(format!(
            "PX4 motor {motor}: each motor number from 1 to {count} once"
        )));
    }
    Ok(())
}
