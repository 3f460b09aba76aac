"""Numeric agreement with a scale, and failures that name what to update.

The scale of every comparison is the term scale `S` of the derivation's
entry (`term_scale`): the size of the terms the entry is summed from, not
of its result. Where large terms nearly cancel, the result is small and its
rounding error is not; `S` keeps the size of the terms, so neither a
near-cancelling entry nor a shifted random draw can fail a comparison. It
is the measure of the Rust tests (`tests/src/scale.rs`), computed the same
way: one walk over the IR's instructions (running error analysis, Higham,
"Accuracy and Stability of Numerical Algorithms", section 3.3), each value
`v` carrying a magnitude `m >= |v|`:

- an input or a constant `c`: `|c|`;
- `a + b`, `a - b`: `m_a + m_b`; `-a`, `|a|`: `m_a`; `2 a`: `2 m_a`;
- `a * b`: `m_a * m_b`; `a^2`: `m_a^2` (the terms multiplied out);
- `a / b`: `m_a / |b| + |a| m_b / b^2`; `1 / a`: `m_a / a^2`;
- a function `g(a)` (`sin`, `cos`, `tan`, `sqrt`): `|g(a)| + |g'(a)| m_a`;
  `atan2` and `hypot` alike with both partial derivatives.

A relative perturbation `delta` of every input and intermediate result
moves an entry by at most about `depth * delta * S`, so two evaluations of
the same terms agree within `TERM_ROUNDING * eps * S`.

`reference.py` writes some terms differently on purpose (the thrust with
the advance ratio `J = V_a/(n*D)`, whose derivative in `n` cancels terms
of size `J^2/n` that the derivation never forms), so it is evaluated in
extended precision (`np.longdouble`, a 64-bit mantissa on x86-64 Linux):
its own rounding, cancellations included, is then about 2000 times below
the derivation's and the allowance `TERM_ROUNDING * eps * S` holds for
both sides (`extended`, `extended_jacobian`).

A disagreement lists every entry that differs, by its IR label (`A[w, q]`,
`xdot[p_d]`), with both values, under a header that names the file to
update: `codegen/tests/reference.py` and its function
(`assert_matches_reference`), or the docs/model.md section and formula of a
closed form (`assert_matches_spec`).
"""

import contextlib
import math
import struct

import numpy as np

from conftest import casadi_function, evaluate, ir_function

EPS = np.finfo(float).eps
REFERENCE_FILE = "codegen/tests/reference.py"
SPEC_FILE = "docs/model.md"

# Allowed disagreement of two evaluations of the same terms, in units of
# `eps * S`, as in the Rust tests (`tests/src/compare.rs`): each evaluation
# is off by at most about `depth * eps/2 * S`, and the deepest entry is a
# dozen operations deep.
TERM_ROUNDING = 32.0


def _apply(op, a, b):
    """`(value, magnitude)` of `op` on operands given as `(value, magnitude)` pairs."""
    (va, ma), (vb, mb) = a, b
    if op == "add":
        return va + vb, ma + mb
    if op == "sub":
        return va - vb, ma + mb
    if op == "mul":
        return va * vb, ma * mb
    if op == "div":
        return va / vb, ma / abs(vb) + abs(va) * mb / (vb * vb)
    if op == "neg":
        return -va, ma
    if op == "fabs":
        return abs(va), ma
    if op == "twice":
        return 2.0 * va, 2.0 * ma
    if op == "sq":
        return va * va, ma * ma
    if op == "inv":
        return 1.0 / va, ma / (va * va)

    def unary(value, slope):
        return value, abs(value) + abs(slope) * ma

    if op == "sin":
        return unary(math.sin(va), math.cos(va))
    if op == "cos":
        return unary(math.cos(va), math.sin(va))
    if op == "tan":
        t = math.tan(va)
        return unary(t, 1.0 + t * t)
    if op == "sqrt":
        r = math.sqrt(va)
        return unary(r, 0.5 / r) if r > 0 else (r, math.sqrt(ma))
    if op in ("atan2", "hypot"):
        r2 = va * va + vb * vb
        if op == "atan2":
            value = math.atan2(va, vb)
            propagated = (abs(vb) * ma + abs(va) * mb) / r2 if r2 > 0 else ma + mb
        else:
            value = math.hypot(va, vb)
            propagated = (abs(va) * ma + abs(vb) * mb) / math.sqrt(r2) if r2 > 0 else ma + mb
        return value, abs(value) + propagated
    raise KeyError(f"agreement.term_scale: no term scale for IR op `{op}`; add it")


