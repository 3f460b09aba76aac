"""The vectors of the model: states, inputs and parameters, one row per entry.

The one place for the vectors of the model (docs/model.md "State" and
"Parameters"). Each entry is one `Entry` row with all its facts: its label
(which becomes an identifier in the generated code), SI unit, one-line doc,
default (parameters), the constraint its value obeys, and the range tests
sample it from. The IR carries all of it, and the typed layer of the
generated crate is generated from it (`validate` enforces the constraints).
Every other module indexes these vectors through the names defined here.

A multirotor's rotor speeds and parameters are built from its airframe file
(`codegen/airframes/NAME.toml`, `airframe.load`): one speed per rotor of the
table (`rotor_speed_vector`), and the parameter rows below with the file's
defaults and its geometry, the scale parameter `l` of the quadrotor or the
coordinates of every rotor (`parameter_vector`). The quadrotor's vectors
are those of `quadrotor.toml`.

The sampling ranges of the parameters are chosen so that every point of
their box is a valid airframe: `D <= 0.3 < 0.31 <= l` for the quadrotor and
`D` below the closest distance of two rotors in one plane for a table of
positions (no overlapping rotor discs, `_diameter_entry`), and
`|Jxz| <= 9e-4 < 1e-3 <= Jx, Jz` (inertia positive definite), so tests draw
each entry independently.
"""

import math
from collections import namedtuple

import airframe
from ir import FREE, NON_NEGATIVE, POSITIVE, Entry, Vector, between, log_uniform, uniform

# Body attitude sampled away from gimbal lock: |theta| <= pi/2 - 0.2, so
# |cos(theta)| >= sin(0.2), about 0.2.
_THETA_SAMPLE = math.pi / 2 - 0.2

# docs/model.md "State": the order is fixed.
STATE_ENTRIES = (
    Entry("p_n", "m", "North position (m), NED.", constraint=FREE, sample=uniform(-100, 100)),
    Entry("p_e", "m", "East position (m), NED.", constraint=FREE, sample=uniform(-100, 100)),
    Entry("p_d", "m", "Down position (m), NED: altitude is `-p_d`.", constraint=FREE, sample=uniform(-100, 100)),
    Entry("phi", "rad", "Roll angle `phi` (rad).", constraint=FREE, sample=uniform(-math.pi, math.pi)),
    Entry(
        "theta", "rad", "Pitch angle `theta` (rad); the Euler kinematics are singular at `+-pi/2`.",
        constraint=FREE, sample=uniform(-_THETA_SAMPLE, _THETA_SAMPLE),
    ),
    Entry("psi", "rad", "Yaw angle `psi` (rad).", constraint=FREE, sample=uniform(-math.pi, math.pi)),
    Entry("u", "m/s", "Body x velocity `u` (m/s).", constraint=FREE, sample=uniform(-10, 10)),
    Entry("v", "m/s", "Body y velocity `v` (m/s).", constraint=FREE, sample=uniform(-10, 10)),
    Entry("w", "m/s", "Body z velocity `w` (m/s), positive down.", constraint=FREE, sample=uniform(-10, 10)),
    Entry("p", "rad/s", "Roll rate `p` (rad/s).", constraint=FREE, sample=uniform(-5, 5)),
    Entry("q", "rad/s", "Pitch rate `q` (rad/s).", constraint=FREE, sample=uniform(-5, 5)),
    Entry("r", "rad/s", "Yaw rate `r` (rad/s).", constraint=FREE, sample=uniform(-5, 5)),
)
_STATE = {e.label: e for e in STATE_ENTRIES}


# Model `rigid_body`: force and moment input.
WRENCH_ENTRIES = (
    Entry("X", "N", "Force along body x (N).", constraint=FREE, sample=uniform(-50, 50)),
    Entry("Y", "N", "Force along body y (N).", constraint=FREE, sample=uniform(-50, 50)),
    Entry("Z", "N", "Force along body z (N), positive down.", constraint=FREE, sample=uniform(-50, 50)),
    Entry("L", "N m", "Rolling moment (N m).", constraint=FREE, sample=uniform(-5, 5)),
    Entry("M", "N m", "Pitching moment (N m).", constraint=FREE, sample=uniform(-5, 5)),
    Entry("N", "N m", "Yawing moment (N m).", constraint=FREE, sample=uniform(-5, 5)),
)

