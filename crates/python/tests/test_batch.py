"""The batch forms: bit for bit the per-call results, any dtype and layout, with their shapes."""

import numpy as np
import pytest

import dronegen
from conftest import random_point

N = 37


def points(model, rng, n=N):
    pairs = [random_point(model, rng) for _ in range(n)]
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_batch_equals_per_call(name, precision):
    model = dronegen.Model(name, precision=precision)
    X, U = points(model, np.random.default_rng(4))
    X, U = X.astype(model.dtype), U.astype(model.dtype)
    f = model.dynamics(X, U)
    fj, A, B = model.dynamics_and_jacobians(X, U)
    A2, B2 = model.jacobians(X, U)
    Xn = model.step(X, U, 0.01)
    Xs, F, G = model.step_and_jacobians(X, U, 0.01)
    assert f.shape == (N, model.nx) and f.dtype == np.dtype(model.dtype)
    assert A.shape == (N, model.nx, model.nx) and B.shape == (N, model.nx, model.nu)
    assert F.shape == (N, model.nx, model.nx) and G.shape == (N, model.nx, model.nu)
    # Each function's batch against its own per-call form (the functions
    # are generated separately, each with its own rounding).
    for k in range(N):
        one = model.dynamics_and_jacobians(X[k], U[k])
        ab = model.jacobians(X[k], U[k])
        step = model.step_and_jacobians(X[k], U[k], 0.01)
        assert np.array_equal(f[k], model.dynamics(X[k], U[k]))
        assert np.array_equal(fj[k], one[0]) and np.array_equal(A[k], one[1]) and np.array_equal(B[k], one[2])
        assert np.array_equal(A2[k], ab[0]) and np.array_equal(B2[k], ab[1])
        assert np.array_equal(Xn[k], model.step(X[k], U[k], 0.01))
        assert np.array_equal(Xs[k], step[0]) and np.array_equal(F[k], step[1]) and np.array_equal(G[k], step[2])


def test_batch_spans_the_lanes():
    # More states than the lane width, and not a multiple of it.
    model = dronegen.Model("quadrotor")
    X, U = points(model, np.random.default_rng(5), n=1001)
    f = model.dynamics(X, U)
    for k in (0, 15, 16, 17, 999, 1000):
        assert np.array_equal(f[k], model.dynamics(X[k], U[k]))


def test_other_layouts_and_dtypes_give_the_same_numbers():
    model = dronegen.Model("hex_x")
    X, U = points(model, np.random.default_rng(6))
    expected = model.dynamics(X, U)
    assert np.array_equal(model.dynamics(np.asfortranarray(X), np.asfortranarray(U)), expected)
    wide = np.zeros((N, 2 * model.nx))
    wide[:, ::2] = X
    assert np.array_equal(model.dynamics(wide[:, ::2], U), expected)
    assert np.array_equal(model.dynamics(X.tolist(), U.tolist()), expected)
    Xi = np.round(X).astype(np.int64)
    assert np.array_equal(model.dynamics(Xi, U), model.dynamics(Xi.astype(float), U))
    one = model.dynamics(X[0].astype(np.float32), U[0])
    assert np.array_equal(one, model.dynamics(X[0].astype(np.float32).astype(float), U[0]))


def test_empty_batch():
    model = dronegen.Model("quadrotor")
    f = model.dynamics(np.zeros((0, model.nx)), np.zeros((0, model.nu)))
    assert f.shape == (0, model.nx)


@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_out_receives_the_result(precision):
    model = dronegen.Model("hex_x", precision=precision)
    X, U = points(model, np.random.default_rng(9))
    X, U = X.astype(model.dtype), U.astype(model.dtype)
    out = np.full((N, model.nx), np.nan, dtype=model.dtype)
    assert model.dynamics(X, U, out=out) is out
    assert np.array_equal(out, model.dynamics(X, U))
    assert model.step(X, U, 0.01, out=out) is out
    assert np.array_equal(out, model.step(X, U, 0.01))
    one = np.zeros(model.nx, dtype=model.dtype)
    assert model.step(X[0], U[0], 0.01, out=one) is one
    assert np.array_equal(one, model.step(X[0], U[0], 0.01))


def test_a_bad_out_is_refused_by_name():
    model = dronegen.Model("quadrotor")
    X, U = points(model, np.random.default_rng(10), n=4)
    with pytest.raises(ValueError, match=r"out: expected .* shape \(4, 12\), got shape \(4, 13\)"):
        model.dynamics(X, U, out=np.zeros((4, 13)))
    with pytest.raises(TypeError, match=r"out: expected .* dtype float64 .*, got float32"):
        model.dynamics(X, U, out=np.zeros((4, 12), dtype=np.float32))
    with pytest.raises(TypeError, match="out: "):
        model.dynamics(X, U, out=[0.0] * 48)
    with pytest.raises(ValueError, match="not C-contiguous"):
        model.dynamics(X, U, out=np.zeros((12, 4)).T)
    frozen = np.zeros((4, 12))
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="out: "):
        model.dynamics(X, U, out=frozen)
    # an out that is the state itself: the step would read what it writes
    with pytest.raises(ValueError, match="share memory with x or u"):
        model.step(X, U, 0.01, out=X)
