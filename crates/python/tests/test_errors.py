"""Bad input: a clear error naming what and where, never a crash or a silent wrong answer."""

import numpy as np
import pytest

import dronegen


def hover(name="quadrotor", **kwargs):
    model = dronegen.Model(name, **kwargs)
    return (model, *model.hover_trim())


def test_unknown_model_lists_the_models():
    with pytest.raises(ValueError, match=r"unknown model `quadcopter` \(models: .*hex_x"):
        dronegen.Model("quadcopter")


def test_unknown_parameter_lists_the_parameters():
    with pytest.raises(ValueError, match=r"model `hex_x` has no parameter `mass` \(parameters: m, g"):
        dronegen.Model("hex_x", params={"mass": 2.0})


@pytest.mark.parametrize("params, what", [
    ({"m": -1.0}, "m"),
    ({"D": float("nan")}, "D"),
    ({"Jx": 0.0}, "Jx"),
])
def test_non_physical_parameters(params, what):
    with pytest.raises(ValueError, match=what):
        dronegen.Model("quadrotor", params=params)


def test_parameter_values_must_be_numbers():
    with pytest.raises(TypeError, match=r"params\['m'\]: not a real number"):
        dronegen.Model("quadrotor", params={"m": "heavy"})


def test_precision_is_f64_or_f32():
    with pytest.raises(ValueError, match=r'precision: expected "f64" or "f32", got "f16"'):
        dronegen.Model("quadrotor", precision="f16")


def test_a_set_valid_in_f64_can_fail_in_f32():
    with pytest.raises(ValueError):
        dronegen.Model("quadrotor", params={"m": 1e39}, precision="f32")


@pytest.mark.parametrize("x_shape, u_shape, message", [
    ((11,), (4,), r"x: model `quadrotor` expects shape \(12,\) or \(N, 12\), got \(11,\)"),
    ((12,), (3,), r"u: model `quadrotor` expects shape \(4,\) as x is one state, got \(3,\)"),
    ((5, 12), (4,), r"u: model `quadrotor` expects shape \(5, 4\) as x is 5 states, got \(4,\)"),
    ((5, 12), (6, 4), r"u: model `quadrotor` expects shape \(5, 4\) as x is 5 states, got \(6, 4\)"),
    ((2, 5, 12), (2, 5, 4), r"x: model `quadrotor` expects shape \(12,\) or \(N, 12\), got \(2, 5, 12\)"),
    ((), (4,), r"x: model `quadrotor` expects shape \(12,\) or \(N, 12\), got \(\)"),
])
def test_wrong_shapes_name_the_argument_and_both_shapes(x_shape, u_shape, message):
    model = dronegen.Model("quadrotor")
    x, u = np.zeros(x_shape), np.ones(u_shape)
    for call in (model.dynamics, model.jacobians, model.dynamics_and_jacobians, model.check):
        with pytest.raises(ValueError, match=message):
            call(x, u)
    for call in (model.step, model.step_and_jacobians):
        with pytest.raises(ValueError, match=message):
            call(x, u, 0.01)


@pytest.mark.parametrize("bad", [np.array(["a"] * 12), np.zeros(12, dtype=complex), np.zeros(12, dtype=bool),
                                 [None] * 12, "state"])
def test_non_real_input_is_refused(bad):
    model, _, u = hover()
    with pytest.raises(TypeError, match="x: "):
        model.dynamics(bad, u)


def test_nan_state_is_refused():
    model, x, u = hover()
    x[7] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        model.dynamics(x, u)


def test_a_batch_error_names_its_row():
    model, x, u = hover()
    X, U = np.tile(x, (10, 1)), np.tile(u, (10, 1))
    U[6, 2] = -1.0
    for call in (model.dynamics, model.dynamics_and_jacobians, model.check):
        with pytest.raises(ValueError, match="row 6: "):
            call(X, U)
    with pytest.raises(ValueError, match="row 6: "):
        model.step(X, U, 0.01)


def test_singular_euler_attitude_is_refused():
    model, x, u = hover()
    x[4] = np.pi / 2
    with pytest.raises(ValueError, match="theta"):
        model.jacobians(x, u)


def test_quaternion_of_wrong_norm_is_refused():
    model, x, u = hover("quadrotor_quat")
    x[3] = 2.0
    with pytest.raises(ValueError, match="quaternion"):
        model.dynamics(x, u)


@pytest.mark.parametrize("dt", [0.0, -0.01, float("nan"), float("inf")])
def test_bad_step_length(dt):
    model, x, u = hover()
    with pytest.raises(ValueError, match="dt"):
        model.step(x, u, dt)


def test_hover_trim_of_rigid_body_is_refused():
    with pytest.raises(ValueError, match="rigid_body"):
        dronegen.Model("rigid_body").hover_trim()


def test_inputs_are_not_modified():
    model, x, u = hover()
    x0, u0 = x.copy(), u.copy()
    model.step_and_jacobians(x, u, 0.01)
    assert np.array_equal(x, x0) and np.array_equal(u, u0)