# docs/model.md "Parameters": the rows of every multirotor's parameter
# vector, in array order, the geometry row `l` standing for the airframe's
# geometry (`parameter_entries`). Defaults come from the airframe file
# (`codegen/airframes/*.toml`), except those of the environment, `g` and
# `rho`, stated here.
_PARAMETER_ROWS = (
    Entry("m", "kg", "Mass `m` (kg).", constraint=POSITIVE, sample=log_uniform(0.1, 100)),
    Entry(
        "g", "m/s^2", "Gravity `g` (m/s^2), acting along +z of NED.",
        default=9.81, constraint=POSITIVE, sample=uniform(1, 25),
    ),
    Entry(
        "Jx", "kg m^2", "Moment of inertia about body x, `Jx` (kg m^2), rotors included as mass.",
        constraint=POSITIVE, sample=log_uniform(1e-3, 1),
    ),
    Entry(
        "Jy", "kg m^2", "Moment of inertia about body y, `Jy` (kg m^2).",
        constraint=POSITIVE, sample=log_uniform(1e-3, 1),
    ),
    Entry(
        "Jz", "kg m^2", "Moment of inertia about body z, `Jz` (kg m^2).",
        constraint=POSITIVE, sample=log_uniform(1e-3, 1),
    ),
    Entry(
        "Jxz", "kg m^2",
        "Product of inertia `Jxz` (kg m^2); `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`, positive definite.",
        constraint=FREE, sample=uniform(-9e-4, 9e-4),
    ),
    Entry(
        "Jp", "kg m^2", "Spin inertia of one rotor (propeller and motor bell), `Jp` (kg m^2).",
        constraint=NON_NEGATIVE, sample=uniform(0, 1e-3),
    ),
    Entry(
        "l", "m", "Side of the rotor square, `l` (m); rotors sit at `(+-l/2, +-l/2, 0)`.",
        constraint=POSITIVE, sample=uniform(0.31, 1.5),
    ),
    Entry("D", "m", "Propeller diameter `D` (m).", constraint=POSITIVE, sample=uniform(0.05, 0.3)),
    Entry("rho", "kg/m^3", "Air density `rho` (kg/m^3).", default=1.225, constraint=POSITIVE, sample=uniform(0.3, 1.5)),
    Entry(
        "CT0", "-", "Static thrust coefficient `CT0` of `C_T(J) = CT0 + CT1 J + CT2 J^2`.",
        constraint=POSITIVE, sample=uniform(0.05, 0.2),
    ),
    Entry(
        "CT1", "-", "Linear thrust coefficient `CT1` (usually negative: thrust drops with inflow).",
        constraint=FREE, sample=uniform(-0.2, 0.05),
    ),
    Entry("CT2", "-", "Quadratic thrust coefficient `CT2`.", constraint=FREE, sample=uniform(-0.2, 0.2)),
    Entry(
        "CQ0", "-", "Static torque coefficient `CQ0` of `C_Q(J) = CQ0 + CQ1 J + CQ2 J^2`.",
        constraint=NON_NEGATIVE, sample=uniform(0.001, 0.02),
    ),
    Entry("CQ1", "-", "Linear torque coefficient `CQ1`.", constraint=FREE, sample=uniform(-0.02, 0.02)),
    Entry("CQ2", "-", "Quadratic torque coefficient `CQ2`.", constraint=FREE, sample=uniform(-0.02, 0.02)),
    Entry(
        "Kc", "s/m", "Lumped drag constant `Kc` (s/m) of `F_A = -rho CT0 D^4 sum(n_i^2) Kc V^b`.",
        constraint=NON_NEGATIVE, sample=uniform(0, 0.5),
    ),
)

_ROW = {e.label: e for e in _PARAMETER_ROWS}

# Half-width (m) of the sampling range of a rotor coordinate around its default.
POSITION_SAMPLE_HALF_WIDTH = 0.01


