//! PX4 control-allocation parameters in and out: the rotor geometry of a
//! multirotor model as PX4's `CA_ROTOR_COUNT` and `CA_ROTOR{i}_*`
//! (PX4-Autopilot `src/modules/control_allocator/module.yaml`), read from an
//! airframe script or a QGroundControl parameter file and written as
//! `param set` lines. The mapping is docs/px4.md; the conventions are those
//! of docs/model.md, "Multirotors from a rotor table".
//!
//! Pure: text in, text or parameters out; the caller reads the file,
//! validates the parameters and prints the notes.

mod error;
mod export;
mod ground_station;
mod layout;
mod line;
mod model_params;
mod params;
mod script;

pub use error::Px4Error;
pub use export::{number, to_px4};
pub use layout::{Positions, Px4Layout};
pub use model_params::rotor_position;
pub use params::{Px4Entry, Px4Params, parse};

use drone_dynamics::{Num, ParameterSet};
use model_params::{km_magnitude, param, set};
use std::fmt::Write as _;

/// What a `CA_ROTOR{i}_*` parameter is about.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Field {
    /// `_PX`, `_PY`, `_PZ`: coordinate 0, 1, 2.
    Position(usize),
    /// `_AX`, `_AY`, `_AZ`: component 0, 1, 2.
    Axis(usize),
    /// `_KM`.
    Km,
    /// `_CT`.
    Ct,
    /// `_TILT`.
    Tilt,
    /// Any other suffix.
    Other,
}

