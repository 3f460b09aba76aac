"""The spec pins: hand-derived closed forms of docs/model.md, in one place.

Each test checks one section of docs/model.md against the derivation, and a
failure names that section and the formula (`agreement.assert_matches_spec`
or the assertion's message). An edit of the model that moves one of these
closed forms edits docs/model.md and the pin here together; every other
Python test checks properties or compares with `reference.py`, so it
follows the edit without a change.

The tables of docs/model.md ("State", "Parameters", "Rotor layout and
spin") are read from the file itself and compared with `params.py` and the
IR, so they are stated once, in the spec.
"""

import math
import os
import re
from decimal import Decimal

import numpy as np
import pytest

import ir
import params
from agreement import assert_matches_spec
from conftest import (
    CODEGEN, casadi_function, evaluate, ir_files, param_vector, random_airframe, random_state, random_vector,
)

MODEL_MD = os.path.join(os.path.dirname(CODEGEN), "docs", "model.md")
X = {label: i for i, label in enumerate(params.STATE.labels)}
XQ = {label: i for i, label in enumerate(params.QUAT_STATE.labels)}
ROTORS = params.ROTOR_SPEEDS.labels


def section_table(heading):
    """The first Markdown table under the heading `heading` of docs/model.md, as one dict per row."""
    with open(MODEL_MD, encoding="utf-8") as f:
        lines = f.read().splitlines()
    starts = [i for i, line in enumerate(lines) if re.fullmatch(r"#+ " + re.escape(heading), line.strip())]
    assert starts, f'docs/model.md has no section "{heading}"'
    rows = []
    for line in lines[starts[0] + 1:]:
        if line.startswith("#"):
            break
        if line.startswith("|"):
            rows.append([cell.strip() for cell in line.strip().strip("|").split("|")])
        elif rows:
            break
    assert len(rows) > 2, f'docs/model.md "{heading}": no table'
    header, _rule, *body = rows
    return [dict(zip(header, row)) for row in body]


def unquote(cell):
    return cell.strip().strip("`")


def state(**values):
    """A 12-state with the named entries set, the others zero."""
    x = np.zeros(len(params.STATE.labels))
    for label, value in values.items():
        x[X[label]] = value
    return x


def airframes(count=5, seed=7):
    """The default airframe, then random ones from the parameters' sampling ranges."""
    rng = np.random.default_rng(seed)
    return [("default", dict(params.DEFAULT_AIRFRAME))] + [(f"random{i}", random_airframe(rng)) for i in range(count)]


def inertia(a):
    """docs/model.md "Parameters": `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`."""
    return np.array([[a["Jx"], 0.0, -a["Jxz"]], [0.0, a["Jy"], 0.0], [-a["Jxz"], 0.0, a["Jz"]]])


# docs/model.md "Rotor layout and spin": corners in units of l/2 and spins, from its table.
def rotor_layout():
    corners, spins = [], []
    for row in section_table("Rotor layout and spin"):
        x, y, _z = (unquote(row["`(x_i, y_i, z_i)`"]).strip("()")).split(",")
        corners.append([1.0 if c.strip().startswith("+") else -1.0 for c in (x, y)])
        spins.append(float(row["spin `s_i`"]))
    return np.array(corners), np.array(spins)


CORNERS, SPIN = rotor_layout()


# The tables -------------------------------------------------------------------

SINGLE_ENTRY_CONSTRAINTS = {"> 0": ir.POSITIVE, ">= 0": ir.NON_NEGATIVE, "": ir.FREE}


