//! The positions of the seed quadrotor, whose rotors are the corners of a
//! square of side `l` at height 0: the file's coordinates must be the
//! corners times one `l/2 > 0`, which sets `l`.

use super::motors::{Field, Motor, Motors};
use crate::px4::error::{HalfSideFrom, OffSquare, Px4Error};
use crate::px4::layout::Px4Layout;
use crate::px4::model_params::{param, set};
use crate::px4::params::Px4Entry;
use drone_dynamics::{Num, ParameterSet};

/// How far (relative to the coordinate, or to `l/2` for a coordinate 0) a
/// coordinate may be from its corner.
const TOLERANCE: f64 = 1e-6;

/// One coordinate the file gives.
#[derive(Clone, Copy)]
struct Given<'m, 'p> {
    /// Its motor.
    motor: &'m Motor<'p>,
    /// The coordinate: 0, 1, 2 for x, y, z.
    axis: usize,
    /// The motor's corner, in units of `l/2`.
    corner: [f64; 2],
    /// The entry.
    entry: &'p Px4Entry,
}

impl Given<'_, '_> {
    /// Whether it is `x` or `y`, which the side scales.
    fn horizontal(&self) -> bool {
        self.axis < 2
    }
}

/// Checks every coordinate given against the square of one `l/2 > 0`, the
/// first horizontal coordinate whose corner component is not 0 setting
/// `l/2`; sets `l`, and returns a note when some of the coordinates are
/// missing (they move with `l`).
pub fn apply_square<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    corners: &[[f64; 2]],
    motors: &Motors,
) -> Result<Option<String>, Px4Error> {
    let given: Vec<Given> = motors
        .motors
        .iter()
        .flat_map(|motor| {
            motor
                .fields
                .iter()
                .filter_map(move |&(field, entry)| match field {
                    Field::Position(axis) => Some(Given {
                        motor,
                        axis,
                        corner: corners[motor.rotor],
                        entry,
                    }),
                    _ => None,
                })
        })
        .collect();
    let fail = |g: &Given, reason: OffSquare| Px4Error::NotSquare {
        origin: motors.origin.to_string(),
        line: g.entry.line,
        name: g.entry.name.clone(),
        value: g.entry.value,
        model: layout.model,
        motor: g.motor.number(),
        corner: g.corner,
        reason: Box::new(reason),
    };
    let scale = given
        .iter()
        .find(|g| g.horizontal() && g.corner[g.axis] != 0.0)
        .map(|g| (g.entry.value / g.corner[g.axis], g));
    if let Some((half, g)) = scale {
        if !(half.is_finite() && half > 0.0) {
            return Err(fail(g, OffSquare::HalfSide { half }));
        }
    }
    let half = scale.map_or(param(params, "l") / 2.0, |(half, _)| half);
    let from = scale.map_or(HalfSideFrom::Current { l: 2.0 * half }, |(_, g)| {
        HalfSideFrom::Entry {
            name: g.entry.name.clone(),
            line: g.entry.line,
        }
    });
    for g in &given {
        let expected = if g.horizontal() {
            g.corner[g.axis] * half
        } else {
            0.0
        };
        let tolerance = TOLERANCE
            * if expected != 0.0 {
                expected.abs()
            } else {
                half
            };
        if (g.entry.value - expected).abs() > tolerance {
            return Err(fail(
                g,
                OffSquare::Coordinate {
                    half,
                    from: from.clone(),
                    expected,
                },
            ));
        }
    }
    if scale.is_none() {
        return Ok(None);
    }
    set(params, "l", 2.0 * half);
    let horizontal = given.iter().filter(|g| g.horizontal()).count();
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
