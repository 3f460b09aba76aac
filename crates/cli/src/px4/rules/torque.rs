//! `CA_ROTOR{i}_KM`, PX4's signed torque-to-thrust ratio: its sign is the
//! rotor's turning direction, its magnitude `D*CQ0/CT0` sets `CQ0`.

use super::motors::{Field, Motor, Motors};
use crate::px4::error::Px4Error;
use crate::px4::layout::Px4Layout;
use crate::px4::model_params::{km_magnitude, param, set};
use crate::px4::params::Px4Entry;
use drone_dynamics::{Num, ParameterSet};
use std::fmt::Write as _;

/// How far apart (relative) two `|KM|` of one propeller may be.
const ONE_PROPELLER: f64 = 1e-9;

/// Checks every `CA_ROTOR{i}_KM` (not 0, the model's turning direction,
/// one magnitude) motor by motor, so the first motor that breaks a rule is
/// the one named; then sets `CQ0` from the magnitude, and returns the note
/// that says so, `None` when the file has no KM.
pub fn apply_km<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    motors: &Motors,
) -> Result<Option<String>, Px4Error> {
    let mut first: Option<&Px4Entry> = None;
    let mut missing = Vec::new();
    for motor in &motors.motors {
        let Some(&(_, entry)) = motor.fields.iter().find(|(f, _)| *f == Field::Km) else {
            missing.push(motor.number());
            continue;
        };
        nonzero(layout, entry, motors.origin)?;
        turning(layout, motor, entry, motors.origin)?;
        match first {
            None => first = Some(entry),
            Some(first) => one_propeller(layout, first, entry, motors.origin)?,
        }
    }
    Ok(first.map(|km| torque_ratio(params, km, &missing)))
}

/// `KM = 0` gives neither a direction nor a torque.
fn nonzero(layout: &Px4Layout, km: &Px4Entry, origin: &str) -> Result<(), Px4Error> {
    if km.value != 0.0 {
        return Ok(());
    }
    Err(Px4Error::ZeroKm {
        origin: origin.to_string(),
        line: km.line,
        name: km.name.clone(),
        model: layout.model,
    })
}

/// The sign of `KM` is the model's turning direction of the motor:
/// positive counter-clockwise.
fn turning(layout: &Px4Layout, motor: &Motor, km: &Px4Entry, origin: &str) -> Result<(), Px4Error> {
    let counter_clockwise = layout.counter_clockwise[motor.rotor];
    if (km.value > 0.0) == counter_clockwise {
        return Ok(());
    }
    Err(Px4Error::Turning {
        motor: motor.number(),
        model: layout.model,
        counter_clockwise,
        origin: origin.to_string(),
        line: km.line,
        name: km.name.clone(),
        value: km.value,
    })
}

/// `|KM|` of `km` is that of the `first`: the model has one propeller,
/// one `CQ0`, for all rotors.
fn one_propeller(
    layout: &Px4Layout,
    first: &Px4Entry,
    km: &Px4Entry,
    origin: &str,
) -> Result<(), Px4Error> {
    let (a, b) = (first.value.abs(), km.value.abs());
    if (a - b).abs() <= ONE_PROPELLER * a.max(b) {
        return Ok(());
    }
    Err(Px4Error::KmDiffers {
        origin: origin.to_string(),
        model: layout.model,
        first_name: first.name.clone(),
        first_line: first.line,
        first: a,
        second_name: km.name.clone(),
        second_line: km.line,
        second: b,
    })
}

/// Sets `CQ0` of `params` from `|KM|` of `km`; the note names the formula
/// and the motors without a KM (`missing`), which get the same `CQ0`.
fn torque_ratio<P: ParameterSet>(params: &mut P, km: &Px4Entry, missing: &[usize]) -> String {
    let magnitude = km.value.abs();
    let cq0 = cq0_for(params, magnitude);
    set(params, "CQ0", cq0);
    let mut note = format!(
        "CQ0 = {} from |KM| = {} ({}, line {}): CQ0 = |KM|*CT0/D with CT0 = {}, D = {}; CQ1, CQ2 unchanged",
        Num(param(params, "CQ0")),
        Num(magnitude),
        km.name,
        km.line,
        Num(param(params, "CT0")),
        Num(param(params, "D")),
    );
    if !missing.is_empty() {
        let motors: Vec<String> = missing.iter().map(usize::to_string).collect();
        let _ = write!(
            note,
            "; no KM for motor {}, CQ0 is every rotor's",
            motors.join(", ")
        );
    }
    note
}

/// The `CQ0` that gives `params` the torque ratio `km = D*CQ0/CT0`: the
/// current one if it does (importing an export of these parameters changes
/// nothing), else `km*CT0/D` or the `f64` nearest it (within 2 ulps) for
/// which `D*CQ0/CT0` is `km` to the last bit, so that exporting again writes
/// the same KM. (`CQ0 -> KM` rounds twice and is not one-to-one: an export
/// imported elsewhere gives `CQ0` back to a few ulps, not always exactly.)
fn cq0_for<P: ParameterSet>(params: &P, km: f64) -> f64 {
    if km_magnitude(params) == km {
        return param(params, "CQ0");
    }
    let (d, ct0) = (param(params, "D"), param(params, "CT0"));
    let guess = km * ct0 / d;
    let (up, down) = (guess.next_up(), guess.next_down());
    [guess, up, down, up.next_up(), down.next_down()]
        .into_iter()
        .find(|&cq0| d * cq0 / ct0 == km)
        .unwrap_or(guess)
}