def test_parameter_table_is_params_py():
    """docs/model.md "Parameters": names in order, units, the default airframe, single-entry constraints."""
    rows = section_table("Parameters")
    where = 'docs/model.md "Parameters" table vs codegen/params.py PARAMETER_ENTRIES'
    documented, declared = [unquote(r["name"]) for r in rows], list(params.QUADROTOR_PARAMETERS.labels)
    assert documented == declared, (
        f"{where}: names, in order; only in docs/model.md {sorted(set(documented) - set(declared))},"
        f" only in params.py {sorted(set(declared) - set(documented))}"
    )
    assert [int(r["index"]) for r in rows] == list(range(len(rows))), f"{where}: the index column"
    for row, entry in zip(rows, params.PARAMETER_ENTRIES):
        name = entry.label
        assert row["unit"] == entry.unit, f"{where}: unit of {name}"
        assert float(row["default airframe"]) == entry.default, f"{where}: default airframe value of {name}"
        assert params.DEFAULT_AIRFRAME[name] == entry.default, f"params.DEFAULT_AIRFRAME[{name!r}]"
        match = re.match(r"`([^`]*)`", row["physical constraint"])
        rule = match.group(1) if match else row["physical constraint"]
        if rule in SINGLE_ENTRY_CONSTRAINTS:  # the others relate several parameters (validate's rules)
            assert entry.constraint == SINGLE_ENTRY_CONSTRAINTS[rule], f"{where}: constraint of {name} is `{rule}`"
    # "rigid_body takes the mass properties m to Jxz, with the same defaults"
    labels = params.QUADROTOR_PARAMETERS.labels
    assert params.RIGID_BODY_PARAMETERS.labels == labels[: labels.index("Jxz") + 1], (
        'docs/model.md "Parameters": rigid_body takes `m` to `Jxz`'
    )
    assert params.RIGID_BODY_PARAMETERS.defaults == params.QUADROTOR_PARAMETERS.defaults[: len(params.RIGID_BODY_PARAMETERS.labels)]


def test_state_table_is_params_py():
    rows = section_table("State")
    where = 'docs/model.md "State" table vs codegen/params.py STATE_ENTRIES'
    assert [unquote(r["name"]) for r in rows] == list(params.STATE.labels), f"{where}: names, in order"
    assert [r["unit"] for r in rows] == list(params.STATE.units), f"{where}: units"


def test_rotor_layout_is_the_ir_rotor_table():
    rotors = ir_files()["quadrotor.json"]["kind"]["rotors"]
    where = 'docs/model.md "Rotor layout and spin" table vs the IR kind (the rotor table of codegen/airframes/quadrotor.toml)'
    # positions `scale * l`, the corners in units of `l/2`; the seed's spin is the opposite of PX4's turning
    assert [[2 * c["scale"] for c in r["position"][:2]] for r in rotors] == CORNERS.tolist(), where
    assert all(c["parameter"] == "l" for r in rotors for c in r["position"]), where
    assert [-r["turning"] for r in rotors] == list(SPIN), where


# Gravity (seed eq. 15), errata 3 and 4 -----------------------------------------

def test_gravity_formula_at_random_attitudes(rng):
    for _ in range(20):
        phi, theta, psi = euler = random_vector(params.EULER, rng)
        m, g = m_g = random_vector(params.MASS_GRAVITY, rng)
        expected = m * g * np.array([-math.sin(theta), math.cos(theta) * math.sin(phi), math.cos(theta) * math.cos(phi)])
        assert_matches_spec("blocks", "gravity_body", [euler, m_g], {"F_g": expected}, "Gravity",
                            "F_g^b = m*g * [-s_th, c_th*s_phi, c_th*c_phi]")


def test_erratum_3_gravity_points_down_in_ned():
    assert_matches_spec("blocks", "gravity_body", [[0.0, 0.0, 1.3], [2.0, 9.81]], {"F_g": [0.0, 0.0, 2.0 * 9.81]},
                        "Seed errors and their corrections", "erratum 3: level attitude gives F_g^b = [0, 0, +m*g]")


