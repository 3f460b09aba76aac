"""Exporter of the derivation to the IR files `generated/ir/*.json`.

    python codegen/export.py --out generated/ir     # write (make generate)
    python codegen/export.py --check generated/ir   # fail if stale (make test)

Defines the three files of `generated/ir/README.md` ("The files and their
functions"): names, docs, labels and units of every function, input and
output, and the derivation each function exports.
"""

import inspect
import sys

import casadi as ca

import artifacts
import forces
import frames
import models
import momentum
from artifacts import check_files, write_files
from ir import FunctionSpec, InputSpec, OutputSpec, dumps, lower_function, model_ir
from params import (
    EULER_LABELS,
    EULER_UNITS,
    QUADROTOR_PARAM_NAMES,
    RATES_LABELS,
    RATES_UNITS,
    RIGID_BODY_INPUT_LABELS,
    RIGID_BODY_INPUT_UNITS,
    RIGID_BODY_PARAM_NAMES,
    ROTOR_SPEED_LABELS,
    ROTOR_SPEED_UNITS,
    STATE_LABELS,
    STATE_UNITS,
    VELOCITY_BODY_LABELS,
    VELOCITY_UNITS,
    QuadrotorParams,
    param_units,
)

BODY_AXES = ("x_b", "y_b", "z_b")
VELOCITY_NED_LABELS = ("V_N", "V_E", "V_D")
# Rows of the allocation matrix: total thrust along -z_b, then the body moments.
WRENCH_LABELS = ("T", "L", "M", "N")
SQUARED_SPEED_LABELS = tuple(f"{n}_sq" for n in ROTOR_SPEED_LABELS)


def doc_lines(function):
    """The docstring of a derivation function as IR doc lines."""
    return inspect.cleandoc(function.__doc__).splitlines()


def _vector_doc(text, labels):
    return f"{text} `[{', '.join(labels)}]`"


# Inputs -------------------------------------------------------------------

STATE = InputSpec(
    "x",
    _vector_doc("state", STATE_LABELS)
    + ": NED position (m), Z-Y-X Euler angles (rad), body velocity (m/s), body rates (rad/s)",
    STATE_LABELS,
    STATE_UNITS,
)
FORCE_MOMENT = InputSpec(
    "u",
    _vector_doc("body-axis force", RIGID_BODY_INPUT_LABELS[:3])
    + " (N) and moment "
    + _vector_doc("", RIGID_BODY_INPUT_LABELS[3:]).strip()
    + " (N m) from propulsion and controls, gravity excluded",
    RIGID_BODY_INPUT_LABELS,
    RIGID_BODY_INPUT_UNITS,
)
RIGID_BODY_PARAMS = InputSpec(
    "params",
    _vector_doc("parameters", RIGID_BODY_PARAM_NAMES)
    + ": mass (kg), gravity (m/s^2), moments and product of inertia (kg m^2)",
    RIGID_BODY_PARAM_NAMES,
    param_units(RIGID_BODY_PARAM_NAMES),
)
_ROTOR_SPEEDS_DOC = (
    _vector_doc("rotor speeds", ROTOR_SPEED_LABELS)
    + " (rev/s, non-negative): 1 front-right, 2 rear-right, 3 rear-left, 4 front-left;"
    " 1 and 3 turn clockwise seen from above"
)
ROTOR_SPEEDS_U = InputSpec("u", _ROTOR_SPEEDS_DOC, ROTOR_SPEED_LABELS, ROTOR_SPEED_UNITS)
ROTOR_SPEEDS = InputSpec("rotor_speeds", _ROTOR_SPEEDS_DOC, ROTOR_SPEED_LABELS, ROTOR_SPEED_UNITS)
QUADROTOR_PARAMS = InputSpec(
    "params",
    _vector_doc("airframe parameters", QUADROTOR_PARAM_NAMES)
    + ": mass, gravity, inertia, rotor inertia, rotor square side, propeller diameter,"
    " air density, thrust and torque coefficients, drag constant (MODEL.md table)",
    QUADROTOR_PARAM_NAMES,
    param_units(QUADROTOR_PARAM_NAMES),
)
EULER = InputSpec(
    "euler", _vector_doc("Z-Y-X Euler angles", EULER_LABELS) + " (rad): roll, pitch, yaw",
    EULER_LABELS, EULER_UNITS,
)
VELOCITY_BODY = InputSpec(
    "velocity_body", _vector_doc("body-axis velocity `V^b` =", VELOCITY_BODY_LABELS) + " (m/s)",
    VELOCITY_BODY_LABELS, VELOCITY_UNITS,
)
RATES = InputSpec(
    "rates", _vector_doc("body rates `omega` =", RATES_LABELS) + " (rad/s)",
    RATES_LABELS, RATES_UNITS,
)
VELOCITY_NED = InputSpec(
    "velocity_ned", _vector_doc("ground velocity `V^E` in NED earth axes =", VELOCITY_NED_LABELS) + " (m/s)",
    VELOCITY_NED_LABELS, VELOCITY_UNITS,
)
MASS_GRAVITY = InputSpec(
    "mass_gravity", "`[m, g]`: mass (kg) and gravitational acceleration (m/s^2)",
    ("m", "g"), ("kg", "m/s^2"),
)


