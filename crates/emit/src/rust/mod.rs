//! Rust emission: one `pub fn` per IR function (and, where parameter-only
//! work is prepared, the items around it), built with `quote!` from the
//! compiled form ([`crate::compiled`]), formatted with prettyplease.
//!
//! By job: [`body`] prints a lowered program's statements
//! ([`crate::lower`]) and places the output stores, [`lanes`] prints them
//! lane-wise; [`items`] builds the items around them; [`docs`] writes their doc comments and lint
//! allowances; [`printer`] holds the printer's state (math path, literals)
//! and writes expressions and files. The statements and the local names
//! come with the compiled form ([`crate::compiled`]).

mod body;
mod docs;
mod items;
mod lanes;
mod printer;

pub(crate) use docs::{doc_attrs, split_lines};
pub(crate) use printer::{Emitter, format_file};
