//! A command line that clap refuses, reported the CLI's way: a value that
//! its flag does not take (the [`ValueError`] of one of the CLI's value
//! parsers, carried by clap's error) is one line `error: ...` like any
//! other failure; clap reports everything else (help, version, unknown or
//! missing flags) itself.

use crate::error::CliError;
use crate::input::ValueError;
use clap::error::ErrorKind;
use std::ffi::OsString;

/// The CLI's error for clap's `error` about the command line `args`, or
/// `None` when clap's own report is the one to give.
///
/// A value of `--x` or `--u` that is not a number is named by the model's
/// label for it (`--x value 10 (q)`), which clap's value parser cannot
/// know: the model is another argument. It is read from a second parse of
/// `args` by `command` in which every value is taken as text.
pub fn value_error(
    error: &clap::Error,
    command: clap::Command,
    args: &[OsString],
) -> Option<CliError> {
    if error.kind() != ErrorKind::ValueValidation {
        return None;
    }
    let value = std::error::Error::source(error)?.downcast_ref::<ValueError>()?;
    Some(CliError::Value(match value.clone() {
        ValueError::Item {
            flag,
            index,
            label: None,
            problem,
        } => ValueError::Item {
            label: model_label(command, args, &flag, index),
            flag,
            index,
            problem,
        },
        other => other,
    }))
}

/// The label of value `index` of `flag` (`--x`: the state, `--u`: the
/// input) of the model that `args` names, if it names one.
fn model_label(
    command: clap::Command,
    args: &[OsString],
    flag: &str,
    index: usize,
) -> Option<&'static str> {
    let as_text = command.mut_subcommands(|sub| {
        sub.mut_args(|arg| {
            if arg.get_action().takes_values() {
                arg.value_parser(clap::value_parser!(String))
            } else {
                arg
            }
        })
    });
    let matches = as_text.try_get_matches_from(args).ok()?;
    let (_, sub) = matches.subcommand()?;
    let model = sub.try_get_one::<String>("model").ok()??;
    let info = drone_dynamics::AnyModel::info_of(model)?;
    let labels = match flag {
        "--x" => info.state_labels,
        "--u" => info.input_labels,
        _ => return None,
    };
    labels.get(index).copied()
}
