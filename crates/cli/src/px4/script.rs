//! The lines of a PX4 airframe script that set a parameter: `param set NAME
//! VALUE` and `param set-default NAME VALUE`, which PX4's shell lets
//! `fail` follow; a `# comment` may end the line.

use super::line::{NotFinite, Setting, is_name, value};
use std::fmt;

/// The `param` subcommands that set a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetCommand {
    /// `param set`.
    Set,
    /// `param set-default`.
    SetDefault,
}

impl fmt::Display for SetCommand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SetCommand::Set => "set",
            SetCommand::SetDefault => "set-default",
        })
    }
}

/// What is wrong with a `param set` line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScriptError {
    /// No parameter name after the command.
    #[error("`param {command}` without a parameter name")]
    NoName {
        /// The command.
        command: SetCommand,
    },
    /// A word where the name should be that is not a parameter name.
    #[error("`param {command} {name}`: `{name}` is not a parameter name")]
    NotAName {
        /// The command.
        command: SetCommand,
        /// The word.
        name: String,
    },
    /// No value after the name.
    #[error("`param {command} {name}` has no value")]
    NoValue {
        /// The command.
        command: SetCommand,
        /// The parameter.
        name: String,
    },
    /// A value that is not a finite number.
    #[error(transparent)]
    Value(#[from] NotFinite),
    /// A word after the value other than PX4's `fail` or a comment.
    #[error("{name}: unexpected `{word}` after the value")]
    Unexpected {
        /// The parameter.
        name: String,
        /// The first word that should not be there.
        word: String,
    },
}

/// Whether `line` (trimmed) is a command of PX4's `param` tool; only
/// [`parse_line`] decides whether it sets a parameter.
pub fn is_param_command(line: &str) -> bool {
    line.split_whitespace().next() == Some("param")
}

/// The parameter a `param` command line (trimmed) sets; `None` for the
/// commands that set none (`param save`, `param select`, `param compare`, ...).
pub fn parse_line(line: &str) -> Result<Option<Setting<'_>>, ScriptError> {
    let mut words = line.split_whitespace().skip(1);
    let command = match words.next() {
        Some("set") => SetCommand::Set,
        Some("set-default") => SetCommand::SetDefault,
        _ => return Ok(None),
    };
    let Some(name) = words.next() else {
        return Err(ScriptError::NoName { command });
    };
    if !is_name(name) {
        return Err(ScriptError::NotAName {
            command,
            name: name.to_string(),
        });
    }
    let Some(text) = words.next() else {
        return Err(ScriptError::NoValue {
            command,
            name: name.to_string(),
        });
    };
    let value = value(name, text)?;
    let mut rest = words.take_while(|w| !w.starts_with('#'));
    match (rest.next(), rest.next()) {
        (None, _) | (Some("fail"), None) => Ok(Some(Setting { name, value })),
        (Some("fail"), Some(word)) | (Some(word), _) => Err(ScriptError::Unexpected {
            name: name.to_string(),
            word: word.to_string(),
        }),
    }
}
