"""The IR files: format v2 as the Rust parser (the one validator) reads it,
the function tables, determinism, freshness, and the exporter's slot mapping
checked by evaluating the IR itself."""

import math
import os
import shutil
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest

import agreement
import artifacts
import export
import ir
import ir_interpreter
import params
from conftest import CODEGEN, casadi_function, draw, evaluate, ir_files, ir_function, resolved_inputs

REPO = os.path.dirname(CODEGEN)
COMMITTED = os.path.join(REPO, "generated", "ir")


def n(vector):
    return len(vector.entries)


NX, NXQ, NP = n(params.STATE), n(params.QUAT_STATE), n(params.QUADROTOR_PARAMETERS)
NU, NW = n(params.ROTOR_SPEEDS), n(params.WRENCH)


def model_functions(nx, nu, np_):
    """`dynamics`, `jacobians`, `dynamics_and_jacobians` of a model with these vector lengths."""
    return {
        name: ([("x", nx), ("u", nu), ("params", np_)], outs)
        for name, outs in [
            ("dynamics", [("xdot", nx, 1)]),
            ("jacobians", [("A", nx, nx), ("B", nx, nu)]),
            ("dynamics_and_jacobians", [("xdot", nx, 1), ("A", nx, nx), ("B", nx, nu)]),
        ]
    }


# README "The files and their functions": (inputs with lengths, outputs with shapes).
E, V, R = n(params.EULER), n(params.VELOCITY_BODY), n(params.RATES)
EXPECTED = {
    "rigid_body": model_functions(NX, NW, n(params.RIGID_BODY_PARAMETERS)),
    "quadrotor": {**model_functions(NX, NU, NP), "allocation_matrix": ([("params", NP)], [("G", 6, NU)])},
    "quadrotor_quat": {
        **model_functions(NXQ, NU, NP),
        "allocation_matrix": ([("params", NP)], [("G", 6, NU)]),
        "euler_to_quaternion": ([("euler", E)], [("quaternion", n(params.QUATERNION), 1)]),
        "quaternion_to_euler": ([("quaternion", n(params.QUATERNION))], [("euler", E, 1)]),
    },
    "blocks": {
        "rotation_earth_to_body": ([("euler", E)], [("R", 3, 3)]),
        "euler_rate_matrix": ([("euler", E)], [("H", R, E)]),
        "euler_rate_matrix_inverse": ([("euler", E)], [("H_inv", E, R)]),
        "gravity_body": ([("euler", E), ("mass_gravity", n(params.MASS_GRAVITY))], [("F_g", 3, 1)]),
        "velocity_ned": ([("euler", E), ("velocity_body", V)], [("V_E", n(params.VELOCITY_NED), 1)]),
        "velocity_body": ([("euler", E), ("velocity_ned", n(params.VELOCITY_NED))], [("V_b", V, 1), ("dV_b", V, 2)]),
        "drag_force": ([("velocity_body", V), ("rotor_speeds", NU), ("params", NP)], [("F_A", 3, 1)]),
        "rotor_thrust_torque": ([("rotor_speeds", NU), ("velocity_body", V), ("params", NP)], [("T", NU, 1), ("Q", NU, 1)]),
        "rotor_forces_moments": ([("rotor_speeds", NU), ("velocity_body", V), ("params", NP)], [("F_T", 3, 1), ("moments", 3, 1)]),
        "allocation_matrix": ([("params", NP)], [("G", 4, NU)]),
        "angular_momentum": ([("rates", R), ("rotor_speeds", NU), ("params", NP)], [("H_total", 3, 1)]),
    },
}
# Every vector the IR may carry: params.py's, as `ir.vector_object` writes them.
PARAMS_VECTORS = [
    params.STATE, params.QUAT_STATE, params.ROTOR_SPEEDS, params.WRENCH, params.QUADROTOR_PARAMETERS,
    params.RIGID_BODY_PARAMETERS, params.BLOCK_PARAMETERS, params.EULER, params.VELOCITY_BODY,
    params.VELOCITY_NED, params.RATES, params.MASS_GRAVITY, params.QUATERNION,
]


def all_functions():
    for file_name, data in sorted(ir_files().items()):
        for fn in data["functions"]:
            yield data["model"], dict(fn, inputs=resolved_inputs(data, fn))