# Models -------------------------------------------------------------------

def _model_functions(dynamics, inputs, n_inputs):
    """`dynamics`, `jacobians`, `dynamics_and_jacobians` of one model (README tables)."""
    input_labels = inputs[1].labels
    xdot = OutputSpec(
        "xdot",
        "state derivative `x_dot`, same order as `x` (units of `x` per second)",
        STATE_LABELS, None,
    )
    A = OutputSpec(
        "A",
        "Jacobian `A = d(x_dot)/dx` (12x12): entry (i, j) is `d xdot_i / d x_j`",
        STATE_LABELS, STATE_LABELS,
    )
    B = OutputSpec(
        "B",
        f"Jacobian `B = d(x_dot)/du` (12x{n_inputs}): entry (i, j) is `d xdot_i / d u_j`",
        STATE_LABELS, input_labels,
    )

    def build_dynamics(x, u, params):
        return [dynamics(x, u, params)]

    def build_jacobians(x, u, params):
        return list(models.linearization(dynamics(x, u, params), x, u))

    def build_all(x, u, params):
        xdot_expr = dynamics(x, u, params)
        return [xdot_expr, *models.linearization(xdot_expr, x, u)]

    jacobian_doc = [
        f"Jacobians `A = d(x_dot)/dx` (12x12) and `B = d(x_dot)/du` (12x{n_inputs}) of `dynamics`"
        " (seed \"Linearization\", MODEL.md \"Linearization\").",
        "",
        "Symbolic in `(x, u, params)`, so valid at any point where `cos(theta) != 0`, not only",
        "at hover; only structural non-zeros are listed.",
    ]
    return [
        FunctionSpec("dynamics", doc_lines(dynamics), inputs, [xdot], build_dynamics),
        FunctionSpec(
            "jacobians",
            jacobian_doc,
            inputs, [A, B], build_jacobians,
        ),
        FunctionSpec(
            "dynamics_and_jacobians",
            [
                "`x_dot`, `A` and `B` in one pass: the outputs of `dynamics` and `jacobians`,",
                "with their common intermediates computed once.",
            ],
            inputs, [xdot, A, B], build_all,
        ),
    ]


def rigid_body_model():
    functions = _model_functions(
        models.rigid_body_dynamics, [STATE, FORCE_MOMENT, RIGID_BODY_PARAMS], 6
    )
    doc = [
        "Rigid-body flight dynamics of any aircraft, force and moment input (MODEL.md model `rigid_body`).",
        "",
        "Seed eq. 20-23 without aerodynamics: the input is the body-axis force and moment",
        "from propulsion and controls; the model adds gravity. NED earth frame, Z-Y-X Euler angles.",
    ]
    return "rigid_body", doc, functions