# docs/model.md "The F-15 case, worked out": 82,000 lb at theta = 60 deg, phi = 45 deg, g = 9.81.
F15_MASS = 82000 * 0.45359237
F15_GRAVITY_BODY = np.array([-315994.29, 129004.13, 129004.13])
F15_WHERE = 'docs/model.md "The F-15 case, worked out" (erratum 4): F_g^b = [-315994.29, 129004.13, 129004.13] N'


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0])
def test_erratum_4_f15_gravity(yaw_deg):
    euler = np.radians([45.0, 60.0, yaw_deg])
    (F_g,) = evaluate(casadi_function("blocks", "gravity_body"), euler, [F15_MASS, 9.81])
    assert F15_MASS == pytest.approx(37194.57434, abs=1e-5), F15_WHERE
    np.testing.assert_allclose(F_g.ravel(), F15_GRAVITY_BODY, rtol=0, atol=0.006, err_msg=F15_WHERE)
    assert np.linalg.norm(F_g) == pytest.approx(364878.77, abs=0.006), F15_WHERE
    # The same through the rigid-body model at rest: nothing else moves.
    x = state(p_n=100.0, p_e=-50.0, p_d=-3000.0, phi=euler[0], theta=euler[1], psi=euler[2])
    body = {"m": F15_MASS, "g": 9.81, "Jx": 3.1e4, "Jy": 2.1e5, "Jz": 2.3e5, "Jxz": -9.0e2}  # J unused at rest
    (xdot,) = evaluate(casadi_function("rigid_body", "dynamics"), x, np.zeros(len(params.WRENCH.labels)),
                       param_vector(body, params.RIGID_BODY_PARAMETERS))
    velocity = [X[s] for s in params.VELOCITY_BODY.labels]
    np.testing.assert_allclose(F15_MASS * xdot.ravel()[velocity], F15_GRAVITY_BODY, rtol=0, atol=0.006, err_msg=F15_WHERE)
    np.testing.assert_array_equal(np.delete(xdot.ravel(), velocity), 0.0, err_msg=F15_WHERE + ": at rest")


# Kinematics and the momentum balance ------------------------------------------

# Unit mass and inertia, no gravity: only the kinematics move.
UNIT_BODY = {"m": 1.0, "g": 0.0, "Jx": 1.0, "Jy": 1.0, "Jz": 1.0, "Jxz": 0.0}


def test_erratum_5_position_rate_east_uses_sin_psi():
    phi, theta, psi, u = 0.3, 0.5, 1.1, 2.0
    body = UNIT_BODY
    expected = state(p_n=u * math.cos(theta) * math.cos(psi), p_e=u * math.cos(theta) * math.sin(psi),
                     p_d=-u * math.sin(theta))
    assert_matches_spec(
        "rigid_body", "dynamics", [state(phi=phi, theta=theta, psi=psi, u=u), np.zeros(len(params.WRENCH.labels)),
                                   param_vector(body, params.RIGID_BODY_PARAMETERS)],
        {"xdot": expected}, "Kinematics (both models)",
        "erratum 5: p_n_dot = u*c_th*c_psi, p_e_dot = u*c_th*s_psi (not s_phi), p_d_dot = -u*s_th; nothing else moves",
    )


def test_erratum_2_momentum_balance_by_hand(rng):
    """`p_dot = (Jz*L + Jxz*N + Jxz*(Jx - Jy + Jz)*p*q - (Jz^2 - Jy*Jz + Jxz^2)*q*r)/G`, ... with `h = 0`."""
    for _ in range(10):
        a = random_airframe(rng)
        Jx, Jy, Jz, Jxz = (a[k] for k in ("Jx", "Jy", "Jz", "Jxz"))
        L, M, N = random_vector(params.WRENCH, rng)[3:6]
        p, q, r = random_vector(params.RATES, rng)
        G = Jx * Jz - Jxz**2
        expected = state(
            p=(Jz * L + Jxz * N + Jxz * (Jx - Jy + Jz) * p * q - (Jz**2 - Jy * Jz + Jxz**2) * q * r) / G,
            q=(M + (Jz - Jx) * p * r - Jxz * (p**2 - r**2)) / Jy,
            r=(Jxz * L + Jx * N + (Jx**2 - Jx * Jy + Jxz**2) * p * q - Jxz * (Jx - Jy + Jz) * q * r) / G,
        )
        x = state(p=p, q=q, r=r)
        rates = [X[s] for s in params.RATES.labels]
        expected[np.setdiff1d(np.arange(len(x)), rates)] = np.nan  # the rates' rows only
        assert_matches_spec(
            "rigid_body", "dynamics", [x, [0, 0, 0, L, M, N], param_vector(a, params.RIGID_BODY_PARAMETERS)],
            {"xdot": expected},
            "Momentum balance in body axes",
            {f"xdot[{s}]": f"erratum 2: {s}_dot of the component-by-component form, h = 0" for s in params.RATES.labels},
        )


