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
import discrete
import forces
import frames
import models
import momentum
from artifacts import check_files, rust_check, write_files
from ir import Constant, FunctionSpec, InputSpec, ModelSpec, OutputSpec, dumps, model_ir
from params import (
    BLOCK_PARAMETERS,
    EULER,
    MASS_GRAVITY,
    QUADROTOR_PARAMETERS,
    RATES,
    RATES_LABELS,
    RIGID_BODY_PARAMETERS,
    ROTOR_SPEED_LABELS,
    ROTOR_SPEEDS,
    STATE,
    STATE_LABELS,
    TIME_STEP,
    VELOCITY_BODY,
    VELOCITY_BODY_LABELS,
    VELOCITY_NED,
    VELOCITY_NED_LABELS,
    WRENCH,
    QuadrotorParams,
)

BODY_AXES = ("x_b", "y_b", "z_b")
# Rows of the allocation matrix: total thrust along -z_b, then the body moments.
WRENCH_LABELS = ("T", "L", "M", "N")
SQUARED_SPEED_LABELS = tuple(f"{n}_sq" for n in ROTOR_SPEED_LABELS)


def doc_lines(function):
    """The docstring of a derivation function as IR doc lines."""
    return inspect.cleandoc(function.__doc__).splitlines()


# Models -------------------------------------------------------------------

def _model_functions(dynamics, input_vector, parameters):
    """`dynamics`, `jacobians`, `dynamics_and_jacobians` of one model (README tables)."""
    inputs = [InputSpec("x", STATE), InputSpec("u", input_vector), InputSpec("params", parameters)]
    input_labels = input_vector.labels
    n_inputs = len(input_labels)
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


def _step_functions(dynamics, state, input_vector, parameters):
    """`step` and `step_and_jacobians` of one model (README tables): one RK4 step of `dynamics`."""
    inputs = [
        InputSpec("x", state), InputSpec("u", input_vector), InputSpec("params", parameters),
        InputSpec("dt", TIME_STEP),
    ]
    n_states, n_inputs = len(state.labels), len(input_vector.labels)
    x_next = OutputSpec(
        "x_next",
        "state after one RK4 step of length `dt`, same order and units as `x`",
        state.labels, None,
    )
    F = OutputSpec(
        "F",
        f"Jacobian `F = d(x_next)/dx` ({n_states}x{n_states}): entry (i, j) is `d x_next_i / d x_j`",
        state.labels, state.labels,
    )
    G = OutputSpec(
        "G",
        f"Jacobian `G = d(x_next)/du` ({n_states}x{n_inputs}): entry (i, j) is `d x_next_i / d u_j`",
        state.labels, input_vector.labels,
    )

    def build_step(x, u, params, dt):
        return [discrete.rk4_step(dynamics, x, u, params, dt)]

    def build_all(x, u, params, dt):
        x_next_expr = discrete.rk4_step(dynamics, x, u, params, dt)
        return [x_next_expr, *discrete.step_jacobians(x_next_expr, x, u)]

    return [
        FunctionSpec("step", doc_lines(discrete.rk4_step), inputs, [x_next], build_step),
        FunctionSpec(
            "step_and_jacobians",
            [
                "`x_next` of `step` with its Jacobians `F = d(x_next)/dx` and `G = d(x_next)/du`,",
                "common intermediates computed once.",
                "",
                *doc_lines(discrete.step_jacobians),
            ],
            inputs, [x_next, F, G], build_all,
        ),
    ]


def rigid_body_model():
    functions = _model_functions(models.rigid_body_dynamics, WRENCH, RIGID_BODY_PARAMETERS)
    doc = [
        "Rigid-body flight dynamics of any aircraft, force and moment input (MODEL.md model `rigid_body`).",
        "",
        "Seed eq. 20-23 without aerodynamics: the input is the body-axis force and moment",
        "from propulsion and controls; the model adds gravity. NED earth frame, Z-Y-X Euler angles.",
    ]
    return ModelSpec("rigid_body", doc, functions, [])


def quadrotor_model():
    functions = _model_functions(models.quadrotor_dynamics, ROTOR_SPEEDS, QUADROTOR_PARAMETERS)
    functions += _step_functions(models.quadrotor_dynamics, STATE, ROTOR_SPEEDS, QUADROTOR_PARAMETERS)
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
    constants = [
        Constant(
            "position",
            "Rotor position `(x, y)` in body axes, in units of `l/2`: front-right, rear-right, rear-left, front-left.",
            ROTOR_SPEEDS, ("x", "y"), forces.ROTOR_CORNERS,
        ),
        Constant(
            "spin",
            "Spin direction `s_i`: rotor `i` spins about `s_i * z_b` (1 and 3 clockwise seen from above).",
            ROTOR_SPEEDS, ("s",), tuple((s,) for s in forces.ROTOR_SPIN),
        ),
    ]
    return ModelSpec("quadrotor", doc, functions, constants)


