//! PX4's control-allocation parameters applied onto a model's parameters:
//! one function per rule, [`apply`] their composition.

mod axis;
mod motors;
mod positions;
mod square;
mod torque;
mod unused;

use super::error::Px4Error;
use super::layout::Px4Layout;
use super::params::Px4Params;
use drone_dynamics::ParameterSet;

/// Applies the rotor geometry and torque ratio of `px4` to `params`, the
/// parameters of `layout`'s model; returns notes (one line each) on what
/// was not mapped and why. The caller validates `params` afterwards. The
/// rules, checked in this order:
///
/// - `CA_ROTOR_COUNT`, if given, must be the model's rotor count;
///   `CA_ROTOR{i}_*` of a motor beyond it are ignored (as PX4 does; a
///   ground-station dump has every instance), but without it they are an
///   error. `CA_ROTOR{i}_*` is PX4 motor `i + 1`: our rotor with that PX4
///   motor number.
/// - `CA_ROTOR{i}_AX/AY/AZ` must give the model's axis (after
///   normalisation, 1e-6 per component; components not given are PX4's
///   defaults `0, 0, -1`): the axes are not parameters.
/// - `CA_ROTOR{i}_KM`: its sign must be the model's turning direction for
///   that motor, all `|KM|` equal (1e-9 relative; one propeller) and not 0;
///   `|KM|` sets `CQ0 = |KM| CT0 / D` (noted; `CQ1`, `CQ2` unchanged), to
///   the last bit the `CQ0` whose `D CQ0 / CT0` is `|KM|` when there is one.
/// - `CA_ROTOR{i}_PX/PY/PZ` set the position of the motor's rotor:
///   `x{k}, y{k}, z{k}`, or for the square
///   ([`Positions::Square`](super::layout::Positions)) `l`, when every
///   given coordinate is its corner times one `l/2 > 0` (1e-6 relative) and
///   every height 0. Positions not given keep their values (for the square:
///   they move with `l`, noted).
/// - `CA_ROTOR{i}_CT` (thrust per normalised command), a non-zero
///   `CA_ROTOR{i}_TILT` and unknown `CA_ROTOR*` names are noted, not used;
///   every other parameter is ignored.
///
/// # Errors
///
/// The first rule broken ([`Px4Error::NotACount`],
/// [`Px4Error::RotorCount`], [`Px4Error::NoSuchMotor`],
/// [`Px4Error::Axis`], [`Px4Error::ZeroKm`], [`Px4Error::Turning`],
/// [`Px4Error::KmDiffers`], [`Px4Error::NotSquare`]), naming the file,
/// line and parameter; `params` is then unchanged.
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
    let count = motors::rotor_count(layout, px4)?;
    let motors = motors::by_motor(layout, px4, count)?;
    axis::check_axes(layout, &motors)?;
    let mut updated = *params;
    let notes = [
        torque::apply_km(&mut updated, layout, &motors)?,
        positions::apply_positions(&mut updated, layout, &motors)?,
        unused::ct_note(&motors),
        unused::tilt_note(layout, &motors),
        unused::unknown_note(&motors),
        unused::beyond_note(&motors),
    ];
    *params = updated;
    Ok(notes.into_iter().flatten().collect())
}