def vector(name, labels, kind="per_call"):
    """A small test vector: unit `-`, the label as its doc, free, default 1 for a parameter."""
    default = 1.0 if kind == "parameter" else None
    entries = tuple(
        ir.Entry(label, "-", label, default=default, constraint=ir.FREE, sample=ir.uniform(-1, 1)) for label in labels
    )
    return ir.Vector(name, name, kind, entries)


def model_text(name, *specs):
    """The IR file text of a test model made of `specs`."""
    return ir.dumps(ir.model_ir(ir.ModelSpec(name, [name], list(specs), [])))


def test_file_set_and_function_tables():
    # The seed's models and blocks, then every airframe's Euler and quaternion model.
    assert sorted(ir_files()) == sorted(f"{name}.json" for name in ir_files_models())
    for model, table in EXPECTED.items():
        data = ir_files()[f"{model}.json"]
        assert list(data) == [
            "format", "version", "generator", "casadi_version", "model", "doc", "kind", "vectors", "constants", "functions",
        ]
        assert (data["format"], data["version"], data["model"]) == ("dronegen-ir", 3, model)
        assert data["casadi_version"] == ca.__version__
        assert [fn["name"] for fn in data["functions"]] == list(table)
        for fn in data["functions"]:
            inputs, outputs = table[fn["name"]]
            assert [(i["name"], len(i["labels"])) for i in resolved_inputs(data, fn)] == inputs
            assert [(o["name"], o["rows"], o["cols"]) for o in fn["outputs"]] == outputs


def test_vectors_are_params_py():
    """Every vector of every file is one of params.py's, with its labels, units, docs, defaults, constraints and samples."""
    known = [ir.vector_object(v) for v in PARAMS_VECTORS]
    for name in export.AIRFRAMES:
        af = export.airframe.load(name)
        known += [ir.vector_object(v) for v in (export.rotor_speed_vector(af), export.parameter_vector(af))]
    for file_name, data in sorted(ir_files().items()):
        for vec in data["vectors"]:
            assert vec in known, f"{file_name}: vector {vec['name']} is not one of params.py's"


def test_model_inputs_and_output_labels():
    for model, state, u, p in [
        ("rigid_body", params.STATE, params.WRENCH, params.RIGID_BODY_PARAMETERS),
        ("quadrotor", params.STATE, params.ROTOR_SPEEDS, params.QUADROTOR_PARAMETERS),
        ("quadrotor_quat", params.QUAT_STATE, params.ROTOR_SPEEDS, params.QUADROTOR_PARAMETERS),
    ]:
        for name in EXPECTED[model]:
            fn = ir_function(model, name)
            if name not in ("dynamics", "jacobians", "dynamics_and_jacobians"):
                continue
            assert [i["vector"] for i in fn["inputs"]] == [state.name, u.name, p.name]
            for inp, vector in zip(fn["inputs"], (state, u, p)):
                carried = {k: v for k, v in inp.items() if k != "vector"}
                assert carried == dict(ir.vector_object(vector), name=inp["name"]), f"{model}.{name}: {inp['name']}"
            assert [i["kind"] for i in fn["inputs"]] == ["per_call", "per_call", "parameter"]
            for out in fn["outputs"]:
                assert tuple(out["row_labels"]) == state.labels
                if out["name"] == "A":
                    assert tuple(out["col_labels"]) == state.labels
                if out["name"] == "B":
                    assert tuple(out["col_labels"]) == u.labels
    to_quat = ir_function("quadrotor_quat", "euler_to_quaternion")
    assert tuple(to_quat["inputs"][0]["labels"]) == params.EULER.labels
    assert tuple(to_quat["outputs"][0]["row_labels"]) == params.QUATERNION.labels
    blocks = {fn["name"]: ir_function("blocks", fn["name"]) for fn in ir_files()["blocks.json"]["functions"]}
    assert all(inp["kind"] == "per_call" for fn in blocks.values() for inp in fn["inputs"])
    assert tuple(blocks["gravity_body"]["inputs"][1]["labels"]) == params.MASS_GRAVITY.labels
    assert tuple(blocks["drag_force"]["inputs"][2]["labels"]) == params.QUADROTOR_PARAMETERS.labels


def test_the_rust_parser_accepts_every_file():
    """The one validator (`dronegen-ir-check`, the emitter's parser) reads every file the derivation writes."""
    artifacts.rust_check(export.render())


