"""Names, units, descriptions and default values of the states, inputs and parameters.

The one place for the vectors of the model (docs/model.md "State" and
"Parameters"): their order, their labels (which become identifiers in the
generated code), their SI units, a one-line description of each entry and,
for parameters, the default airframe. The IR carries all of it (`VECTORS`
below), and the typed layer of the generated crate is generated from it.
Every other module indexes these vectors through the names defined here.
"""

from collections import namedtuple

from ir import Vector

# docs/model.md "State": the order is fixed.
STATE_LABELS = (
    "p_n", "p_e", "p_d",
    "phi", "theta", "psi",
    "u", "v", "w",
    "p", "q", "r",
)
STATE_UNITS = (
    "m", "m", "m",
    "rad", "rad", "rad",
    "m/s", "m/s", "m/s",
    "rad/s", "rad/s", "rad/s",
)

EULER_LABELS = ("phi", "theta", "psi")
EULER_UNITS = ("rad", "rad", "rad")
VELOCITY_BODY_LABELS = ("u", "v", "w")
VELOCITY_UNITS = ("m/s", "m/s", "m/s")
VELOCITY_NED_LABELS = ("V_N", "V_E", "V_D")
RATES_LABELS = ("p", "q", "r")
RATES_UNITS = ("rad/s", "rad/s", "rad/s")

# Model `rigid_body`: force and moment input, six parameters.
RIGID_BODY_INPUT_LABELS = ("X", "Y", "Z", "L", "M", "N")
RIGID_BODY_INPUT_UNITS = ("N", "N", "N", "N m", "N m", "N m")
RIGID_BODY_PARAM_NAMES = ("m", "g", "Jx", "Jy", "Jz", "Jxz")

# Model `quadrotor`: rotor-speed input, seventeen parameters.
ROTOR_SPEED_LABELS = ("n1", "n2", "n3", "n4")
ROTOR_SPEED_UNITS = ("rev/s", "rev/s", "rev/s", "rev/s")
QUADROTOR_PARAM_NAMES = (
    "m", "g", "Jx", "Jy", "Jz", "Jxz", "Jp", "l", "D", "rho",
    "CT0", "CT1", "CT2", "CQ0", "CQ1", "CQ2", "Kc",
)

PARAM_UNITS = {
    "m": "kg",
    "g": "m/s^2",
    "Jx": "kg m^2",
    "Jy": "kg m^2",
    "Jz": "kg m^2",
    "Jxz": "kg m^2",
    "Jp": "kg m^2",
    "l": "m",
    "D": "m",
    "rho": "kg/m^3",
    "CT0": "-",
    "CT1": "-",
    "CT2": "-",
    "CQ0": "-",
    "CQ1": "-",
    "CQ2": "-",
    "Kc": "s/m",
}

# docs/model.md parameter table, column "default airframe".
DEFAULT_AIRFRAME = {
    "m": 1.2,
    "g": 9.81,
    "Jx": 0.0123,
    "Jy": 0.0123,
    "Jz": 0.0224,
    "Jxz": 0.0,
    "Jp": 6.0e-5,
    "l": 0.32,
    "D": 0.254,
    "rho": 1.225,
    "CT0": 0.11,
    "CT1": 0.0,
    "CT2": 0.0,
    "CQ0": 0.0072,
    "CQ1": 0.0,
    "CQ2": 0.0,
    "Kc": 0.22,
}

# Named views of a parameter vector: `QuadrotorParams(*casadi.vertsplit(params))`.
RigidBodyParams = namedtuple("RigidBodyParams", RIGID_BODY_PARAM_NAMES)
QuadrotorParams = namedtuple("QuadrotorParams", QUADROTOR_PARAM_NAMES)


def param_units(names):
    """Units of the parameters `names`, in that order."""
    return tuple(PARAM_UNITS[name] for name in names)


def default_quadrotor_params():
    """The default airframe as a list in `QUADROTOR_PARAM_NAMES` order."""
    return [DEFAULT_AIRFRAME[name] for name in QUADROTOR_PARAM_NAMES]


