"""The multirotors of the airframe files (`export.AIRFRAMES`: quad_x, hex_x, octa_cox)
against the numpy reference, PX4's effectiveness matrix and PX4's geometry
files, and the signs and symmetries docs/model.md "Multirotors from a rotor
table" states.

The PX4 facts are transcribed here from PX4-Autopilot (read, not copied):
the geometry files `src/lib/mixer/MultirotorMixer/geometries/{quad_x,hex_x,octa_cox}.toml`,
the x500 SITL airframe `ROMFS/px4fmu_common/init.d-posix/airframes/4001_gz_x500`
and the effectiveness of `ActuatorEffectivenessRotors::computeEffectivenessMatrix`
(`src/modules/control_allocator/VehicleActuatorEffectiveness/ActuatorEffectivenessRotors.cpp`).
"""

import math

import casadi as ca
import numpy as np
import pytest

import airframe
import artifacts
import export
import forces
import params
import reference
from agreement import assert_matches_reference, extended
from conftest import (
    QUATERNION_SLICE, airframe_ir_files, airframe_vectors, casadi_function, default_parameters, evaluate, ir_function,
    random_parameters, random_quat_state, random_state, random_vector,
)
from test_jacobians import check_jacobians
from test_spec import section_table, unquote

ATTITUDES = (("euler", ""), ("quaternion", "_quat"))
MODELS = [(name, attitude, name + suffix) for name in export.AIRFRAMES for attitude, suffix in ATTITUDES]
MODEL_IDS = [model for _name, _attitude, model in MODELS]

# PX4's geometry files: (position with unit arms, turning direction) per motor, in motor order.
PX4_GEOMETRY = {
    "quad_x": [  # quad_x.toml
        ((0.707107, 0.707107, 0.0), "ccw"),    # front_right
        ((-0.707107, -0.707107, 0.0), "ccw"),  # rear_left
        ((0.707107, -0.707107, 0.0), "cw"),    # front_left
        ((-0.707107, 0.707107, 0.0), "cw"),    # rear_right
    ],
    "hex_x": [  # hex_x.toml
        ((0.0, 1.0, 0.0), "cw"),             # mid_right
        ((0.0, -1.0, 0.0), "ccw"),           # mid_left
        ((0.866025, -0.5, 0.0), "cw"),       # front_left
        ((-0.866025, 0.5, 0.0), "ccw"),      # rear_right
        ((0.866025, 0.5, 0.0), "ccw"),       # front_right
        ((-0.866025, -0.5, 0.0), "cw"),      # rear_left
    ],
    "octa_cox": [  # octa_cox.toml
        ((0.707107, 0.707107, -0.1), "ccw"),    # front_right_top
        ((0.707107, -0.707107, -0.1), "cw"),    # front_left_top
        ((-0.707107, -0.707107, -0.1), "ccw"),  # rear_left_top
        ((-0.707107, 0.707107, -0.1), "cw"),    # rear_right_top
        ((0.707107, -0.707107, 0.1), "ccw"),    # front_left_bottom
        ((0.707107, 0.707107, 0.1), "cw"),      # front_right_bottom
        ((-0.707107, 0.707107, 0.1), "ccw"),    # rear_right_bottom
        ((-0.707107, -0.707107, 0.1), "cw"),    # rear_left_bottom
    ],
}
PX4_AXIS = (0.0, 0.0, -1.0)  # [rotor_default] axis of the three files, CA_ROTOR{i}_AZ's default
# 4001_gz_x500: CA_ROTOR{i}_PX, _PY, _KM (PZ left at its default 0).
X500 = [(0.13, 0.22, 0.05), (-0.13, -0.20, 0.05), (0.13, -0.22, -0.05), (-0.13, 0.20, -0.05)]
# The arm length of hex_x.toml and octa_cox.toml, whose PX4 positions have unit arms.
ARM = 0.35


def state_for(attitude, rng):
    return random_state(rng) if attitude == "euler" else random_quat_state(rng)


def reference_function(name, attitude):
    multirotor = reference.Multirotor(name)
    return multirotor.xdot if attitude == "euler" else multirotor.quat_xdot


def vector_of(values, vector):
    return np.array([values[label] for label in vector.labels], dtype=float)


