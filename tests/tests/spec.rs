//! The spec pins: the hand-derived closed forms of `docs/model.md`, checked
//! against the generated crate. This file (with its modules in `spec/`) is
//! the one place outside the derivation that restates the model; every
//! failure names the docs/model.md section and formula it checks. Other
//! tests check properties, or compare with the independent oracle or with
//! the generated model itself, so that a model edit breaks only these pins
//! and the references.

mod control;
