//! The MPC's integration tests, one binary.

mod closed_loop;
mod model;
mod mppi;
