//! The named scenarios: where a run starts and where the controller takes it.

use core::f64::consts::PI;
use core::fmt;
use core::str::FromStr;
use drone_dynamics::state;
use dronegen_control::HoverReference;

/// A simulation scenario, by name (`hover-recovery`, `step`, `flip`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// Start at the origin tilted (roll 20 deg, pitch 10 deg) and tumbling
    /// (body rates `p, q, r = 1.0, -0.5, 0.3` rad/s); the controller brings it
    /// back to hover at the origin, heading 0.
    HoverRecovery,
    /// Start in hover at the origin; the reference steps to 1 m north and 1 m
    /// up (`p_n = 1`, `p_d = -1`), heading 0.
    Step,
    /// Start in hover at the origin; a scripted backflip through
    /// `theta = 90 deg` and upside down ([`crate::flip`]), then the hover LQR
    /// back to the origin. Only the quaternion model can fly it.
    Flip,
}

impl Scenario {
    /// All scenarios, in the order of [`Scenario::NAMES`].
    pub const ALL: [Scenario; 3] = [Scenario::HoverRecovery, Scenario::Step, Scenario::Flip];
    /// Their names, as the CLI spells them.
    pub const NAMES: [&'static str; 3] = ["hover-recovery", "step", "flip"];

    /// The name, as the CLI spells it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scenario::HoverRecovery => Self::NAMES[0],
            Scenario::Step => Self::NAMES[1],
            Scenario::Flip => Self::NAMES[2],
        }
    }

    /// `true` when the scenario pitches through `theta = +-90 deg`, where the
    /// Euler-angle model is singular.
    #[must_use]
    pub fn passes_gimbal_lock(self) -> bool {
        self == Scenario::Flip
    }

    /// The scenario called `name`, if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The initial state, as the Euler-angle 12-state (the quaternion model
    /// converts it, [`crate::FlightState::from_euler_state`]).
    #[must_use]
    pub fn initial_state(self) -> [f64; 12] {
        let mut x = [0.0; 12];
        if self == Scenario::HoverRecovery {
            x[state::PHI] = 20.0 * PI / 180.0;
            x[state::THETA] = 10.0 * PI / 180.0;
            x[state::P] = 1.0;
            x[state::Q] = -0.5;
            x[state::R] = 0.3;
        }
        x
    }

    /// The hover point the controller is asked to hold.
    #[must_use]
    pub fn reference(self) -> HoverReference {
        match self {
            Scenario::HoverRecovery | Scenario::Flip => HoverReference::default(),
            Scenario::Step => HoverReference {
                position: [1.0, 0.0, -1.0],
                yaw: 0.0,
            },
        }
    }
}

impl fmt::Display for Scenario {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no scenario.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown scenario `{0}` (expected one of: hover-recovery, step, flip)")]
pub struct UnknownScenario(pub String);

impl FromStr for Scenario {
    type Err = UnknownScenario;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s).ok_or_else(|| UnknownScenario(s.to_string()))
    }
}
