"""Shared fixtures of the `dronegen` package's tests: the module under test,
the numpy reference (codegen/tests/reference.py, written from docs/model.md
independently of the derivation), and random points of the flight envelope."""

import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "codegen", "tests"))

import dronegen  # noqa: E402
import reference  # noqa: E402

UNDER_TEST = os.environ.get("DRONEGEN_PACKAGE_UNDER_TEST")
if UNDER_TEST:
    assert os.path.samefile(dronegen.__file__, UNDER_TEST), (dronegen.__file__, UNDER_TEST)


def reference_xdot(model):
    """`x_dot(x, u)` of the reference for the `dronegen.Model` `model`, with its parameters."""
    a = model.params
    if model.model_type == "rigid_body":
        return lambda x, u: reference.rigid_body_xdot(x, u[:3], u[3:], a)
    table = reference.Multirotor(model.airframe)
    if model.attitude == "quaternion":
        return lambda x, u: table.quat_xdot(x, u, a)
    return lambda x, u: table.xdot(x, u, a)


def reference_step(model, dt):
    """The classical RK4 step of the reference's `x_dot`, input held."""
    f = reference_xdot(model)

    def step(x, u):
        k1 = f(x, u)
        k2 = f(x + 0.5 * dt * k1, u)
        k3 = f(x + 0.5 * dt * k2, u)
        k4 = f(x + dt * k3, u)
        return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    return step


def jacobian(f, x, u):
    """`(df/dx, df/du)` of the reference by complex steps."""
    nx = len(x)
    J = reference.complex_step(lambda z: f(z[:nx], z[nx:]), np.concatenate([x, u]))
    return J[:, :nx], J[:, nx:]


def random_point(model, rng):
    """A state of the envelope in `model`'s attitude and an input near its hover."""
    euler = np.concatenate([
        rng.uniform(-5.0, 5.0, 3),
        rng.uniform(-0.6, 0.6, 2),
        rng.uniform(-np.pi, np.pi, 1),
        rng.uniform(-4.0, 4.0, 3),
        rng.uniform(-1.5, 1.5, 3),
    ])
    x = euler
    if model.attitude == "quaternion":
        x = np.concatenate([euler[:3], reference.euler_to_quaternion(*euler[3:6]), euler[6:]])
    if model.model_type == "rigid_body":
        weight = model.params["m"] * model.params["g"]
        u = np.concatenate([rng.uniform(-weight, weight, 3), rng.uniform(-0.5, 0.5, 3)])
    else:
        _, hover = model.hover_trim()
        u = hover * rng.uniform(0.6, 1.4, model.nu)
    return x, u


@pytest.fixture(params=dronegen.models())
def name(request):
    return request.param