def blocks_model():
    def P(params):
        return QuadrotorParams(*ca.vertsplit(params))

    def vector(name, doc, labels):
        return OutputSpec(name, doc, labels, None)

    ROTOR_SPEEDS_IN = InputSpec("rotor_speeds", ROTOR_SPEEDS)
    PARAMS_IN = InputSpec("params", BLOCK_PARAMETERS)

    functions = [
        FunctionSpec(
            "rotation_earth_to_body", doc_lines(frames.rotation_earth_to_body), [InputSpec("euler", EULER)],
            [OutputSpec("R", "`R_E^b` (-): rows body axes, columns NED earth axes", BODY_AXES, ("north", "east", "down"))],
            lambda euler: [frames.rotation_earth_to_body(euler)],
        ),
        FunctionSpec(
            "euler_rate_matrix", doc_lines(frames.euler_rate_matrix), [InputSpec("euler", EULER)],
            [OutputSpec("H", "`H(Theta)` (-): `[p, q, r] = H * [phi_dot, theta_dot, psi_dot]`",
                        RATES_LABELS, ("phi_dot", "theta_dot", "psi_dot"))],
            lambda euler: [frames.euler_rate_matrix(euler)],
        ),
        FunctionSpec(
            "euler_rate_matrix_inverse", doc_lines(frames.euler_rate_matrix_inverse), [InputSpec("euler", EULER)],
            [OutputSpec("H_inv", "`H(Theta)^-1` (-): `[phi_dot, theta_dot, psi_dot] = H_inv * [p, q, r]`",
                        ("phi_dot", "theta_dot", "psi_dot"), RATES_LABELS)],
            lambda euler: [frames.euler_rate_matrix_inverse(euler)],
        ),
        FunctionSpec(
            "gravity_body", doc_lines(forces.gravity_body), [InputSpec("euler", EULER), InputSpec("mass_gravity", MASS_GRAVITY)],
            [vector("F_g", "gravity force `F_g^b` in body axes (N)", BODY_AXES)],
            lambda euler, mg: [forces.gravity_body(euler, mg[0], mg[1])],
        ),
        FunctionSpec(
            "velocity_ned", doc_lines(frames.velocity_ned), [InputSpec("euler", EULER), InputSpec("velocity_body", VELOCITY_BODY)],
            [vector("V_E", "velocity `V^E` in NED earth axes (m/s), the position rate", VELOCITY_NED_LABELS)],
            lambda euler, v: [frames.velocity_ned(euler, v)],
        ),
        FunctionSpec(
            "velocity_body",
            [*doc_lines(frames.velocity_body), "", *doc_lines(frames.velocity_body_tilt_derivatives)],
            [InputSpec("euler", EULER), InputSpec("velocity_ned", VELOCITY_NED)],
            [
                vector("V_b", "body-axis velocity `V^b = [u, v, w]` (m/s)", VELOCITY_BODY_LABELS),
                OutputSpec("dV_b", "`[dV^b/dphi, dV^b/dtheta]` (m/s per rad): rows `u, v, w`, columns roll, pitch",
                           VELOCITY_BODY_LABELS, ("phi", "theta")),
            ],
            lambda euler, v: [frames.velocity_body(euler, v), frames.velocity_body_tilt_derivatives(euler, v)],
        ),
        FunctionSpec(
            "drag_force", doc_lines(forces.drag_force), [InputSpec("velocity_body", VELOCITY_BODY), ROTOR_SPEEDS_IN, PARAMS_IN],
            [vector("F_A", "lumped drag force `F_A^b` in body axes (N)", BODY_AXES)],
            lambda v, n, params: [forces.drag_force(v, n, P(params))],
        ),
        FunctionSpec(
            "rotor_thrust_torque", doc_lines(forces.rotor_thrust_torque),
            [ROTOR_SPEEDS_IN, InputSpec("velocity_body", VELOCITY_BODY), PARAMS_IN],
            [
                vector("T", "thrust of each rotor along `-z_b` (N)", ("T1", "T2", "T3", "T4")),
                vector("Q", "torque of each rotor about its spin axis (N m)", ("Q1", "Q2", "Q3", "Q4")),
            ],
            lambda n, v, params: list(forces.rotor_thrust_torque(n, v, P(params))),
        ),
        FunctionSpec(
            "rotor_forces_moments", doc_lines(forces.rotor_forces_moments),
            [ROTOR_SPEEDS_IN, InputSpec("velocity_body", VELOCITY_BODY), PARAMS_IN],
            [
                vector("F_T", "total rotor force `F_T` in body axes (N)", BODY_AXES),
                vector("moments", "rotor moment `[L, M, N]` about the body axes (N m)", ("L", "M", "N")),
            ],
            lambda n, v, params: list(forces.rotor_forces_moments(n, v, P(params))),
        ),
        FunctionSpec(
            "allocation_matrix", doc_lines(forces.allocation_matrix), [PARAMS_IN],
            [OutputSpec("G", "allocation matrix: `[T, L, M, N] = G * [n1^2, n2^2, n3^2, n4^2]`"
                        " (N and N m per (rev/s)^2), zero inflow", WRENCH_LABELS, SQUARED_SPEED_LABELS)],
            lambda params: [forces.allocation_matrix(P(params))],
        ),
        FunctionSpec(
            "angular_momentum", doc_lines(momentum.angular_momentum_total),
            [InputSpec("rates", RATES), ROTOR_SPEEDS_IN, PARAMS_IN],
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
    return ModelSpec("blocks", doc, functions, [])


MODELS = (rigid_body_model, quadrotor_model, blocks_model)


def render():
    """`{file name: JSON text}` of every IR file."""
    files = {}
    for make_model in MODELS:
        spec = make_model()
        files[f"{spec.name}.json"] = dumps(model_ir(spec))
    return files


SUFFIXES = (".json",)


def validated_render():
    """`render()`, after the Rust parser (the IR's one validator) accepted every file."""
    files = render()
    rust_check(files)
    return files


def write(directory, log=print):
    """Write every IR file into `directory`, only files whose text changed; remove stale `.json` files."""
    write_files(directory, validated_render(), SUFFIXES, log)


def check(directory):
    """Messages for every IR file in `directory` that differs from a fresh export; empty when up to date."""
    return check_files(directory, validated_render, SUFFIXES)


def main(argv=None):
    return artifacts.main("Export the CasADi derivation to the dronegen IR.", "IR files", write, check, argv)


if __name__ == "__main__":
    sys.exit(main())