def hover(af, p):
    """Every rotor at `n_h = sqrt(m*g/(N*k))`, `k = rho*D^4*CT0`, level and at rest."""
    k = p["rho"] * p["D"] ** 4 * p["CT0"]
    return math.sqrt(p["m"] * p["g"] / (af.rotor_count * k))


# The reference ------------------------------------------------------------------

@pytest.mark.parametrize("name, attitude, model", MODELS, ids=MODEL_IDS)
def test_dynamics_match_reference(name, attitude, model, rng):
    _af, rotors, parameters = airframe_vectors(name)
    function = reference_function(name, attitude)
    for _ in range(30):
        a = random_parameters(parameters, rng)
        x, n = state_for(attitude, rng), random_vector(rotors, rng)
        assert_matches_reference(model, "dynamics", [x, n, vector_of(a, parameters)],
                                 {"xdot": extended(function, x, n, a)}, function)


@pytest.mark.parametrize("name, attitude, model", MODELS, ids=MODEL_IDS)
def test_jacobians_match_reference(name, attitude, model, rng):
    _af, rotors, parameters = airframe_vectors(name)
    function = reference_function(name, attitude)
    for _ in range(8):
        a = random_parameters(parameters, rng)
        x, n = state_for(attitude, rng), random_vector(rotors, rng)
        check_jacobians(model, x, n, vector_of(a, parameters), function, [a])


def test_the_quadrotor_reference_is_the_square_of_side_l():
    """The reference reads quadrotor.toml: rotor i at `(l/2) * corner`, corners going round from front-right."""
    a = dict(params.DEFAULT_AIRFRAME)
    positions = np.array(reference.QUADROTOR.positions(a))
    np.testing.assert_array_equal(positions, a["l"] / 2 * np.array([[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]]))
    np.testing.assert_array_equal(reference.QUADROTOR.turning, [-1.0, 1.0, -1.0, 1.0])


# PX4 ------------------------------------------------------------------------------

def px4_effectiveness(positions, axes, ct, km):
    """PX4's effectiveness matrix, rows `[Mx, My, Mz, Fx, Fy, Fz]`, one column per rotor.

    Transcribed from `ActuatorEffectivenessRotors::computeEffectivenessMatrix`
    (src/modules/control_allocator/VehicleActuatorEffectiveness/ActuatorEffectivenessRotors.cpp):
    the axis normalized, `thrust = ct * axis`, `moment = ct * position.cross(axis) - ct * km * axis`.
    """
    E = np.zeros((6, len(positions)))
    for i, (position, axis) in enumerate(zip(positions, axes)):
        axis = np.asarray(axis, float) / np.linalg.norm(axis)
        thrust = ct * axis
        moment = ct * np.cross(position, axis) - ct * km[i] * axis
        E[0:3, i] = moment
        E[3:6, i] = thrust
    return E


@pytest.mark.parametrize("name", export.AIRFRAMES)
def test_allocation_matrix_is_px4_effectiveness(name, rng):
    """`G` (rows X, Y, Z, L, M, N) against PX4's formula from the same geometry: `CT = k`, `KM = k_i * D*CQ0/CT0`."""
    af, _rotors, parameters = airframe_vectors(name)
    model = name  # the Euler and quaternion models share the rotor table
    for p in [default_parameters(parameters)] + [random_parameters(parameters, rng) for _ in range(10)]:
        (G,) = evaluate(casadi_function(model, "allocation_matrix"), vector_of(p, parameters))
        positions = [np.array([p[f"{c}{r.number}"] for c in "xyz"]) for r in af.rotors]
        k = p["rho"] * p["D"] ** 4 * p["CT0"]
        km = [r.turning * p["D"] * p["CQ0"] / p["CT0"] for r in af.rotors]
        E = px4_effectiveness(positions, [r.axis for r in af.rotors], k, km)
        expected = np.vstack([E[3:6], E[0:3]])  # PX4's rows [Mx, My, Mz, Fx, Fy, Fz], force first here
        np.testing.assert_allclose(G, expected, rtol=1e-12, atol=1e-15 * np.max(np.abs(expected)),
                                   err_msg=f"{name}: allocation matrix vs PX4's effectiveness (rows X, Y, Z, L, M, N)")
    (G_quat,) = evaluate(casadi_function(name + "_quat", "allocation_matrix"), vector_of(p, parameters))
    np.testing.assert_array_equal(G_quat, G)


