//! `dronegen params [MODEL]`: the parameters as TOML, one `name = value` a line.

use crate::error::CliError;
use crate::params_source::{ParamArgs, load};
use crate::px4::{self, Px4Layout};
use drone_dynamics::{Model, ParameterSet, TypeVisitor};
use std::io::Write;

/// The flags of `dronegen params`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A model of `dronegen models` (default `quadrotor`; a quaternion model
    /// has the parameters of its airframe).
    pub model: Option<String>,
    /// Print PX4's control-allocation parameters (CA_ROTOR_COUNT,
    /// CA_ROTOR{i}_PX/PY/PZ/AX/AY/AZ/KM) instead of TOML.
    #[arg(long = "to-px4")]
    pub to_px4: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// TOML of a parameter set of `model`, with the unit of each value as a comment.
fn to_toml<P: ParameterSet>(model: &str, params: &P) -> String {
    let mut text =
        format!("# {model} parameters (docs/model.md names, SI units); use with --params FILE\n");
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
fn print<P: ParameterSet>(
    model: &'static str,
    params: &P,
    to_px4: bool,
) -> Result<String, CliError> {
    if !to_px4 {
        return Ok(to_toml(model, params));
    }
    let layout = Px4Layout::for_model(model).ok_or(CliError::UnsupportedModel {
        command: "params --to-px4",
        model,
        supported: "the rotor-speed models (every model but rigid_body)",
    })?;
    Ok(px4::to_px4(params, &layout))
}

/// The parameters of the model type (a quaternion model's are those of the
/// airframe it shares with its Euler-angle twin).
struct Print<'a> {
    to_px4: bool,
    params: &'a ParamArgs,
}

impl TypeVisitor for Print<'_> {
    type Output = Result<String, CliError>;
    fn visit<M: Model>(self) -> Self::Output {
        print(M::NAME, &load::<M::Params>(self.params)?, self.to_px4)
    }
}

/// Runs the subcommand.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let model = args.model.as_deref().unwrap_or("quadrotor");
    let print = Print {
        to_px4: args.to_px4,
        params: &args.params,
    };
    let text = drone_dynamics::visit_model_type(model, print)
        .ok_or_else(|| CliError::UnknownModel(model.to_string()))??;
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
