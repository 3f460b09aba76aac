//! `dronegen params [MODEL]`: the parameters as TOML, one `name = value` a line.

use crate::ParamArgs;
use crate::error::CliError;
use crate::input::{Model, for_model};
use crate::params_source::load;
use crate::px4::{self, Px4Layout};
use drone_dynamics::{Model as ModelTrait, ParameterSet, RigidBodyParams};
use std::io::Write;

/// TOML of a parameter set of `model`, with the unit of each value as a comment.
fn to_toml<P: ParameterSet>(model: Model, params: &P) -> String {
    let mut text = format!(
        "# {} parameters (docs/model.md names, SI units); use with --params FILE\n",
        model.name()
    );
    let name_width = P::NAMES.iter().map(|n| n.len()).max().unwrap_or(0);
    // Debug formatting of f64 is the shortest text that reads back to the same
    // bits, and always a valid TOML float (`1.2`, `0.0`, `6e-5`)
    let literals: Vec<String> = P::NAMES
        .iter()
        .filter_map(|name| params.get(name))
        .map(|v| format!("{v:?}"))
        .collect();
    let value_width = literals.iter().map(String::len).max().unwrap_or(0);
    for ((name, unit), literal) in P::NAMES.iter().zip(P::UNITS).zip(&literals) {
        text.push_str(&format!(
            "{name:<name_width$} = {literal:<value_width$}  # {unit}\n"
        ));
    }
    text
}

/// TOML of `params`, or with `to_px4` PX4's control-allocation parameters
/// of the rotor table.
fn print<P: ParameterSet>(model: Model, params: &P, to_px4: bool) -> Result<String, CliError> {
    if !to_px4 {
        return Ok(to_toml(model, params));
    }
    let layout = Px4Layout::for_model(model.name()).ok_or(CliError::UnsupportedModel {
        command: "params --to-px4",
        model: model.name(),
        supported: "the rotor-speed models (every model but rigid_body)",
    })?;
    Ok(px4::to_px4(params, &layout))
}

/// Runs the subcommand.
pub fn run(
    model: &str,
    to_px4: bool,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let model = Model::parse(model)?;
    // a quaternion model flies the airframe of its Euler-angle twin
    let text = for_model!(
        model,
        |M, _E| print(model, &load::<<M as ModelTrait>::Params>(params)?, to_px4)?,
        rigid_body => print(model, &load::<RigidBodyParams>(params)?, to_px4)?,
    );
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