/// `CA_ROTOR{index}_{field}`, or `None` for any other name.
fn rotor_parameter(name: &str) -> Option<(usize, Field)> {
    let rest = name.strip_prefix("CA_ROTOR")?;
    let (index, suffix) = rest.split_once('_')?;
    if index.is_empty() || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let index = index.parse().ok()?;
    let field = match suffix {
        "PX" => Field::Position(0),
        "PY" => Field::Position(1),
        "PZ" => Field::Position(2),
        "AX" => Field::Axis(0),
        "AY" => Field::Axis(1),
        "AZ" => Field::Axis(2),
        "KM" => Field::Km,
        "CT" => Field::Ct,
        "TILT" => Field::Tilt,
        _ => Field::Other,
    };
    Some((index, field))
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

/// `a` scaled to length 1; `None` for a zero or non-finite vector.
fn normalised(a: [f64; 3]) -> Option<[f64; 3]> {
    let length = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (length.is_finite() && length > 0.0).then(|| a.map(|c| c / length))
}

/// `a, b and c` of a list of names.
fn listing(names: &[String]) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Applies the rotor geometry and torque ratio of `px4` to `params`, the
/// parameters of `layout`'s model; returns notes (one line each) on what
/// was not mapped and why. The caller validates `params` afterwards.
///
/// - `CA_ROTOR_COUNT`, if given, must be the model's rotor count;
///   `CA_ROTOR{i}_*` of a motor beyond it are ignored (as PX4 does; a
///   ground-station dump has every instance), but without it they are an
///   error.
/// - `CA_ROTOR{i}_PX/PY/PZ` (PX4 motor `i + 1`) set the position of our
///   rotor with that PX4 motor number: `x{k}, y{k}, z{k}`, or for the
///   square ([`Positions::Square`]) `l`, when every given coordinate is its
///   corner times one `l/2 > 0` (1e-6 relative) and every height 0.
///   Positions not given keep their values (for the square: they move with
///   `l`, noted).
/// - `CA_ROTOR{i}_KM`: its sign must be the model's turning direction for
///   that motor, all `|KM|` equal (1e-9 relative; one propeller) and not 0;
///   `|KM|` sets `CQ0 = |KM| CT0 / D` (noted; `CQ1`, `CQ2` unchanged), to
///   the last bit the `CQ0` whose `D CQ0 / CT0` is `|KM|` when there is one.
/// - `CA_ROTOR{i}_AX/AY/AZ` must give the model's axis (after
///   normalisation, 1e-6 per component; components not given are PX4's
///   defaults `0, 0, -1`): the axes are not parameters.
/// - `CA_ROTOR{i}_CT` (thrust per normalised command), a non-zero
///   `CA_ROTOR{i}_TILT` and unknown `CA_ROTOR*` names are noted, not used;
///   every other parameter is ignored.
///
/// # Errors
///
/// The first rule broken ([`Px4Error::RotorCount`],
/// [`Px4Error::NoSuchMotor`], [`Px4Error::Axis`], [`Px4Error::Turning`],
/// [`Px4Error::ZeroKm`], [`Px4Error::KmDiffers`], [`Px4Error::NotSquare`],
/// [`Px4Error::BadValue`]), naming the file, line and parameter; `params`
/// is then unchanged.
///
/// # Panics
///
/// If `P` lacks a parameter the layout names (`D`, `CT0`, `CQ0`, `l` or
/// `x{k}, y{k}, z{k}`): `P` is not the layout's model.
pub fn apply<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    px4: &Px4Params,
) -> Result<Vec<String>, Px4Error> {
    let origin = px4.origin();
    let model = layout.model;
    let rotors = layout.rotor_count();
    let mut notes = Vec::new();

    let count = px4.entry("CA_ROTOR_COUNT");
    if let Some(entry) = count {
        if entry.value.fract() != 0.0 || entry.value < 0.0 {
            return Err(Px4Error::BadValue {
                origin: origin.to_string(),
                line: entry.line,
                name: entry.name.clone(),
                value: entry.value,
                message: "is not a rotor count (a whole number)".to_string(),
            });
        }
        if entry.value != rotors as f64 {
            return Err(Px4Error::RotorCount {
                model,
                rotors,
                origin: origin.to_string(),
                count: entry.value,
                line: entry.line,
            });
        }
    }

    // per PX4 motor index: the entries of that rotor, in file order
    let mut by_motor: Vec<Vec<(Field, &Px4Entry)>> = vec![Vec::new(); rotors];
    let mut beyond = Vec::new();
    let mut unknown = Vec::new();
    for entry in px4.entries() {
        if !entry.name.starts_with("CA_ROTOR") || entry.name == "CA_ROTOR_COUNT" {
            continue;
        }
        let Some((index, field)) = rotor_parameter(&entry.name) else {
            unknown.push(entry.name.clone());
            continue;
        };
        if index >= rotors {
            if count.is_none() {
                return Err(Px4Error::NoSuchMotor {
                    origin: origin.to_string(),
                    line: entry.line,
                    name: entry.name.clone(),
                    motor: index + 1,
                    model,
                    rotors,
                });
            }
            beyond.push(entry.name.clone());
            continue;
        }
        by_motor[index].push((field, entry));
    }

    let mut updated = *params;

    // the axes: fixed by the airframe file
    for (index, fields) in by_motor.iter().enumerate() {
        let given: Vec<(usize, &Px4Entry)> = fields
            .iter()
            .filter_map(|&(field, entry)| match field {
                Field::Axis(c) => Some((c, entry)),
                _ => None,
            })
            .collect();
        let Some(&(_, first)) = given.first() else {
            continue;
        };
        let rotor = layout.rotor_of_index(index);
        let mut axis = [0.0, 0.0, -1.0];
        for &(c, entry) in &given {
            axis[c] = entry.value;
        }
        let model_axis = normalised(layout.axis[rotor]).unwrap_or(layout.axis[rotor]);
        let file_axis = normalised(axis);
        let same =
            file_axis.is_some_and(|a| a.iter().zip(model_axis).all(|(x, y)| (x - y).abs() <= 1e-6));
        if !same {
            let given = given
                .iter()
                .map(|(_, e)| format!("{} = {}", e.name, Num(e.value)))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(Px4Error::Axis {
                origin: origin.to_string(),
                line: first.line,
                motor: index + 1,
                file_axis: format!(
                    "{} ({given})",
                    drone_dynamics::NumList(&file_axis.unwrap_or(axis))
                ),
                model_axis,
                model,
            });
        }
    }

    // KM: the turning directions and one torque ratio
    let mut km: Option<&Px4Entry> = None;
    let mut km_missing = Vec::new();
    for (index, fields) in by_motor.iter().enumerate() {
        let Some(&(_, entry)) = fields.iter().find(|(f, _)| *f == Field::Km) else {
            km_missing.push((index + 1).to_string());
            continue;
        };
        if entry.value == 0.0 {
            return Err(Px4Error::ZeroKm {
                origin: origin.to_string(),
                line: entry.line,
                name: entry.name.clone(),
                model,
            });
        }
        let counter_clockwise = layout.counter_clockwise[layout.rotor_of_index(index)];
        if (entry.value > 0.0) != counter_clockwise {
            return Err(Px4Error::Turning {
                motor: index + 1,
                model,
                counter_clockwise,
                origin: origin.to_string(),
                line: entry.line,
                name: entry.name.clone(),
                value: entry.value,
            });
        }
        match km {
            None => km = Some(entry),
            Some(first) => {
                let (a, b) = (first.value.abs(), entry.value.abs());
                if (a - b).abs() > 1e-9 * a.max(b) {
                    return Err(Px4Error::KmDiffers {
                        origin: origin.to_string(),
                        model,
                        first_name: first.name.clone(),
                        first_line: first.line,
                        first: a,
                        second_name: entry.name.clone(),
                        second_line: entry.line,
                        second: b,
                    });
                }
            }
        }
    }
    if let Some(first) = km {
        let magnitude = first.value.abs();
        let cq0 = cq0_for(&updated, magnitude);
        set(&mut updated, "CQ0", cq0);
        let mut note = format!(
            "CQ0 = {} from |KM| = {} ({}, line {}): CQ0 = |KM|*CT0/D with CT0 = {}, D = {}; CQ1, CQ2 unchanged",
            Num(param(&updated, "CQ0")),
            Num(magnitude),
            first.name,
            first.line,
            Num(param(&updated, "CT0")),
            Num(param(&updated, "D")),
        );
        if !km_missing.is_empty() {
            let _ = write!(
                note,
                "; no KM for motor {}, CQ0 is every rotor's",
                km_missing.join(", ")
            );
        }
        notes.push(note);
    }

    // the positions
    match layout.positions {
        Positions::PerRotor => {
            for (index, fields) in by_motor.iter().enumerate() {
                let rotor = layout.rotor_of_index(index) + 1;
                for &(field, entry) in fields {
                    if let Field::Position(c) = field {
                        let axis = ["x", "y", "z"][c];
                        set(&mut updated, &format!("{axis}{rotor}"), entry.value);
                    }
                }
            }
        }
        Positions::Square { corners } => {
            if let Some(note) = apply_square(&mut updated, layout, corners, &by_motor, origin)? {
                notes.push(note);
            }
        }
    }

    // what is not used
    let mut cts = Vec::new();
    let mut tilts = Vec::new();
    for fields in &by_motor {
        for &(field, entry) in fields {
            match field {
                Field::Ct => cts.push(entry.name.clone()),
                Field::Tilt if entry.value != 0.0 => {
                    tilts.push(format!("{} = {}", entry.name, Num(entry.value)));
                }
                Field::Other => unknown.push(entry.name.clone()),
                _ => {}
            }
        }
    }
    if !cts.is_empty() {
        let (verb, what) = if cts.len() == 1 {
            ("has", "")
        } else {
            ("have", "s")
        };
        notes.push(format!(
            "{} (thrust per normalised command) {verb} no counterpart in C_T(J); not used (thrust coefficient{what} of PX4's mixer, not of the propeller)",
            listing(&cts)
        ));
    }
    if !tilts.is_empty() {
        notes.push(format!(
            "{}: tilt servos are not modelled (`{model}`'s axes are fixed); not used",
            listing(&tilts)
        ));
    }
    if !unknown.is_empty() {
        notes.push(format!(
            "{}: not a rotor-geometry parameter dronegen knows; not used",
            listing(&unknown)
        ));
    }
    if let Some(count) = count.filter(|_| !beyond.is_empty()) {
        notes.push(format!(
            "{} parameter{} of motors beyond CA_ROTOR_COUNT = {} (line {}) ignored, as PX4 does",
            beyond.len(),
            if beyond.len() == 1 { "" } else { "s" },
            Num(count.value),
            count.line
        ));
    }

    *params = updated;
    Ok(notes)
}