def term_scale(fn, *inputs):
    """The term scale `S` of every output of IR function `fn` at `inputs`, dense like the outputs.

    Where the IR has no structural non-zero, the derivation's zero is exact
    but the other side may form that entry from terms that cancel (a linear
    solve where the derivation writes `H^-1` out); it gets the largest
    scale of its row, the size of the terms that function of the state sums.
    """
    values, scales = [], []
    for ins in fn["instructions"]:
        op = ins["op"]
        if op == "input":
            v = float(inputs[ins["input"]][ins["index"]])
            m = abs(v)
        elif op == "const":
            v = struct.unpack(">d", bytes.fromhex(ins["bits"]))[0]
            m = abs(v)
        else:
            operands = [(values[i], scales[i]) for i in ins["args"]] + [(0.0, 0.0)]
            v, m = _apply(op, operands[0], operands[1])
        values.append(v)
        scales.append(m)
    dense = []
    for out in fn["outputs"]:
        scale = np.zeros((out["rows"], out["cols"]))
        inside = np.zeros(scale.shape, bool)
        for nz in out["nonzeros"]:
            scale[nz["row"], nz["col"]] = scales[nz["value"]]
            inside[nz["row"], nz["col"]] = True
        row_max = np.broadcast_to(scale.max(axis=1, keepdims=True), scale.shape)
        dense.append(np.where(inside, scale, row_max))
    return dense


# Extended precision for reference.py --------------------------------------

EXTENDED = np.longdouble


def _solve(a, b):
    """`np.linalg.solve` for the extended types LAPACK lacks: Gaussian elimination with partial pivoting."""
    dtype = np.result_type(a, b)
    a, b = np.array(a, dtype=dtype), np.array(b, dtype=dtype)
    vector = b.ndim == 1
    b = b.reshape(len(a), -1)
    for k in range(len(a)):
        p = k + int(np.argmax(np.abs(a[k:, k])))
        a[[k, p]], b[[k, p]] = a[[p, k]], b[[p, k]]
        for i in range(k + 1, len(a)):
            f = a[i, k] / a[k, k]
            a[i, k:] -= f * a[k, k:]
            b[i] -= f * b[k]
    x = np.zeros_like(b)
    for k in reversed(range(len(a))):
        x[k] = (b[k] - a[k, k + 1:] @ x[k + 1:]) / a[k, k]
    return x[:, 0] if vector else x


@contextlib.contextmanager
def _extended_linalg():
    numpy_solve = np.linalg.solve

    def solve(a, b):
        if np.result_type(a, b) in (np.float64, np.complex128):
            return numpy_solve(a, b)
        return _solve(a, b)

    np.linalg.solve = solve
    try:
        yield
    finally:
        np.linalg.solve = numpy_solve


def _to_extended(value, dtype=EXTENDED):
    if isinstance(value, dict):
        return {k: dtype(v) for k, v in value.items()}
    return np.asarray(value).astype(dtype)


def extended(function, *args):
    """`function(*args)` of reference.py evaluated in extended precision, rounded to float64.

    Array and scalar arguments and the values of a parameter dict are
    converted; the result is returned as a tuple of float64 arrays if
    `function` returns a tuple, else as one array.
    """
    with _extended_linalg():
        result = function(*[_to_extended(a) for a in args])
    if isinstance(result, tuple):
        return tuple(np.asarray(r, dtype=float) for r in result)
    return np.asarray(result, dtype=float)


def extended_jacobian(function, args, wrt):
    """The Jacobian of `function(*args)` in argument number `wrt`, by complex steps in extended precision.

    A complex step has no difference to cancel, so the result is the
    reference's derivative to its (extended) rounding.
    """
    h = 1e-30
    ext = [_to_extended(a) for a in args]
    z = ext[wrt]
    columns = []
    with _extended_linalg():
        for j in range(z.size):
            zc = z.astype(np.clongdouble)
            zc[j] += 1j * h
            call = list(ext)
            call[wrt] = zc
            columns.append(np.imag(function(*call)) / h)
    return np.asarray(np.stack(columns, axis=1), dtype=float)


def entry_label(out, row, col):
    """The IR label of one entry: `xdot[w]` for a column output, `A[w, q]` for a matrix."""
    rows = out.get("row_labels") or [str(i) for i in range(out["rows"])]
    if out["cols"] == 1 and not out.get("col_labels"):
        return f"{out['name']}[{rows[row]}]"
    cols = out.get("col_labels") or [str(j) for j in range(out["cols"])]
    return f"{out['name']}[{rows[row]}, {cols[col]}]"


def _input_text(fn, args):
    parts = []
    for inp, value in zip(fn["inputs"], args):
        values = ", ".join(f"{label}={float(v)!r}" for label, v in zip(inp["labels"], np.ravel(value)))
        parts.append(f"{inp['name']}: {values}")
    return "\n    ".join(parts)


def disagreements(out, got, expected, scale, tolerance=TERM_ROUNDING):
    """`[(label, got, expected, allowed)]` of the entries of IR output `out` that differ by more than allowed.

    An expected NaN leaves its entry unchecked; a NaN of the derivation fails.
    """
    got = np.asarray(got, float).reshape(out["rows"], out["cols"])
    expected = np.asarray(expected, float).reshape(out["rows"], out["cols"])
    allowed = tolerance * EPS * scale
    bad = ~(np.abs(got - expected) <= allowed) & ~np.isnan(expected)
    return [
        (entry_label(out, i, j), got[i, j], expected[i, j], allowed[i, j])
        for i, j in zip(*np.nonzero(bad))
    ]


