//! One module per subcommand: its flags (`Args`) and what it does (`run`).

pub mod eval;
pub mod linearize;
pub mod models;
pub mod params;
pub mod simulate;
pub mod step;
pub mod trim;
