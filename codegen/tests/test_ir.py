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

import artifacts
import export
import ir
import ir_interpreter
from conftest import (
    CODEGEN, DEFAULT_AIRFRAME, casadi_function, evaluate, ir_files, ir_function, param_vector, random_airframe, random_state,
    resolved_inputs,
)

REPO = os.path.dirname(CODEGEN)
COMMITTED = os.path.join(REPO, "generated", "ir")
STATE = ["p_n", "p_e", "p_d", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
QUAD_PARAMS = ["m", "g", "Jx", "Jy", "Jz", "Jxz", "Jp", "l", "D", "rho",
               "CT0", "CT1", "CT2", "CQ0", "CQ1", "CQ2", "Kc"]
# README "The files and their functions": (inputs with lengths, outputs with shapes).
EXPECTED = {
    "rigid_body": {
        name: ([("x", 12), ("u", 6), ("params", 6)], outs)
        for name, outs in [
            ("dynamics", [("xdot", 12, 1)]),
            ("jacobians", [("A", 12, 12), ("B", 12, 6)]),
            ("dynamics_and_jacobians", [("xdot", 12, 1), ("A", 12, 12), ("B", 12, 6)]),
        ]
    },
    "quadrotor": {
        name: ([("x", 12), ("u", 4), ("params", 17)], outs)
        for name, outs in [
            ("dynamics", [("xdot", 12, 1)]),
            ("jacobians", [("A", 12, 12), ("B", 12, 4)]),
            ("dynamics_and_jacobians", [("xdot", 12, 1), ("A", 12, 12), ("B", 12, 4)]),
        ]
    } | {
        name: ([("x", 12), ("u", 4), ("params", 17), ("dt", 1)], outs)
        for name, outs in [
            ("step", [("x_next", 12, 1)]),
            ("step_and_jacobians", [("x_next", 12, 1), ("F", 12, 12), ("G", 12, 4)]),
        ]
    },
    "blocks": {
        "rotation_earth_to_body": ([("euler", 3)], [("R", 3, 3)]),
        "euler_rate_matrix": ([("euler", 3)], [("H", 3, 3)]),
        "euler_rate_matrix_inverse": ([("euler", 3)], [("H_inv", 3, 3)]),
        "gravity_body": ([("euler", 3), ("mass_gravity", 2)], [("F_g", 3, 1)]),
        "velocity_ned": ([("euler", 3), ("velocity_body", 3)], [("V_E", 3, 1)]),
        "velocity_body": ([("euler", 3), ("velocity_ned", 3)], [("V_b", 3, 1), ("dV_b", 3, 2)]),
        "drag_force": ([("velocity_body", 3), ("rotor_speeds", 4), ("params", 17)], [("F_A", 3, 1)]),
        "rotor_thrust_torque": ([("rotor_speeds", 4), ("velocity_body", 3), ("params", 17)], [("T", 4, 1), ("Q", 4, 1)]),
        "rotor_forces_moments": ([("rotor_speeds", 4), ("velocity_body", 3), ("params", 17)], [("F_T", 3, 1), ("moments", 3, 1)]),
        "allocation_matrix": ([("params", 17)], [("G", 4, 4)]),
        "angular_momentum": ([("rates", 3), ("rotor_speeds", 4), ("params", 17)], [("H_total", 3, 1)]),
    },
}


def all_functions():
    for file_name, data in sorted(ir_files().items()):
        for fn in data["functions"]:
            yield data["model"], dict(fn, inputs=resolved_inputs(data, fn))


def vector(name, labels, kind="per_call"):
    """A small test vector: unit `-`, the label as its doc."""
    defaults = tuple(1.0 for _ in labels) if kind == "parameter" else None
    return ir.Vector(name, name, kind, tuple(labels), ("-",) * len(labels), tuple(labels), defaults)


def model_text(name, *specs):
    """The IR file text of a test model made of `specs`."""
    return ir.dumps(ir.model_ir(ir.ModelSpec(name, [name], list(specs), [])))


def test_file_set_and_function_tables():
    assert sorted(ir_files()) == ["blocks.json", "quadrotor.json", "rigid_body.json"]
    for model, table in EXPECTED.items():
        data = ir_files()[f"{model}.json"]
        assert list(data) == [
            "format", "version", "generator", "casadi_version", "model", "doc", "vectors", "constants", "functions",
        ]
        assert (data["format"], data["version"], data["model"]) == ("dronegen-ir", 2, model)
        assert data["casadi_version"] == ca.__version__
        assert [fn["name"] for fn in data["functions"]] == list(table)
        for fn in data["functions"]:
            inputs, outputs = table[fn["name"]]
            assert [(i["name"], len(i["labels"])) for i in resolved_inputs(data, fn)] == inputs
            assert [(o["name"], o["rows"], o["cols"]) for o in fn["outputs"]] == outputs


def test_labels_and_units():
    for model in ("rigid_body", "quadrotor"):
        data = ir_files()[f"{model}.json"]
        for fn in data["functions"]:
            x, u, params, *step = resolved_inputs(data, fn)
            assert (x["kind"], u["kind"], params["kind"]) == ("per_call", "per_call", "parameter")
            if fn["name"].startswith("step"):
                [dt] = step
                assert (dt["kind"], dt["labels"], dt["units"]) == ("per_call", ["dt"], ["s"])
            else:
                assert step == []
            assert x["labels"] == STATE
            assert x["units"] == ["m"] * 3 + ["rad"] * 3 + ["m/s"] * 3 + ["rad/s"] * 3
            for out in fn["outputs"]:
                assert out["row_labels"] == STATE
                if out["name"] in ("A", "F"):
                    assert out["col_labels"] == STATE
                if out["name"] in ("B", "G"):
                    assert out["col_labels"] == u["labels"]
    rb = ir_function("rigid_body", "dynamics")
    assert rb["inputs"][1]["labels"] == ["X", "Y", "Z", "L", "M", "N"]
    assert rb["inputs"][1]["units"] == ["N"] * 3 + ["N m"] * 3
    assert rb["inputs"][2]["labels"] == QUAD_PARAMS[:6]
    assert rb["inputs"][2]["units"] == ["kg", "m/s^2"] + ["kg m^2"] * 4
    quad = ir_function("quadrotor", "dynamics")
    assert quad["inputs"][1]["labels"] == ["n1", "n2", "n3", "n4"]
    assert quad["inputs"][1]["units"] == ["rev/s"] * 4
    assert quad["inputs"][2]["labels"] == QUAD_PARAMS
    assert quad["inputs"][2]["units"] == (
        ["kg", "m/s^2"] + ["kg m^2"] * 5 + ["m", "m", "kg/m^3"] + ["-"] * 6 + ["s/m"]
    )
    assert quad["inputs"][2]["defaults"] == [DEFAULT_AIRFRAME[name] for name in QUAD_PARAMS]
    blocks = {fn["name"]: ir_function("blocks", fn["name"]) for fn in ir_files()["blocks.json"]["functions"]}
    assert all(inp["kind"] == "per_call" for fn in blocks.values() for inp in fn["inputs"])
    assert blocks["gravity_body"]["inputs"][0]["labels"] == ["phi", "theta", "psi"]
    assert blocks["gravity_body"]["inputs"][1]["labels"] == ["m", "g"]
    assert blocks["velocity_ned"]["inputs"][1]["labels"] == ["u", "v", "w"]
    assert blocks["angular_momentum"]["inputs"][0]["labels"] == ["p", "q", "r"]


def test_the_rust_parser_accepts_every_file():
    """The one validator (`dronegen-ir-check`, the emitter's parser) reads every file the derivation writes."""
    artifacts.rust_check(export.render())


def test_the_rust_parser_names_what_is_wrong():
    files = export.render()
    broken = files["blocks.json"].replace('"version": 2', '"version": 7', 1)
    with pytest.raises(artifacts.InvalidArtifact, match="blocks.json: unsupported IR version 7"):
        artifacts.rust_check({"blocks.json": broken})


def test_constant_tables_of_the_rotors():
    data = ir_files()["quadrotor.json"]
    tables = {c["name"]: c for c in data["constants"]}
    assert tables["position"]["vector"] == "rotor"
    assert tables["position"]["values"] == [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]
    assert tables["spin"]["values"] == [[1.0], [-1.0], [1.0], [-1.0]]


def random_inputs(fn, rng):
    """Random valid input vectors for an IR function, by input name."""
    a = random_airframe(rng)
    params_input = next((inp for inp in fn["inputs"] if inp["name"] == "params"), None)
    make = {
        "x": lambda: random_state(rng),
        "params": lambda: param_vector(a) if len(params_input["labels"]) == 17 else param_vector(a)[:6],
        "dt": lambda: [rng.uniform(1e-4, 0.05)],
        "euler": lambda: rng.uniform(-1.2, 1.2, 3),
        "velocity_body": lambda: rng.normal(0, 3, 3),
        "velocity_ned": lambda: rng.normal(0, 3, 3),
        "rates": lambda: rng.normal(0, 2, 3),
        "rotor_speeds": lambda: rng.uniform(10, 150, 4),
        "mass_gravity": lambda: [rng.uniform(0.5, 5), 9.81],
    }
    values = []
    for inp in fn["inputs"]:
        if inp["name"] == "u":
            values.append(rng.uniform(10, 150, len(inp["labels"])))
        else:
            values.append(np.asarray(make[inp["name"]](), float))
    return values


@pytest.mark.parametrize("model,fn", list(all_functions()), ids=lambda v: v if isinstance(v, str) else v["name"])
def test_ir_evaluates_like_casadi(model, fn, rng):
    function = casadi_function(model, fn["name"])
    for _ in range(5):
        args = random_inputs(fn, rng)
        expected = evaluate(function, *args)
        got = ir_interpreter.run(fn, *args)
        for e, g in zip(expected, got):
            np.testing.assert_allclose(g, e, rtol=1e-13, atol=1e-13)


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
    for model in ("rigid_body", "quadrotor"):
        total = {fn["name"]: fn["op_counts"]["total"] for fn in ir_files()[f"{model}.json"]["functions"]}
        assert total["dynamics_and_jacobians"] < total["dynamics"] + total["jacobians"]
        assert total["dynamics_and_jacobians"] >= max(total["dynamics"], total["jacobians"])


def run_exporter(*args, env=None):
    return subprocess.run(
        [sys.executable, os.path.join(CODEGEN, "export.py"), *args],
        cwd=REPO, capture_output=True, text=True, env=env,
    )


def test_export_is_deterministic_across_processes(tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    env = dict(os.environ)
    assert run_exporter("--out", str(first), env=dict(env, PYTHONHASHSEED="1")).returncode == 0
    assert run_exporter("--out", str(second), env=dict(env, PYTHONHASHSEED="2")).returncode == 0
    names = sorted(os.listdir(first))
    assert names == sorted(os.listdir(second)) == ["blocks.json", "quadrotor.json", "rigid_body.json"]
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
    quad.write_bytes(quad.read_bytes().replace(b'"version": 2', b'"version": 2 '))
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
