"""Exporter of the derivation to the IR files `generated/ir/*.json`.

    python codegen/export.py --out generated/ir     # write (make generate)
    python codegen/export.py --check generated/ir   # fail if stale (make test)

Defines the files of `generated/ir/README.md` ("The files and their
functions"): names, docs, labels and units of every function, input and
output, and the derivation each function exports. The models of the
airframe files in `AIRFRAMES` (`codegen/airframes/NAME.toml`) are built by
`airframe_models(NAME)` and rendered by `render_airframes`, outside the
exported files (`MODELS`).
"""

import inspect
import sys

import casadi as ca

import airframe
import artifacts
import forces
import frames
import models
import momentum
from artifacts import check_files, rust_check, write_files
from ir import FunctionSpec, InputSpec, ModelKind, ModelSpec, OutputSpec, RotorRow, dumps, model_ir
from params import (
    BLOCK_PARAMETERS,
    EULER,
    EULER_LABELS,
    MASS_GRAVITY,
    QUADROTOR_AIRFRAME,
    QUADROTOR_PARAMETERS,
    QUAT_STATE,
    QUATERNION,
    QUATERNION_LABELS,
    RATES,
    RATES_LABELS,
    RIGID_BODY_PARAMETERS,
    ROTOR_SPEED_LABELS,
    ROTOR_SPEEDS,
    STATE,
    VELOCITY_BODY,
    VELOCITY_BODY_LABELS,
    VELOCITY_NED,
    VELOCITY_NED_LABELS,
    WRENCH,
    QuadrotorParams,
    parameter_vector,
    params_view,
    rotor_speed_vector,
)

BODY_AXES = ("x_b", "y_b", "z_b")
# Rows of the seed's allocation matrix (blocks): total thrust along -z_b, then the body moments.
WRENCH_LABELS = ("T", "L", "M", "N")
# Rows of a model's allocation matrix: the rotor force and moment, body axes FRD.
FULL_WRENCH_LABELS = ("X", "Y", "Z", "L", "M", "N")
SQUARED_SPEED_LABELS = tuple(f"{n}_sq" for n in ROTOR_SPEED_LABELS)


def doc_lines(function):
    """The docstring of a derivation function as IR doc lines."""
    return inspect.cleandoc(function.__doc__).splitlines()


# Models -------------------------------------------------------------------