def test_erratum_1_rotor_momentum_is_a_vector_along_z(rng):
    a = random_airframe(rng)
    n = np.array([50.0, 60.0, 70.0, 40.0])
    assert_matches_spec(
        "blocks", "angular_momentum", [np.zeros(3), n, param_vector(a, params.BLOCK_PARAMETERS)],
        {"H_total": [0.0, 0.0, a["Jp"] * 2 * math.pi * np.dot(SPIN, n)]}, "Angular momentum of the rotors",
        "erratum 1: h_r = [0, 0, Jp*2*pi*(n1 - n2 + n3 - n4)] at omega = 0",
    )


def test_erratum_6_gravity_drag_and_rotor_momentum_are_in_the_equations():
    a = dict(params.DEFAULT_AIRFRAME, Jxz=0.001)
    n = np.array([60.0, 70.0, 60.0, 70.0])
    x = state(u=2.0, v=-1.0, w=0.5)
    k = a["rho"] * a["CT0"] * a["D"] ** 4
    V = x[[X["u"], X["v"], X["w"]]]
    drag = -k * np.sum(n**2) * a["Kc"] * V
    thrust = a["rho"] * a["D"] ** 4 * (a["CT0"] * n**2).sum()
    expected = np.full(len(x), np.nan)  # the velocity rows only
    expected[[X["u"], X["v"], X["w"]]] = drag / a["m"] + np.array([0.0, 0.0, a["g"] - thrust / a["m"]])
    assert_matches_spec(
        "quadrotor", "dynamics", [x, n, param_vector(a)], {"xdot": expected}, "Model `quadrotor`",
        "erratum 6: V_dot = (F_T + F_g^b + F_A^b)/m at level attitude, omega = 0, with"
        " F_A^b = -rho*CT0*D^4*sum(n_i^2)*Kc*V^b (\"Lumped drag\")",
    )
    # Rotor momentum: with rates, omega_dot changes by -J^-1 (omega x h_r).
    x = state(u=2.0, v=-1.0, w=0.5, p=0.8, q=-0.5, r=0.3)
    omega = x[[X[s] for s in params.RATES.labels]]
    (without_jp,) = evaluate(casadi_function("quadrotor", "dynamics"), x, n, param_vector(dict(a, Jp=0.0)))
    h_r = np.array([0.0, 0.0, a["Jp"] * 2 * math.pi * np.dot(SPIN, n)])
    gyro = -np.linalg.solve(inertia(a), np.cross(omega, h_r))
    assert np.linalg.norm(gyro) > 1e-3
    expected = without_jp.ravel().copy()
    expected[[X[s] for s in params.RATES.labels]] += gyro
    assert_matches_spec(
        "quadrotor", "dynamics", [x, n, param_vector(a)], {"xdot": expected}, "Momentum balance in body axes",
        "erratum 6: omega_dot gains -J^-1 (omega x h_r), h_r = [0, 0, Jp*2*pi*(n1 - n2 + n3 - n4)]",
    )


