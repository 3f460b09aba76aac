//! What the simulator's integration tests share.

use drone_dynamics::rotor;

/// The CSV header of a run over `states`: time, the state labels, the rotor labels.
pub fn header(states: &[&str]) -> String {
    std::iter::once("t")
        .chain(states.iter().copied())
        .chain(rotor::LABELS)
        .collect::<Vec<_>>()
        .join(",")
}
