"""The comparison helpers themselves: the term scale and the failure messages."""

import numpy as np
import pytest

import ir
import params
import reference
from agreement import (
    EPS, TERM_ROUNDING, assert_matches_reference, assert_matches_spec, extended, ir_function, term_scale,
)
from conftest import casadi_function, evaluate, param_vector, random_airframe, random_rotor_speeds, random_state


def lowered(build, *lengths):
    """The IR function of `build` over free test vectors of the given lengths."""
    inputs = [
        ir.InputSpec(f"x{i}", ir.Vector(f"x{i}", "test", "per_call", tuple(
            ir.Entry(f"a{i}_{j}", "-", "test", constraint=ir.FREE, sample=ir.uniform(-1, 1)) for j in range(length)
        )))
        for i, length in enumerate(lengths)
    ]
    return ir.lower_function(ir.FunctionSpec("f", ["f"], inputs, [ir.OutputSpec("y", "y", None, None)], build))


def test_a_cancelling_sum_keeps_the_size_of_its_terms():
    fn = lowered(lambda x: [x[0] * x[1] - x[2]], 3)
    (scale,) = term_scale(fn, [3.0, 1.0 / 3.0, 1.0])
    assert scale[0, 0] == pytest.approx(2.0)  # |3 * 1/3| + |1|, though the result is about 1e-16
    fn = lowered(lambda x: [x[0] / x[1]], 2)
    (scale,) = term_scale(fn, [1.0, 4.0])
    assert scale[0, 0] == 0.5  # m_a/|b| + |a| m_b/b^2


def test_the_scale_is_never_below_the_entry(rng):
    fn = ir_function("quadrotor", "dynamics_and_jacobians")
    for _ in range(5):
        args = [random_state(rng), random_rotor_speeds(rng), param_vector(random_airframe(rng))]
        outputs = evaluate(casadi_function("quadrotor", "dynamics_and_jacobians"), *args)
        for out, scale in zip(outputs, term_scale(fn, *args)):
            assert np.all(scale >= np.abs(out))
    assert TERM_ROUNDING * EPS < 1e-13


def test_extended_evaluation_agrees_with_float64(rng):
    a = random_airframe(rng)
    x, n = random_state(rng), random_rotor_speeds(rng)
    np.testing.assert_allclose(extended(reference.quadrotor_xdot, x, n, a), reference.quadrotor_xdot(x, n, a),
                               rtol=1e-12, atol=1e-12)
    T, Q = extended(reference.thrust_torque, n, x[6:9], a)
    assert T.dtype == np.float64 and Q.shape == n.shape


def test_a_reference_disagreement_names_the_file_the_function_the_entry_and_both_values(rng):
    a = random_airframe(rng)
    x, n = random_state(rng), random_rotor_speeds(rng)
    expected = extended(reference.quadrotor_xdot, x, n, a)
    w = params.STATE.labels.index("w")
    expected[w] += 0.1
    with pytest.raises(AssertionError) as failure:
        assert_matches_reference("quadrotor", "dynamics", [x, n, param_vector(a)], {"xdot": expected},
                                 reference.quadrotor_xdot)
    message = str(failure.value)
    assert "codegen/tests/reference.py" in message and "`quadrotor_xdot`" in message
    (xdot,) = evaluate(casadi_function("quadrotor", "dynamics"), x, n, param_vector(a))
    assert f"  xdot[w]: derivation {float(xdot[w, 0])!r}, expected {float(expected[w])!r}" in message
    assert len([line for line in message.splitlines() if line.startswith("  xdot[")]) == 1

def test_a_spec_disagreement_names_the_section_and_the_formula():
    x = np.zeros(len(params.STATE.labels))
    with pytest.raises(AssertionError, match=r'docs/model.md "Gravity".*\n\s*F_g\[z_b\] \(F_g\^b = m\*g'):
        assert_matches_spec("blocks", "gravity_body", [x[3:6], [2.0, 9.81]], {"F_g": [0.0, 0.0, 1.0]}, "Gravity",
                            "F_g^b = m*g * [-s_th, c_th*s_phi, c_th*c_phi]")


def test_a_nan_expectation_is_not_checked_and_a_nan_result_fails():
    x = np.zeros(len(params.STATE.labels))
    assert_matches_spec("blocks", "gravity_body", [x[3:6], [2.0, 9.81]], {"F_g": [np.nan, np.nan, 2.0 * 9.81]}, "Gravity")
    with pytest.raises(AssertionError, match=r"F_g\[z_b\]: derivation nan"):
        assert_matches_spec("blocks", "gravity_body", [x[3:6], [np.nan, 9.81]], {"F_g": [0.0, 0.0, 1.0]}, "Gravity")

