"""Airframe files: the rotor table of a multirotor, read and validated.

One TOML file per airframe in `codegen/airframes/` (schema in
`codegen/airframes/README.md`, the model in docs/model.md "Multirotors from
a rotor table"). `load(name)` reads `codegen/airframes/NAME.toml`,
`load_file(path)` any file; both return an `Airframe` or raise
`AirframeError`, whose message names the file, the rotor (its place in the
list, 1-based) and the field.

Conventions are PX4's (`src/modules/control_allocator/module.yaml`): body
axes FRD (x forward, y right, z down), positions in metres from the centre
of gravity, the thrust axis a unit vector (`[0, 0, -1]` pushes up), and the
turning direction seen from the side the thrust points to (from above for
an upward axis): counter-clockwise is PX4's positive `CA_ROTOR{i}_KM`.

This module knows nothing of CasADi: it returns plain Python numbers.
"""

import math
import os
import re
import tomllib
from dataclasses import dataclass

AIRFRAMES_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "airframes")

# Turning direction -> sign: +1 for counter-clockwise (PX4's positive KM), -1 for clockwise.
DIRECTIONS = {"ccw": +1, "cw": -1}
DIRECTION_WORDS = {"ccw": "counter-clockwise", "cw": "clockwise"}

# The sections of a file and the keys each must have (defaults of the
# parameters of the same names, docs/model.md "Parameters").
MASS_KEYS = ("m", "Jx", "Jy", "Jz", "Jxz")
PROPELLER_KEYS = ("D", "Jp", "CT0", "CT1", "CT2", "CQ0", "CQ1", "CQ2")
DRAG_KEYS = ("Kc",)
ROTOR_KEYS = ("number", "name", "position", "axis", "direction", "px4_motor")
TOP_KEYS = ("name", "doc", "rotor_count", "mass", "propeller", "drag", "geometry", "rotor")

# Sign rules on single defaults: the physical constraints of docs/model.md "Parameters".
POSITIVE_KEYS = ("m", "Jx", "Jy", "Jz", "D", "CT0")
NON_NEGATIVE_KEYS = ("Jp", "CQ0", "Kc")

# A thrust axis must have unit length to this tolerance (PX4 normalizes; a file states it exactly).
AXIS_NORM_TOLERANCE = 1e-9

METRES = "m"
_SCALED_UNIT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:/([1-9][0-9]*))?$")
_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


class AirframeError(ValueError):
    """An airframe file that cannot be read or breaks a rule of the schema; the message says where."""


@dataclass(frozen=True)
class PositionScale:
    """Positions in units of `parameter / divisor` (m): `r_i = (parameter / divisor) * position_i`."""

    parameter: str
    divisor: int
    default: float

    @property
    def unit(self):
        return self.parameter if self.divisor == 1 else f"{self.parameter}/{self.divisor}"


@dataclass(frozen=True)
class Rotor:
    """One row of the rotor table.

    `position` is in the file's position unit (metres, or units of the
    airframe's `PositionScale`), body FRD; `axis` the unit thrust axis in body
    axes; `direction` "cw" or "ccw" seen from the side the thrust points to;
    `px4_motor` the PX4 motor (output function "Motor N", parameters
    `CA_ROTOR{N-1}_*`) this rotor is.
    """

    number: int
    name: str
    position: tuple
    axis: tuple
    direction: str
    px4_motor: int

    @property
    def turning(self):
        """+1 counter-clockwise, -1 clockwise: the sign of PX4's `CA_ROTOR{i}_KM`.

        The rotor turns at `2*pi*n*turning` rad/s about its thrust axis, and its
        drag torque `Q` pushes the airframe with `-turning*Q*axis`.
        """
        return DIRECTIONS[self.direction]

    @property
    def direction_words(self):
        return DIRECTION_WORDS[self.direction]


@dataclass(frozen=True)
class Airframe:
    """A validated airframe file.

    `defaults` maps the parameter names of the file's `[mass]`,
    `[propeller]` and `[drag]` sections (and the scale parameter, if any) to
    their default values. `scale` is None when positions are in metres (each
    coordinate a parameter), else the `PositionScale`.
    """

    name: str
    doc: str
    path: str
    rotors: tuple
    scale: object
    defaults: dict

    @property
    def rotor_count(self):
        return len(self.rotors)

    @property
    def position_unit(self):
        return METRES if self.scale is None else self.scale.unit