def quadrotor_model():
    functions = _model_functions(
        models.quadrotor_dynamics, [STATE, ROTOR_SPEEDS_U, QUADROTOR_PARAMS], 4
    )
    hover = [
        "",
        "At hover (`V = 0`, `omega = 0`, `phi = theta = 0`, `psi = 0`,",
        "`n_i = n_h = sqrt(m*g/(4*rho*D^4*CT0))`), with `k = rho*D^4*CT0`:",
        "`A[0..3, 6..9] = I`, `A[3..6, 9..12] = I`, `A[6,4] = -g`, `A[7,3] = +g`,",
        "`A[6..9, 6..9] = -g*Kc*I` plus `A[8,8] += 4*rho*D^3*CT1*n_h/m`;",
        "`B[8, i] = -2*k*n_h/m`, `B[9..12, i] = J^-1 * d[L, M, N]/dn_i`; everything else 0.",
    ]
    functions[1] = functions[1]._replace(doc=functions[1].doc + hover)
    doc = [
        "Quadrotor flight dynamics, rotor-speed input (MODEL.md model `quadrotor`).",
        "",
        "Seed eq. 20-23 with rotor thrust and torque, lumped drag, gravity and the",
        "rotors' angular momentum. Rotors on the corners of a square of side `l`:",
        "1 front-right, 2 rear-right, 3 rear-left, 4 front-left; spin `s = [+1, -1, +1, -1]` about `z_b`.",
    ]
    return "quadrotor", doc, functions


