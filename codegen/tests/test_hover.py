"""Properties of the hover equilibrium, found on the derivation itself.

The closed forms of docs/model.md "Linearization" (`n_h`, the hover `A` and
`B`) are pinned in `test_spec.py`; here the hover is found by Newton's
method on the model's own `x_dot`, so these checks hold for any rotor and
drag model that keeps the four rotors alike and the layout symmetric.
"""

import math

import numpy as np
import pytest

import params
from agreement import EPS, TERM_ROUNDING, assert_agrees, assert_functions_agree, ir_function, term_scale
from conftest import casadi_function, evaluate, param_vector, random_airframe, random_state

X = {label: i for i, label in enumerate(params.STATE.labels)}
N_ROTORS = len(params.ROTOR_SPEEDS.labels)
POSITION = [X[s] for s in ("p_n", "p_e", "p_d")]
VELOCITY = [X[s] for s in params.VELOCITY_BODY.labels]
RATES = [X[s] for s in params.RATES.labels]


def airframes():
    rng = np.random.default_rng(7)
    return [("default", dict(params.DEFAULT_AIRFRAME))] + [(f"random{i}", random_airframe(rng)) for i in range(5)]


def level_at_rest(psi=0.0, position=(0.0, 0.0, 0.0)):
    x = np.zeros(len(params.STATE.labels))
    x[POSITION] = position
    x[X["psi"]] = psi
    return x


def trim_speed(airframe):
    """The equal rotor speed at which `w_dot = 0`, level and at rest: Newton's method on the derivation."""
    f = casadi_function("quadrotor", "dynamics_and_jacobians")
    p = param_vector(airframe)
    ((_kind, (_low, n)),) = params.ROTOR_SPEEDS.entries[0].sample.items()  # from the top of the sampling range
    for _ in range(200):
        xdot, _A, B = evaluate(f, level_at_rest(), np.full(N_ROTORS, n), p)
        step = xdot[X["w"], 0] / B[X["w"]].sum()
        n -= step
        if abs(step) <= 4 * EPS * n:
            return n
    raise AssertionError(f"no hover trim found for {airframe}")


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_is_an_equilibrium_at_any_position_and_yaw(label, airframe):
    n_h = trim_speed(airframe)
    rng = np.random.default_rng(3)
    for psi in [0.0, 1.0, -2.5, math.pi]:
        x = level_at_rest(psi, random_state(rng)[POSITION])
        assert_agrees(
            "quadrotor", "dynamics", [x, np.full(N_ROTORS, n_h), param_vector(airframe)],
            {"xdot": np.zeros(len(x))}, f"{label}: equal rotor speeds that balance the weight are not an equilibrium",
        )


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_jacobians_rotate_with_yaw_only_in_the_position_rows(label, airframe):
    """At another yaw only `A[pE, V^b]` changes, to `R_b^E(psi)` times its value at `psi = 0`."""
    u = np.full(N_ROTORS, trim_speed(airframe))
    p = param_vector(airframe)
    at_zero = level_at_rest(0.0, (3.0, -4.0, -10.0))
    fn = ir_function("quadrotor", "jacobians")
    A0, _B0 = evaluate(casadi_function("quadrotor", "jacobians"), at_zero, u, p)
    S0, _ = term_scale(fn, at_zero, u, p)
    others = [i for i in range(len(at_zero)) if i not in POSITION]
    for psi in [0.7, -2.0]:
        x = level_at_rest(psi, (3.0, -4.0, -10.0))
        assert_functions_agree(
            ("quadrotor", "jacobians", [x, u, p]), ("quadrotor", "jacobians", [at_zero, u, p]),
            [("A", others, "A", others), ("B", slice(None), "B", slice(None))],
            f"{label}: the hover Jacobians outside A[pE, :] depend on the yaw",
        )
        A, _B = evaluate(casadi_function("quadrotor", "jacobians"), x, u, p)
        S, _ = term_scale(fn, x, u, p)
        (R,) = evaluate(casadi_function("blocks", "rotation_earth_to_body"), [0.0, 0.0, psi])
        rotated = R.T @ A0[np.ix_(POSITION, VELOCITY)]
        allowed = TERM_ROUNDING * EPS * (S[np.ix_(POSITION, VELOCITY)] + np.abs(R.T) @ S0[np.ix_(POSITION, VELOCITY)])
        difference = np.abs(A[np.ix_(POSITION, VELOCITY)] - rotated)
        assert np.all(difference <= allowed), f"{label}: A[pE, V^b] at psi = {psi} is not R_b^E(psi) A[pE, V^b](0)"


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_inputs_are_symmetric(label, airframe):
    """Equal rotors: every rotor moves `w_dot` alike, and a common change of speed produces no moment."""
    u = np.full(N_ROTORS, trim_speed(airframe))
    args = [level_at_rest(), u, param_vector(airframe)]
    _A, B = evaluate(casadi_function("quadrotor", "jacobians"), *args)
    _SA, SB = term_scale(ir_function("quadrotor", "jacobians"), *args)
    allowed = TERM_ROUNDING * EPS * SB
    assert np.all(np.abs(B[X["w"]] - B[X["w"], 0]) <= allowed[X["w"]] + allowed[X["w"], 0]), B[X["w"]]
    assert np.all(np.abs(B[RATES].sum(axis=1)) <= allowed[RATES].sum(axis=1)), B[RATES]