def _position_entries(af):
    """`x_i, y_i, z_i` of every rotor of `af` (m, body FRD), defaults from the file.

    Each coordinate is sampled within `POSITION_SAMPLE_HALF_WIDTH` of its default.
    """
    entries = []
    for rotor in af.rotors:
        for axis, value in zip("xyz", rotor.position):
            px4 = f"CA_ROTOR{rotor.px4_motor - 1}_P{axis.upper()}"
            entries.append(Entry(
                f"{axis}{rotor.number}", "m",
                f"Position of rotor {rotor.number} ({rotor.name}) along body {axis}, `{axis}{rotor.number}` (m),"
                f" from the c.g.; PX4 `{px4}`.",
                default=value, constraint=FREE,
                sample=uniform(round(value - POSITION_SAMPLE_HALF_WIDTH, 9), round(value + POSITION_SAMPLE_HALF_WIDTH, 9)),
            ))
    return tuple(entries)


def _diameter_entry(af):
    """`D` of an airframe with rotor positions in metres: sampled below the closest distance of two rotors in one plane.

    Two rotors whose default `z` is the same turn in one plane, and their
    discs must not overlap anywhere in the sampling box: `D` is sampled up to
    90 % of the closest such distance, less what the position ranges can
    take off it (at most 0.3 m, the quadrotor's bound). Coaxial rotors turn in
    different planes.
    """
    closest = math.inf
    for i, a in enumerate(af.rotors):
        for b in af.rotors[i + 1:]:
            if a.position[2] == b.position[2]:
                closest = min(closest, math.dist(a.position[:2], b.position[:2]))
    low, high = _ROW["D"].sample["uniform"]
    high = min(high, math.floor(900 * (closest - 2 * math.sqrt(2) * POSITION_SAMPLE_HALF_WIDTH)) / 1000)
    if not high > low:
        raise ValueError(f"{af.path}: rotors {closest} m apart in one plane: no propeller diameter fits")
    return _ROW["D"]._replace(sample=uniform(low, high))


def parameter_entries(af):
    """The parameter vector's entries of the airframe `af` (an `airframe.Airframe`), in order.

    `m, g, Jx, Jy, Jz, Jxz, Jp`, then the geometry (the scale parameter, `l`
    for the quadrotor, or every rotor's `x_i, y_i, z_i`), then
    `D, rho, CT0, CT1, CT2, CQ0, CQ1, CQ2, Kc`; defaults from the file.
    """
    entries = []
    for row in _PARAMETER_ROWS:
        if row.label == "l":
            if af.scale is None:
                entries.extend(_position_entries(af))
                continue
            if af.scale.parameter not in GEOMETRY_PHRASES:
                raise ValueError(
                    f"{af.path}: [geometry]: position_unit {af.scale.unit!r}: no parameter row"
                    f" '{af.scale.parameter}' in codegen/params.py (known: {', '.join(GEOMETRY_PHRASES)})"
                )
            entries.append(_ROW[af.scale.parameter]._replace(default=af.scale.default))
        elif row.label == "D" and af.scale is None:
            entries.append(_diameter_entry(af)._replace(default=af.defaults["D"]))
        elif row.default is None:
            entries.append(row._replace(default=af.defaults[row.label]))
        else:
            entries.append(row)
    return tuple(entries)


# What the parameter vector's doc calls each geometry row.
GEOMETRY_PHRASES = {"l": "rotor square side"}


def _rotor_entry(rotor):
    return Entry(
        f"n{rotor.number}", "rev/s",
        f"Speed of rotor {rotor.number}, {rotor.name}, {rotor.direction_words} seen from above (rev/s, >= 0).",
        constraint=NON_NEGATIVE, sample=uniform(0, 150),
    )


def rotor_speed_entries(af):
    """The rotor speeds `n1 ... nN` of the airframe `af`, one per row of its rotor table."""
    return tuple(_rotor_entry(rotor) for rotor in af.rotors)