def test_erratum_6_omega_dot_depends_on_rotor_speeds_through_rotor_momentum():
    """d(omega_dot)/dn_i gains `-J^-1 (omega x [0, 0, Jp*2*pi*s_i])` when omega != 0 and Jp != 0."""
    a = dict(params.DEFAULT_AIRFRAME, Jxz=0.002)
    x = state(p=1.0, q=-2.0, r=0.5)
    n = np.full(len(ROTORS), 70.0)
    omega = x[[X[s] for s in params.RATES.labels]]
    _A0, B0 = evaluate(casadi_function("quadrotor", "jacobians"), x, n, param_vector(dict(a, Jp=0.0)))
    expected = B0.copy()
    for i in range(len(ROTORS)):
        dh = np.array([0.0, 0.0, a["Jp"] * 2 * math.pi * SPIN[i]])
        gyro = -np.linalg.solve(inertia(a), np.cross(omega, dh))
        assert abs(gyro[0]) > 1e-3
        expected[[X[s] for s in params.RATES.labels], i] += gyro
    assert_matches_spec(
        "quadrotor", "jacobians", [x, n, param_vector(a)], {"B": expected}, "Momentum balance in body axes",
        "erratum 6: B[omega, n_i] gains -J^-1 (omega x [0, 0, Jp*2*pi*s_i])",
    )


def test_erratum_8_gimbal_lock():
    """`det H = cos(theta)`; at `theta = +-pi/2`, only `phi_dot -+ psi_dot = p` is defined."""
    where = 'docs/model.md "Euler-rate kinematics" (erratum 8)'
    f = casadi_function("blocks", "euler_rate_matrix")
    for phi, theta in [(0.3, 0.2), (-1.0, 1.1), (2.0, -0.7)]:
        (H,) = evaluate(f, [phi, theta, 0.4])
        assert abs(np.linalg.det(H) - math.cos(theta)) < 1e-14, f"{where}: det H(Theta) = cos(theta)"
    p = 5.0
    for theta, sign in [(math.pi / 2, -1.0), (-math.pi / 2, +1.0)]:
        (H,) = evaluate(f, [0.7, theta, 0.0])
        for phi_dot in [0.0, 1.0, 10.0]:
            psi_dot = (phi_dot - p) / -sign  # phi_dot + sign*psi_dot = p
            omega = H @ [phi_dot, 0.0, psi_dot]
            np.testing.assert_allclose(omega, [p, 0.0, 0.0], atol=1e-12,
                                       err_msg=f"{where}: at theta = +-pi/2, p = phi_dot -+ psi_dot, q = r = 0")


def test_erratum_9_state_order_is_position_angles_velocity_rates():
    body = UNIT_BODY
    assert_matches_spec(
        "rigid_body", "dynamics", [state(u=1.0, p=0.5), np.zeros(len(params.WRENCH.labels)),
                                   param_vector(body, params.RIGID_BODY_PARAMETERS)],
        {"xdot": state(p_n=1.0, phi=0.5)}, "State",
        "erratum 9: u moves p_n, p moves phi (x = [pE, Theta, V^b, omega], x_dot in the same order)",
    )


# Rotors ------------------------------------------------------------------------

def test_thrust_is_smooth_at_zero_speed():
    """The multiplied-out polynomial is finite at n = 0 (the advance ratio is not)."""
    a = dict(params.DEFAULT_AIRFRAME, CT1=-0.05, CT2=0.02, CQ1=0.01, CQ2=-0.003)
    Va_over_D = 2.0 / a["D"]
    n = np.zeros(len(ROTORS))
    assert_matches_spec(
        "blocks", "rotor_thrust_torque", [n, [0.0, 0.0, -2.0], param_vector(a, params.BLOCK_PARAMETERS)],
        {"T": np.full(len(n), a["rho"] * a["D"] ** 4 * a["CT2"] * Va_over_D**2),
         "Q": np.full(len(n), a["rho"] * a["D"] ** 5 * a["CQ2"] * Va_over_D**2)},
        "Thrust and torque of one propeller",
        "T_i = rho*D^4*CT2*(V_a/D)^2 and Q_i = rho*D^5*CQ2*(V_a/D)^2 at n_i = 0",
    )


