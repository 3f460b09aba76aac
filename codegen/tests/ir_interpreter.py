"""A tiny evaluator of IR FUNCTION objects (generated/ir/README.md), written
from the README alone: it checks the exporter's slot-to-SSA mapping when its
results are compared with CasADi's."""

import math
import struct

import numpy as np

UNARY = {
    "neg": lambda a: -a,
    "sq": lambda a: a * a,
    "twice": lambda a: 2.0 * a,
    "inv": lambda a: 1.0 / a,
    "sqrt": math.sqrt,
    "exp": math.exp,
    "log": math.log,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "asin": math.asin,
    "acos": math.acos,
    "atan": math.atan,
    "sinh": math.sinh,
    "cosh": math.cosh,
    "tanh": math.tanh,
    "fabs": math.fabs,
    "sign": lambda a: float(np.sign(a)),
    "floor": math.floor,
    "ceil": math.ceil,
}
BINARY = {
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
    "pow": lambda a, b: a**b,
    "constpow": lambda a, b: a**b,
    "atan2": math.atan2,
    "fmin": min,
    "fmax": max,
    "copysign": math.copysign,
    "hypot": math.hypot,
}


def run(fn, *inputs):
    """Dense output matrices of IR function `fn` for the given input vectors."""
    values = []
    for ins in fn["instructions"]:
        op = ins["op"]
        if op == "input":
            values.append(float(inputs[ins["input"]][ins["index"]]))
        elif op == "const":
            values.append(struct.unpack(">d", bytes.fromhex(ins["bits"]))[0])
        elif op in UNARY:
            (a,) = ins["args"]
            values.append(UNARY[op](values[a]))
        else:
            a, b = ins["args"]
            values.append(BINARY[op](values[a], values[b]))
    outputs = []
    for out in fn["outputs"]:
        matrix = np.zeros((out["rows"], out["cols"]))
        for nz in out["nonzeros"]:
            matrix[nz["row"], nz["col"]] = values[nz["value"]]
        outputs.append(matrix)
    return outputs
