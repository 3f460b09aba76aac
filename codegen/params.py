"""The vectors of the model: states, inputs and parameters, one row per entry.

The one place for the vectors of the model (docs/model.md "State" and
"Parameters"). Each entry is one `Entry` row with all its facts: its label
(which becomes an identifier in the generated code), SI unit, one-line doc,
default (parameters), the constraint its value obeys, and the range tests
sample it from. The IR carries all of it, and the typed layer of the
generated crate is generated from it (`validate` enforces the constraints).
Every other module indexes these vectors through the names defined here.

The sampling ranges of the parameters are chosen so that every point of
their box is a valid airframe: `D <= 0.3 < 0.31 <= l` (no overlapping
rotor discs) and `|Jxz| <= 9e-4 < 1e-3 <= Jx, Jz` (inertia positive
definite), so tests draw each entry independently.
"""

import math
from collections import namedtuple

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


def _rotor(index, corner, spin):
    return Entry(
        f"n{index}", "rev/s", f"Speed of rotor {index}, {corner}, {spin} seen from above (rev/s, >= 0).",
        constraint=NON_NEGATIVE, sample=uniform(0, 150),
    )


ROTOR_SPEED_ENTRIES = (
    _rotor(1, "front-right", "clockwise"),
    _rotor(2, "rear-right", "counter-clockwise"),
    _rotor(3, "rear-left", "clockwise"),
    _rotor(4, "front-left", "counter-clockwise"),
)

# Model `rigid_body`: force and moment input.
WRENCH_ENTRIES = (
    Entry("X", "N", "Force along body x (N).", constraint=FREE, sample=uniform(-50, 50)),
    Entry("Y", "N", "Force along body y (N).", constraint=FREE, sample=uniform(-50, 50)),
    Entry("Z", "N", "Force along body z (N), positive down.", constraint=FREE, sample=uniform(-50, 50)),
    Entry("L", "N m", "Rolling moment (N m).", constraint=FREE, sample=uniform(-5, 5)),
    Entry("M", "N m", "Pitching moment (N m).", constraint=FREE, sample=uniform(-5, 5)),
    Entry("N", "N m", "Yawing moment (N m).", constraint=FREE, sample=uniform(-5, 5)),
)

# docs/model.md "Parameters": the table, in array order; `default` is the
# column "default airframe".
PARAMETER_ENTRIES = (
    Entry("m", "kg", "Mass `m` (kg).", default=1.2, constraint=POSITIVE, sample=log_uniform(0.1, 100)),
    Entry(
        "g", "m/s^2", "Gravity `g` (m/s^2), acting along +z of NED.",
        default=9.81, constraint=POSITIVE, sample=uniform(1, 25),
    ),
    Entry(
        "Jx", "kg m^2", "Moment of inertia about body x, `Jx` (kg m^2), rotors included as mass.",
        default=0.0123, constraint=POSITIVE, sample=log_uniform(1e-3, 1),
    ),
    Entry(
        "Jy", "kg m^2", "Moment of inertia about body y, `Jy` (kg m^2).",
        default=0.0123, constraint=POSITIVE, sample=log_uniform(1e-3, 1),
    ),
    Entry(
        "Jz", "kg m^2", "Moment of inertia about body z, `Jz` (kg m^2).",
        default=0.0224, constraint=POSITIVE, sample=log_uniform(1e-3, 1),
    ),
    Entry(
        "Jxz", "kg m^2",
        "Product of inertia `Jxz` (kg m^2); `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`, positive definite.",
        default=0.0, constraint=FREE, sample=uniform(-9e-4, 9e-4),
    ),
    Entry(
        "Jp", "kg m^2", "Spin inertia of one rotor (propeller and motor bell), `Jp` (kg m^2).",
        default=6.0e-5, constraint=NON_NEGATIVE, sample=uniform(0, 1e-3),
    ),
    Entry(
        "l", "m", "Side of the rotor square, `l` (m); rotors sit at `(+-l/2, +-l/2, 0)`.",
        default=0.32, constraint=POSITIVE, sample=uniform(0.31, 1.5),
    ),
    Entry("D", "m", "Propeller diameter `D` (m).", default=0.254, constraint=POSITIVE, sample=uniform(0.05, 0.3)),
    Entry("rho", "kg/m^3", "Air density `rho` (kg/m^3).", default=1.225, constraint=POSITIVE, sample=uniform(0.3, 1.5)),
    Entry(
        "CT0", "-", "Static thrust coefficient `CT0` of `C_T(J) = CT0 + CT1 J + CT2 J^2`.",
        default=0.11, constraint=POSITIVE, sample=uniform(0.05, 0.2),
    ),
    Entry(
        "CT1", "-", "Linear thrust coefficient `CT1` (usually negative: thrust drops with inflow).",
        default=0.0, constraint=FREE, sample=uniform(-0.2, 0.05),
    ),
    Entry("CT2", "-", "Quadratic thrust coefficient `CT2`.", default=0.0, constraint=FREE, sample=uniform(-0.2, 0.2)),
    Entry(
        "CQ0", "-", "Static torque coefficient `CQ0` of `C_Q(J) = CQ0 + CQ1 J + CQ2 J^2`.",
        default=0.0072, constraint=NON_NEGATIVE, sample=uniform(0.001, 0.02),
    ),
    Entry("CQ1", "-", "Linear torque coefficient `CQ1`.", default=0.0, constraint=FREE, sample=uniform(-0.02, 0.02)),
    Entry("CQ2", "-", "Quadratic torque coefficient `CQ2`.", default=0.0, constraint=FREE, sample=uniform(-0.02, 0.02)),
    Entry(
        "Kc", "s/m", "Lumped drag constant `Kc` (s/m) of `F_A = -rho CT0 D^4 sum(n_i^2) Kc V^b`.",
        default=0.22, constraint=NON_NEGATIVE, sample=uniform(0, 0.5),
    ),
)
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
ROTOR_SPEEDS = _per_call(
    "rotor",
    _vector_doc("rotor speeds", ROTOR_SPEED_ENTRIES)
    + " (rev/s, non-negative): 1 front-right, 2 rear-right, 3 rear-left, 4 front-left;"
    " 1 and 3 turn clockwise seen from above",
    ROTOR_SPEED_ENTRIES,
)
WRENCH = _per_call(
    "wrench",
    _vector_doc("body-axis force", WRENCH_ENTRIES[:3])
    + " (N) and moment "
    + _vector_doc("", WRENCH_ENTRIES[3:]).strip()
    + " (N m) from propulsion and controls, gravity excluded",
    WRENCH_ENTRIES,
)
QUADROTOR_PARAMETERS = Vector(
    "params",
    _vector_doc("airframe parameters", PARAMETER_ENTRIES)
    + ": mass, gravity, inertia, rotor inertia, rotor square side, propeller diameter,"
    " air density, thrust and torque coefficients, drag constant (docs/model.md parameter table)",
    "parameter", PARAMETER_ENTRIES,
)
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
