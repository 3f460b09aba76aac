"""Shared fixtures: the derivation's modules on `sys.path`, the exported
functions as CasADi functions and as IR objects, and random inputs drawn
from the sampling ranges that `params.py` declares for every vector entry.

The tests take every count, name, default and sampling range from
`params.py` (the one table of the model's vectors) or from the IR it
writes; the only restatement of docs/model.md is `test_spec.py`.
"""

import functools
import json
import math
import os
import sys

import numpy as np
import pytest

CODEGEN = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, CODEGEN)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import airframe  # noqa: E402
import export  # noqa: E402
import ir  # noqa: E402
import params  # noqa: E402


@functools.lru_cache(maxsize=None)
def _specs():
    specs = {}
    models = [make_model() for make_model in export.MODELS]
    models += [model for name in export.AIRFRAMES for model in export.airframe_models(name)]
    for model in models:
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


@functools.lru_cache(maxsize=None)
def airframe_ir_files():
    """`{file name: parsed JSON}` of the airframe models the exporter builds outside its list (`export.AIRFRAMES`)."""
    return {name: json.loads(text) for name, text in export.render_airframes().items()}


@functools.lru_cache(maxsize=None)
def _ir_function(model, name):
    files = ir_files()
    data = files[f"{model}.json"] if f"{model}.json" in files else airframe_ir_files()[f"{model}.json"]
    for fn in data["functions"]:
        if fn["name"] == name:
            return dict(fn, inputs=resolved_inputs(data, fn))
    raise KeyError(f"{model}.{name}")


def ir_function(model, name):
    """IR function `name` of `model`, its inputs resolved to their vectors (labels, units, samples, ...)."""
    return _ir_function(model, name)


def evaluate(function, *args):
    """Dense numpy outputs of a CasADi function."""
    return [np.array(out, dtype=float) for out in function.call([np.asarray(a, float) for a in args])]


# Sampling --------------------------------------------------------------------

def draw(sample, rng):
    """One value from a sampling range of `params.py` or the IR (`{"uniform": [lo, hi]}` or `{"log_uniform": [lo, hi]}`)."""
    ((kind, (low, high)),) = sample.items()
    if kind == "uniform":
        return rng.uniform(low, high)
    if kind == "log_uniform":
        return math.exp(rng.uniform(math.log(low), math.log(high)))
    raise ValueError(f"unknown sampling range {sample!r}")


def random_vector(vector, rng):
    """A value of the `ir.Vector` `vector`, each entry drawn from its own sampling range."""
    return np.array([draw(entry.sample, rng) for entry in vector.entries])


def random_airframe(rng):
    """A valid airframe by name: every parameter drawn from its range (the box is valid by construction, params.py)."""
    return dict(zip(params.QUADROTOR_PARAMETERS.labels, random_vector(params.QUADROTOR_PARAMETERS, rng)))


def param_vector(airframe, vector=params.QUADROTOR_PARAMETERS):
    """The parameter vector `vector` (quadrotor by default) of an airframe given by name."""
    return np.array([airframe[label] for label in vector.labels], dtype=float)


def random_state(rng):
    """A 12-state from the state's sampling ranges (|theta| kept away from gimbal lock there)."""
    return random_vector(params.STATE, rng)


def random_rotor_speeds(rng):
    return random_vector(params.ROTOR_SPEEDS, rng)


QUATERNION_SLICE = slice(
    params.QUAT_STATE.labels.index(params.QUATERNION.labels[0]),
    params.QUAT_STATE.labels.index(params.QUATERNION.labels[-1]) + 1,
)


def random_unit_quaternion(rng):
    """A unit quaternion: the quaternion's sampling box, normalized (redrawn near zero)."""
    while True:
        q = random_vector(params.QUATERNION, rng)
        norm = np.linalg.norm(q)
        if norm > 0.1:
            return q / norm


def random_quat_state(rng):
    """A 13-state of `quadrotor_quat` from its sampling ranges, the quaternion normalized."""
    x = random_vector(params.QUAT_STATE, rng)
    x[QUATERNION_SLICE] = random_unit_quaternion(rng)
    return x


@functools.lru_cache(maxsize=None)
def airframe_vectors(name):
    """`(airframe, rotor speed vector, parameter vector)` of the airframe file `name`."""
    af = airframe.load(name)
    return af, params.rotor_speed_vector(af), params.parameter_vector(af)


def random_parameters(vector, rng):
    """A parameter dict of `vector`, every entry drawn from its sampling range."""
    return dict(zip(vector.labels, random_vector(vector, rng)))


def default_parameters(vector):
    """The defaults of the parameter vector `vector`, by name."""
    return dict(zip(vector.labels, vector.defaults))


@pytest.fixture
def rng():
    return np.random.default_rng(20240611)