def path_of(name):
    """The file of the shipped airframe `name`: `codegen/airframes/NAME.toml`."""
    return os.path.join(AIRFRAMES_DIR, f"{name}.toml")


def shipped():
    """The names of the airframe files in `codegen/airframes/`, sorted."""
    return tuple(sorted(f[: -len(".toml")] for f in os.listdir(AIRFRAMES_DIR) if f.endswith(".toml")))


def load(name):
    """The shipped airframe `name` (`codegen/airframes/NAME.toml`)."""
    return load_file(path_of(name))


def load_file(path):
    """Read and validate the airframe file at `path`."""
    where = _display(path)
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except FileNotFoundError:
        raise AirframeError(f"{where}: no such airframe file") from None
    except tomllib.TOMLDecodeError as err:
        raise AirframeError(f"{where}: not valid TOML: {err}") from None
    return parse(data, path)


def parse(data, path):
    """An `Airframe` from the TOML tables `data` of the file at `path` (used for messages and the name check)."""
    where = _display(path)
    _no_unknown(data, TOP_KEYS, where, "the file")
    name = _string(data, "name", where)
    stem = os.path.splitext(os.path.basename(path))[0]
    if name != stem:
        raise AirframeError(f"{where}: field 'name': {name!r} differs from the file name {stem!r}")
    if not _NAME.match(name):
        raise AirframeError(f"{where}: field 'name': {name!r} is not a snake-case identifier")
    doc = _string(data, "doc", where)
    count = _integer(data, "rotor_count", where, minimum=1)

    defaults = {}
    for section, keys in (("mass", MASS_KEYS), ("propeller", PROPELLER_KEYS), ("drag", DRAG_KEYS)):
        table = _table(data, section, where)
        _no_unknown(table, keys, where, f"section [{section}]")
        for key in keys:
            defaults[key] = _number(table, key, f"{where}: [{section}]")
    _check_signs(defaults, where)

    scale = _geometry(_table(data, "geometry", where), where)
    if scale is not None:
        defaults[scale.parameter] = scale.default

    rows = data.get("rotor")
    if rows is None:
        raise AirframeError(f"{where}: missing the rotor table ([[rotor]], one per rotor)")
    if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        raise AirframeError(f"{where}: 'rotor' must be an array of tables ([[rotor]])")
    if len(rows) != count:
        raise AirframeError(f"{where}: rotor_count = {count} but the file lists {len(rows)} rotors ([[rotor]])")
    rotors = tuple(_rotor(row, index + 1, count, where) for index, row in enumerate(rows))
    motors = {}
    for rotor in rotors:
        if rotor.px4_motor in motors:
            raise AirframeError(
                f"{where}: rotor {rotor.number}: field 'px4_motor': motor {rotor.px4_motor} is already"
                f" rotor {motors[rotor.px4_motor]}'s (each PX4 motor number once)"
            )
        motors[rotor.px4_motor] = rotor.number
    return Airframe(name, doc, path, rotors, scale, defaults)


def _geometry(table, where):
    unit = _string(table, "position_unit", f"{where}: [geometry]")
    if unit == METRES:
        _no_unknown(table, ("position_unit",), where, "section [geometry]")
        return None
    match = _SCALED_UNIT.match(unit)
    if not match:
        raise AirframeError(
            f"{where}: [geometry]: field 'position_unit': {unit!r} is neither \"m\" nor a parameter"
            " name, optionally divided by a positive integer (\"l/2\")"
        )
    parameter, divisor = match.group(1), int(match.group(2) or 1)
    _no_unknown(table, ("position_unit", parameter), where, "section [geometry]")
    default = _number(table, parameter, f"{where}: [geometry]")
    if not default > 0:
        raise AirframeError(f"{where}: [geometry]: field '{parameter}': {default!r} must be > 0 (the position unit)")
    return PositionScale(parameter, divisor, default)