def _model_functions(dynamics, state, input_vector, parameters, valid_where):
    """`dynamics`, `jacobians`, `dynamics_and_jacobians` of one model (README tables).

    `state` is the model's state vector; `valid_where` completes the Jacobians'
    doc line "so valid ..., not only at hover".
    """
    inputs = [InputSpec("x", state), InputSpec("u", input_vector), InputSpec("params", parameters)]
    state_labels = state.labels
    n_states = len(state_labels)
    input_labels = input_vector.labels
    n_inputs = len(input_labels)
    xdot = OutputSpec(
        "xdot",
        "state derivative `x_dot`, same order as `x` (units of `x` per second)",
        state_labels, None,
    )
    A = OutputSpec(
        "A",
        f"Jacobian `A = d(x_dot)/dx` ({n_states}x{n_states}): entry (i, j) is `d xdot_i / d x_j`",
        state_labels, state_labels,
    )
    B = OutputSpec(
        "B",
        f"Jacobian `B = d(x_dot)/du` ({n_states}x{n_inputs}): entry (i, j) is `d xdot_i / d u_j`",
        state_labels, input_labels,
    )

    def build_dynamics(x, u, params):
        return [dynamics(x, u, params)]

    def build_jacobians(x, u, params):
        return list(models.linearization(dynamics(x, u, params), x, u))

    def build_all(x, u, params):
        xdot_expr = dynamics(x, u, params)
        return [xdot_expr, *models.linearization(xdot_expr, x, u)]

    jacobian_doc = [
        f"Jacobians `A = d(x_dot)/dx` ({n_states}x{n_states}) and `B = d(x_dot)/du` ({n_states}x{n_inputs}) of `dynamics`"
        " (seed \"Linearization\", docs/model.md \"Linearization\").",
        "",
        f"Symbolic in `(x, u, params)`, so valid {valid_where}, not only",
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


EULER_VALIDITY = "at any point where `cos(theta) != 0`"


ATTITUDE_SUFFIXES = {"euler": "", "quaternion": "_quat"}
# The state entries of each attitude representation (README "KIND").
ATTITUDE_ENTRIES = {
    "euler": (STATE, ("phi", "theta", "psi")),
    "quaternion": (QUAT_STATE, ("q_w", "q_x", "q_y", "q_z")),
}


def _attitude(representation):
    state, labels = ATTITUDE_ENTRIES[representation]
    return representation, tuple(state.labels.index(label) for label in labels)


def _rotor_rows(af):
    """The rotor table of `af` as the IR states it: each position coordinate `scale * parameter`."""
    def position(rotor):
        if af.scale is None:
            return tuple((f"{c}{rotor.number}", 1.0) for c in "xyz")
        return tuple((af.scale.parameter, coordinate / af.scale.divisor) for coordinate in rotor.position)

    return tuple(RotorRow(position(r), r.axis, r.turning, r.px4_motor) for r in af.rotors)


def multirotor_kind(af, attitude):
    """The IR kind of the model of airframe `af` with `attitude`: its twin is the other attitude's model."""
    other = "quaternion" if attitude == "euler" else "euler"
    return ModelKind("multirotor", _attitude(attitude), af.name, af.name + ATTITUDE_SUFFIXES[other], _rotor_rows(af))


def allocation_function(af, rotors, parameters, params_of):
    """`allocation_matrix(params)` of the rotor table of `af`, the full wrench; `params_of(symbols)` names the parameters."""
    squared = tuple(f"{label}_sq" for label in rotors.labels)
    return FunctionSpec(
        "allocation_matrix", doc_lines(forces.wrench_allocation_matrix), [InputSpec("params", parameters)],
        [OutputSpec("G", f"allocation matrix: `[X, Y, Z, L, M, N] = G * [{', '.join(f'{n}^2' for n in rotors.labels)}]`"
                    " (N and N m per (rev/s)^2, body axes FRD), zero inflow", FULL_WRENCH_LABELS, squared)],
        lambda params: [forces.wrench_allocation_matrix(af, params_of(ca.vertsplit(params)))],
    )


def _seed_allocation():
    return allocation_function(
        QUADROTOR_AIRFRAME, ROTOR_SPEEDS, QUADROTOR_PARAMETERS, lambda symbols: QuadrotorParams(*symbols),
    )


def rigid_body_model():
    functions = _model_functions(models.rigid_body_dynamics, STATE, WRENCH, RIGID_BODY_PARAMETERS, EULER_VALIDITY)
    doc = [
        "Rigid-body flight dynamics of any aircraft, force and moment input (docs/model.md model `rigid_body`).",
        "",
        "Seed eq. 20-23 without aerodynamics: the input is the body-axis force and moment",
        "from propulsion and controls; the model adds gravity. NED earth frame, Z-Y-X Euler angles.",
    ]
    return ModelSpec("rigid_body", doc, functions, [], ModelKind("rigid_body", _attitude("euler"), None, None, ()))


def quadrotor_model():
    functions = _model_functions(models.quadrotor_dynamics, STATE, ROTOR_SPEEDS, QUADROTOR_PARAMETERS, EULER_VALIDITY)
    hover = [
        "",
        "At hover (`V = 0`, `omega = 0`, `phi = theta = 0`, `psi = 0`,",
        "`n_i = n_h = sqrt(m*g/(4*rho*D^4*CT0))`), with `k = rho*D^4*CT0`:",
        "`A[0..3, 6..9] = I`, `A[3..6, 9..12] = I`, `A[6,4] = -g`, `A[7,3] = +g`,",
        "`A[6..9, 6..9] = -g*Kc*I` plus `A[8,8] += 4*rho*D^3*CT1*n_h/m`;",
        "`B[8, i] = -2*k*n_h/m`, `B[9..12, i] = J^-1 * d[L, M, N]/dn_i`; everything else 0.",
    ]
    functions[1] = functions[1]._replace(doc=functions[1].doc + hover)
    functions.append(_seed_allocation())
    doc = [
        "Quadrotor flight dynamics, rotor-speed input (docs/model.md model `quadrotor`).",
        "",
        "Seed eq. 20-23 with rotor thrust and torque, lumped drag, gravity and the",
        "rotors' angular momentum. Rotors on the corners of a square of side `l`:",
        "1 front-right, 2 rear-right, 3 rear-left, 4 front-left; spin `s = [+1, -1, +1, -1]` about `z_b`.",
    ]
    return ModelSpec("quadrotor", doc, functions, [], multirotor_kind(QUADROTOR_AIRFRAME, "euler"))


def _quaternion_conversions():
    """`euler_to_quaternion` and `quaternion_to_euler` of a quaternion model."""
    return [
        FunctionSpec(
            "euler_to_quaternion", doc_lines(frames.euler_to_quaternion), [InputSpec("euler", EULER)],
            [OutputSpec("quaternion", "unit quaternion `[q_w, q_x, q_y, q_z]` (-) rotating body vectors into NED",
                        QUATERNION_LABELS, None)],
            lambda euler: [frames.euler_to_quaternion(euler)],
        ),
        FunctionSpec(
            "quaternion_to_euler", doc_lines(frames.quaternion_to_euler), [InputSpec("quaternion", QUATERNION)],
            [OutputSpec("euler", "Z-Y-X Euler angles `[phi, theta, psi]` (rad): roll, pitch, yaw",
                        EULER_LABELS, None)],
            lambda quat: [frames.quaternion_to_euler(quat)],
        ),
    ]


def quadrotor_quat_model():
    functions = _model_functions(
        models.quadrotor_quat_dynamics, QUAT_STATE, ROTOR_SPEEDS, QUADROTOR_PARAMETERS,
        "at any attitude (a quaternion has no gimbal lock)",
    )
    hover = [
        "",
        "At hover (`V = 0`, `omega = 0`, `q = [1, 0, 0, 0]`, `n_i = n_h = sqrt(m*g/(4*rho*D^4*CT0))`),",
        "with `k = rho*D^4*CT0`: `A[0..3, 7..10] = I`, `A[4..7, 10..13] = I/2`,",
        "`A[7,5] = -2*g`, `A[8,4] = +2*g`, `A[7..10, 7..10] = -g*Kc*I` plus",
        "`A[9,9] += 4*rho*D^3*CT1*n_h/m`; `B[9, i] = -2*k*n_h/m`, `B[10..13, i] = J^-1 * d[L, M, N]/dn_i`;",
        "everything else 0.",
    ]
    functions[1] = functions[1]._replace(doc=functions[1].doc + hover)
    functions.append(_seed_allocation())
    functions += _quaternion_conversions()
    doc = [
        "Quadrotor flight dynamics with a quaternion attitude, rotor-speed input"
        " (docs/model.md \"Quaternion variant `quadrotor_quat`\").",
        "",
        "The forces, moments, parameters and input of `quadrotor`; the attitude is the unit quaternion",
        "`[q_w, q_x, q_y, q_z]` rotating body vectors into NED, so no attitude is singular.",
        "Conversions to and from Z-Y-X Euler angles.",
    ]
    return ModelSpec(
        "quadrotor_quat", doc, functions, [], multirotor_kind(QUADROTOR_AIRFRAME, "quaternion"),
    )


# Doc lines of the blocks that sum over the rotor table, as the quadrotor's instance of them.
QUADROTOR_BLOCK_DOCS = {
    "drag_force": [
        "Lumped drag `F_A^b` (N), body axes (seed eq. 18, aerodynamic moments `M_A^b = 0`, eq. 19).",
        "",
        "`F_A = -rho*CT0*D^4*(n1^2 + n2^2 + n3^2 + n4^2)*Kc*V^b`, the seed's `C_T`",
        "read as the static coefficient `CT0`.",
    ],
    "rotor_thrust_torque": [
        "Thrust `T_i` (N) and torque `Q_i` (N m) of the four rotors (seed propeller model).",
        "",
        "`T_i = rho*D^4*(CT0*n_i^2 + CT1*n_i*V_a/D + CT2*(V_a/D)^2)`,",
        "`Q_i = rho*D^5*(CQ0*n_i^2 + CQ1*n_i*V_a/D + CQ2*(V_a/D)^2)`, with the",
        "polynomials `C_T(J)`, `C_Q(J)` in the advance ratio `J = V_a/(n*D)`",
        "multiplied out, and the axial inflow `V_a = -w`. One entry per rotor.",
    ],
    "rotor_forces_moments": [
        "Rotor force `F_T` (N) and moment `[L, M, N]` (N m) on the airframe, body axes.",
        "",
        "`F_T = [0, 0, -(T1 + T2 + T3 + T4)]`;",
        "`L = (l/2)*(-T1 - T2 + T3 + T4)` (sum of `-y_i*T_i`),",
        "`M = (l/2)*(T1 - T2 - T3 + T4)` (sum of `x_i*T_i`),",
        "`N = -Q1 + Q2 - Q3 + Q4` (reaction torque `-s_i*Q_i`, spin `s = [+1, -1, +1, -1]`).",
        "Rotors 1..4 sit front-right, rear-right, rear-left, front-left on a square of",
        "side `l`.",
    ],
    "allocation_matrix": [
        "Static allocation matrix `G`: `[T, L, M, N] = G * [n1^2, n2^2, n3^2, n4^2]` at zero inflow"
        " (seed propeller model, docs/model.md \"Model `quadrotor`\").",
        "",
        "`T = T1 + T2 + T3 + T4` is the total thrust along `-z_b` (`F_T = [0, 0, -T]`),",
        "`[L, M, N]` the rotor moment of `rotor_forces_moments`. At rest (`V^b = 0`, so",
        "`V_a = 0`) the rotor model is `T_i = k*n_i^2`, `Q_i = kq*n_i^2` with",
        "`k = rho*D^4*CT0`, `kq = rho*D^5*CQ0`; the wrench is linear in the squared",
        "speeds and `G` is its Jacobian with respect to them:",
        "`G = [[k, k, k, k], (l/2)*k*[-1, -1, 1, 1], (l/2)*k*[1, -1, -1, 1], kq*[-1, 1, -1, 1]]`",
        "for the docs/model.md layout and spins.",
    ],
    "angular_momentum": [
        "Total angular momentum `H_total = J*omega + h_r` (kg m^2/s), body axes (seed problem 1).",
        "",
        "`J*omega` is the airframe's (seed eq. 4), `h_r = [0, 0, Jp*2*pi*(n1 - n2 + n3 - n4)]`",
        "the rotors' spin momentum, a vector (docs/model.md errata 1).",
    ],
}


def blocks_model():
    af = QUADROTOR_AIRFRAME
    docs = QUADROTOR_BLOCK_DOCS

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
            "drag_force", docs["drag_force"], [InputSpec("velocity_body", VELOCITY_BODY), ROTOR_SPEEDS_IN, PARAMS_IN],
            [vector("F_A", "lumped drag force `F_A^b` in body axes (N)", BODY_AXES)],
            lambda v, n, params: [forces.drag_force(v, n, P(params))],
        ),
        FunctionSpec(
            "rotor_thrust_torque", docs["rotor_thrust_torque"],
            [ROTOR_SPEEDS_IN, InputSpec("velocity_body", VELOCITY_BODY), PARAMS_IN],
            [
                vector("T", "thrust of each rotor along `-z_b` (N)", ("T1", "T2", "T3", "T4")),
                vector("Q", "torque of each rotor about its spin axis (N m)", ("Q1", "Q2", "Q3", "Q4")),
            ],
            lambda n, v, params: list(forces.rotor_thrust_torque(af, n, v, P(params))),
        ),
        FunctionSpec(
            "rotor_forces_moments", docs["rotor_forces_moments"],
            [ROTOR_SPEEDS_IN, InputSpec("velocity_body", VELOCITY_BODY), PARAMS_IN],
            [
                vector("F_T", "total rotor force `F_T` in body axes (N)", BODY_AXES),
                vector("moments", "rotor moment `[L, M, N]` about the body axes (N m)", ("L", "M", "N")),
            ],
            lambda n, v, params: list(forces.rotor_forces_moments(af, n, v, P(params))),
        ),
        FunctionSpec(
            "allocation_matrix", docs["allocation_matrix"], [PARAMS_IN],
            [OutputSpec("G", "allocation matrix: `[T, L, M, N] = G * [n1^2, n2^2, n3^2, n4^2]`"
                        " (N and N m per (rev/s)^2), zero inflow", WRENCH_LABELS, SQUARED_SPEED_LABELS)],
            lambda params: [forces.allocation_matrix(af, P(params))],
        ),
        FunctionSpec(
            "angular_momentum", docs["angular_momentum"],
            [InputSpec("rates", RATES), ROTOR_SPEEDS_IN, PARAMS_IN],
            [vector("H_total", "total angular momentum `J*omega + h_r` in body axes (kg m^2/s)", BODY_AXES)],
            lambda w, n, params: [momentum.angular_momentum_total(af, w, n, P(params))],
        ),
    ]
    doc = [
        "Building blocks of the derivation, each on its own (docs/model.md \"Building blocks the derivation exposes\").",
        "",
        "Rotations and Euler-rate kinematics, gravity in body axes, NED velocity, body velocity",
        "from NED with its derivatives by roll and pitch, lumped drag, rotor thrust and torque,",
        "rotor forces and moments, the static allocation matrix, total angular momentum.",
    ]
    return ModelSpec("blocks", doc, functions, [])


