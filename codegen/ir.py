"""Lowering of CasADi SX functions to the dronegen IR, format v1.

The format is specified in `generated/ir/README.md`; this module knows
nothing of drones. `lower_function` builds a `casadi.Function` from a
`FunctionSpec`, walks its SX instruction list into SSA form and returns the
FUNCTION object of the IR; `check_function` validates one such object;
`dumps` serializes a whole file deterministically.
"""

import json
import math
import re
import struct
from collections import Counter, namedtuple

import casadi as ca

FORMAT = "dronegen-ir"
VERSION = 1
GENERATOR = "dronegen-codegen 0.1.0"

# README "Operations": op name -> arity. `input` and `const` are the leaves.
ARITY = {
    "input": 0, "const": 0,
    "add": 2, "sub": 2, "mul": 2, "div": 2,
    "neg": 1, "sq": 1, "twice": 1, "inv": 1, "sqrt": 1,
    "exp": 1, "log": 1,
    "sin": 1, "cos": 1, "tan": 1,
    "asin": 1, "acos": 1, "atan": 1,
    "sinh": 1, "cosh": 1, "tanh": 1,
    "fabs": 1, "sign": 1, "floor": 1, "ceil": 1,
    "pow": 2, "constpow": 2, "atan2": 2,
    "fmin": 2, "fmax": 2, "copysign": 2, "hypot": 2,
}

RUST_KEYWORDS = frozenset(
    """as async await break const continue crate dyn else enum extern false fn for
    gen if impl in let loop match mod move mut pub ref return self Self static
    struct super trait true type unsafe use where while abstract become box do
    final macro override priv try typeof unsized virtual yield""".split()
)
_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

InputSpec = namedtuple("InputSpec", "name doc labels units")
OutputSpec = namedtuple("OutputSpec", "name doc row_labels col_labels")
# `build(*symbols)` returns one SX expression per output, in `outputs` order.
FunctionSpec = namedtuple("FunctionSpec", "name doc inputs outputs build")


class IRError(Exception):
    """An expression or IR object that format v1 cannot represent or that is malformed."""


def _casadi_op_names():
    """CasADi op code -> IR op name, from the `casadi.OP_*` attributes.

    Aliases (two names for one code) resolve to the name in `ARITY` if there
    is one, else to the alphabetically first, so the choice is deterministic.
    """
    by_code = {}
    for attr in sorted(dir(ca)):
        if attr.startswith("OP_") and isinstance(getattr(ca, attr), int):
            by_code.setdefault(getattr(ca, attr), []).append(attr[3:].lower())
    return {
        code: min(names, key=lambda name: (name not in ARITY, name))
        for code, names in by_code.items()
    }


OP_NAMES = _casadi_op_names()


def is_identifier(name):
    """A valid Rust identifier that is not a keyword."""
    return bool(_IDENTIFIER.match(name)) and name != "_" and name not in RUST_KEYWORDS


def float_bits(value):
    """IEEE-754 binary64 bit pattern of `value`, 16 lower-case hex digits."""
    return struct.pack(">d", value).hex()


def const_instruction(value):
    value = float(value)
    return {
        "op": "const",
        "value": value if math.isfinite(value) else None,
        "bits": float_bits(value),
    }


def build_casadi_function(spec):
    """The `casadi.Function` of `spec`: dense vector inputs, outputs sparsified and CSE'd together."""
    symbols = [ca.SX.sym(inp.name, len(inp.labels)) for inp in spec.inputs]
    expressions = spec.build(*symbols)
    if len(expressions) != len(spec.outputs):
        raise IRError(f"function '{spec.name}': {len(expressions)} expressions for {len(spec.outputs)} outputs")
    # Structural sparsity: entries that simplified to an exact 0 leave the pattern.
    sparse = [ca.sparsify(ca.SX(e)) for e in expressions]
    # One CSE pass over all outputs, so that f, A and B share intermediates.
    shared = ca.cse(sparse)
    for out, before, after in zip(spec.outputs, sparse, shared):
        if before.sparsity() != after.sparsity():
            raise IRError(f"function '{spec.name}', output '{out.name}': cse changed the sparsity")
    try:
        function = ca.Function(
            spec.name, symbols, shared,
            [inp.name for inp in spec.inputs], [out.name for out in spec.outputs],
        )
    except RuntimeError as err:
        raise IRError(f"function '{spec.name}': CasADi refused it: {err}") from err
    if function.has_free():
        raise IRError(f"function '{spec.name}': free variables {function.get_free()}")
    for i, inp in enumerate(spec.inputs):
        sp = function.sparsity_in(i)
        if not (sp.is_dense() and sp.is_column() and sp.numel() == len(inp.labels)):
            raise IRError(f"function '{spec.name}', input '{inp.name}': not a dense vector of {len(inp.labels)}")
    return function


