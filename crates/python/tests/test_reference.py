"""Every compiled model through the package against the numpy reference, at random points."""

import numpy as np

import dronegen
from conftest import jacobian, random_point, reference_step, reference_xdot

POINTS = 8
DT = 0.01


def scale(value):
    """The size of an output, for absolute tolerances."""
    return max(1.0, float(np.max(np.abs(value))))


def test_models_lists_every_model_once():
    names = dronegen.models()
    assert len(names) == len(set(names)) > 0
    assert "quadrotor" in names


def test_dynamics_and_jacobians_match_reference(name):
    rng = np.random.default_rng(1)
    model = dronegen.Model(name)
    f_ref = reference_xdot(model)
    for _ in range(POINTS):
        x, u = random_point(model, rng)
        f, A, B = model.dynamics_and_jacobians(x, u)
        A_ref, B_ref = jacobian(f_ref, x, u)
        expected = f_ref(x, u)
        np.testing.assert_allclose(f, expected, rtol=0, atol=1e-12 * scale(expected))
        np.testing.assert_allclose(A, A_ref, rtol=0, atol=1e-10 * scale(A_ref))
        np.testing.assert_allclose(B, B_ref, rtol=0, atol=1e-10 * scale(B_ref))
        np.testing.assert_allclose(model.dynamics(x, u), expected, rtol=0, atol=1e-12 * scale(expected))
        A2, B2 = model.jacobians(x, u)
        np.testing.assert_allclose(A2, A_ref, rtol=0, atol=1e-10 * scale(A_ref))
        np.testing.assert_allclose(B2, B_ref, rtol=0, atol=1e-10 * scale(B_ref))


def test_step_and_jacobians_match_reference_rk4(name):
    rng = np.random.default_rng(2)
    model = dronegen.Model(name)
    step_ref = reference_step(model, DT)
    for _ in range(POINTS):
        x, u = random_point(model, rng)
        x_next, F, G = model.step_and_jacobians(x, u, DT)
        F_ref, G_ref = jacobian(step_ref, x, u)
        expected = step_ref(x, u)
        np.testing.assert_allclose(x_next, expected, rtol=0, atol=1e-12 * scale(expected))
        np.testing.assert_allclose(F, F_ref, rtol=0, atol=1e-10 * scale(F_ref))
        np.testing.assert_allclose(G, G_ref, rtol=0, atol=1e-10 * scale(G_ref))
        np.testing.assert_allclose(model.step(x, u, DT), expected, rtol=0, atol=1e-12 * scale(expected))


def test_parameters_reach_the_model():
    # A heavier hexacopter: the reference with the same dict agrees, and the default one does not.
    rng = np.random.default_rng(3)
    heavy = dronegen.Model("hex_x", params={"m": 2.5, "Kc": 0.3})
    assert heavy.params["m"] == 2.5 and heavy.params["Kc"] == 0.3
    x, u = random_point(heavy, rng)
    expected = reference_xdot(heavy)(x, u)
    np.testing.assert_allclose(heavy.dynamics(x, u), expected, rtol=0, atol=1e-12 * scale(expected))
    assert not np.allclose(dronegen.Model("hex_x").dynamics(x, u), expected, rtol=0, atol=1e-6)


def test_hover_trim_is_an_equilibrium(name):
    model = dronegen.Model(name)
    if model.model_type != "multirotor":
        return
    x, u = model.hover_trim()
    assert x.shape == (model.nx,) and u.shape == (model.nu,)
    f = reference_xdot(model)(x, u)
    assert np.max(np.abs(f)) < 1e-9 * model.params["g"]
    assert np.all(u > 0)


def test_labels_and_sizes_agree():
    for name in dronegen.models():
        model = dronegen.Model(name)
        assert len(model.state_labels) == len(model.state_units) == model.nx
        assert len(model.input_labels) == len(model.input_units) == model.nu
        assert list(model.params) == list(model.param_units)
        assert model.name == name and model.precision == "f64" and model.dtype == "float64"