def allocation_by_hand(a):
    """docs/model.md "Forces and moments of the rotors", static allocation: rows T, L, M, N."""
    k = a["rho"] * a["D"] ** 4 * a["CT0"]
    kq = a["rho"] * a["D"] ** 5 * a["CQ0"]
    half = a["l"] / 2
    x, y = CORNERS.T
    return np.vstack([np.full(len(ROTORS), k), -half * y * k, half * x * k, -SPIN * kq])


@pytest.mark.parametrize("label,airframe", airframes())
def test_static_allocation_matrix(label, airframe):
    assert_matches_spec(
        "blocks", "allocation_matrix", [param_vector(airframe, params.BLOCK_PARAMETERS)],
        {"G": allocation_by_hand(airframe)}, "Forces and moments of the rotors",
        "static allocation: [T, L, M, N] = [k; -k*y_i; k*x_i; -s_i*k_Q] n_i^2, k = rho*D^4*CT0, k_Q = rho*D^5*CQ0",
    )


# Hover -------------------------------------------------------------------------

def hover_speed(a):
    """docs/model.md "Hover equilibrium of `quadrotor`": `n_h = sqrt(m*g/(4*rho*D^4*CT0))`."""
    return math.sqrt(a["m"] * a["g"] / (4 * a["rho"] * a["D"] ** 4 * a["CT0"]))


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_speed_is_an_equilibrium(label, airframe):
    rng = np.random.default_rng(3)
    for psi in [0.0, 1.0, -2.5, math.pi]:
        x = state(psi=psi)
        x[[X["p_n"], X["p_e"], X["p_d"]]] = random_state(rng)[[X["p_n"], X["p_e"], X["p_d"]]]
        assert_matches_spec(
            "quadrotor", "dynamics", [x, np.full(len(ROTORS), hover_speed(airframe)), param_vector(airframe)],
            {"xdot": np.zeros(len(x))}, "Hover equilibrium of `quadrotor`",
            "x_dot = 0 at n_i = n_h = sqrt(m*g/(4*rho*D^4*CT0)), level, at rest, any position and yaw",
        )


def hover_linearization(a):
    """A and B at hover with psi = 0, from docs/model.md "A and B at hover, closed form", with each entry's formula."""
    m, g = a["m"], a["g"]
    n_h = hover_speed(a)
    k = a["rho"] * a["D"] ** 4 * a["CT0"]
    k_Q = a["rho"] * a["D"] ** 5 * a["CQ0"]
    d = g * a["Kc"]
    nx, nu = len(params.STATE.labels), len(ROTORS)
    A, B = np.zeros((nx, nx)), np.zeros((nx, nu))
    formulas = {}

    def set_(matrix, name, row, col, value, formula):
        matrix[X[row], col if isinstance(col, int) else X[col]] = value
        formulas[f"{name}[{row}, {col if isinstance(col, str) else ROTORS[col]}]"] = formula

    for pos, vel in zip(("p_n", "p_e", "p_d"), params.VELOCITY_BODY.labels):
        set_(A, "A", pos, vel, 1.0, "A[0..3, 6..9] = I")
    for angle, rate in zip(params.EULER.labels, params.RATES.labels):
        set_(A, "A", angle, rate, 1.0, "A[3..6, 9..12] = I")
    set_(A, "A", "u", "theta", -g, "A[6,4] = -g")
    set_(A, "A", "v", "phi", +g, "A[7,3] = +g")
    set_(A, "A", "u", "u", -d, "A[6..9, 6..9] = -d*I, d = g*Kc")
    set_(A, "A", "v", "v", -d, "A[6..9, 6..9] = -d*I, d = g*Kc")
    set_(A, "A", "w", "w", -d + 4 * a["rho"] * a["D"] ** 3 * a["CT1"] * n_h / m,
         "A[8,8] = -d + 4*rho*D^3*CT1*n_h/m, d = g*Kc")
    J_inv = np.linalg.inv(inertia(a))
    for i in range(nu):
        set_(B, "B", "w", i, -2 * k * n_h / m, "B[8, j] = -2*k*n_h/m")
        x_i, y_i = a["l"] / 2 * CORNERS[i]
        dLMN = 2 * n_h * np.array([-y_i * k, x_i * k, -SPIN[i] * k_Q])
        for rate, value in zip(params.RATES.labels, J_inv @ dLMN):
            set_(B, "B", rate, i, value, "B[9..12, j] = J^-1 * 2*n_h*[-y_i*k, x_i*k, -s_i*k_Q]")
    return A, B, formulas


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_linearization_closed_form(label, airframe):
    A, B, formulas = hover_linearization(airframe)
    x = state(p_n=3.0, p_e=-4.0, p_d=-10.0)
    assert_matches_spec(
        "quadrotor", "jacobians", [x, np.full(len(ROTORS), hover_speed(airframe)), param_vector(airframe)],
        {"A": A, "B": B}, "A and B at hover, closed form", formulas,
    )