def test_quad_x_is_px4_quad_x_with_the_x500_positions():
    af = airframe.load("quad_x")
    for rotor, (px, py, km), (unit, direction) in zip(af.rotors, X500, PX4_GEOMETRY["quad_x"]):
        where = f"quad_x.toml rotor {rotor.number}"
        assert rotor.px4_motor == rotor.number, where
        assert rotor.position == (px, py, 0.0), f"{where}: CA_ROTOR{rotor.number - 1}_PX/PY of 4001_gz_x500"
        assert rotor.turning == math.copysign(1, km), f"{where}: the sign of CA_ROTOR{rotor.number - 1}_KM"
        assert rotor.direction == direction, f"{where}: PX4 quad_x.toml's direction"
        assert np.all(np.sign(rotor.position[:2]) == np.sign(unit[:2])), f"{where}: PX4 quad_x.toml's quadrant"
        assert rotor.axis == PX4_AXIS, where


@pytest.mark.parametrize("name", ["hex_x", "octa_cox"])
def test_hex_x_and_octa_cox_are_px4_geometries_with_arms_of_035_m(name):
    af = airframe.load(name)
    assert af.rotor_count == len(PX4_GEOMETRY[name])
    for rotor, (unit, direction) in zip(af.rotors, PX4_GEOMETRY[name]):
        where = f"{name}.toml rotor {rotor.number} vs PX4 {name}.toml"
        assert rotor.px4_motor == rotor.number and rotor.direction == direction, where
        np.testing.assert_allclose(rotor.position[:2], ARM * np.array(unit[:2]), atol=1e-6, err_msg=where)
        assert rotor.position[2] == unit[2] and rotor.axis == PX4_AXIS, where


def test_octa_cox_pairs_turn_in_opposite_directions():
    af = airframe.load("octa_cox")
    top = [r for r in af.rotors if r.position[2] < 0]
    bottom = [r for r in af.rotors if r.position[2] > 0]
    assert len(top) == len(bottom) == 4
    for upper in top:
        (lower,) = [r for r in bottom if r.position[:2] == upper.position[:2]]
        assert (upper.position[2], lower.position[2]) == (-0.1, 0.1)
        assert upper.turning == -lower.turning, (upper.number, lower.number)


# Signs -----------------------------------------------------------------------------

def hover_B(name, attitude):
    af, rotors, parameters = airframe_vectors(name)
    p = default_parameters(parameters)
    assert p["Jxz"] == 0.0  # so that roll does not leak into yaw
    x = np.zeros(len((params.STATE if attitude == "euler" else params.QUAT_STATE).labels))
    if attitude == "quaternion":
        x[QUATERNION_SLICE.start] = 1.0
    model = name + dict(ATTITUDES)[attitude]
    n = np.full(af.rotor_count, hover(af, p))
    (xdot,) = evaluate(casadi_function(model, "dynamics"), x, n, vector_of(p, parameters))
    np.testing.assert_allclose(xdot.ravel(), 0.0, atol=1e-12, err_msg=f"{model}: hover is an equilibrium")
    _A, B = evaluate(casadi_function(model, "jacobians"), x, n, vector_of(p, parameters))
    labels = (params.STATE if attitude == "euler" else params.QUAT_STATE).labels
    return {label: B[labels.index(label)] for label in ("p", "q", "r")}


@pytest.mark.parametrize("attitude", ["euler", "quaternion"])
def test_quad_x_motor_1_rolls_left_pitches_up_and_yaws_right(attitude):
    """quad_x motor 1, front-right, counter-clockwise: negative roll, positive pitch and positive yaw acceleration."""
    B = hover_B("quad_x", attitude)
    assert B["p"][0] < 0 and B["q"][0] > 0 and B["r"][0] > 0, {k: v[0] for k, v in B.items()}


@pytest.mark.parametrize("attitude", ["euler", "quaternion"])
def test_hex_x_motor_1_rolls_left_does_not_pitch_and_yaws_left(attitude):
    """hex_x motor 1, right, clockwise: negative roll, no pitch, negative yaw acceleration."""
    B = hover_B("hex_x", attitude)
    assert B["p"][0] < 0 and B["q"][0] == 0.0 and B["r"][0] < 0, {k: v[0] for k, v in B.items()}