def _and(items):
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def rotor_speed_vector(af):
    """The per-call input `rotor` of the airframe `af`: its speeds, where each rotor sits and which turn clockwise."""
    entries = rotor_speed_entries(af)
    where = ", ".join(f"{r.number} {r.name}" for r in af.rotors)
    clockwise = [str(r.number) for r in af.rotors if r.direction == "cw"]
    verb = "turns" if len(clockwise) == 1 else "turn"
    return _per_call(
        "rotor",
        _vector_doc("rotor speeds", entries)
        + f" (rev/s, non-negative): {where}; {_and(clockwise)} {verb} clockwise seen from above",
        entries,
    )


def parameter_vector(af):
    """The parameter vector `params` of the airframe `af` (docs/model.md "Parameters")."""
    entries = parameter_entries(af)
    geometry = "rotor positions (m, body axes)" if af.scale is None else GEOMETRY_PHRASES[af.scale.parameter]
    return Vector(
        "params",
        _vector_doc("airframe parameters", entries)
        + f": mass, gravity, inertia, rotor inertia, {geometry}, propeller diameter,"
        " air density, thrust and torque coefficients, drag constant (docs/model.md parameter table)",
        "parameter", entries,
    )


def params_view(af):
    """The named view of `af`'s parameter vector: `params_view(af)(*casadi.vertsplit(params))`."""
    return namedtuple(f"{af.name.title().replace('_', '')}Params", [e.label for e in parameter_entries(af)])


# The seed's quadrotor, `codegen/airframes/quadrotor.toml`.
QUADROTOR_AIRFRAME = airframe.load("quadrotor")
PARAMETER_ENTRIES = parameter_entries(QUADROTOR_AIRFRAME)
ROTOR_SPEED_ENTRIES = rotor_speed_entries(QUADROTOR_AIRFRAME)
_PARAMETER = {e.label: e for e in PARAMETER_ENTRIES}

# The mass properties, the first six parameters: the `rigid_body` model's set.
RIGID_BODY_PARAM_NAMES = ("m", "g", "Jx", "Jy", "Jz", "Jxz")
QUADROTOR_PARAM_NAMES = tuple(e.label for e in PARAMETER_ENTRIES)
assert QUADROTOR_PARAM_NAMES[: len(RIGID_BODY_PARAM_NAMES)] == RIGID_BODY_PARAM_NAMES

# The default airframe, by name.
DEFAULT_AIRFRAME = {e.label: e.default for e in PARAMETER_ENTRIES}

# Model `quadrotor_quat` (docs/model.md "Quaternion model `quadrotor_quat`"): the attitude as a
# unit quaternion `[q_w, q_x, q_y, q_z]` in place of the Euler angles, scalar
# first, rotating body vectors into NED; position, velocity and rates as in
# the 12-state models.
QUATERNION_ENTRIES = tuple(
    Entry(label, "-", doc, constraint=between(-1, 1), sample=uniform(-1, 1))
    for label, doc in (
        ("q_w", "Quaternion scalar part `q_w` (-), `cos(angle/2)` of the body-to-NED rotation; `|q| = 1`."),
        ("q_x", "Quaternion vector part `q_x` (-), `sin(angle/2)` times the x component of the rotation axis."),
        ("q_y", "Quaternion vector part `q_y` (-), `sin(angle/2)` times the y component of the rotation axis."),
        ("q_z", "Quaternion vector part `q_z` (-), `sin(angle/2)` times the z component of the rotation axis."),
    )
)

# Named views of a parameter vector: `QuadrotorParams(*casadi.vertsplit(params))`.
RigidBodyParams = namedtuple("RigidBodyParams", RIGID_BODY_PARAM_NAMES)
QuadrotorParams = namedtuple("QuadrotorParams", QUADROTOR_PARAM_NAMES)


def default_quadrotor_params():
    """The default airframe as a list in `QUADROTOR_PARAM_NAMES` order."""
    return [DEFAULT_AIRFRAME[name] for name in QUADROTOR_PARAM_NAMES]


def _labels(entries):
    return tuple(e.label for e in entries)


def _vector_doc(text, entries):
    return f"{text} `[{', '.join(_labels(entries))}]`"


def _per_call(name, doc, entries):
    return Vector(name, doc, "per_call", tuple(entries))


def _state_entries(*labels):
    return tuple(_STATE[label] for label in labels)