def decimal_tolerance(text):
    """Half a unit in the last digit of a rounded value as printed: `"2.943"` -> `5e-4`."""
    return 0.5 * 10.0 ** Decimal(text).as_tuple().exponent


# docs/model.md "A and B at hover, closed form", table "Default airframe, rounded".
DEFAULT_ROUNDED = {
    "k = rho*D^4*CT0": "5.60872e-4",
    "k_Q = rho*D^5*CQ0": "9.32475e-6",
    "n_h (rev/s)": "72.4375",
    "n_h (rad/s)": "455.138",
    "n_h (rpm)": "4346.2",
    "thrust per rotor at hover": "2.943",
    "torque per rotor at hover": "0.0489287",
    "d = g*Kc": "2.1582",
    "B[8, j] = -g/(2*n_h)": "-0.0677136",
    "b_L = b_M": "1.05699",
    "b_N": "0.0603090",
}


def test_default_airframe_rounded_values():
    a = params.DEFAULT_AIRFRAME
    n_h = hover_speed(a)
    p = param_vector(a)
    (G,) = evaluate(casadi_function("blocks", "allocation_matrix"), param_vector(a, params.BLOCK_PARAMETERS))
    T, Q = evaluate(casadi_function("blocks", "rotor_thrust_torque"), np.full(len(ROTORS), n_h), np.zeros(3),
                    param_vector(a, params.BLOCK_PARAMETERS))
    A, B = evaluate(casadi_function("quadrotor", "jacobians"), state(), np.full(len(ROTORS), n_h), p)
    n1 = 0
    got = {
        "k = rho*D^4*CT0": G[0, n1],
        "k_Q = rho*D^5*CQ0": -SPIN[n1] * G[3, n1],
        "n_h (rev/s)": n_h,
        "n_h (rad/s)": 2 * math.pi * n_h,
        "n_h (rpm)": 60 * n_h,
        "thrust per rotor at hover": T[n1, 0],
        "torque per rotor at hover": Q[n1, 0],
        "d = g*Kc": -A[X["u"], X["u"]],
        "B[8, j] = -g/(2*n_h)": B[X["w"], n1],
        "b_L = b_M": -B[X["p"], n1],
        "b_N": -SPIN[n1] * B[X["r"], n1],
    }
    assert B[X["q"], n1] == pytest.approx(-B[X["p"], n1], rel=1e-12), "b_L = b_M (Jx = Jy)"
    for name, text in DEFAULT_ROUNDED.items():
        assert abs(got[name] - float(text)) <= decimal_tolerance(text), (
            f'docs/model.md "A and B at hover, closed form", table "Default airframe, rounded": {name} = {text},'
            f" the derivation gives {got[name]!r}"
        )


