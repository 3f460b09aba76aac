//! The C library of the generated dynamics: `libdronegen_capi.a` (and
//! `libdronegen_capi.so`) with the header `include/dronegen.h`, written by
//! cbindgen (`make capi-header`).
//!
//! Per model `MODEL` of [`drone_dynamics::MODELS`], in double precision
//! and, with the suffix `_f32`, in single precision:
//!
//! - `dronegen_MODEL_new` builds an opaque handle from the parameters (an
//!   array in the model's parameter order, validated; `NULL` and `0` for
//!   the defaults), the one allocation; `dronegen_MODEL_free` frees it;
//! - `dronegen_MODEL_dynamics` (`f`), `dronegen_MODEL_jacobians_into` (the
//!   structural non-zeros of `A` and `B` in CasADi's compressed-column
//!   order, the pattern from `dronegen_MODEL_a_sparsity` and `_b_sparsity`)
//!   and `dronegen_MODEL_step_and_jacobians` (one RK4 step with its dense
//!   `F`, `G`) write into caller buffers, after checking the handle, every
//!   pointer and length, and the state and input (finite, the attitude
//!   and input rules); nothing allocates after `new`;
//! - the sizes as `#define`s (`DRONEGEN_MODEL_NX`, `_NU`, `_NP`,
//!   `_A_NNZ`, `_B_NNZ`), the defaults (`dronegen_MODEL_default_params`),
//!   a parameter's index by name (`dronegen_MODEL_param_index`).
//!
//! Every call returns a [`DronegenStatus`] and never unwinds into C (a
//! panic is caught and reported as [`DronegenStatus::DRONEGEN_PANIC`]); a
//! failing call leaves its message in [`dronegen_last_error`].
//!
//! The per-model functions are `src/models.rs`, written by
//! `dronegen-capi-gen` from the registry, each a thin wrapper over one
//! generic function of [`double`] or [`single`]; nothing here names a model.

// The C ABI is raw pointers; every dereference is behind the checks of
// `calls.rs` and the contract the header states.
#![allow(unsafe_code)]
// `calls.rs` is compiled twice on purpose: in `double` (f64) and `single` (f32).
#![allow(clippy::duplicate_mod)]

pub mod double;
mod models;
pub mod single;
mod status;

pub use models::*;
pub use status::{DronegenSparsity, DronegenStatus, dronegen_last_error};