MODELS = (rigid_body_model, quadrotor_model, quadrotor_quat_model, blocks_model)

# Airframe files (codegen/airframes/NAME.toml) whose models the derivation
# builds and exports, Euler and quaternion: `airframe_models(name)`. The
# folder is the list: every file but the seed's quadrotor, whose models
# are `MODELS`' own.
AIRFRAMES = tuple(name for name in airframe.shipped() if name != QUADROTOR_AIRFRAME.name)


def airframe_model(name, attitude):
    """The model of the airframe file `name` with the attitude `attitude` ("euler" or "quaternion").

    Named `name` (Euler) or `name_quat`; `dynamics`, `jacobians`,
    `dynamics_and_jacobians`, the static `allocation_matrix` of the rotor
    table, and for the quaternion attitude the conversions to and from Euler
    angles; the constant tables `axis`, `turning` and `px4_motor`.
    """
    af = airframe.load(name)
    rotors = rotor_speed_vector(af)
    parameters = parameter_vector(af)
    state, valid_where = {
        "euler": (STATE, EULER_VALIDITY),
        "quaternion": (QUAT_STATE, "at any attitude (a quaternion has no gimbal lock)"),
    }[attitude]
    functions = _model_functions(models.multirotor_dynamics(af, attitude), state, rotors, parameters, valid_where)
    view = params_view(af)
    functions.append(allocation_function(af, rotors, parameters, lambda symbols: view(*symbols)))
    if attitude == "quaternion":
        functions += _quaternion_conversions()
    model = name + ATTITUDE_SUFFIXES[attitude]
    doc = [
        f"{af.doc}",
        "",
        f"Multirotor flight dynamics from the rotor table of codegen/airframes/{name}.toml"
        " (docs/model.md \"Multirotors from a rotor table\"),",
        f"{af.rotor_count} rotors, rotor-speed input; "
        + ("Z-Y-X Euler angles." if attitude == "euler" else "a unit quaternion attitude, no singular attitude."),
    ]
    return ModelSpec(model, doc, functions, [], multirotor_kind(af, attitude))


def airframe_models(name):
    """The Euler and quaternion models of the airframe file `name`."""
    return [airframe_model(name, attitude) for attitude in ATTITUDE_SUFFIXES]


def render_airframes(names=AIRFRAMES):
    """`{file name: JSON text}` of the airframe models of `names`, as `render` writes the exported ones."""
    files = {}
    for name in names:
        for spec in airframe_models(name):
            files[f"{spec.name}.json"] = dumps(model_ir(spec))
    return files


def render():
    """`{file name: JSON text}` of every IR file: `MODELS`, then the airframe models of `AIRFRAMES`."""
    files = {}
    for make_model in MODELS:
        spec = make_model()
        files[f"{spec.name}.json"] = dumps(model_ir(spec))
    files.update(render_airframes())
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
