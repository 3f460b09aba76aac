"""Lowering of CasADi SX functions to the dronegen IR, format v3.

The format is specified in `generated/ir/README.md`; this module knows
nothing of drones. `lower_function` builds a `casadi.Function` from a
`FunctionSpec`, walks its SX instruction list into SSA form and returns the
FUNCTION object of the IR; `model_ir` assembles a file with its vectors and
constant tables; `dumps` serializes it deterministically. The IR's rules are
checked by the Rust parser (`artifacts.rust_check`), not here: this module
checks only what is specific to CasADi.
"""

import json
import math
import struct
from collections import Counter, namedtuple

import casadi as ca

FORMAT = "dronegen-ir"
VERSION = 3
GENERATOR = "dronegen-codegen 0.2.0"

# Constraints an entry's value obeys (README "VECTOR", `constraints`): the
# generated parameter structs enforce them in `validate`.
POSITIVE = "positive"
NON_NEGATIVE = "non_negative"
FREE = "free"
CONSTRAINT_KINDS = (POSITIVE, NON_NEGATIVE, FREE)


def between(low, high):
    """The constraint `low <= value <= high`."""
    return {"range": [float(low), float(high)]}


def uniform(low, high):
    """A sampling range: uniform in `[low, high]`."""
    return {"uniform": [float(low), float(high)]}


def log_uniform(low, high):
    """A sampling range: uniform in `log(value)` over `[low, high]`, `0 < low`."""
    return {"log_uniform": [float(low), float(high)]}


class Entry(namedtuple("Entry", "label unit doc default constraint sample")):
    """One entry of a vector, all its facts in one row (README "VECTOR").

    `default` is the default value (parameters; None for entries passed per
    call), `constraint` what a value must obey (`POSITIVE`, `NON_NEGATIVE`,
    `FREE` or `between(low, high)`), `sample` the range that tests draw it
    from (`uniform(low, high)` or `log_uniform(low, high)`).
    """

    def __new__(cls, label, unit, doc, *, constraint, sample, default=None):
        where = f"entry '{label}'"
        if constraint is None or not (constraint in CONSTRAINT_KINDS or _is_range(constraint, "range")):
            raise IRError(
                f"{where}: constraint {constraint!r} is not declared; give one of "
                "POSITIVE, NON_NEGATIVE, FREE or between(low, high)"
            )
        if sample is None or not (_is_range(sample, "uniform") or _is_range(sample, "log_uniform")):
            raise IRError(f"{where}: sampling range {sample!r} is not declared; give uniform(low, high) or log_uniform(low, high)")
        return super().__new__(cls, label, unit, doc, default, constraint, sample)


def _is_range(value, key):
    return isinstance(value, dict) and list(value) == [key] and len(value[key]) == 2


class Vector(namedtuple("Vector", "name doc kind entries")):
    """A named vector of the model (README "VECTOR"): `kind` is "per_call" or
    "parameter"; `entries` one `Entry` per component, in order."""

    @property
    def labels(self):
        return tuple(e.label for e in self.entries)

    @property
    def units(self):
        return tuple(e.unit for e in self.entries)

    @property
    def entry_docs(self):
        return tuple(e.doc for e in self.entries)

    @property
    def defaults(self):
        """The default of each entry for a parameter vector, else None."""
        if self.kind != "parameter":
            return None
        return tuple(e.default for e in self.entries)

    def entry(self, label):
        """The entry called `label`."""
        for e in self.entries:
            if e.label == label:
                return e
        raise KeyError(f"vector '{self.name}' has no entry '{label}'")


# A constant table attached to a vector (README "CONSTANT"): one row per entry
# of `vector`, `len(col_labels)` columns; `rows` is a tuple of tuples.
Constant = namedtuple("Constant", "name doc vector col_labels rows")
OutputSpec = namedtuple("OutputSpec", "name doc row_labels col_labels")
# `build(*symbols)` returns one SX expression per output, in `outputs` order.
FunctionSpec = namedtuple("FunctionSpec", "name doc inputs outputs build")
# One IR file: the model's name, doc lines, functions and constant tables, and
# what the model is (`kind`, a `ModelKind`; `BLOCKS` when it is a set of functions).
ModelSpec = namedtuple("ModelSpec", "name doc functions constants kind", defaults=(None,))