assert tuple(DEFAULT_AIRFRAME) == QUADROTOR_PARAM_NAMES
assert set(PARAM_UNITS) == set(QUADROTOR_PARAM_NAMES)
assert QUADROTOR_PARAM_NAMES[: len(RIGID_BODY_PARAM_NAMES)] == RIGID_BODY_PARAM_NAMES


# One line per entry: the doc comment of each generated index constant and field.
STATE_DOCS = (
    "North position (m), NED.",
    "East position (m), NED.",
    "Down position (m), NED: altitude is `-p_d`.",
    "Roll angle `phi` (rad).",
    "Pitch angle `theta` (rad); the Euler kinematics are singular at `+-pi/2`.",
    "Yaw angle `psi` (rad).",
    "Body x velocity `u` (m/s).",
    "Body y velocity `v` (m/s).",
    "Body z velocity `w` (m/s), positive down.",
    "Roll rate `p` (rad/s).",
    "Pitch rate `q` (rad/s).",
    "Yaw rate `r` (rad/s).",
)
ROTOR_SPEED_DOCS = (
    "Speed of rotor 1, front-right, clockwise seen from above (rev/s, >= 0).",
    "Speed of rotor 2, rear-right, counter-clockwise seen from above (rev/s, >= 0).",
    "Speed of rotor 3, rear-left, clockwise seen from above (rev/s, >= 0).",
    "Speed of rotor 4, front-left, counter-clockwise seen from above (rev/s, >= 0).",
)
RIGID_BODY_INPUT_DOCS = (
    "Force along body x (N).",
    "Force along body y (N).",
    "Force along body z (N), positive down.",
    "Rolling moment (N m).",
    "Pitching moment (N m).",
    "Yawing moment (N m).",
)
PARAM_DOCS = {
    "m": "Mass `m` (kg).",
    "g": "Gravity `g` (m/s^2), acting along +z of NED.",
    "Jx": "Moment of inertia about body x, `Jx` (kg m^2), rotors included as mass.",
    "Jy": "Moment of inertia about body y, `Jy` (kg m^2).",
    "Jz": "Moment of inertia about body z, `Jz` (kg m^2).",
    "Jxz": "Product of inertia `Jxz` (kg m^2); `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`, positive definite.",
    "Jp": "Spin inertia of one rotor (propeller and motor bell), `Jp` (kg m^2).",
    "l": "Side of the rotor square, `l` (m); rotors sit at `(+-l/2, +-l/2, 0)`.",
    "D": "Propeller diameter `D` (m).",
    "rho": "Air density `rho` (kg/m^3).",
    "CT0": "Static thrust coefficient `CT0` of `C_T(J) = CT0 + CT1 J + CT2 J^2`.",
    "CT1": "Linear thrust coefficient `CT1` (usually negative: thrust drops with inflow).",
    "CT2": "Quadratic thrust coefficient `CT2`.",
    "CQ0": "Static torque coefficient `CQ0` of `C_Q(J) = CQ0 + CQ1 J + CQ2 J^2`.",
    "CQ1": "Linear torque coefficient `CQ1`.",
    "CQ2": "Quadratic torque coefficient `CQ2`.",
    "Kc": "Lumped drag constant `Kc` (s/m) of `F_A = -rho CT0 D^4 sum(n_i^2) Kc V^b`.",
}
EULER_DOCS = ("Roll angle `phi` (rad).", "Pitch angle `theta` (rad).", "Yaw angle `psi` (rad).")
VELOCITY_BODY_DOCS = STATE_DOCS[6:9]
RATES_DOCS = STATE_DOCS[9:12]


def _vector_doc(text, labels):
    return f"{text} `[{', '.join(labels)}]`"


def _parameters(names, doc):
    return Vector(
        "params", doc, "parameter", names, param_units(names),
        tuple(PARAM_DOCS[name] for name in names), tuple(DEFAULT_AIRFRAME[name] for name in names),
    )


