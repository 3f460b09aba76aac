"""Shared fixtures: the derivation's modules on `sys.path`, the exported
functions as CasADi functions and as IR objects, random valid airframes."""

import functools
import json
import os
import sys

import numpy as np
import pytest

CODEGEN = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, CODEGEN)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import export  # noqa: E402
import ir  # noqa: E402


@functools.lru_cache(maxsize=None)
def _specs():
    specs = {}
    for make_model in export.MODELS:
        model = make_model()
        specs[model.name] = {spec.name: spec for spec in model.functions}
    return specs


@functools.lru_cache(maxsize=None)
def casadi_function(model, name):
    """The exported function `name` of `model` as the `casadi.Function` the IR is walked from."""
    return ir.build_casadi_function(_specs()[model][name])


@functools.lru_cache(maxsize=None)
def ir_files():
    """`{file name: parsed JSON}` of a fresh export."""
    return {name: json.loads(text) for name, text in export.render().items()}


def resolved_inputs(data, fn):
    """The inputs of IR function `fn` of file `data`, each with its vector's fields inlined."""
    vectors = {v["name"]: v for v in data["vectors"]}
    return [dict(vectors[inp["vector"]], name=inp["name"], vector=inp["vector"]) for inp in fn["inputs"]]


def ir_function(model, name):
    """IR function `name` of `model`, its inputs resolved to their vectors (labels, units, ...)."""
    data = ir_files()[f"{model}.json"]
    for fn in data["functions"]:
        if fn["name"] == name:
            return dict(fn, inputs=resolved_inputs(data, fn))
    raise KeyError(f"{model}.{name}")


def evaluate(function, *args):
    """Dense numpy outputs of a CasADi function."""
    return [np.array(out, dtype=float) for out in function.call([np.asarray(a, float) for a in args])]


DEFAULT_AIRFRAME = {
    "m": 1.2, "g": 9.81, "Jx": 0.0123, "Jy": 0.0123, "Jz": 0.0224, "Jxz": 0.0,
    "Jp": 6.0e-5, "l": 0.32, "D": 0.254, "rho": 1.225,
    "CT0": 0.11, "CT1": 0.0, "CT2": 0.0, "CQ0": 0.0072, "CQ1": 0.0, "CQ2": 0.0, "Kc": 0.22,
}
# docs/model.md parameter order, written out here so that the tests do not take it from the code.
QUADROTOR_PARAM_ORDER = (
    "m", "g", "Jx", "Jy", "Jz", "Jxz", "Jp", "l", "D", "rho",
    "CT0", "CT1", "CT2", "CQ0", "CQ1", "CQ2", "Kc",
)


def param_vector(airframe):
    return np.array([airframe[name] for name in QUADROTOR_PARAM_ORDER])


def random_airframe(rng):
    """A valid airframe: J positive definite with Jxz != 0, l > D, nonzero CT1, CT2, CQ1, CQ2."""
    Jx, Jy, Jz = rng.uniform(0.005, 0.05, 3)
    return {
        "m": rng.uniform(0.5, 3.0),
        "g": rng.uniform(9.7, 9.9),
        "Jx": Jx, "Jy": Jy, "Jz": Jz,
        "Jxz": rng.uniform(-0.5, 0.5) * np.sqrt(Jx * Jz),
        "Jp": rng.uniform(1e-5, 1e-4),
        "l": rng.uniform(0.25, 0.5),
        "D": rng.uniform(0.1, 0.24),
        "rho": rng.uniform(1.0, 1.3),
        "CT0": rng.uniform(0.08, 0.15),
        "CT1": rng.uniform(-0.1, -0.01),
        "CT2": rng.uniform(-0.1, 0.1),
        "CQ0": rng.uniform(0.005, 0.01),
        "CQ1": rng.uniform(-0.01, 0.01),
        "CQ2": rng.uniform(-0.01, 0.01),
        "Kc": rng.uniform(0.1, 0.3),
    }


def random_state(rng):
    """A state away from gimbal lock (|theta| < 1.2 rad) with nonzero velocity and rates."""
    x = rng.uniform(-1.0, 1.0, 12)
    x[0:3] *= 10.0
    x[3:6] *= np.array([1.2, 1.2, 3.0])
    x[6:9] *= 3.0
    x[9:12] *= 2.0
    return x


@pytest.fixture
def rng():
    return np.random.default_rng(20240611)