def walk_instructions(function):
    """SSA instructions and per-output `{nonzero index: value id}` of an SX `function`.

    CasADi's instructions read and write slots of a work vector that it
    reuses; each slot is mapped to the SSA value that last wrote it.
    `OP_INPUT` reads `(input index, nonzero index)` from `instruction_input`,
    `OP_OUTPUT` writes `(output index, nonzero index)` given by
    `instruction_output` from the slot in `instruction_input`.
    """
    name = function.name()
    instructions = []
    slot_value = {}
    outputs = [{} for _ in range(function.n_out())]

    def read(k, slot):
        if slot not in slot_value:
            raise IRError(f"function '{name}', CasADi instruction {k}: reads slot {slot} before any write")
        return slot_value[slot]

    for k in range(function.n_instructions()):
        code = function.instruction_id(k)
        args = list(function.instruction_input(k))
        res = list(function.instruction_output(k))
        if code == ca.OP_OUTPUT:
            out, nz = res
            if nz in outputs[out]:
                raise IRError(f"function '{name}', CasADi instruction {k}: output {out} non-zero {nz} written twice")
            outputs[out][nz] = read(k, args[0])
            continue
        if code == ca.OP_ASSIGN:  # a copy between slots: no new value
            slot_value[res[0]] = read(k, args[0])
            continue
        if code == ca.OP_INPUT:
            instruction = {"op": "input", "input": args[0], "index": args[1]}
        elif code == ca.OP_CONST:
            instruction = const_instruction(function.instruction_constant(k))
        else:
            op = OP_NAMES.get(code, f"<op code {code}>")
            if op not in ARITY or ARITY[op] == 0:
                raise IRError(f"function '{name}', CasADi instruction {k}: operation '{op}' is not in IR format v1")
            if len(args) != ARITY[op]:
                raise IRError(f"function '{name}', CasADi instruction {k}: '{op}' has {len(args)} operands, expected {ARITY[op]}")
            instruction = {"op": op, "args": [read(k, slot) for slot in args]}
        if len(res) != 1:
            raise IRError(f"function '{name}', CasADi instruction {k}: writes {len(res)} slots")
        slot_value[res[0]] = len(instructions)
        instructions.append(instruction)
    return instructions, outputs


def op_counts(instructions):
    """README `op_counts`: instructions per op, `input` and `const` excluded, keys sorted."""
    counts = Counter(ins["op"] for ins in instructions if ins["op"] not in ("input", "const"))
    return {"total": sum(counts.values()), "by_op": {op: counts[op] for op in sorted(counts)}}


def lower_function(spec):
    """The IR FUNCTION object of `spec` (README "FUNCTION"), validated."""
    function = build_casadi_function(spec)
    instructions, output_values = walk_instructions(function)
    outputs = []
    for i, out in enumerate(spec.outputs):
        sp = function.sparsity_out(i)
        colind, rows = sp.colind(), sp.row()
        nonzeros = []
        for col in range(sp.size2()):
            for nz in range(colind[col], colind[col + 1]):
                if nz not in output_values[i]:
                    raise IRError(f"function '{spec.name}', output '{out.name}': non-zero {nz} never written")
                nonzeros.append({"row": rows[nz], "col": col, "value": output_values[i][nz]})
        entry = {"name": out.name, "doc": out.doc, "rows": sp.size1(), "cols": sp.size2()}
        if out.row_labels is not None:
            entry["row_labels"] = list(out.row_labels)
        if out.col_labels is not None:
            entry["col_labels"] = list(out.col_labels)
        entry["nonzeros"] = nonzeros
        outputs.append(entry)
    ir_function = {
        "name": spec.name,
        "doc": list(spec.doc),
        "inputs": [
            {"name": inp.name, "doc": inp.doc, "labels": list(inp.labels), "units": list(inp.units)}
            for inp in spec.inputs
        ],
        "outputs": outputs,
        "instructions": instructions,
        "op_counts": op_counts(instructions),
    }
    check_function(ir_function)
    return ir_function