def assert_agrees(model, name, args, expected, header, *, describe=None, expected_scale=None, tolerance=TERM_ROUNDING):
    """Evaluate `model.name` at `args` and compare each output with `expected`.

    `expected` maps output names to arrays (an output left out is not
    compared, nor an entry given as NaN). On failure the message is `header`, then one line per
    differing entry: its label, `describe(label)` if given (the formula it
    checks), the derivation's value and the expected one, then the inputs.
    `expected_scale` maps output names to the term scale of the expected
    side, added to the derivation's where it sums other terms (an input
    that is itself a rounded result). Returns the derivation's outputs by name.
    """
    fn = ir_function(model, name)
    outputs = evaluate(casadi_function(model, name), *args)
    bounds = term_scale(fn, *args)
    lines = []
    for out, got, bound in zip(fn["outputs"], outputs, bounds):
        if out["name"] not in expected:
            continue
        if expected_scale and out["name"] in expected_scale:
            bound = bound + np.reshape(expected_scale[out["name"]], bound.shape)
        for label, g, e, allowed in disagreements(out, got, expected[out["name"]], bound, tolerance):
            what = f" ({describe(label)})" if describe else ""
            lines.append(
                    f"  {label}{what}: derivation {float(g)!r}, expected {float(e)!r}"
                    f" (difference {abs(g - e):.3g}, allowed {allowed:.3g})"
                )
    unknown = set(expected) - {out["name"] for out in fn["outputs"]}
    assert not unknown, f"{model}.{name} has no output {sorted(unknown)}"
    if lines:
        raise AssertionError(f"{header}\n" + "\n".join(lines) + f"\n  at {model}.{name} inputs\n    {_input_text(fn, args)}")
    return {out["name"]: got for out, got in zip(fn["outputs"], outputs)}


def assert_matches_reference(model, name, args, expected, reference_function, expected_scale=None):
    """`assert_agrees` against a function of `reference.py`; the failure names the file and function to update."""
    function = getattr(reference_function, "__name__", str(reference_function))
    header = (
        f"{model}.{name} (the derivation) disagrees with `{function}` in {REFERENCE_FILE}, the independent"
        f" numpy transcription of {SPEC_FILE}: after an edit of the model, update `{function}` in"
        f" {REFERENCE_FILE} the same way; otherwise the derivation is wrong."
    )
    return assert_agrees(model, name, args, expected, header, expected_scale=expected_scale)


def assert_matches_spec(model, name, args, expected, section, formulas=None):
    """`assert_agrees` against a hand-derived closed form of docs/model.md section `section`.

    `formulas` maps entry labels to the formula each checks (a string for all).
    """
    header = (
        f"{model}.{name} (the derivation) disagrees with {SPEC_FILE} \"{section}\": the closed form pinned"
        f" in codegen/tests/test_spec.py. After an edit of the model that moves it, update {SPEC_FILE}"
        " and the pin together."
    )
    if formulas is None:
        describe = None
    elif isinstance(formulas, str):
        describe = lambda _label: formulas  # noqa: E731
    else:
        describe = lambda label: formulas.get(label, "0")  # noqa: E731
    return assert_agrees(model, name, args, expected, header, describe=describe)


def assert_functions_agree(first, second, pairs, header):
    """Two derivation functions at their own inputs, compared on matching entries.

    `first` and `second` are `(model, name, args)`; `pairs` lists
    `(output of first, rows of first, output of second, rows of second)`,
    rows as slices or index lists. The scale is the sum of both term scales.
    """
    results = []
    for model, name, args in (first, second):
        fn = ir_function(model, name)
        outputs = evaluate(casadi_function(model, name), *args)
        results.append((fn, dict(zip((o["name"] for o in fn["outputs"]), outputs)),
                        dict(zip((o["name"] for o in fn["outputs"]), term_scale(fn, *args)))))
    (fn_a, out_a, bound_a), (_fn_b, out_b, bound_b) = results
    lines = []
    for name_a, rows_a, name_b, rows_b in pairs:
        (out,) = [o for o in fn_a["outputs"] if o["name"] == name_a]
        got, other = out_a[name_a][rows_a], out_b[name_b][rows_b]
        allowed = TERM_ROUNDING * EPS * (bound_a[name_a][rows_a] + bound_b[name_b][rows_b])
        bad = ~(np.abs(got - other) <= allowed)
        row_offset = np.arange(out["rows"])[rows_a]
        for i, j in zip(*np.nonzero(bad)):
            label = entry_label(out, row_offset[i], j)
            lines.append(
                f"  {label}: {float(got[i, j])!r} vs {float(other[i, j])!r}"
                f" (difference {abs(got[i, j] - other[i, j]):.3g}, allowed {allowed[i, j]:.3g})"
            )
    if lines:
        raise AssertionError(header + "\n" + "\n".join(lines))