def test_the_rust_parser_names_what_is_wrong():
    files = export.render()
    broken = files["blocks.json"].replace('"version": 3', '"version": 7', 1)
    with pytest.raises(artifacts.InvalidArtifact, match="blocks.json: unsupported IR version 7"):
        artifacts.rust_check({"blocks.json": broken})


def random_inputs(fn, rng):
    """Input vectors for an IR function, each entry drawn from the sampling range the IR declares for it."""
    return [np.array([draw(sample, rng) for sample in inp["samples"]]) for inp in fn["inputs"]]


@pytest.mark.parametrize("model,fn", list(all_functions()), ids=lambda v: v if isinstance(v, str) else v["name"])
def test_ir_evaluates_like_casadi(model, fn, rng):
    function = casadi_function(model, fn["name"])
    for _ in range(5):
        args = random_inputs(fn, rng)
        expected = evaluate(function, *args)
        got = ir_interpreter.run(fn, *args)
        for out, e, g, scale in zip(fn["outputs"], expected, got, agreement.term_scale(fn, *args)):
            assert not agreement.disagreements(out, g, e, scale), f"{model}.{fn['name']}: the IR evaluates unlike CasADi"


def test_readme_example_lowers_to_the_readme_instructions():
    spec = ir.FunctionSpec(
        "example", ["README example"],
        [ir.InputSpec("x", vector("x", ("a", "b")))],
        [ir.OutputSpec("y", "y", None, None)],
        lambda x: [ca.vertcat(ca.sin(x[0]) * x[1], 2 * x[0], 3)],
    )
    fn = ir.lower_function(spec)
    assert fn["instructions"] == [
        {"op": "input", "input": 0, "index": 0},
        {"op": "sin", "args": [0]},
        {"op": "input", "input": 0, "index": 1},
        {"op": "mul", "args": [1, 2]},
        {"op": "twice", "args": [0]},
        {"op": "const", "value": 3.0, "bits": "4008000000000000"},
    ]
    assert fn["outputs"][0]["nonzeros"] == [
        {"row": 0, "col": 0, "value": 3}, {"row": 1, "col": 0, "value": 4}, {"row": 2, "col": 0, "value": 5},
    ]


def test_output_may_be_an_input_and_slots_are_reused():
    """An output that is an input value, and CasADi's in-place slot reuse (`sq` writing its own operand's slot)."""
    spec = ir.FunctionSpec(
        "reuse", ["slots"],
        [ir.InputSpec("x", vector("x", ("a", "b"))), ir.InputSpec("y", vector("y", ("c",)))],
        [ir.OutputSpec("J", "J", None, None)],
        lambda x, y: [ca.jacobian(ca.vertcat(x[0] * y, ca.sin(x[1]) ** 2 + x[1] * y), x)],
    )
    fn = ir.lower_function(spec)
    for _ in range(3):
        x, y = np.random.default_rng(1).normal(size=2), np.array([0.7])
        (got,) = ir_interpreter.run(fn, x, y)
        expected = np.array([[y[0], 0.0], [0.0, 2 * math.sin(x[1]) * math.cos(x[1]) + y[0]]])
        np.testing.assert_allclose(got, expected, rtol=1e-14)
    assert [(nz["row"], nz["col"]) for nz in fn["outputs"][0]["nonzeros"]] == [(0, 0), (1, 1)]


def test_exact_zeros_leave_the_sparsity_pattern():
    (H,) = ir_function("blocks", "euler_rate_matrix")["outputs"]
    assert [(nz["row"], nz["col"]) for nz in H["nonzeros"]] == [(0, 0), (1, 1), (2, 1), (0, 2), (1, 2), (2, 2)]
    (F_T, _moments) = ir_function("blocks", "rotor_forces_moments")["outputs"]
    assert [(nz["row"], nz["col"]) for nz in F_T["nonzeros"]] == [(2, 0)]


def test_unsupported_operation_is_rejected_by_name():
    """CasADi's name goes into the IR as it is; the Rust parser rejects it, naming it."""
    spec = ir.FunctionSpec(
        "bad", ["bad"], [ir.InputSpec("x", vector("x", ("a",)))], [ir.OutputSpec("y", "y", None, None)],
        lambda x: [ca.erf(x)],
    )
    assert [i["op"] for i in ir.lower_function(spec)["instructions"]] == ["input", "erf"]
    with pytest.raises(artifacts.InvalidArtifact, match="function `bad`, instruction 1: unknown op `erf`"):
        artifacts.rust_check({"bad.json": model_text("bad", spec)})


