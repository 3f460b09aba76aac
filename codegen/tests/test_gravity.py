"""Gravity in body axes: docs/model.md errata 3 (sign) and 4 (the F-15 case)."""

import math

import numpy as np
import pytest

from conftest import casadi_function, evaluate

# docs/model.md errata 4: 82,000 lb at theta = 60 deg, phi = 45 deg, g = 9.81.
F15_MASS = 82000 * 0.45359237
F15_GRAVITY_BODY = np.array([-315994.29, 129004.13, 129004.13])
F15_INERTIA = [3.1e4, 2.1e5, 2.3e5, -9.0e2]  # any positive definite J; unused at zero rates


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0])
def test_f15_gravity_block(yaw_deg):
    euler = np.radians([45.0, 60.0, yaw_deg])
    (F_g,) = evaluate(casadi_function("blocks", "gravity_body"), euler, [F15_MASS, 9.81])
    assert F15_MASS == pytest.approx(37194.57434, abs=1e-5)
    np.testing.assert_allclose(F_g.ravel(), F15_GRAVITY_BODY, rtol=0, atol=0.006)
    assert np.linalg.norm(F_g) == pytest.approx(364878.77, abs=0.006)


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0])
def test_f15_gravity_via_rigid_body_dynamics(yaw_deg):
    x = np.zeros(12)
    x[0:3] = [100.0, -50.0, -3000.0]
    x[3:6] = np.radians([45.0, 60.0, yaw_deg])
    params = [F15_MASS, 9.81, *F15_INERTIA]
    (xdot,) = evaluate(casadi_function("rigid_body", "dynamics"), x, np.zeros(6), params)
    np.testing.assert_allclose(F15_MASS * xdot.ravel()[6:9], F15_GRAVITY_BODY, rtol=0, atol=0.006)
    # At rest nothing else moves.
    np.testing.assert_array_equal(xdot.ravel()[[0, 1, 2, 3, 4, 5, 9, 10, 11]], 0.0)


def test_gravity_points_down_in_ned():
    """Errata 3: level attitude gives `F_g^b = [0, 0, +m*g]` (the seed flips the sign)."""
    (F_g,) = evaluate(casadi_function("blocks", "gravity_body"), [0.0, 0.0, 1.3], [2.0, 9.81])
    np.testing.assert_allclose(F_g.ravel(), [0.0, 0.0, 2.0 * 9.81], atol=1e-12)


def test_gravity_formula_at_random_attitudes(rng):
    f = casadi_function("blocks", "gravity_body")
    for _ in range(20):
        phi, theta, psi = rng.uniform(-math.pi, math.pi, 3)
        m, g = rng.uniform(0.1, 10.0), rng.uniform(9.0, 10.0)
        (F_g,) = evaluate(f, [phi, theta, psi], [m, g])
        expected = m * g * np.array(
            [-math.sin(theta), math.cos(theta) * math.sin(phi), math.cos(theta) * math.cos(phi)]
        )
        np.testing.assert_allclose(F_g.ravel(), expected, rtol=1e-13, atol=1e-13)