/// `(l/2, -l/2, 0)` for a corner in units of `l/2`.
fn corner_text(corner: [f64; 2]) -> String {
    let coordinate = |c: f64| {
        if c == 0.0 {
            "0".to_string()
        } else if c == 1.0 {
            "l/2".to_string()
        } else if c == -1.0 {
            "-l/2".to_string()
        } else {
            format!("{}*l/2", Num(c))
        }
    };
    format!("({}, {}, 0)", coordinate(corner[0]), coordinate(corner[1]))
}

/// The positions of the seed quadrotor: every given coordinate the corner
/// times one `l/2 > 0`, heights 0; sets `l`, and returns a note when some
/// coordinates are missing (they move with `l`).
fn apply_square<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    corners: &[[f64; 2]],
    by_motor: &[Vec<(Field, &Px4Entry)>],
    origin: &str,
) -> Result<Option<String>, Px4Error> {
    // (motor index, coordinate, corner component or 0 for z, entry)
    let mut given = Vec::new();
    for (index, fields) in by_motor.iter().enumerate() {
        let corner = corners[layout.rotor_of_index(index)];
        for &(field, entry) in fields {
            if let Field::Position(c) = field {
                given.push((index, c, corner, entry));
            }
        }
    }
    // l/2 from the first horizontal coordinate whose corner component is not 0
    let scale = given
        .iter()
        .find(|&&(_, c, corner, _)| c < 2 && corner[c] != 0.0)
        .map(|&(index, c, corner, entry)| (entry.value / corner[c], index, entry));
    let half = scale.map_or(param(params, "l") / 2.0, |(h, _, _)| h);
    let fail = |index: usize, entry: &Px4Entry, why: String| Px4Error::NotSquare {
        origin: origin.to_string(),
        line: entry.line,
        name: entry.name.clone(),
        value: entry.value,
        model: layout.model,
        motor: index + 1,
        why: format!(
            "motor {} at {}: {why}",
            index + 1,
            corner_text(corners[layout.rotor_of_index(index)])
        ),
    };
    if let Some((h, index, entry)) = scale {
        if !(h.is_finite() && h > 0.0) {
            return Err(fail(
                index,
                entry,
                format!("it gives l/2 = {}, not positive", Num(h)),
            ));
        }
    }
    let from = scale.map_or_else(
        || format!("the current l = {}", Num(2.0 * half)),
        |(_, _, e)| format!("{} (line {})", e.name, e.line),
    );
    for &(index, c, corner, entry) in &given {
        let expected = if c < 2 { corner[c] * half } else { 0.0 };
        let tolerance = 1e-6
            * if expected != 0.0 {
                expected.abs()
            } else {
                half
            };
        if (entry.value - expected).abs() > tolerance {
            return Err(fail(
                index,
                entry,
                format!(
                    "with l/2 = {} from {from} it would be {}",
                    Num(half),
                    number(expected)
                ),
            ));
        }
    }
    if scale.is_none() {
        return Ok(None);
    }
    set(params, "l", 2.0 * half);
    let horizontal = given.iter().filter(|g| g.1 < 2).count();
    let rotors = layout.rotor_count();
    Ok((horizontal < 2 * rotors).then(|| {
        format!(
            "l = {} from {from}: {horizontal} of the {} CA_ROTOR{{i}}_PX/PY given; `{}`'s rotors all move with l",
            Num(2.0 * half),
            2 * rotors,
            layout.model
        )
    }))
}

#[cfg(test)]
mod tests;
