"""The exported RK4 step (`codegen/discrete.py`) against an RK4 step of the
numpy reference model written here: the step to round-off, its Jacobians
`F`, `G` against complex steps through the reference step (exact to round-off)."""

import numpy as np
import pytest

import reference
from conftest import casadi_function, evaluate, param_vector, random_airframe, random_state


def reference_step(x, n, a, dt):
    """Classical RK4 over `reference.quadrotor_xdot`, the input held."""
    def f(z):
        return reference.quadrotor_xdot(z, n, a)

    k1 = f(x)
    k2 = f(x + dt / 2 * k1)
    k3 = f(x + dt / 2 * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


@pytest.mark.parametrize("dt", [1e-4, 1e-3, 0.01, 0.05])
def test_step_and_jacobians_match_the_reference_step(dt, rng):
    step = casadi_function("quadrotor", "step")
    both = casadi_function("quadrotor", "step_and_jacobians")
    for _ in range(10):
        a = random_airframe(rng)
        x = random_state(rng)
        n = rng.uniform(20.0, 120.0, 4)
        p = param_vector(a)
        [x_next] = evaluate(step, x, n, p, [dt])
        x_next_fused, F, G = evaluate(both, x, n, p, [dt])
        expected = reference_step(x, n, a, dt)
        scale = np.maximum(1.0, np.abs(expected))
        np.testing.assert_allclose(x_next.ravel() / scale, expected / scale, rtol=0, atol=1e-14)
        np.testing.assert_allclose(x_next_fused.ravel() / scale, expected / scale, rtol=0, atol=1e-14)
        F_cs = reference.complex_step(lambda z: reference_step(z, n, a, dt), x)
        G_cs = reference.complex_step(lambda z: reference_step(x, z, a, dt), n)
        np.testing.assert_allclose(F, F_cs, rtol=1e-11, atol=1e-13 * np.max(np.abs(F_cs)))
        np.testing.assert_allclose(G, G_cs, rtol=1e-11, atol=1e-13 * np.max(np.abs(G_cs)))


def test_step_is_the_identity_plus_dt_times_f_to_first_order(rng):
    """`F = I + dt A + O(dt^2)` and `G = dt B + O(dt^2)`: the step belongs to the model's `f`."""
    both = casadi_function("quadrotor", "step_and_jacobians")
    jac = casadi_function("quadrotor", "jacobians")
    a = random_airframe(rng)
    x = random_state(rng)
    n = rng.uniform(20.0, 120.0, 4)
    p = param_vector(a)
    A, B = evaluate(jac, x, n, p)
    dt = 1e-6
    _, F, G = evaluate(both, x, n, p, [dt])
    np.testing.assert_allclose((F - np.eye(12)) / dt, A, rtol=0, atol=1e-4 * max(1.0, np.max(np.abs(A))))
    np.testing.assert_allclose(G / dt, B, rtol=0, atol=1e-4 * max(1.0, np.max(np.abs(B))))