def _rotor(row, index, count, where):
    at = f"{where}: rotor {index}"
    _no_unknown(row, ROTOR_KEYS, at, "the rotor")
    number = _integer(row, "number", at, minimum=1)
    if number != index:
        raise AirframeError(f"{at}: field 'number': {number}, but rotors are listed in order, so this one is {index}")
    name = _string(row, "name", at)
    position = _vector3(row, "position", at)
    axis = _vector3(row, "axis", at)
    norm = math.sqrt(sum(c * c for c in axis))
    if norm == 0.0:
        raise AirframeError(f"{at}: field 'axis': the zero vector has no direction")
    if abs(norm - 1.0) > AXIS_NORM_TOLERANCE:
        raise AirframeError(f"{at}: field 'axis': {list(axis)} has length {norm!r}, not 1 (write the unit vector)")
    direction = _string(row, "direction", at)
    if direction not in DIRECTIONS:
        raise AirframeError(
            f"{at}: field 'direction': unknown turning direction {direction!r}; give \"cw\" (clockwise) or"
            " \"ccw\" (counter-clockwise, PX4's positive KM)"
        )
    motor = _integer(row, "px4_motor", at, minimum=1)
    if motor > count:
        raise AirframeError(f"{at}: field 'px4_motor': {motor} is beyond the {count} rotors of the file")
    return Rotor(number, name, position, axis, direction, motor)


def _check_signs(defaults, where):
    for key in POSITIVE_KEYS:
        if not defaults[key] > 0:
            raise AirframeError(f"{where}: field '{key}': {defaults[key]!r} must be > 0")
    for key in NON_NEGATIVE_KEYS:
        if not defaults[key] >= 0:
            raise AirframeError(f"{where}: field '{key}': {defaults[key]!r} must be >= 0")
    if not defaults["Jx"] * defaults["Jz"] > defaults["Jxz"] ** 2:
        raise AirframeError(f"{where}: [mass]: Jx*Jz > Jxz^2 fails: the inertia matrix is not positive definite")


# Field readers -------------------------------------------------------------

def _display(path):
    """`path` relative to the repository when inside it, for messages."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    full = os.path.abspath(path)
    return os.path.relpath(full, root) if full.startswith(root + os.sep) else str(path)


def _no_unknown(table, known, where, what):
    unknown = sorted(set(table) - set(known))
    if unknown:
        raise AirframeError(f"{where}: unknown field {unknown[0]!r} in {what} (known: {', '.join(known)})")


def _get(table, key, where):
    if key not in table:
        raise AirframeError(f"{where}: missing field '{key}'")
    return table[key]


def _table(data, key, where):
    value = _get(data, key, where)
    if not isinstance(value, dict):
        raise AirframeError(f"{where}: '{key}' must be a table ([{key}])")
    return value


def _string(table, key, where):
    value = _get(table, key, where)
    if not isinstance(value, str) or not value.strip():
        raise AirframeError(f"{where}: field '{key}': {value!r} is not a non-empty string")
    return value


def _integer(table, key, where, minimum):
    value = _get(table, key, where)
    if isinstance(value, bool) or not isinstance(value, int):
        raise AirframeError(f"{where}: field '{key}': {value!r} is not an integer")
    if value < minimum:
        raise AirframeError(f"{where}: field '{key}': {value} is below {minimum}")
    return value


def _finite(value, key, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise AirframeError(f"{where}: field '{key}': {value!r} is not a number")
    if not math.isfinite(value):
        raise AirframeError(f"{where}: field '{key}': {value!r} is not finite")
    return float(value)


def _number(table, key, where):
    return _finite(_get(table, key, where), key, where)


def _vector3(table, key, where):
    value = _get(table, key, where)
    if not isinstance(value, list):
        raise AirframeError(f"{where}: field '{key}': {value!r} is not an array of 3 numbers")
    if len(value) != 3:
        raise AirframeError(f"{where}: field '{key}': {len(value)} components, not 3 (x, y, z)")
    return tuple(_finite(c, f"{key}[{i}]", where) for i, c in enumerate(value))