# The vectors of the models, as the IR declares them (`ir.Vector`). `kind` is
# "per_call" for what changes on every call and "parameter" for what a model
# value holds fixed (the generated code prepares parameter-only work once).
STATE = _per_call(
    "state",
    _vector_doc("state", STATE_ENTRIES)
    + ": NED position (m), Z-Y-X Euler angles (rad), body velocity (m/s), body rates (rad/s)",
    STATE_ENTRIES,
)
ROTOR_SPEEDS = rotor_speed_vector(QUADROTOR_AIRFRAME)
WRENCH = _per_call(
    "wrench",
    _vector_doc("body-axis force", WRENCH_ENTRIES[:3])
    + " (N) and moment "
    + _vector_doc("", WRENCH_ENTRIES[3:]).strip()
    + " (N m) from propulsion and controls, gravity excluded",
    WRENCH_ENTRIES,
)
QUADROTOR_PARAMETERS = parameter_vector(QUADROTOR_AIRFRAME)
RIGID_BODY_PARAMETERS = Vector(
    "params",
    _vector_doc("parameters", PARAMETER_ENTRIES[: len(RIGID_BODY_PARAM_NAMES)])
    + ": mass (kg), gravity (m/s^2), moments and product of inertia (kg m^2)",
    "parameter", tuple(_PARAMETER[name] for name in RIGID_BODY_PARAM_NAMES),
)
EULER = _per_call(
    "euler", _vector_doc("Z-Y-X Euler angles", _state_entries("phi", "theta", "psi")) + " (rad): roll, pitch, yaw",
    _state_entries("phi", "theta", "psi"),
)
VELOCITY_BODY = _per_call(
    "velocity_body", _vector_doc("body-axis velocity `V^b` =", _state_entries("u", "v", "w")) + " (m/s)",
    _state_entries("u", "v", "w"),
)
VELOCITY_NED_ENTRIES = (
    Entry("V_N", "m/s", "North velocity (m/s).", constraint=FREE, sample=uniform(-10, 10)),
    Entry("V_E", "m/s", "East velocity (m/s).", constraint=FREE, sample=uniform(-10, 10)),
    Entry("V_D", "m/s", "Down velocity (m/s), positive descending.", constraint=FREE, sample=uniform(-10, 10)),
)
VELOCITY_NED = _per_call(
    "velocity_ned", _vector_doc("ground velocity `V^E` in NED earth axes =", VELOCITY_NED_ENTRIES) + " (m/s)",
    VELOCITY_NED_ENTRIES,
)
RATES = _per_call(
    "rates", _vector_doc("body rates `omega` =", _state_entries("p", "q", "r")) + " (rad/s)",
    _state_entries("p", "q", "r"),
)
MASS_GRAVITY = _per_call(
    "mass_gravity", "`[m, g]`: mass (kg) and gravitational acceleration (m/s^2)",
    (_PARAMETER["m"], _PARAMETER["g"]),
)
QUAT_STATE_ENTRIES = STATE_ENTRIES[0:3] + QUATERNION_ENTRIES + STATE_ENTRIES[6:12]
QUAT_STATE = _per_call(
    "state",
    _vector_doc("state", QUAT_STATE_ENTRIES)
    + ": NED position (m), unit quaternion rotating body vectors into NED (-),"
    " body velocity (m/s), body rates (rad/s)",
    QUAT_STATE_ENTRIES,
)
QUATERNION = _per_call(
    "quaternion",
    _vector_doc("attitude quaternion", QUATERNION_ENTRIES)
    + " (-): scalar first, Hamilton product, rotating body vectors into NED"
    " (`[0, v^E] = q (x) [0, v^b] (x) q*`)",
    QUATERNION_ENTRIES,
)
# The building blocks are stateless functions: every input is passed per call.
BLOCK_PARAMETERS = QUADROTOR_PARAMETERS._replace(kind="per_call")

# Label tuples the derivation indexes by.
EULER_LABELS = EULER.labels
RATES_LABELS = RATES.labels
ROTOR_SPEED_LABELS = ROTOR_SPEEDS.labels
VELOCITY_BODY_LABELS = VELOCITY_BODY.labels
VELOCITY_NED_LABELS = VELOCITY_NED.labels
QUATERNION_LABELS = QUATERNION.labels
