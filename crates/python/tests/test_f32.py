"""The f32 models against the f64 ones: every output within the bound the package states.

The bound (README "The Python package"): each entry of an f32 result is
within `32 u` of the f64 result, `u = 2^-24`, relative to the largest
magnitude of that output (`f`, `A`, `B`, `x_next`, `F`, `G`); docs/f32.md
gives the per-entry analysis (every entry within about 4 u of its term
scale) that this coarser, per-output form covers.
"""

import numpy as np

import dronegen
from conftest import random_point

U = 2.0**-24
BOUND = 32 * U


def within(single, double):
    scale = max(float(np.max(np.abs(double))), np.finfo(np.float32).tiny)
    return float(np.max(np.abs(single.astype(np.float64) - double))) / scale


def test_f32_within_bound(name):
    rng = np.random.default_rng(7)
    double = dronegen.Model(name)
    single = dronegen.Model(name, precision="f32")
    assert single.precision == "f32" and single.dtype == "float32"
    # The f32 model's parameters are the f64 ones rounded once.
    for key, value in double.params.items():
        assert single.params[key] == float(np.float32(value))
    worst = 0.0
    for _ in range(20):
        x, u = random_point(double, rng)
        x32, u32 = x.astype(np.float32), u.astype(np.float32)
        x64, u64 = x32.astype(np.float64), u32.astype(np.float64)
        results = single.dynamics_and_jacobians(x32, u32) + single.step_and_jacobians(x32, u32, 0.01)
        exact = double.dynamics_and_jacobians(x64, u64) + double.step_and_jacobians(x64, u64, 0.01)
        for r32, r64 in zip(results, exact):
            assert r32.dtype == np.float32
            worst = max(worst, within(r32, r64))
    assert worst <= BOUND, f"{name}: largest f32 error {worst / U:.1f} u of the output's scale"


def test_f32_is_not_f64():
    # The f32 path computes in f32: its results differ from the f64 ones somewhere.
    rng = np.random.default_rng(8)
    double, single = dronegen.Model("quadrotor"), dronegen.Model("quadrotor", precision="f32")
    x, u = random_point(double, rng)
    x = x.astype(np.float32).astype(np.float64)
    u = u.astype(np.float32).astype(np.float64)
    assert not np.array_equal(single.dynamics(x, u).astype(np.float64), double.dynamics(x, u))
