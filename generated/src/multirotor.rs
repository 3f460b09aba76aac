//! How the rotor positions of a multirotor are parameters ([`RotorPositions`]).
//!
//! Code generic over the rotor-speed models is written against
//! [`crate::Multirotor`] (`crate::interface`); the impls are generated.

use super::scalar::Real;

/// How the rotor positions of a model are parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RotorPositions {
    /// Each coordinate is a parameter: `x{k}, y{k}, z{k}` (m, body axes FRD)
    /// for rotor `k` (the airframes of `codegen/airframes/` in metres).
    PerRotor,
    /// The rotors sit at `corners` (one `(x, y)` per rotor, in units of
    /// half of one length parameter, at height 0): the seed's quadrotor,
    /// the side `l` its one position parameter.
    Square {
        /// Rotor positions `(x, y)` in units of `l/2`, one per rotor.
        corners: &'static [[Real; 2]],
    },
}