def blocks_model():
    def P(params):
        return QuadrotorParams(*ca.vertsplit(params))

    def vector(name, doc, labels):
        return OutputSpec(name, doc, labels, None)

    functions = [
        FunctionSpec(
            "rotation_earth_to_body", doc_lines(frames.rotation_earth_to_body), [EULER],
            [OutputSpec("R", "`R_E^b` (-): rows body axes, columns NED earth axes", BODY_AXES, ("north", "east", "down"))],
            lambda euler: [frames.rotation_earth_to_body(euler)],
        ),
        FunctionSpec(
            "euler_rate_matrix", doc_lines(frames.euler_rate_matrix), [EULER],
            [OutputSpec("H", "`H(Theta)` (-): `[p, q, r] = H * [phi_dot, theta_dot, psi_dot]`",
                        RATES_LABELS, ("phi_dot", "theta_dot", "psi_dot"))],
            lambda euler: [frames.euler_rate_matrix(euler)],
        ),
        FunctionSpec(
            "euler_rate_matrix_inverse", doc_lines(frames.euler_rate_matrix_inverse), [EULER],
            [OutputSpec("H_inv", "`H(Theta)^-1` (-): `[phi_dot, theta_dot, psi_dot] = H_inv * [p, q, r]`",
                        ("phi_dot", "theta_dot", "psi_dot"), RATES_LABELS)],
            lambda euler: [frames.euler_rate_matrix_inverse(euler)],
        ),
        FunctionSpec(
            "gravity_body", doc_lines(forces.gravity_body), [EULER, MASS_GRAVITY],
            [vector("F_g", "gravity force `F_g^b` in body axes (N)", BODY_AXES)],
            lambda euler, mg: [forces.gravity_body(euler, mg[0], mg[1])],
        ),
        FunctionSpec(
            "velocity_ned", doc_lines(frames.velocity_ned), [EULER, VELOCITY_BODY],
            [vector("V_E", "velocity `V^E` in NED earth axes (m/s), the position rate", VELOCITY_NED_LABELS)],
            lambda euler, v: [frames.velocity_ned(euler, v)],
        ),
        FunctionSpec(
            "velocity_body",
            [*doc_lines(frames.velocity_body), "", *doc_lines(frames.velocity_body_tilt_derivatives)],
            [EULER, VELOCITY_NED],
            [
                vector("V_b", "body-axis velocity `V^b = [u, v, w]` (m/s)", VELOCITY_BODY_LABELS),
                OutputSpec("dV_b", "`[dV^b/dphi, dV^b/dtheta]` (m/s per rad): rows `u, v, w`, columns roll, pitch",
                           VELOCITY_BODY_LABELS, ("phi", "theta")),
            ],
            lambda euler, v: [frames.velocity_body(euler, v), frames.velocity_body_tilt_derivatives(euler, v)],
        ),
        FunctionSpec(
            "drag_force", doc_lines(forces.drag_force), [VELOCITY_BODY, ROTOR_SPEEDS, QUADROTOR_PARAMS],
            [vector("F_A", "lumped drag force `F_A^b` in body axes (N)", BODY_AXES)],
            lambda v, n, params: [forces.drag_force(v, n, P(params))],
        ),
        FunctionSpec(
            "rotor_thrust_torque", doc_lines(forces.rotor_thrust_torque),
            [ROTOR_SPEEDS, VELOCITY_BODY, QUADROTOR_PARAMS],
            [
                vector("T", "thrust of each rotor along `-z_b` (N)", ("T1", "T2", "T3", "T4")),
                vector("Q", "torque of each rotor about its spin axis (N m)", ("Q1", "Q2", "Q3", "Q4")),
            ],
            lambda n, v, params: list(forces.rotor_thrust_torque(n, v, P(params))),
        ),
        FunctionSpec(
            "rotor_forces_moments", doc_lines(forces.rotor_forces_moments),
            [ROTOR_SPEEDS, VELOCITY_BODY, QUADROTOR_PARAMS],
            [
                vector("F_T", "total rotor force `F_T` in body axes (N)", BODY_AXES),
                vector("moments", "rotor moment `[L, M, N]` about the body axes (N m)", ("L", "M", "N")),
            ],
            lambda n, v, params: list(forces.rotor_forces_moments(n, v, P(params))),
        ),
        FunctionSpec(
            "allocation_matrix", doc_lines(forces.allocation_matrix), [QUADROTOR_PARAMS],
            [OutputSpec("G", "allocation matrix: `[T, L, M, N] = G * [n1^2, n2^2, n3^2, n4^2]`"
                        " (N and N m per (rev/s)^2), zero inflow", WRENCH_LABELS, SQUARED_SPEED_LABELS)],
            lambda params: [forces.allocation_matrix(P(params))],
        ),
        FunctionSpec(
            "angular_momentum", doc_lines(momentum.angular_momentum_total),
            [RATES, ROTOR_SPEEDS, QUADROTOR_PARAMS],
            [vector("H_total", "total angular momentum `J*omega + h_r` in body axes (kg m^2/s)", BODY_AXES)],
            lambda w, n, params: [momentum.angular_momentum_total(w, n, P(params))],
        ),
    ]
    doc = [
        "Building blocks of the derivation, each on its own (MODEL.md \"Building blocks the derivation exposes\").",
        "",
        "Rotations and Euler-rate kinematics, gravity in body axes, NED velocity, body velocity",
        "from NED with its derivatives by roll and pitch, lumped drag, rotor thrust and torque,",
        "rotor forces and moments, the static allocation matrix, total angular momentum.",
    ]
    return "blocks", doc, functions


MODELS = (rigid_body_model, quadrotor_model, blocks_model)


def render():
    """`{file name: JSON text}` of every IR file."""
    files = {}
    for make_model in MODELS:
        model, doc, specs = make_model()
        functions = [lower_function(spec) for spec in specs]
        files[f"{model}.json"] = dumps(model_ir(model, doc, functions))
    return files


SUFFIXES = (".json",)


def write(directory, log=print):
    """Write every IR file into `directory`, only files whose text changed; remove stale `.json` files."""
    write_files(directory, render(), SUFFIXES, log)


def check(directory):
    """Messages for every IR file in `directory` that differs from a fresh export; empty when up to date."""
    return check_files(directory, render, SUFFIXES)


def main(argv=None):
    return artifacts.main("Export the CasADi derivation to the dronegen IR.", "IR files", write, check, argv)


if __name__ == "__main__":
    sys.exit(main())
