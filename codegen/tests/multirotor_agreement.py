"""The airframe models against `reference.py` at many random points, with the numbers.

    python codegen/tests/multirotor_agreement.py [POINTS [AIRFRAME...]]   # 10000, every airframe by default

For every model of `export.AIRFRAMES` (Euler and quaternion attitude), at
POINTS random points drawn from the sampling ranges (state, rotor speeds,
parameters), `dynamics_and_jacobians` is compared with the reference's
`x_dot` and its complex-step Jacobians, both in extended precision
(`agreement.extended`, `agreement.extended_jacobian`). It prints, per model
and output, the largest difference relative to the term scale `S` of the
entry (`agreement.term_scale`) and in units of `eps * S`, and exits 1 if any
exceeds the acceptance bound of 1e-9 relative to scale. The tests
(`test_multirotor.py`) check fewer points at the tighter bound
`TERM_ROUNDING * eps * S`.

The reference writes the thrust and torque with the advance ratio
`J = V_a/(n*D)`, so its `dT/dn` cancels terms of size `J^2/n` that the
derivation (multiplied out, smooth at `n = 0`) never forms; extended
precision resolves them only for rotors faster than about `SLOW` rev/s. `B`
is therefore also reported over the points whose rotors all turn at least
that fast (`B, n >= SLOW`); below it the differences are the reference's
rounding, in the slow rotor's column.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import export  # noqa: E402
import reference  # noqa: E402
from agreement import EPS, entry_label, extended, extended_jacobian, term_scale  # noqa: E402
from conftest import (  # noqa: E402
    airframe_vectors, casadi_function, evaluate, ir_function, random_parameters, random_quat_state, random_state,
    random_vector,
)

BOUND = 1e-9
SLOW = 0.1
ATTITUDES = (("euler", ""), ("quaternion", "_quat"))


def measure(name, attitude, suffix, points, rng):
    """`{output: (largest |derivation - reference| / S, where)}` of one model over `points` random points.

    `where` names the entry and the rotor speeds and `w` of that point.
    """
    _af, rotors, parameters = airframe_vectors(name)
    multirotor = reference.Multirotor(name)
    function = multirotor.xdot if attitude == "euler" else multirotor.quat_xdot
    model = name + suffix
    fn = ir_function(model, "dynamics_and_jacobians")
    casadi = casadi_function(model, "dynamics_and_jacobians")
    worst = {"xdot": (0.0, ""), "A": (0.0, ""), "B": (0.0, ""), f"B, n >= {SLOW:g}": (0.0, "")}
    for _ in range(points):
        a = random_parameters(parameters, rng)
        x = random_state(rng) if attitude == "euler" else random_quat_state(rng)
        n = random_vector(rotors, rng)
        p = np.array([a[label] for label in parameters.labels])
        got = evaluate(casadi, x, n, p)
        scales = term_scale(fn, x, n, p)
        expected = [
            extended(function, x, n, a).reshape(-1, 1),
            extended_jacobian(function, [x, n, a], 0),
            extended_jacobian(function, [x, n, a], 1),
        ]
        outputs = list(zip(fn["outputs"], got, expected, scales))
        keys = ["xdot", "A", "B"] + ([f"B, n >= {SLOW:g}"] if np.min(n) >= SLOW else [])
        for key, (out, g, e, s) in zip(keys, outputs + outputs[2:]):
            ratio = np.abs(g - e) / np.where(s > 0, s, 1.0)
            i, j = np.unravel_index(np.argmax(ratio), ratio.shape)
            if ratio[i, j] > worst[key][0]:
                speeds = ", ".join(f"{v:.6g}" for v in n)
                worst[key] = (float(ratio[i, j]), f"{entry_label(out, i, j)} at n = [{speeds}], w = {x[-4]:.6g}")
    return worst


def main(argv):
    points = int(argv[1]) if len(argv) > 1 else 10000
    names = argv[2:] or export.AIRFRAMES
    rng = np.random.default_rng(20240611)
    failed = False
    print(f"{points} random points per model; largest |derivation - reference| / S, and in units of eps*S")
    for name in names:
        for attitude, suffix in ATTITUDES:
            worst = measure(name, attitude, suffix, points, rng)
            print(f"  {name + suffix}:")
            for key, (value, where) in worst.items():
                print(f"    {key}: {value:.3g} ({value / EPS:.2f} eps), {where}")
            failed |= any(value > BOUND for value, _where in worst.values())
    print("FAILED: beyond 1e-9 relative to scale" if failed else f"all within {BOUND:g} relative to scale")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