def vertical(name):
    """Whether every thrust axis of the airframe file `name` is `-z_b`."""
    return all(r.axis == PX4_AXIS for r in airframe.load(name).rotors)


@pytest.mark.parametrize("name", [n for n in export.AIRFRAMES if vertical(n)])
def test_each_rotor_yaws_with_its_turning_direction(name):
    """With vertical axes a rotor's yaw moment is its reaction torque alone (docs/model.md
    "Multirotors from a rotor table"); a tilted axis adds the yaw of its horizontal thrust."""
    af = airframe.load(name)
    B = hover_B(name, "euler")
    for i, rotor in enumerate(af.rotors):
        assert np.sign(B["r"][i]) == rotor.turning, f"{name} rotor {rotor.number} ({rotor.direction})"


# Symmetries and sparsity -------------------------------------------------------------

def z_labels(af):
    return [f"z{r.number}" for r in af.rotors]


def test_octa_cox_z_offsets_leave_the_moments_unchanged(rng):
    """With vertical axes `r_i x (T_i a_i)` has no `z_i` term: no function of octa_cox reads a `z_i`,
    and moving the pairs apart or together changes no output, bit for bit."""
    af, rotors, parameters = airframe_vectors("octa_cox")
    zs = [parameters.labels.index(label) for label in z_labels(af)]
    for model in ("octa_cox", "octa_cox_quat"):
        for fn_name in ("dynamics", "jacobians", "dynamics_and_jacobians", "allocation_matrix"):
            fn = ir_function(model, fn_name)
            params_input = [inp["name"] for inp in fn["inputs"]].index("params")
            read = {ins["index"] for ins in fn["instructions"] if ins["op"] == "input" and ins["input"] == params_input}
            assert not read & set(zs), f"{model}.{fn_name} reads a rotor z"
    for _ in range(10):
        p = random_parameters(parameters, rng)
        flat = dict(p, **{label: 0.0 for label in z_labels(af)})
        x, n = random_state(rng), random_vector(rotors, rng)
        stacked = evaluate(casadi_function("octa_cox", "dynamics_and_jacobians"), x, n, vector_of(p, parameters))
        level = evaluate(casadi_function("octa_cox", "dynamics_and_jacobians"), x, n, vector_of(flat, parameters))
        for a, b in zip(stacked, level):
            np.testing.assert_array_equal(a, b)


def test_z_offsets_move_the_moments_of_a_tilted_rotor(tmp_path):
    """The counter-check: with an axis off `z_b` the same z offsets do move the moments (`r_z * a_y` terms)."""
    text = open(airframe.path_of("octa_cox")).read().replace(
        "axis = [0.0, 0.0, -1.0]", "axis = [0.0, 0.6, -0.8]", 1)
    path = tmp_path / "octa_cox.toml"
    path.write_text(text)
    af = airframe.load_file(path)
    view = params.params_view(af)
    p = ca.SX.sym("p", len(view._fields))
    _force, moments = forces.rotor_forces_moments(af, ca.SX.sym("n", af.rotor_count), ca.SX.sym("v", 3),
                                                  view(*ca.vertsplit(p)))
    z1 = view._fields.index("z1")
    assert ca.depends_on(moments[0], p[z1]) and not ca.depends_on(moments[0], p[view._fields.index("z2")])


def pattern(model, fn_name, output):
    fn = ir_function(model, fn_name)
    (out,) = [o for o in fn["outputs"] if o["name"] == output]
    return {(nz["row"], nz["col"]) for nz in out["nonzeros"]}


@pytest.mark.parametrize("name, attitude, model", [m for m in MODELS if vertical(m[0])],
                         ids=[i for i, m in zip(MODEL_IDS, MODELS) if vertical(m[0])])
def test_jacobian_sparsity_is_the_quadrotors(name, attitude, model):
    """The thrust axes are constants, so every layout with vertical axes has the quadrotor's A, and B's
    columns are all the quadrotor's column."""
    quadrotor = "quadrotor" + dict(ATTITUDES)[attitude]
    assert pattern(model, "jacobians", "A") == pattern(quadrotor, "jacobians", "A")
    column = {row for row, col in pattern(quadrotor, "jacobians", "B") if col == 0}
    count = airframe.load(name).rotor_count
    assert pattern(model, "jacobians", "B") == {(row, col) for row in column for col in range(count)}


