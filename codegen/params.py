"""Names, units and default values of the states, inputs and parameters.

The one Python place for the vectors of MODEL.md: their order, their labels
(which become identifiers in the generated Rust) and their SI units. Every
other module indexes these vectors through the names defined here.
"""

from collections import namedtuple

# MODEL.md "State, order fixed".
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

# MODEL.md parameter table, column "default airframe".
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
