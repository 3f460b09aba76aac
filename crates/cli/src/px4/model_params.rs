//! The parameters of a model that PX4's control-allocation parameters
//! speak of: rotor positions and the torque ratio `KM`. The layout names
//! them; a parameter set that lacks one is not the layout's model, which
//! is a bug of the caller, not of the file, hence the panics.

use super::layout::Positions;
use drone_dynamics::ParameterSet;

/// The position (m, body axes FRD) of rotor `rotor` (0-based) of a table
/// whose positions are `positions`, under `params`: the parameters `x{k}`,
/// `y{k}`, `z{k}`, or the square's corner times `l/2`; `None` if `params`
/// lacks a parameter it needs.
pub fn rotor_position<P: ParameterSet>(
    positions: Positions,
    params: &P,
    rotor: usize,
) -> Option<[f64; 3]> {
    match positions {
        Positions::PerRotor => Some([
            params.get(&format!("x{}", rotor + 1))?,
            params.get(&format!("y{}", rotor + 1))?,
            params.get(&format!("z{}", rotor + 1))?,
        ]),
        Positions::Square { corners } => {
            let half = params.get("l")? / 2.0;
            let [x, y] = *corners.get(rotor)?;
            Some([x * half, y * half, 0.0])
        }
    }
}

/// The value of parameter `name` of `params`, which the layout says exists.
pub fn param<P: ParameterSet>(params: &P, name: &str) -> f64 {
    params.get(name).unwrap_or_else(|| {
        panic!(
            "`{}` has no parameter `{name}`: not the layout's model",
            P::MODEL
        )
    })
}

/// Sets parameter `name` of `params`, which the layout says exists.
pub fn set<P: ParameterSet>(params: &mut P, name: &str, value: f64) {
    if params.set(name, value).is_err() {
        panic!(
            "`{}` has no parameter `{name}`: not the layout's model",
            P::MODEL
        );
    }
}

/// `|KM| = D*CQ0/CT0`: PX4's torque-to-thrust ratio at zero inflow.
pub fn km_magnitude<P: ParameterSet>(params: &P) -> f64 {
    param(params, "D") * param(params, "CQ0") / param(params, "CT0")
}