def test_the_per_call_cost_grows_with_the_rotor_count():
    totals = {model: {fn["name"]: fn["op_counts"]["total"] for fn in ir_function_file(model)["functions"]}
              for _n, _a, model in MODELS}
    by_rotors = sorted(export.AIRFRAMES, key=lambda name: airframe.load(name).rotor_count)
    counts = [airframe.load(name).rotor_count for name in by_rotors]
    for suffix in ("", "_quat"):
        costs = [totals[name + suffix]["dynamics_and_jacobians"] for name in by_rotors]
        for (fewer, more), (cheaper, dearer) in zip(zip(counts, counts[1:]), zip(costs, costs[1:])):
            assert fewer == more or cheaper < dearer, (by_rotors, costs)


def ir_function_file(model):
    return airframe_ir_files()[f"{model}.json"]


def test_the_rust_parser_accepts_the_airframe_models():
    artifacts.rust_check(export.render_airframes())


# docs/model.md -----------------------------------------------------------------------

@pytest.mark.parametrize("name", airframe.shipped())
def test_the_numbering_table_of_docs_is_the_file(name):
    """docs/model.md "Airframe `NAME`": number, where, position, turning direction and PX4 motor of every rotor."""
    rows = section_table(f"Airframe `{name}`")
    af = airframe.load(name)
    where = f'docs/model.md "Airframe `{name}`" table vs codegen/airframes/{name}.toml'
    assert len(rows) == af.rotor_count, where
    for row, rotor in zip(rows, af.rotors):
        position = tuple(float(c) for c in unquote(row["position `(x_i, y_i, z_i)`"]).strip("()").split(","))
        assert int(row["rotor"]) == rotor.number and row["where"] == rotor.name, where
        assert position == rotor.position, f"{where}: rotor {rotor.number} position"
        assert row["turning"] == rotor.direction_words, f"{where}: rotor {rotor.number} turning"
        assert int(row["PX4 motor"]) == rotor.px4_motor, f"{where}: rotor {rotor.number} PX4 motor"
        if "axis `a_i`" in row:
            axis = tuple(float(c) for c in unquote(row["axis `a_i`"]).strip("()").split(","))
            np.testing.assert_allclose(axis, rotor.axis, atol=5e-7, err_msg=f"{where}: rotor {rotor.number} axis")
        else:
            assert rotor.axis == PX4_AXIS, f"{where}: rotor {rotor.number}: an axis off -z_b needs the axis column"


@pytest.mark.parametrize("name", export.AIRFRAMES)
def test_the_sampling_box_keeps_the_discs_of_one_plane_apart(name):
    """Every point of the parameters' sampling box is a valid airframe: two rotors turning in one plane
    (the same default z) stay more than the largest sampled `D` apart, however far each moves."""
    af, _rotors, parameters = airframe_vectors(name)
    ((_kind, (_low, d_max)),) = parameters.entry("D").sample.items()
    for label in parameters.labels:
        if label[0] in "xyz" and label[1:].isdigit():
            ((_kind, (low, high)),) = parameters.entry(label).sample.items()
            assert low < parameters.entry(label).default < high, label
    for i, a in enumerate(af.rotors):
        for b in af.rotors[i + 1:]:
            if a.position[2] != b.position[2]:
                continue
            boxes = [[parameters.entry(f"{c}{r.number}").sample["uniform"] for c in "xy"] for r in (a, b)]
            # the closest the two rotors' boxes get, in x and in y
            gap = [max(0.0, lo2 - hi1, lo1 - hi2) for (lo1, hi1), (lo2, hi2) in zip(*boxes)]
            assert math.hypot(*gap) > d_max, f"{name}: rotors {a.number} and {b.number}"
    planes = {r.position[2] for r in af.rotors}
    for r in af.rotors:  # a rotor's z range reaches no other plane
        ((_kind, (low, high)),) = parameters.entry(f"z{r.number}").sample.items()
        assert all(not (low <= z <= high) for z in planes - {r.position[2]}), r.number