def test_free_variables_are_rejected():
    free = ca.SX.sym("free")
    spec = ir.FunctionSpec(
        "leaky", ["leaky"], [ir.InputSpec("x", vector("x", ("a",)))], [ir.OutputSpec("y", "y", None, None)],
        lambda x: [x * free],
    )
    with pytest.raises(ir.IRError, match="free"):
        ir.lower_function(spec)


def test_op_names_come_from_casadi():
    for name in ("add", "sub", "mul", "div", "neg", "sq", "twice", "inv", "sin", "cos", "tan", "constpow"):
        assert ir.OP_NAMES[getattr(ca, "OP_" + name.upper())] == name
    assert ir.OP_NAMES[ca.OP_OUTPUT] == "output"


def test_two_vectors_with_one_name_are_an_error():
    first = ir.FunctionSpec("f", ["f"], [ir.InputSpec("x", vector("v", ("a",)))], [ir.OutputSpec("y", "y", None, None)], lambda x: [x])
    second = first._replace(name="g", inputs=[ir.InputSpec("x", vector("v", ("b",)))])
    with pytest.raises(ir.IRError, match="two different vectors are called 'v'"):
        ir.model_ir(ir.ModelSpec("m", ["m"], [first, second], []))


def test_dynamics_and_jacobians_share_intermediates():
    for model in ("rigid_body", "quadrotor", "quadrotor_quat"):
        total = {fn["name"]: fn["op_counts"]["total"] for fn in ir_files()[f"{model}.json"]["functions"]}
        assert total["dynamics_and_jacobians"] < total["dynamics"] + total["jacobians"]
        assert total["dynamics_and_jacobians"] >= max(total["dynamics"], total["jacobians"])


def run_exporter(*args, env=None):
    return subprocess.run(
        [sys.executable, os.path.join(CODEGEN, "export.py"), *args],
        cwd=REPO, capture_output=True, text=True, env=env,
    )


def ir_files_models():
    """The model names `export.py` writes: the seed's models and blocks, then every airframe's."""
    return [make().name for make in export.MODELS] + [
        spec.name for name in export.AIRFRAMES for spec in export.airframe_models(name)
    ]


def test_export_is_deterministic_across_processes(tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    env = dict(os.environ)
    assert run_exporter("--out", str(first), env=dict(env, PYTHONHASHSEED="1")).returncode == 0
    assert run_exporter("--out", str(second), env=dict(env, PYTHONHASHSEED="2")).returncode == 0
    names = sorted(os.listdir(first))
    assert names == sorted(os.listdir(second)) == sorted(f"{name}.json" for name in ir_files_models())
    for name in names:
        data = (first / name).read_bytes()
        assert data == (second / name).read_bytes(), name
        assert data.endswith(b"}\n") and b"\r" not in data
        assert str(tmp_path).encode() not in data and str(REPO).encode() not in data


def test_committed_ir_is_up_to_date():
    result = run_exporter("--check", "generated/ir")
    assert result.returncode == 0, result.stderr
    assert "up to date" in result.stdout


def test_check_reports_stale_missing_and_extra_files(tmp_path):
    target = tmp_path / "ir"
    export.write(str(target))
    assert export.check(str(target)) == []
    quad = target / "quadrotor.json"
    quad.write_bytes(quad.read_bytes().replace(b'"version": 3', b'"version": 3 '))
    (target / "blocks.json").unlink()
    (target / "old.json").write_text("{}\n")
    problems = export.check(str(target))
    assert f"{target}/quadrotor.json is not up to date: run `make generate`" in problems
    assert f"{target}/blocks.json is missing: run `make generate`" in problems
    assert any(p.startswith(f"{target}/old.json ") for p in problems)
    result = run_exporter("--check", str(target))
    assert result.returncode == 1
    assert f"{target}/quadrotor.json is not up to date: run `make generate`" in result.stderr
    # `make generate` fixes all three, and a second write changes nothing.
    export.write(str(target))
    assert export.check(str(target)) == []
    mtime = quad.stat().st_mtime_ns
    result = run_exporter("--out", str(target))
    assert result.returncode == 0 and result.stdout == ""
    assert quad.stat().st_mtime_ns == mtime
    shutil.rmtree(target)
