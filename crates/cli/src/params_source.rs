//! Parameters from `--params FILE` (TOML, `name = value`), `--px4 FILE` and
//! `--param NAME=VALUE`: the flags every subcommand shares ([`ParamArgs`]),
//! applied in that order onto the defaults and validated once ([`load`]).

use crate::error::{CliError, Origin, Sources};
use crate::input::{OverrideError, Parsed, ValueError, number};
use crate::px4::{self, Px4Layout};
use drone_dynamics::{Model as ModelTrait, ParameterSet};

/// Parameter sources shared by every subcommand.
#[derive(Debug, clap::Args)]
pub struct ParamArgs {
    /// TOML file of `name = value` parameters (docs/model.md names), applied first.
    #[arg(long = "params", value_name = "FILE")]
    pub file: Option<String>,
    /// PX4 parameter file (`param set CA_ROTOR0_PX 0.13` lines of an
    /// airframe script, or a QGroundControl dump): the rotor geometry and
    /// torque ratio of a multirotor model (docs/px4.md), after --params.
    #[arg(long = "px4", value_name = "FILE")]
    pub px4: Option<String>,
    /// Override one parameter (docs/model.md name), after the files; repeatable.
    #[arg(long = "param", value_name = "NAME=VALUE", value_parser = OVERRIDE)]
    pub overrides: Vec<Override>,
}

/// One `--param NAME=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The text as typed, for messages (`m=2`).
    pub item: String,
    /// The parameter name, blanks around it removed.
    pub name: String,
    /// The value.
    pub value: f64,
}

/// The value parser of `--param`.
const OVERRIDE: Parsed<Override> = Parsed(parse_override);

fn parse_override(flag: &str, item: &str) -> Result<Override, ValueError> {
    let fail = |problem| ValueError::Override {
        flag: flag.to_string(),
        item: item.to_string(),
        problem,
    };
    let (name, value) = item
        .split_once('=')
        .ok_or_else(|| fail(OverrideError::NoEquals))?;
    let value = number(value).map_err(|e| fail(OverrideError::Value(e)))?;
    Ok(Override {
        item: item.to_string(),
        name: name.trim().to_string(),
        value,
    })
}

fn set_named<P: ParameterSet>(
    params: &mut P,
    origin: Origin,
    name: &str,
    value: f64,
) -> Result<(), CliError> {
    params.set(name, value).map_err(|_| CliError::UnknownParam {
        origin,
        model: P::MODEL,
        name: name.to_string(),
        known: P::NAMES,
    })
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

fn read(flag: &'static str, path: &str) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|source| CliError::ReadFile {
        flag,
        path: path.to_string(),
        source,
    })
}

fn apply_file<P: ParameterSet>(params: &mut P, path: &str) -> Result<(), CliError> {
    let text = read("--params", path)?;
    let table: toml::Table = toml::from_str(&text).map_err(|source| CliError::ParamsToml {
        path: path.to_string(),
        at: source.span().map(|s| line_col(&text, s.start)),
        source: Box::new(source),
    })?;
    for (name, value) in &table {
        let number = match value {
            toml::Value::Float(f) => *f,
            // integers convert exactly up to 2^53, far beyond any parameter
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(CliError::ParamNotANumber {
                    path: path.to_string(),
                    name: name.clone(),
                    found: other.type_str(),
                });
            }
        };
        set_named(params, Origin::File(path.to_string()), name, number)?;
    }
    Ok(())
}

/// Applies the PX4 parameter file `path` to `params` (docs/px4.md); its
/// notes (what it did not map, and why) go to stderr.
fn apply_px4<P: ParameterSet>(params: &mut P, path: &str) -> Result<(), CliError> {
    let layout = Px4Layout::for_model(P::MODEL).ok_or_else(|| CliError::Px4NoRotors {
        path: path.to_string(),
        model: P::MODEL,
    })?;
    let text = read("--px4", path)?;
    let px4_error = |source| CliError::Px4 {
        path: path.to_string(),
        source: Box::new(source),
    };
    let parsed = px4::parse(&text, path).map_err(px4_error)?;
    let notes = px4::apply(params, &layout, &parsed).map_err(px4_error)?;
    for note in notes {
        eprintln!("note: --px4 {path}: {note}");
    }
    Ok(())
}

/// The parameters: defaults, then the `--params` file, then the `--px4`
/// file, then each `--param`, validated.
pub fn load<P: ParameterSet>(args: &ParamArgs) -> Result<P, CliError> {
    let mut params = P::default();
    let mut origins = Vec::new();
    if let Some(path) = &args.file {
        apply_file(&mut params, path)?;
        origins.push(Origin::File(path.clone()));
    }
    if let Some(path) = &args.px4 {
        apply_px4(&mut params, path)?;
        origins.push(Origin::Px4(path.clone()));
    }
    for o in &args.overrides {
        let origin = Origin::Override(o.item.clone());
        set_named(&mut params, origin.clone(), &o.name, o.value)?;
        origins.push(origin);
    }
    params
        .validate()
        .map_err(|source| CliError::InvalidParams {
            model: P::MODEL,
            sources: Sources::Applied(origins),
            source,
        })?;
    Ok(params)
}

/// The model built from [`load`]ed parameters.
pub fn load_model<M: ModelTrait>(args: &ParamArgs) -> Result<M, CliError> {
    build_model(load::<M::Params>(args)?)
}

/// The model built from parameters already [`load`]ed (one airframe for two
/// models: `quadrotor` and `quadrotor_quat`).
pub fn build_model<M: ModelTrait>(params: M::Params) -> Result<M, CliError> {
    M::new(params).map_err(|source| CliError::InvalidParams {
        model: <M::Params as ParameterSet>::MODEL,
        sources: Sources::Validated,
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_override_is_a_name_and_a_number() {
        let o = parse_override("--param", " m = 2.5").unwrap();
        assert_eq!(
            (o.item.as_str(), o.name.as_str(), o.value),
            (" m = 2.5", "m", 2.5)
        );
        assert_eq!(
            parse_override("--param", "m").unwrap_err().to_string(),
            "--param m: expected NAME=VALUE"
        );
        assert_eq!(
            parse_override("--param", "m=heavy")
                .unwrap_err()
                .to_string(),
            "--param m=heavy: `heavy` is not a number"
        );
    }

    #[test]
    fn toml_positions_are_one_based() {
        assert_eq!(line_col("a = 1\nb = = 2\n", 10), (2, 5));
        assert_eq!(line_col("x", 0), (1, 1));
    }
}