class ModelKind(namedtuple("ModelKind", "type attitude airframe twin rotors")):
    """What a model is (README "KIND"): `type` is "multirotor", "rigid_body" or
    "blocks"; `attitude` None or `(representation, state_entries)` with
    representation "euler" or "quaternion"; `airframe` and `twin` model names
    or None; `rotors` one `RotorRow` per rotor (multirotors), else empty."""

    def to_object(self):
        return {
            "type": self.type,
            "attitude": None if self.attitude is None else {
                "representation": self.attitude[0],
                "state_entries": list(self.attitude[1]),
            },
            "airframe": self.airframe,
            "twin": self.twin,
            "rotors": [row.to_object() for row in self.rotors],
        }


class RotorRow(namedtuple("RotorRow", "position axis turning px4_motor")):
    """One rotor of a multirotor's table: `position` three `(parameter, scale)`
    pairs (coordinate = scale * the parameter's value, m, body FRD), `axis` the
    unit thrust axis, `turning` +1 counter-clockwise / -1 clockwise seen from
    where the thrust points, `px4_motor` PX4's motor number (1-based)."""

    def to_object(self):
        return {
            "position": [{"parameter": name, "scale": float(scale)} for name, scale in self.position],
            "axis": [float(a) for a in self.axis],
            "turning": int(self.turning),
            "px4_motor": int(self.px4_motor),
        }


BLOCKS = ModelKind("blocks", None, None, None, ())


class InputSpec(namedtuple("InputSpec", "name vector")):
    """A function argument: a name and the `Vector` it carries."""

    @property
    def labels(self):
        return self.vector.labels

    @property
    def units(self):
        return self.vector.units


class IRError(Exception):
    """An expression that the IR cannot represent, or CasADi output this exporter does not expect.

    The IR's own rules (names, SSA order, shapes, op names and arities) are
    checked by the Rust parser, the one validator (`artifacts.rust_check`).
    """


def _casadi_op_names():
    """CasADi op code -> IR op name: the `casadi.OP_*` name, lower case, without `OP_`."""
    return {
        getattr(ca, attr): attr[3:].lower()
        for attr in sorted(dir(ca))
        if attr.startswith("OP_") and isinstance(getattr(ca, attr), int)
    }


OP_NAMES = _casadi_op_names()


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
            # Unknown names and wrong arities are the Rust parser's to reject, by name.
            op = OP_NAMES.get(code, f"op_code_{code}")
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
    """The IR FUNCTION object of `spec` (README "FUNCTION")."""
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
        "inputs": [{"name": inp.name, "vector": inp.vector.name} for inp in spec.inputs],
        "outputs": outputs,
        "instructions": instructions,
        "op_counts": op_counts(instructions),
    }
    return ir_function


def vector_object(vector):
    """The README VECTOR object of `vector`."""
    entry = {
        "name": vector.name,
        "doc": vector.doc,
        "kind": vector.kind,
        "labels": list(vector.labels),
        "units": list(vector.units),
        "entry_docs": list(vector.entry_docs),
    }
    if vector.defaults is not None:
        missing = [e.label for e in vector.entries if e.default is None]
        if missing:
            raise IRError(f"parameter vector '{vector.name}': no default for {', '.join(missing)}")
        entry["defaults"] = [float(v) for v in vector.defaults]
    entry["constraints"] = [e.constraint for e in vector.entries]
    entry["samples"] = [e.sample for e in vector.entries]
    return entry


def constant_object(constant):
    """The README CONSTANT object of `constant`."""
    return {
        "name": constant.name,
        "doc": constant.doc,
        "vector": constant.vector.name,
        "col_labels": list(constant.col_labels),
        "values": [[float(v) for v in row] for row in constant.rows],
    }


def model_vectors(spec):
    """The vectors of a model's inputs and constants, in order of first use; one object per name."""
    vectors = {}
    used = [inp.vector for fn in spec.functions for inp in fn.inputs] + [c.vector for c in spec.constants]
    for vector in used:
        if vectors.setdefault(vector.name, vector) != vector:
            raise IRError(f"model '{spec.name}': two different vectors are called '{vector.name}'")
    return list(vectors.values())


def model_ir(spec):
    """The top-level IR object of the model `spec` (a `ModelSpec`), keys in README order."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "generator": GENERATOR,
        "casadi_version": ca.__version__,
        "model": spec.name,
        "doc": list(spec.doc),
        "kind": (spec.kind or BLOCKS).to_object(),
        "vectors": [vector_object(v) for v in model_vectors(spec)],
        "constants": [constant_object(c) for c in spec.constants],
        "functions": [lower_function(fn) for fn in spec.functions],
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