def test_quaternion_hover_closed_form():
    """docs/model.md "A and B at hover, quaternion model" (default airframe with CT1 != 0 and Jxz != 0)."""
    a = dict(params.DEFAULT_AIRFRAME, CT1=-0.04, Jxz=0.002)
    n_h = hover_speed(a)
    x = np.zeros(len(params.QUAT_STATE.labels))
    x[XQ["q_w"]] = 1.0
    A_euler, B_euler, _ = hover_linearization(a)
    nx = len(x)
    A, B = np.zeros((nx, nx)), np.zeros((nx, len(ROTORS)))
    formulas = {}
    for pos, vel in zip(("p_n", "p_e", "p_d"), params.VELOCITY_BODY.labels):
        A[XQ[pos], XQ[vel]] = 1.0
        formulas[f"A[{pos}, {vel}]"] = "A[0..3, 7..10] = I"
    for q, rate in zip(("q_x", "q_y", "q_z"), params.RATES.labels):
        A[XQ[q], XQ[rate]] = 0.5
        formulas[f"A[{q}, {rate}]"] = "A[4..7, 10..13] = I/2"
    A[XQ["u"], XQ["q_y"]] = -2 * a["g"]
    formulas["A[u, q_y]"] = "A[7,5] = -2*g"
    A[XQ["v"], XQ["q_x"]] = 2 * a["g"]
    formulas["A[v, q_x]"] = "A[8,4] = +2*g"
    velocity = [X[s] for s in params.VELOCITY_BODY.labels]
    for s in params.VELOCITY_BODY.labels:
        A[XQ[s], [XQ[t] for t in params.VELOCITY_BODY.labels]] = A_euler[X[s], velocity]
        formulas[f"A[{s}, {s}]"] = "A[7..10, 7..10] = -d*I, plus A[9,9] += 4*rho*D^3*CT1*n_h/m"
    for s in ("w",) + params.RATES.labels:
        B[XQ[s]] = B_euler[X[s]]
        for j in ROTORS:
            formulas[f"B[{s}, {j}]"] = "B[9, j] = -2*k*n_h/m, B[10..13, j] = J^-1 * d[L, M, N]/dn_i, as in quadrotor"
    assert_matches_spec(
        "quadrotor_quat", "dynamics_and_jacobians", [x, np.full(len(ROTORS), n_h), param_vector(a)],
        {"xdot": np.zeros(nx), "A": A, "B": B}, "A and B at hover, quaternion model", formulas,
    )


def test_rigid_body_equilibrium():
    """docs/model.md "Equilibrium of `rigid_body`": B[6..9, 0..3] = I/m, B[9..12, 3..6] = J^-1, zero elsewhere."""
    rng = np.random.default_rng(11)
    for _ in range(5):
        a = random_airframe(rng)
        u0 = np.zeros(len(params.WRENCH.labels))
        u0[params.WRENCH.labels.index("Z")] = -a["m"] * a["g"]
        B = np.zeros((len(params.STATE.labels), len(u0)))
        force, moment = params.WRENCH.labels[:3], params.WRENCH.labels[3:]
        for s, f in zip(params.VELOCITY_BODY.labels, force):
            B[X[s], params.WRENCH.labels.index(f)] = 1.0 / a["m"]
        B[np.ix_([X[s] for s in params.RATES.labels], [params.WRENCH.labels.index(f) for f in moment])] = (
            np.linalg.inv(inertia(a))
        )
        x = state(psi=rng.uniform(-3, 3))
        assert_matches_spec(
            "rigid_body", "dynamics_and_jacobians", [x, u0, param_vector(a, params.RIGID_BODY_PARAMETERS)],
            {"xdot": np.zeros(len(x)), "B": B}, "Equilibrium of `rigid_body`",
            "x_dot = 0 at u_0 = [0, 0, -m*g, 0, 0, 0]; B[6..9, 0..3] = I/m, B[9..12, 3..6] = J^-1, 0 elsewhere",
        )

