"""Hover trim and the hover linearization of docs/model.md "Linearization"."""

import math

import numpy as np
import pytest

from conftest import DEFAULT_AIRFRAME, casadi_function, evaluate, param_vector, random_airframe

SPIN = np.array([+1.0, -1.0, +1.0, -1.0])
ROLL_ARM = np.array([-1.0, -1.0, +1.0, +1.0])   # -y_i / (l/2)
PITCH_ARM = np.array([+1.0, -1.0, -1.0, +1.0])  # +x_i / (l/2)


def hover_speed(a):
    return math.sqrt(a["m"] * a["g"] / (4 * a["rho"] * a["D"] ** 4 * a["CT0"]))


def airframes():
    rng = np.random.default_rng(7)
    return [("default", DEFAULT_AIRFRAME)] + [(f"random{i}", random_airframe(rng)) for i in range(5)]


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_trim_residual(label, airframe):
    f = casadi_function("quadrotor", "dynamics")
    rng = np.random.default_rng(3)
    n_h = hover_speed(airframe)
    for psi in [0.0, 1.0, -2.5, math.pi]:
        x = np.zeros(12)
        x[0:3] = rng.uniform(-100, 100, 3)
        x[5] = psi
        (xdot,) = evaluate(f, x, np.full(4, n_h), param_vector(airframe))
        assert np.max(np.abs(xdot)) < 1e-12, (label, psi, xdot.ravel())


def expected_hover_linearization(a):
    """A and B at hover with psi = 0, written from docs/model.md "Linearization" by hand."""
    m, g = a["m"], a["g"]
    n_h = hover_speed(a)
    k = a["rho"] * a["D"] ** 4 * a["CT0"]
    d = g * a["Kc"]
    A = np.zeros((12, 12))
    A[0:3, 6:9] = np.eye(3)
    A[3:6, 9:12] = np.eye(3)
    A[6, 4] = -g
    A[7, 3] = +g
    A[6:9, 6:9] = -d * np.eye(3)
    A[8, 8] += 4 * a["rho"] * a["D"] ** 3 * a["CT1"] * n_h / m
    B = np.zeros((12, 4))
    B[8, :] = -2 * k * n_h / m
    dT = 2 * k * n_h                                    # dT_i/dn_i
    dQ = 2 * a["rho"] * a["D"] ** 5 * a["CQ0"] * n_h    # dQ_i/dn_i
    dLMN = np.vstack([a["l"] / 2 * ROLL_ARM * dT, a["l"] / 2 * PITCH_ARM * dT, -SPIN * dQ])
    J = np.array([[a["Jx"], 0, -a["Jxz"]], [0, a["Jy"], 0], [-a["Jxz"], 0, a["Jz"]]])
    B[9:12, :] = np.linalg.inv(J) @ dLMN
    return A, B


@pytest.mark.parametrize("label,airframe", airframes())
def test_hover_linearization(label, airframe):
    x = np.zeros(12)
    x[0:3] = [3.0, -4.0, -10.0]
    u = np.full(4, hover_speed(airframe))
    A, B = evaluate(casadi_function("quadrotor", "jacobians"), x, u, param_vector(airframe))
    A_ref, B_ref = expected_hover_linearization(airframe)
    np.testing.assert_allclose(A, A_ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(B, B_ref, rtol=1e-12, atol=1e-12)


def test_hover_default_numbers():
    """Spot values of the default airframe, by hand: n_h, the drag and the thrust column."""
    a = DEFAULT_AIRFRAME
    n_h = hover_speed(a)
    assert n_h == pytest.approx(72.4375, abs=1e-4)
    A, B = evaluate(
        casadi_function("quadrotor", "jacobians"), np.zeros(12), np.full(4, n_h), param_vector(a)
    )
    assert A[6, 6] == pytest.approx(-9.81 * 0.22, rel=1e-12)
    assert A[8, 8] == pytest.approx(-9.81 * 0.22, rel=1e-12)  # CT1 = 0: no inflow damping
    assert B[8, 0] == pytest.approx(-2 * 9.81 / (4 * n_h), rel=1e-12)  # -2 k n_h / m = -g/(2 n_h)


def test_hover_inflow_damping_needs_ct1():
    a = dict(DEFAULT_AIRFRAME, CT1=-0.05)
    n_h = hover_speed(a)
    A, _B = evaluate(
        casadi_function("quadrotor", "jacobians"), np.zeros(12), np.full(4, n_h), param_vector(a)
    )
    inflow = 4 * a["rho"] * a["D"] ** 3 * a["CT1"] * n_h / a["m"]
    assert inflow < 0
    assert A[8, 8] == pytest.approx(-a["g"] * a["Kc"] + inflow, rel=1e-12)
    assert A[6, 6] == pytest.approx(-a["g"] * a["Kc"], rel=1e-12)