# The vectors of the models, as the IR declares them (`ir.Vector`). `kind` is
# "per_call" for what changes on every call and "parameter" for what a model
# value holds fixed (the generated code prepares parameter-only work once).
STATE = Vector(
    "state",
    _vector_doc("state", STATE_LABELS)
    + ": NED position (m), Z-Y-X Euler angles (rad), body velocity (m/s), body rates (rad/s)",
    "per_call", STATE_LABELS, STATE_UNITS, STATE_DOCS, None,
)
ROTOR_SPEEDS = Vector(
    "rotor",
    _vector_doc("rotor speeds", ROTOR_SPEED_LABELS)
    + " (rev/s, non-negative): 1 front-right, 2 rear-right, 3 rear-left, 4 front-left;"
    " 1 and 3 turn clockwise seen from above",
    "per_call", ROTOR_SPEED_LABELS, ROTOR_SPEED_UNITS, ROTOR_SPEED_DOCS, None,
)
WRENCH = Vector(
    "wrench",
    _vector_doc("body-axis force", RIGID_BODY_INPUT_LABELS[:3])
    + " (N) and moment "
    + _vector_doc("", RIGID_BODY_INPUT_LABELS[3:]).strip()
    + " (N m) from propulsion and controls, gravity excluded",
    "per_call", RIGID_BODY_INPUT_LABELS, RIGID_BODY_INPUT_UNITS, RIGID_BODY_INPUT_DOCS, None,
)
QUADROTOR_PARAMETERS = _parameters(
    QUADROTOR_PARAM_NAMES,
    _vector_doc("airframe parameters", QUADROTOR_PARAM_NAMES)
    + ": mass, gravity, inertia, rotor inertia, rotor square side, propeller diameter,"
    " air density, thrust and torque coefficients, drag constant (docs/model.md parameter table)",
)
RIGID_BODY_PARAMETERS = _parameters(
    RIGID_BODY_PARAM_NAMES,
    _vector_doc("parameters", RIGID_BODY_PARAM_NAMES)
    + ": mass (kg), gravity (m/s^2), moments and product of inertia (kg m^2)",
)
EULER = Vector(
    "euler", _vector_doc("Z-Y-X Euler angles", EULER_LABELS) + " (rad): roll, pitch, yaw",
    "per_call", EULER_LABELS, EULER_UNITS, EULER_DOCS, None,
)
VELOCITY_BODY = Vector(
    "velocity_body", _vector_doc("body-axis velocity `V^b` =", VELOCITY_BODY_LABELS) + " (m/s)",
    "per_call", VELOCITY_BODY_LABELS, VELOCITY_UNITS, VELOCITY_BODY_DOCS, None,
)
VELOCITY_NED = Vector(
    "velocity_ned", _vector_doc("ground velocity `V^E` in NED earth axes =", VELOCITY_NED_LABELS) + " (m/s)",
    "per_call", VELOCITY_NED_LABELS, VELOCITY_UNITS,
    ("North velocity (m/s).", "East velocity (m/s).", "Down velocity (m/s), positive descending."), None,
)
RATES = Vector(
    "rates", _vector_doc("body rates `omega` =", RATES_LABELS) + " (rad/s)",
    "per_call", RATES_LABELS, RATES_UNITS, RATES_DOCS, None,
)
MASS_GRAVITY = Vector(
    "mass_gravity", "`[m, g]`: mass (kg) and gravitational acceleration (m/s^2)",
    "per_call", ("m", "g"), ("kg", "m/s^2"), (PARAM_DOCS["m"], PARAM_DOCS["g"]), None,
)
# The step length of the discrete-time functions (codegen/discrete.py): passed per call.
TIME_STEP = Vector(
    "time_step", "`[dt]`: length of one integration step (s), finite and positive",
    "per_call", ("dt",), ("s",), ("Step length `dt` (s), finite and positive.",), None,
)
# The building blocks are stateless functions: every input is passed per call.
BLOCK_PARAMETERS = QUADROTOR_PARAMETERS._replace(kind="per_call", defaults=None)

assert set(PARAM_DOCS) == set(QUADROTOR_PARAM_NAMES)
