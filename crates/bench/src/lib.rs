//! Speed anchors for the generated quadrotor dynamics of `drone-dynamics`.
//!
//! `make bench` (`cargo bench -p dronegen-bench`) times the generated Rust
//! side by side with what it should be measured against, in one criterion run
//! (`benches/anchors.rs`), one group per quantity (`f`, `A_B`, `f_A_B`), then
//! prints the medians as one table (`src/bin/bench_table.rs`):
//!
//! - [`casadi`]: CasADi's own C code of the same functions
//!   (`casadi/quadrotor.c`, written by `codegen/export_c.py`), compiled with
//!   `-O3` and called through its C calling convention ([`CasadiQuadrotor`]);
//!   the same file compiled a second time with `casadi_real` as `float`
//!   ([`CasadiQuadrotorF32`]), the anchor of `drone_dynamics::f32`.
//! - [`wrenfold_quadrotor`]: wrenfold's generated Rust of the same model,
//!   written in wrenfold's Python API from docs/model.md by
//!   `codegen/export_wrenfold.py`, independently of the CasADi derivation
//!   (`wrenfold/quadrotor.rs`).
//! - [`finite_difference`]: central differences of the generated `f`, the
//!   cheapest way to get `A` and `B` without a derivation.
//! - [`forward_ad`]: forward-mode automatic differentiation with [`dual`]
//!   numbers through [`reference`](mod@reference), a hand-written `f` of docs/model.md that shares
//!   no code with the derivation: the workspace tests' independent oracle
//!   (`dronegen_tests::oracle`).
//!
//! The RK4 step with its Jacobians `F`, `G` (group `step`) and the step
//! alone (`step_x`, and `step_batch` per state) are timed against CasADi's C
//! of the same RK4 composed and differentiated by CasADi
//! (`casadi/quadrotor_step.c`, [`CasadiStep`]), central differences of the
//! step over the generated `f`
//! ([`finite_difference::step_jacobians`]) and forward AD through the
//! oracle's step ([`forward_ad::step_and_jacobians`]).
//!
//! [`operating_point`] holds the flight conditions: one named point, and the
//! ring of 64 varied points every benchmark cycles through.
//! `tests/anchors_agree.rs` and `tests/wrenfold_agrees.rs` check that each
//! anchor computes the generated code's numbers, so a benchmark cannot
//! silently compare different things.
//!
//! [`capi`] calls the workspace's own C library (`crates/capi`) through its
//! C ABI, the call a C or C++ caller makes.
//!
//! The only `unsafe` of this crate is the FFI in [`casadi`] and [`capi`],
//! each block with its reason.

#![warn(missing_docs)]
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

// The C library's quadrotor through its C ABI (`extern "C"` declarations).
#[allow(unsafe_code)]
pub mod capi;
#[allow(unsafe_code)]
pub mod casadi;
pub mod casadi_quadrotor;
pub mod casadi_step;
pub use dronegen_tests::dual;
pub mod finite_difference;
pub mod forward_ad;
pub mod operating_point;
pub mod reference;
pub mod sparsity;
pub mod wrenfold_quadrotor;

pub use capi::{CapiQuadrotor, CapiQuadrotorF32};
pub use casadi::CasadiError;
pub use casadi_quadrotor::{CasadiQuadrotor, CasadiQuadrotorF32};
pub use casadi_step::CasadiStep;
pub use dronegen_tests::{Dual, Scalar};
pub use operating_point::OperatingPoint;
pub use sparsity::Sparsity;