def check_function(fn):
    """Raise `IRError` unless `fn` is a valid FUNCTION object of format v1 (README rules)."""
    where = f"function '{fn.get('name')}'"
    if not is_identifier(fn["name"]):
        raise IRError(f"{where}: name is not a Rust identifier")
    if not fn["outputs"]:
        raise IRError(f"{where}: no outputs")
    labels_seen = set()
    input_sizes = []
    for inp in fn["inputs"]:
        if not is_identifier(inp["name"]):
            raise IRError(f"{where}: input name '{inp['name']}' is not a Rust identifier")
        if not inp["labels"] or len(inp["labels"]) != len(inp["units"]):
            raise IRError(f"{where}, input '{inp['name']}': labels and units must be non-empty and of equal length")
        for label in inp["labels"]:
            if not is_identifier(label) or label in labels_seen:
                raise IRError(f"{where}, input '{inp['name']}': label '{label}' is not a unique Rust identifier")
            labels_seen.add(label)
        input_sizes.append(len(inp["labels"]))
    if len({inp["name"] for inp in fn["inputs"]}) != len(fn["inputs"]):
        raise IRError(f"{where}: input names are not unique")
    if len({out["name"] for out in fn["outputs"]}) != len(fn["outputs"]):
        raise IRError(f"{where}: output names are not unique")

    instructions = fn["instructions"]
    for index, ins in enumerate(instructions):
        op = ins["op"]
        at = f"{where}, instruction {index}"
        if op not in ARITY:
            raise IRError(f"{at}: unknown op '{op}'")
        if op == "input":
            if not (0 <= ins["input"] < len(input_sizes) and 0 <= ins["index"] < input_sizes[ins["input"]]):
                raise IRError(f"{at}: input ({ins['input']}, {ins['index']}) out of range")
        elif op == "const":
            if not re.fullmatch(r"[0-9a-f]{16}", ins["bits"]):
                raise IRError(f"{at}: bits must be 16 lower-case hex digits")
            value = struct.unpack(">d", bytes.fromhex(ins["bits"]))[0]
            expected = value if math.isfinite(value) else None
            if ins["value"] != expected or (expected is not None and float_bits(ins["value"]) != ins["bits"]):
                raise IRError(f"{at}: value {ins['value']} disagrees with bits {ins['bits']}")
        else:
            if len(ins["args"]) != ARITY[op]:
                raise IRError(f"{at}: '{op}' takes {ARITY[op]} operands, has {len(ins['args'])}")
            if any(not (0 <= arg < index) for arg in ins["args"]):
                raise IRError(f"{at}: operand {ins['args']} is not an earlier value")
            if op == "constpow" and instructions[ins["args"][1]]["op"] != "const":
                raise IRError(f"{at}: constpow exponent is not a const")

    for out in fn["outputs"]:
        at = f"{where}, output '{out['name']}'"
        if not is_identifier(out["name"]):
            raise IRError(f"{at}: name is not a Rust identifier")
        if out["rows"] < 1 or out["cols"] < 1:
            raise IRError(f"{at}: empty shape")
        for key, size in (("row_labels", out["rows"]), ("col_labels", out["cols"])):
            if key in out and len(out[key]) != size:
                raise IRError(f"{at}: {key} has {len(out[key])} entries, expected {size}")
        positions = [(nz["col"], nz["row"]) for nz in out["nonzeros"]]
        if positions != sorted(set(positions)):
            raise IRError(f"{at}: non-zeros not strictly column-major")
        for nz in out["nonzeros"]:
            if not (0 <= nz["row"] < out["rows"] and 0 <= nz["col"] < out["cols"]):
                raise IRError(f"{at}: non-zero ({nz['row']}, {nz['col']}) out of shape")
            if not (0 <= nz["value"] < len(instructions)):
                raise IRError(f"{at}: non-zero value {nz['value']} is not a value id")

    if fn["op_counts"] != op_counts(instructions):
        raise IRError(f"{where}: op_counts do not match the instructions")


def model_ir(model, doc, functions):
    """The top-level IR object of one file, keys in README order."""
    names = [fn["name"] for fn in functions]
    if len(set(names)) != len(names):
        raise IRError(f"model '{model}': function names are not unique")
    if not is_identifier(model):
        raise IRError(f"model '{model}': not a Rust identifier")
    return {
        "format": FORMAT,
        "version": VERSION,
        "generator": GENERATOR,
        "casadi_version": ca.__version__,
        "model": model,
        "doc": list(doc),
        "functions": functions,
    }


def _is_scalar(value):
    return not isinstance(value, (dict, list))


def _is_leaf(value):
    """A list of scalars, or an object whose values are scalars or lists of scalars."""
    if isinstance(value, list):
        return all(_is_scalar(v) for v in value)
    if isinstance(value, dict):
        return all(_is_scalar(v) or (isinstance(v, list) and all(_is_scalar(x) for x in v))
                   for v in value.values())
    return True


_LINE = 120


def _dump(value, indent):
    if _is_leaf(value):
        line = json.dumps(value, allow_nan=False, ensure_ascii=False, separators=(", ", ": "))
        if _is_scalar(value) or len(line) <= _LINE or not value:
            return line
    pad = "  " * (indent + 1)
    if isinstance(value, list):
        items = [pad + _dump(v, indent + 1) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + "  " * indent + "]"
    items = [pad + json.dumps(k) + ": " + _dump(v, indent + 1) for k, v in value.items()]
    return "{\n" + ",\n".join(items) + "\n" + "  " * indent + "}"


def dumps(ir_object):
    """Deterministic JSON text: insertion-ordered keys, two-space indent, final newline.

    Short leaves (an instruction, a non-zero, a label list) stay on one line, so a
    model edit reads as a diff of whole instructions.
    """
    return _dump(ir_object, 0) + "\n"
