//! PX4 control-allocation parameters in and out: the rotor geometry of a
//! multirotor model as PX4's `CA_ROTOR_COUNT` and `CA_ROTOR{i}_*`
//! (PX4-Autopilot `src/modules/control_allocator/module.yaml`), read from an
//! airframe script or a QGroundControl parameter file and written as
//! `param set` lines. The mapping is docs/px4.md; the conventions are those
//! of docs/model.md, "Multirotors from a rotor table".
//!
//! Pure: text in, text or parameters out; the caller reads the file,
//! validates the parameters and prints the notes.
//!
//! - [`layout`]: the model's rotor table as PX4 sees it ([`Px4Layout`]);
//!   [`model_params`]: the model parameters the mapping reads and writes;
//! - [`script`] (`param set` lines) and [`ground_station`] (QGroundControl
//!   rows), over what they share in [`line`](mod@line); [`params`]: a file of
//!   either, line by line ([`parse`]);
//! - [`rules`]: the file applied onto the model's parameters ([`apply`]);
//! - [`export`]: the model's parameters as `param set` lines ([`to_px4`]);
//! - [`error`]: what is wrong, with file, line and parameter ([`Px4Error`]).

mod error;
mod export;
mod ground_station;
mod layout;
mod line;
mod model_params;
mod params;
mod rules;
mod script;

pub use error::Px4Error;
pub use export::to_px4;
pub use layout::Px4Layout;
pub use model_params::rotor_position;
pub use params::parse;
pub use rules::apply;

#[cfg(test)]
mod tests;
