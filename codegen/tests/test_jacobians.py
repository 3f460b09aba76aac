"""The exported Jacobians against derivatives of the numpy reference model:
complex steps in extended precision (exact to round-off, compared at the
term scale) and central finite differences (a coarse, independent check of
the complex-step machinery itself)."""

import numpy as np
import pytest

import params
import reference
from agreement import assert_functions_agree, assert_matches_reference, extended_jacobian
from conftest import (
    casadi_function, param_vector, random_airframe, random_rotor_speeds, random_state, random_vector,
)


def check_jacobians(model, x, u, p, reference_function, reference_args):
    """`model.jacobians` at `(x, u, p)` against complex steps of `reference_function(x, u, *reference_args)`."""
    args = [x, u, *reference_args]
    expected = {
        "A": extended_jacobian(reference_function, args, 0),
        "B": extended_jacobian(reference_function, args, 1),
    }
    got = assert_matches_reference(model, "jacobians", [x, u, p], expected, reference_function)
    # Central differences: truncation and round-off limited, so loose; their
    # scale is the largest entry of the complex-step Jacobian.
    for name, wrt in (("A", x), ("B", u)):
        fd = reference.central_difference(
            (lambda z: reference_function(z, u, *reference_args)) if name == "A"
            else (lambda z: reference_function(x, z, *reference_args)),
            wrt, 1e-6 * np.maximum(1.0, np.abs(wrt)),
        )
        scale = max(1.0, np.max(np.abs(expected[name])))
        np.testing.assert_allclose(got[name], fd, rtol=1e-6, atol=1e-6 * scale,
                                   err_msg=f"{model}: {name} vs central differences")


def rigid_body_xdot(x, wrench, a):
    """`reference.rigid_body_xdot` with the wrench as one input, as the model takes it."""
    return reference.rigid_body_xdot(x, wrench[0:3], wrench[3:6], a)


def test_quadrotor_jacobians_match_reference(rng):
    for _ in range(20):
        a = random_airframe(rng)
        x = random_state(rng)
        n = random_rotor_speeds(rng)
        check_jacobians("quadrotor", x, n, param_vector(a), reference.quadrotor_xdot, [a])


def test_rigid_body_jacobians_match_reference(rng):
    for _ in range(20):
        a = random_airframe(rng)
        x = random_state(rng)
        u = random_vector(params.WRENCH, rng)
        check_jacobians("rigid_body", x, u, param_vector(a, params.RIGID_BODY_PARAMETERS), rigid_body_xdot, [a])


def test_jacobians_at_extreme_points():
    """Large rates, very unequal inertia, strong wrench: where finite differences lose digits to round-off."""
    x = np.array([
        67.1, -72.5, -58.0, -1.648, 0.4969, 1.5018, 1.474, -5.906, 9.673, -2.277, 0.2424, 2.810,
    ])
    wrench = np.array([-22.3, 423.7, 528.7, -76.5, 122.5, -11.3])
    body = {"m": 32.4, "g": 8.38, "Jx": 0.00102, "Jy": 0.00587, "Jz": 0.00464, "Jxz": -0.00193}
    p = param_vector(body, params.RIGID_BODY_PARAMETERS)
    expected = {
        "A": extended_jacobian(rigid_body_xdot, [x, wrench, body], 0),
        "B": extended_jacobian(rigid_body_xdot, [x, wrench, body], 1),
    }
    assert_matches_reference("rigid_body", "jacobians", [x, wrench, p], expected, reference.rigid_body_xdot)


MODELS = {
    "rigid_body": lambda rng: (random_state(rng), random_vector(params.WRENCH, rng),
                               param_vector(random_airframe(rng), params.RIGID_BODY_PARAMETERS)),
    "quadrotor": lambda rng: (random_state(rng), random_rotor_speeds(rng), param_vector(random_airframe(rng))),
}


@pytest.mark.parametrize("model", sorted(MODELS))
def test_dynamics_and_jacobians_agree_with_the_separate_functions(model, rng):
    for _ in range(10):
        args = MODELS[model](rng)
        everything = (model, "dynamics_and_jacobians", args)
        header = f"{model}: dynamics_and_jacobians disagrees with"
        whole = slice(None)
        assert_functions_agree(everything, (model, "dynamics", args), [("xdot", whole, "xdot", whole)],
                               f"{header} dynamics")
        assert_functions_agree(everything, (model, "jacobians", args),
                               [("A", whole, "A", whole), ("B", whole, "B", whole)], f"{header} jacobians")


def test_rigid_body_structural_sparsity():
    """Structural zeros that docs/model.md implies stay out of the pattern (no psi, position dependence)."""
    jac = casadi_function("rigid_body", "jacobians")
    A = jac.sparsity_out(0)
    B = jac.sparsity_out(1)
    labels = params.STATE.labels
    n = len(labels)
    pattern_A = np.zeros((n, n), bool)
    for col in range(n):
        for k in range(A.colind()[col], A.colind()[col + 1]):
            pattern_A[A.row()[k], col] = True
    position = [labels.index(s) for s in ("p_n", "p_e", "p_d")]
    psi = labels.index("psi")
    rates = [labels.index(s) for s in params.RATES.labels]
    assert not pattern_A[:, position].any()               # nothing depends on position
    assert not np.delete(pattern_A[:, psi], position).any()  # only the NED velocity depends on psi
    assert not np.delete(pattern_A[rates], rates, axis=1).any()  # rates depend on rates only
    assert B.nnz() == 3 + 5                               # I/m on the force, J^-1 (5 non-zeros) on the moment

